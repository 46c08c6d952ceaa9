#include "core/contact/elastic_foundation.h"

#include <cmath>
#include <initializer_list>
#include <numbers>

namespace jw::contact {

double elasticFoundationForce_N(double kf_Npm3, double R2_m, double c_m, double delta_m) {
  if (delta_m <= 0.0) return 0.0;
  // The bracket of the formula (docs/model.md, "Elastic foundation (Winkler)"),
  // (c + d)(1 - x0^3)/3 - c (1 - x0^2)/2 with x0 = c/(c + d), equals d^2 (2 + x0) / (6 (c + d)): no cancellation for d << c.
  const double a = c_m + delta_m;
  const double x0 = c_m / a;
  return 2.0 * std::numbers::pi * R2_m * R2_m * kf_Npm3 * delta_m * delta_m * (2.0 + x0) / (6.0 * a);
}

double elasticFoundationPressure_Pa(double kf_Npm3, double c_m, double delta_m, double phi_rad) {
  const double u = (c_m + delta_m) * std::cos(phi_rad) - c_m;
  return u > 0.0 ? kf_Npm3 * u : 0.0;
}

double elasticFoundationCapAngle_rad(double c_m, double delta_m) {
  if (delta_m <= 0.0) return 0.0;
  return std::acos(c_m / (c_m + delta_m));
}

double elasticFoundationEnergy_J(double kf_Npm3, double R2_m, double c_m, double delta_m) {
  if (delta_m <= 0.0) return 0.0;
  // 8-point Gauss-Legendre on [0, delta]; F_el is smooth (polynomial-like) there.
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double sum = 0.0;
  for (int k = 0; k < 4; ++k)
    for (int s : {-1, 1}) sum += w[k] * elasticFoundationForce_N(kf_Npm3, R2_m, c_m, 0.5 * delta_m * (1.0 + s * x[k]));
  return 0.5 * delta_m * sum;
}

}  // namespace jw::contact
