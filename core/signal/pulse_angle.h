#pragma once
// Crank angle from a once-per-revolution pulse (the rig's photoelectric tach):
// each rising edge through the mid threshold is one more revolution; the angle
// is linear in time between edges and extrapolated with the nearest period.
#include <optional>
#include <vector>

namespace jw::signal {

struct PulseAngle {
  std::vector<double> angle_rad;  // unwrapped, 0 at the first edge
  std::vector<double> edge_time_s;
  double threshold = 0.0;         // (min + max) / 2 of the pulse signal
};

// nullopt when there are fewer than two rising edges.
std::optional<PulseAngle> angleFromOncePerRevPulse(const std::vector<double>& time_s,
                                                   const std::vector<double>& pulse);

}  // namespace jw::signal
