#pragma once
// The "other rig" of the rig issue, shared by the tests that check that nothing
// derived from geometry comes from the reference rig: crank 0.07 m, rod 0.28 m,
// crank pivot (0, 0.09, 0.11) m, guide along x through the origin, crank
// assembled along +z at driver angle 0 (50 r/min and 0.20 mm clearance are the
// tests' to set). And the RMS difference the engine tests compare runs by.
#include <cmath>
#include <limits>
#include <vector>

#include "core/rssp/rssp_closed_form.h"

namespace jw::testing {

inline rssp::RsspGeometry otherRigGeometry() {
  rssp::RsspGeometry g;
  g.crank_pivot_x_m = 0.0;
  g.crank_pivot_y_m = 0.09;
  g.crank_pivot_z_m = 0.11;
  g.crank_length_m = 0.07;
  g.rod_length_m = 0.28;
  g.guide_offset_y_m = 0.0;
  g.guide_offset_z_m = 0.0;
  g.crank_angle_offset_rad = 0.0;
  return g;
}

// sqrt(mean((a - b)^2)); infinity for arrays of other lengths or none.
inline double rmsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace jw::testing
