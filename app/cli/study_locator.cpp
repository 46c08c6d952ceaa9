#include "study_locator.h"

#include <filesystem>
#include <stdexcept>

#include <unistd.h>

namespace jw::cli {

// The bundled studies sit in share/jointwear/studies beside the executable's
// bin/: in an install prefix (cmake --install, the .deb) and in the build tree
// alike (cmake/JointWearInstall.cmake), so nothing depends on the source tree.
std::string findBundledStudy(const std::string& fileName) {
  namespace fs = std::filesystem;
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw std::runtime_error("cannot find the bundled study " + fileName + ": /proc/self/exe unreadable");
  const fs::path dir = fs::path(std::string(buf, static_cast<size_t>(n))).parent_path() / "../share/jointwear/studies";
  const fs::path file = (dir / fileName).lexically_normal();
  if (!fs::exists(file))
    throw std::runtime_error("cannot find the bundled study " + file.string() +
                             " (is jointwear-cli installed with its share/jointwear folder?); give --study FILE");
  return file.string();
}

}  // namespace jw::cli
