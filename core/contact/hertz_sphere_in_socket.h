#pragma once
// Hertz contact of a sphere inside a spherical socket (conformal, concave).
// Source: K. L. Johnson, Contact Mechanics (1985), sec. 4.2, with the concave
// curvature 1/R = 1/R1 - 1/R2; as used for spherical clearance joints by
// P. Flores et al., Nonlinear Dyn. 2006: K = (4/3) E* sqrt(R1 R2 / (R2 - R1)),
// F = K delta^1.5, with 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
namespace jw::contact {

// Effective modulus E* of two elastic bodies (Pa).
double effectiveModulus_Pa(double E1_Pa, double nu1, double E2_Pa, double nu2);

// K of a ball of radius R1 in a socket of radius R2 > R1 (N/m^1.5).
double hertzSphereInSocketStiffness(double Estar_Pa, double R1_m, double R2_m);

// F_el = K delta^1.5 for delta > 0, else 0 (N).
double hertzForce_N(double K, double delta_m);

// Elastic energy stored at penetration delta: (2/5) K delta^2.5 (J).
double hertzEnergy_J(double K, double delta_m);

// Radius of the circular contact patch: a = (3 F R / (4 E*))^(1/3) with the
// concave effective radius R = R1 R2 / (R2 - R1); Johnson eq. 4.22.
double hertzContactRadius_m(double force_N, double Estar_Pa, double R1_m, double R2_m);

}  // namespace jw::contact
