#pragma once
// Hu & Guo, "A dissipative contact force model for impact analysis in multibody
// dynamics", Multibody Syst. Dyn. 35 (2015):
//   F = F_el (1 + 3 (1 - cr) / (2 cr) * ddelta / v0).
namespace jw::contact {
inline double huGuoFactor(double cr) { return 3.0 * (1.0 - cr) / (2.0 * cr); }
}  // namespace jw::contact
