#include "core/wear/wear_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <boost/math/tools/minima.hpp>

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
  // Brent's method on ln k over the whole bracket (Boost.Math): one variable,
  // no derivative (each evaluation may be a whole wear prediction). Its
  // stopping width is relative to |x|, so it searches u = (ln k - ln k_min) / span
  // in [0, 1], where relTol in ln k is relTol / span in u.
  const double lnMin = std::log(kMin);
  const double span = std::log(kMax / kMin);
  const int bits = std::clamp(static_cast<int>(std::ceil(1.0 - std::log2(relTol / span))), 4,
                              std::numeric_limits<double>::digits / 2);
  std::uintmax_t maxIterations = 200;
  const double u = boost::math::tools::brent_find_minima(
                       [&](double x) { return misfit(lnMin + x * span, nullptr); }, 0.0, 1.0, bits, maxIterations)
                       .first;
  const double lnk = lnMin + u * span;
  res.k_m2_per_N = std::exp(lnk);
  const double s = misfit(lnk, &res.predicted_m);
  res.residual_log = std::sqrt(s / res.quadrants_used);
  return res;
}

}  // namespace jw::wear
