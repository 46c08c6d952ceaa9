#include "core/io/units.h"

#include <array>
#include <utility>

namespace jw::io {

namespace {
constexpr double kStandardGravity_mps2 = 9.80665;
}

std::optional<UnitInfo> parseUnit(std::string_view u) {
  if (u == "s") return UnitInfo{Quantity::Time, 1.0, "s", "s"};
  if (u == "ms") return UnitInfo{Quantity::Time, 1e-3, "s", "s"};
  if (u == "deg" || u == "\u00B0") return UnitInfo{Quantity::Angle, 3.14159265358979323846 / 180.0, "rad", "rad"};
  if (u == "rad") return UnitInfo{Quantity::Angle, 1.0, "rad", "rad"};
  if (u == "m/s^2" || u == "m/s2" || u == "m/s\u00B2") return UnitInfo{Quantity::Acceleration, 1.0, "m/s^2", "mps2"};
  if (u == "mm/s^2" || u == "mm/s2" || u == "mm/s\u00B2") return UnitInfo{Quantity::Acceleration, 1e-3, "m/s^2", "mps2"};
  if (u == "g") return UnitInfo{Quantity::Acceleration, kStandardGravity_mps2, "m/s^2", "mps2"};
  if (u == "m") return UnitInfo{Quantity::Length, 1.0, "m", "m"};
  if (u == "mm") return UnitInfo{Quantity::Length, 1e-3, "m", "m"};
  if (u == "um" || u == "\u00B5m" || u == "\u03BCm") return UnitInfo{Quantity::Length, 1e-6, "m", "m"};
  if (u == "m/s") return UnitInfo{Quantity::Velocity, 1.0, "m/s", "mps"};
  if (u == "mm/s") return UnitInfo{Quantity::Velocity, 1e-3, "m/s", "mps"};
  return std::nullopt;
}

std::optional<NameUnit> unitFromNameSuffix(std::string_view name) {
  // Longest suffixes first so "_mps2" is not read as "_s".
  static const std::array<std::pair<std::string_view, std::string_view>, 11> kSuffixes{{
      {"_mmps2", "mm/s^2"}, {"_mps2", "m/s^2"}, {"_mmps", "mm/s"}, {"_mps", "m/s"}, {"_deg", "deg"},
      {"_rad", "rad"}, {"_ms", "ms"}, {"_mm", "mm"}, {"_um", "um"}, {"_s", "s"}, {"_m", "m"}}};
  for (const auto& [suffix, unit] : kSuffixes)
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix)
      return NameUnit{std::string(unit), suffix.size()};
  return std::nullopt;
}

}  // namespace jw::io
