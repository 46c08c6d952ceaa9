#include "core/wear/wear_calibration.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

namespace jw::wear {

CalibrationResult calibrateWearCoefficient(const std::array<double, 4>& measured,
                                           const std::function<std::array<double, 4>(double k)>& predict,
                                           double k0, double kMin, double kMax, double relTol) {
  if (!(kMin > 0.0 && kMax > kMin && k0 >= kMin && k0 <= kMax))
    throw std::invalid_argument("calibration: need 0 < k_min <= k_initial <= k_max");
  CalibrationResult res;
  for (double d : measured)
    if (std::isfinite(d) && d > 0.0) ++res.quadrants_used;
  if (res.quadrants_used == 0) throw std::invalid_argument("calibration: no measured quadrant depth");

  auto misfit = [&](double lnk, std::array<double, 4>* pred) {
    const std::array<double, 4> d = predict(std::exp(lnk));
    ++res.evaluations;
    if (pred) *pred = d;
    double s = 0.0;
    for (int q = 0; q < 4; ++q) {
      if (!(std::isfinite(measured[q]) && measured[q] > 0.0)) continue;
      const double r = std::log(std::max(d[q], 1e-300)) - std::log(measured[q]);
      s += r * r;
    }
    return s;
  };
  struct Ctx {
    decltype(misfit)* f;
  } ctx{&misfit};
  // BOBYQA needs at least two variables: the second one is a dummy that does not enter the misfit.
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  opt.set_lower_bounds({std::log(kMin), -1.0});
  opt.set_upper_bounds({std::log(kMax), 1.0});
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
        return (*static_cast<Ctx*>(data)->f)(x[0], nullptr) + x[1] * x[1];
      },
      &ctx);
  opt.set_xtol_abs({relTol, 1e-6});
  opt.set_maxeval(200);
  const double span = std::log(kMax / kMin);
  opt.set_initial_step({std::min(0.5, 0.25 * span), 0.1});
  std::vector<double> x{std::log(k0), 0.0};
  double fmin = 0.0;
  try {
    opt.optimize(x, fmin);
  } catch (const nlopt::roundoff_limited&) {
    // converged as far as the arithmetic allows: x holds the best point
  }
  res.k_m2_per_N = std::exp(x[0]);
  const double s = misfit(x[0], &res.predicted_m);
  res.residual_log = std::sqrt(s / res.quadrants_used);
  return res;
}

}  // namespace jw::wear
