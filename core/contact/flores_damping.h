#pragma once
// Flores, Machado, Silva & Martins, "On the continuous contact force models for
// soft materials in multibody dynamics", Multibody Syst. Dyn. 25 (2011):
//   F = F_el (1 + 8 (1 - cr) / (5 cr) * ddelta / v0).
namespace jw::contact {
inline double floresFactor(double cr) { return 8.0 * (1.0 - cr) / (5.0 * cr); }
}  // namespace jw::contact
