#include "core/contact/ambrosio_friction.h"

namespace jw::contact {

double ambrosioBlend(double speed_mps, double v0_mps, double v1_mps) {
  if (speed_mps <= v0_mps) return 0.0;
  if (speed_mps >= v1_mps) return 1.0;
  const double s = (speed_mps - v0_mps) / (v1_mps - v0_mps);
  return s * s * (3.0 - 2.0 * s);
}

math::Vec3 ambrosioFrictionForce_N(const FrictionParams& p, double normalForce_N, const math::Vec3& vt_W) {
  const double speed = vt_W.norm();
  if (!p.enabled || normalForce_N <= 0.0 || speed <= p.stick_velocity_mps) return math::Vec3::Zero();
  const double cd = ambrosioBlend(speed, p.stick_velocity_mps, p.slip_velocity_mps);
  return (-p.coefficient * cd * normalForce_N / speed) * vt_W;
}

}  // namespace jw::contact
