#pragma once
// Elastic-foundation (Winkler) contact of a ball in a spherical shell: pressure
// p = k_f u with u the local interference. For a spherical shell of radius R2,
// clearance c and penetration delta, with x0 = c / (c + delta), integrating
// p cos(phi) over the contact cap (dA = 2 pi R2^2 sin(phi) dphi) gives
//   F_el = 2 pi R2^2 k_f [ (c + delta)(1 - x0^3)/3 - c (1 - x0^2)/2 ]
// (docs/model.md, "Elastic foundation (Winkler)"; Y. Bei and B. J. Fregly, Med. Eng. Phys.
// 26 (2004) for the foundation model of conformal joints).
namespace jw::contact {

// Normal force (N) for foundation stiffness kf_Npm3 (N/m^3).
double elasticFoundationForce_N(double kf_Npm3, double R2_m, double c_m, double delta_m);

// Pressure at polar angle phi from the contact normal (Pa).
double elasticFoundationPressure_Pa(double kf_Npm3, double c_m, double delta_m, double phi_rad);

// Half-angle of the contact cap: cos(phi_max) = c / (c + delta).
double elasticFoundationCapAngle_rad(double c_m, double delta_m);

// Elastic energy: the integral of F_el over delta, by Gauss-Legendre quadrature (J).
double elasticFoundationEnergy_J(double kf_Npm3, double R2_m, double c_m, double delta_m);

}  // namespace jw::contact
