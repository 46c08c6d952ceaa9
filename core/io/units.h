#pragma once
// The measurement units the importers accept and their conversion to SI.
#include <optional>
#include <string>
#include <string_view>

namespace jw::io {

enum class Quantity { Time, Angle, Acceleration, Length, Velocity, Dimensionless };

struct UnitInfo {
  Quantity quantity;
  double to_si = 1.0;        // SI value = value * to_si
  std::string si_unit;       // "s", "rad", "m/s^2", "m", "m/s", ""
  std::string si_suffix;     // appended to channel names: "s", "rad", "mps2", "m", "mps", ""
};

// "s", "ms", "deg" (or the degree sign), "rad", "m/s^2" (or "m/s2", "m/s" with a
// superscript two), "g" (9.80665 m/s^2), "mm/s^2", "m", "mm", "um" (or with the
// micro sign), "m/s", "mm/s"; case-sensitive (UTF-8); nullopt for anything else.
std::optional<UnitInfo> parseUnit(std::string_view unit);

// A unit written as a name suffix ("time_s", "crank_angle_deg", "accel_x_mps2"):
// returns the suffix's unit string ("s", "deg", "m/s^2") and the length of
// "_suffix", or nullopt when the name has no known unit suffix.
struct NameUnit {
  std::string unit;
  std::size_t suffix_length;
};
std::optional<NameUnit> unitFromNameSuffix(std::string_view name);

}  // namespace jw::io
