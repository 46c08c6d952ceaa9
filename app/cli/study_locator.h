#pragma once
// Finds a study file shipped in resources/studies/: next to the executable's
// install tree, or in the source tree the binary was built from.
#include <string>

namespace jw::cli {
std::string findBundledStudy(const std::string& fileName);
}
