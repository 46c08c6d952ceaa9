#pragma once
// Modified Coulomb friction with a velocity blend (J. Ambrosio, "Impact of rigid
// and flexible multibody systems: deformation description and contact models",
// 2003): F_t = -mu c_d(|v_t|) F_n v_t / |v_t|, c_d = 0 below v0, 1 above v1 and
// c_d = s^2 (3 - 2 s), s = (|v_t| - v0)/(v1 - v0), in between.
#include "core/contact/clearance_contact_params.h"
#include "core/math/rotation.h"

namespace jw::contact {

double ambrosioBlend(double speed_mps, double v0_mps, double v1_mps);

// Friction force on the body whose relative tangential velocity is vt_W (N).
math::Vec3 ambrosioFrictionForce_N(const FrictionParams& p, double normalForce_N, const math::Vec3& vt_W);

}  // namespace jw::contact
