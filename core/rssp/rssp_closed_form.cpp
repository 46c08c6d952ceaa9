#include "core/rssp/rssp_closed_form.h"

#include <cmath>
#include <stdexcept>

namespace jw::rssp {

SliderKinematics sliderKinematics(const RsspGeometry& g, double theta_rad, double omega_radps,
                                  double alpha_radps2) {
  const double r = g.crank_length_m;
  const double phi = theta_rad + g.crank_angle_offset_rad;
  // B relative to the guide line: only these two components enter x.
  const double yB = g.crank_pivot_y_m - r * std::sin(phi) - g.guide_offset_y_m;
  const double zB = g.crank_pivot_z_m + r * std::cos(phi) - g.guide_offset_z_m;
  const double s = g.rod_length_m * g.rod_length_m - yB * yB - zB * zB;  // (x - xA)^2
  if (s <= 0.0) throw std::domain_error("slider-crank cannot be assembled at this crank angle");
  const double x = std::sqrt(s);
  // d(yB)/dtheta, d(zB)/dtheta and second derivatives.
  const double dy = -r * std::cos(phi), dz = -r * std::sin(phi);
  const double ddy = r * std::sin(phi), ddz = -r * std::cos(phi);
  // x^2 = L^2 - yB^2 - zB^2 -> x x' = -(yB y' + zB z'), x x'' + x'^2 = -(y'^2 + yB y'' + z'^2 + zB z'').
  const double xp = -(yB * dy + zB * dz) / x;
  const double xpp = (-(dy * dy + yB * ddy + dz * dz + zB * ddz) - xp * xp) / x;
  return {g.crank_pivot_x_m + x, xp * omega_radps, xpp * omega_radps * omega_radps + xp * alpha_radps2};
}

}  // namespace jw::rssp
