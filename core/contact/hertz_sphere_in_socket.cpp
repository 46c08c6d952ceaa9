#include "core/contact/hertz_sphere_in_socket.h"

#include <cmath>

namespace jw::contact {

double effectiveModulus_Pa(double E1_Pa, double nu1, double E2_Pa, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / E1_Pa + (1.0 - nu2 * nu2) / E2_Pa);
}

double hertzSphereInSocketStiffness(double Estar_Pa, double R1_m, double R2_m) {
  return 4.0 / 3.0 * Estar_Pa * std::sqrt(R1_m * R2_m / (R2_m - R1_m));
}

double hertzForce_N(double K, double delta_m) { return delta_m > 0.0 ? K * delta_m * std::sqrt(delta_m) : 0.0; }

double hertzEnergy_J(double K, double delta_m) {
  return delta_m > 0.0 ? 0.4 * K * delta_m * delta_m * std::sqrt(delta_m) : 0.0;
}

double hertzContactRadius_m(double force_N, double Estar_Pa, double R1_m, double R2_m) {
  if (force_N <= 0.0) return 0.0;
  const double R = R1_m * R2_m / (R2_m - R1_m);
  return std::cbrt(3.0 * force_N * R / (4.0 * Estar_Pa));
}

}  // namespace jw::contact
