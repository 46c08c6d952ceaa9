#pragma once
// Lankarani & Nikravesh, "A contact force model with hysteresis damping for
// impact analysis of multibody systems", J. Mech. Des. 112 (1990):
//   F = F_el (1 + 3 (1 - cr^2) / 4 * ddelta / v0).
namespace jw::contact {
inline double lankaraniNikraveshFactor(double cr) { return 3.0 * (1.0 - cr * cr) / 4.0; }
}  // namespace jw::contact
