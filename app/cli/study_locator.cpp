#include "study_locator.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include <unistd.h>

namespace jw::cli {

std::string findBundledStudy(const std::string& fileName) {
  namespace fs = std::filesystem;
  std::vector<fs::path> roots;
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    const fs::path exe(std::string(buf, static_cast<size_t>(n)));
    roots.push_back(exe.parent_path() / "../share/jointwear/studies");
  }
  roots.push_back(fs::path(JW_SOURCE_DIR) / "resources/studies");
  for (const auto& r : roots)
    if (fs::exists(r / fileName)) return (r / fileName).string();
  throw std::runtime_error("cannot find the bundled study " + fileName + " (looked in resources/studies)");
}

}  // namespace jw::cli
