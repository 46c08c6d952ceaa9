#pragma once
// Removal of the crank's start-up and run-down (the paper's "bad points"): the
// crank speed is estimated by a centred difference of the angle, the steady
// speed is its median, and the kept range is from the first to the last sample
// whose speed lies within the tolerance band around it.
#include <cstddef>
#include <string>
#include <vector>

namespace jw::signal {

struct TrimOptions {
  double speed_tolerance = 0.05;  // band half-width as a fraction of the steady speed
  double speed_window_s = 0.01;   // span of the centred difference
};

struct TrimResult {
  std::size_t begin = 0, end = 0;     // kept samples [begin, end)
  double steady_speed_radps = 0.0;    // median crank speed
  double low_threshold_radps = 0.0;   // band shown to the user
  double high_threshold_radps = 0.0;
  std::string describe() const;       // "kept samples a..b: crank speed within [lo, hi] rad/s ..."
};

// angle_rad must be unwrapped (see unwrapAngle).
TrimResult detectSteadyCrank(const std::vector<double>& time_s, const std::vector<double>& angle_rad,
                             const TrimOptions& options = {});

// Adds 2 pi at each downward jump larger than pi (a 0..360 deg column wrapping).
std::vector<double> unwrapAngle(const std::vector<double>& angle_rad);

}  // namespace jw::signal
