#include "core/wear/archard_wear.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/contact/hertz_sphere_in_socket.h"

namespace jw::wear {

ContactInstant contactInstant(const mb::ContactSample& s, const Vec3& w_ball_W, const Vec3& w_socket_W) {
  ContactInstant c;
  const math::Mat3 RT = s.R_W_socket.transpose();
  c.e_S_m = RT * s.e_W_m;
  const double d = c.e_S_m.norm();
  c.n_S = d > 0 ? Vec3(c.e_S_m / d) : Vec3::UnitX();
  c.normal_force_N = s.in_contact ? s.normal_force_N : 0.0;
  c.elastic_force_N = s.in_contact ? s.elastic_force_N : 0.0;
  c.slip_S_mps = RT * s.slip_velocity_W_mps;
  c.w_rel_S_radps = RT * (w_ball_W - w_socket_W);
  return c;
}

double hertzPatchPressure_Pa(double force_N, double a_m, double r_m) {
  if (!(a_m > 0.0) || r_m >= a_m) return 0.0;
  const double p0 = 3.0 * force_N / (2.0 * std::numbers::pi * a_m * a_m);
  return p0 * std::sqrt(1.0 - (r_m * r_m) / (a_m * a_m));
}

ArchardWear::ArchardWear(const ShellMesh& mesh, const contact::ClearanceContactParams& params,
                         const contact::NormalContactLaw& law)
    : mesh_(mesh),
      p_(params),
      foundation_(law.isFoundation()),
      Estar_(law.effectiveModulus_Pa()),
      kf_(law.foundationStiffness_Npm3()),
      R1_(params.ball_radius_m),
      R2_(params.socketRadius_m()),
      c_(params.radial_clearance_m),
      k_(params.wear_coefficient_m2_per_N) {}

double ArchardWear::patchAngle_rad(const ContactInstant& c) const {
  if (!(c.normal_force_N > 0.0)) return 0.0;
  if (foundation_) {
    const double e = c.e_S_m.norm();
    return e > c_ ? std::acos(c_ / e) : 0.0;
  }
  return contact::hertzContactRadius_m(c.normal_force_N, Estar_, R1_, R2_) / R2_;
}

double ArchardWear::pressure_Pa(const ContactInstant& c, int node) const {
  if (!(c.normal_force_N > 0.0)) return 0.0;
  const Vec3& m = mesh_.direction(node);
  if (foundation_) {
    const double u = c.e_S_m.dot(m) - c_ - mesh_.depth_m()[node];
    if (u <= 0.0) return 0.0;
    const double scale = c.elastic_force_N > 0.0 ? c.normal_force_N / c.elastic_force_N : 1.0;
    return kf_ * u * scale;
  }
  const double a = contact::hertzContactRadius_m(c.normal_force_N, Estar_, R1_, R2_);
  const double ang = std::acos(std::clamp(m.dot(c.n_S), -1.0, 1.0));
  return hertzPatchPressure_Pa(c.normal_force_N, a, R2_ * ang);
}

double ArchardWear::accumulate(const ContactInstant& c, double dt_s, std::vector<double>& dh, double* slidingWork_J) {
  const double ang = patchAngle_rad(c);
  if (!(ang > 0.0)) return 0.0;
  mesh_.nodesWithin(c.n_S, ang, nodes_);
  const std::vector<double>& h = mesh_.depth_m();
  const double a = foundation_ ? 0.0 : R2_ * ang;
  const double p0 = foundation_ ? 0.0 : 3.0 * c.normal_force_N / (2.0 * std::numbers::pi * a * a);
  const double scale = foundation_ && c.elastic_force_N > 0.0 ? c.normal_force_N / c.elastic_force_N : 1.0;
  const Vec3 pc = R2_ * c.n_S;
  double vol = 0.0, work = 0.0;
  for (int i : nodes_) {
    const Vec3& m = mesh_.direction(i);
    double p;
    if (foundation_) {
      const double u = c.e_S_m.dot(m) - c_ - h[i];
      if (u <= 0.0) continue;
      p = kf_ * u * scale;
    } else {
      const double r = R2_ * std::acos(std::clamp(m.dot(c.n_S), -1.0, 1.0));
      if (r >= a) continue;
      p = p0 * std::sqrt(1.0 - (r * r) / (a * a));
    }
    Vec3 v = c.slip_S_mps + c.w_rel_S_radps.cross(R2_ * m - pc);
    v -= v.dot(m) * m;
    const double pv = p * v.norm();
    const double d = k_ * pv * dt_s;
    dh[i] += d;
    vol += d * mesh_.area_m2(i);
    work += pv * mesh_.area_m2(i) * dt_s;
  }
  if (slidingWork_J) *slidingWork_J += work;
  return vol;
}

double wornFoundationForce_N(const ShellMesh& mesh, double kf_Npm3, double c_m, const Vec3& e_S_m) {
  const double e = e_S_m.norm();
  if (!(e > c_m)) return 0.0;
  const Vec3 n = e_S_m / e;
  const std::vector<double>& h = mesh.depth_m();
  double F = 0.0;
  mesh.forEachNodeWithin(n, std::acos(c_m / e), [&](int i, double cosPhi) {
    const double u = e_S_m.dot(mesh.direction(i)) - c_m - h[i];
    if (u > 0.0) F += kf_Npm3 * u * cosPhi * mesh.area_m2(i);
  });
  return F;
}

}  // namespace jw::wear
