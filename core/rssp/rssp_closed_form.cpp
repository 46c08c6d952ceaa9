#include "core/rssp/rssp_closed_form.h"

#include <cmath>
#include <stdexcept>

namespace jw::rssp {

SliderKinematics sliderKinematics(const RsspGeometry& g, double theta_rad, double omega_radps,
                                  double alpha_radps2) {
  const double r = g.crank_length_m;
  const double yB = g.crank_pivot_y_m - r * std::sin(theta_rad);
  const double zB = g.crank_pivot_z_m + r * std::cos(theta_rad);
  const double s = g.rod_length_m * g.rod_length_m - yB * yB - zB * zB;  // x^2
  if (s <= 0.0) throw std::domain_error("slider-crank cannot be assembled at this crank angle");
  const double x = std::sqrt(s);
  // d(yB)/dtheta, d(zB)/dtheta and second derivatives.
  const double dy = -r * std::cos(theta_rad), dz = -r * std::sin(theta_rad);
  const double ddy = r * std::sin(theta_rad), ddz = -r * std::cos(theta_rad);
  // x^2 = L^2 - yB^2 - zB^2 -> x x' = -(yB y' + zB z'), x x'' + x'^2 = -(y'^2 + yB y'' + z'^2 + zB z'').
  const double xp = -(yB * dy + zB * dz) / x;
  const double xpp = (-(dy * dy + yB * ddy + dz * dz + zB * ddz) - xp * xp) / x;
  return {x, xp * omega_radps, xpp * omega_radps * omega_radps + xp * alpha_radps2};
}

}  // namespace jw::rssp
