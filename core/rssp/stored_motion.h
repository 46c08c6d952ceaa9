#pragma once
// The motion of a stored run over one crank revolution, for animating the
// mechanism (core/rssp/mechanism_pose.h): crank angle, slider position and the
// clearance joint's eccentricity sample by sample, read at any crank angle.
#include <optional>
#include <vector>

#include "core/results/simulation_result.h"
#include "core/rssp/mechanism_pose.h"

namespace jw::rssp {

struct StoredMotion {
  std::vector<double> angle_rad;  // increasing within [0, 2 pi)
  std::vector<double> slider_x_m, e_x_m, e_y_m, e_z_m;  // e_*: empty when the run has none
};

// The last complete revolution of the channels (crank_angle_rad wrapped to
// 0..2 pi, disp_x_m; e_x_m/e_y_m/e_z_m if stored), or the whole run when it
// holds less. Nullopt without crank_angle_rad and disp_x_m of equal length.
std::optional<StoredMotion> lastRevolution(const std::vector<results::Channel>& channels);

// The sample at crank angle angle_rad (any value; taken modulo 2 pi), linear
// between the two stored samples around it (across the wrap too, unless the
// revolution is incomplete there: then the nearest end).
RunSample sampleAtAngle(const StoredMotion& m, double angle_rad);

}  // namespace jw::rssp
