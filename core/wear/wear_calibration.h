#pragma once
// Calibration of the wear coefficient k = K_W / H to measured maximum depths per
// quadrant of the shell (docs/model.md, "Calibration": k is a calibration
// parameter): k minimises the least-squares misfit on a log scale,
//   S(k) = sum over measured quadrants of (ln d_pred,q(k) - ln d_meas,q)^2,
// searched over ln k within [k_min, k_max] by Brent's method (R. P. Brent,
// Algorithms for Minimization without Derivatives, 1973, ch. 5; Boost.Math's
// brent_find_minima): derivative-free, since each evaluation of d_pred may be
// a whole wear prediction. The residual reported is sqrt(S / n), the RMS log misfit.
#include <array>
#include <functional>

namespace jw::wear {

struct CalibrationResult {
  double k_m2_per_N = 0.0;
  double residual_log = 0.0;               // RMS of ln(predicted / measured) over the measured quadrants
  std::array<double, 4> predicted_m{0, 0, 0, 0};  // at the fitted k
  int evaluations = 0;
  int quadrants_used = 0;
};

// measured_m: maximum depth per quadrant, <= 0 or NaN where not measured.
// predict(k): the predicted maximum depth per quadrant for coefficient k.
// k_initial is checked to lie within the bounds; Brent's method brackets the
// whole interval, so it needs no starting point.
CalibrationResult calibrateWearCoefficient(const std::array<double, 4>& measured_m,
                                           const std::function<std::array<double, 4>(double k)>& predict,
                                           double k_initial, double k_min, double k_max, double relativeTolerance = 1e-4);

}  // namespace jw::wear
