#include "core/multibody/system.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/contact/ambrosio_friction.h"

namespace jw::mb {

using math::skew;

namespace {

Vec3 toBody(const Body* b, const Vec3& v_W) { return b ? Vec3(b->R_WB.transpose() * v_W) : v_W; }
Vec3 pointToBody(const Body* b, const Vec3& p_W) { return b ? Vec3(b->R_WB.transpose() * (p_W - b->p_WBo_W)) : p_W; }

// A 6 x 6 LU factorisation with partial pivoting, row-major in place; false
// when a pivot is negligible against the largest entry. Written out because
// Eigen's general kernel spends about five times as long on this size, and it
// runs at every evaluation.
bool luFactor6(double* a, int* perm) {
  double scale = 0.0;
  for (int k = 0; k < 36; ++k) scale = std::max(scale, std::abs(a[k]));
  for (int i = 0; i < 6; ++i) perm[i] = i;
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::abs(a[6 * r + c]) > std::abs(a[6 * p + c])) p = r;
    if (!(std::abs(a[6 * p + c]) > 1e-12 * scale)) return false;
    if (p != c) {
      for (int k = 0; k < 6; ++k) std::swap(a[6 * p + k], a[6 * c + k]);
      std::swap(perm[p], perm[c]);
    }
    const double inv = 1.0 / a[6 * c + c];
    for (int r = c + 1; r < 6; ++r) {
      const double f = a[6 * r + c] * inv;
      a[6 * r + c] = f;
      if (f != 0.0)
        for (int k = c + 1; k < 6; ++k) a[6 * r + k] -= f * a[6 * c + k];
    }
  }
  return true;
}

// Solves A x = b with the factors of luFactor6 (P A = L U).
void luSolve6(const double* a, const int* perm, const double* b, double* x) {
  for (int i = 0; i < 6; ++i) {
    double v = b[perm[i]];
    for (int k = 0; k < i; ++k) v -= a[6 * i + k] * x[k];
    x[i] = v;
  }
  for (int i = 5; i >= 0; --i) {
    double v = x[i];
    for (int k = i + 1; k < 6; ++k) v -= a[6 * i + k] * x[k];
    x[i] = v / a[6 * i + i];
  }
}

// Solves A^T x = b with the same factors: U^T L^T P x = b.
void luSolveTransposed6(const double* a, const int* perm, const double* b, double* x) {
  double z[6];
  for (int i = 0; i < 6; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= a[6 * k + i] * z[k];
    z[i] = v / a[6 * i + i];
  }
  for (int i = 5; i >= 0; --i) {
    double v = z[i];
    for (int k = i + 1; k < 6; ++k) v -= a[6 * k + i] * z[k];
    z[i] = v;
  }
  for (int i = 0; i < 6; ++i) x[perm[i]] = z[i];
}

double wrapPi(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace

int Model::bodyIndex(const std::string& name) const {
  if (name == "ground") return kGround;
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -2;
}

System::System(const Model& model) : model_(model), nb_(static_cast<int>(model.bodies.size())) {
  if (nb_ == 0) throw std::invalid_argument("the model has no bodies");
  for (const Body& b : model_.bodies) {
    if (!(b.mass_kg > 0.0)) throw std::invalid_argument("body '" + b.name + "': mass must be positive");
    Eigen::SelfAdjointEigenSolver<Mat3> es(b.inertia_B_kgm2);
    if (!(es.eigenvalues().minCoeff() > 0.0))
      throw std::invalid_argument("body '" + b.name + "': inertia tensor is not positive definite");
    inertia_.push_back(b.inertia_B_kgm2);
    inertiaInv_.push_back(b.inertia_B_kgm2.inverse());
  }
  auto bodyPtr = [&](int i) -> const Body* { return i >= 0 ? &model_.bodies[i] : nullptr; };
  auto checkBody = [&](int i, const std::string& what) {
    if (i < kGround || i >= nb_) throw std::invalid_argument(what + ": references a missing body");
  };
  // A primitive between bodies i and j, its vectors given in the world frame at assembly.
  auto newPrimitive = [&](Primitive::Kind kind, int i, int j) {
    Primitive pr;
    pr.kind = kind;
    pr.body_i = i;
    pr.body_j = j;
    return pr;
  };
  auto rowsSoFar = [&] {
    int rows = 0;
    for (const Primitive& p : prims_) rows += p.rows();
    return rows;
  };
  auto addPoint = [&](int i, int j, const Vec3& p_W) {
    Primitive pr = newPrimitive(Primitive::Kind::Point, i, j);
    pr.s_i_B = pointToBody(bodyPtr(i), p_W);
    pr.s_j_B = pointToBody(bodyPtr(j), p_W);
    prims_.push_back(pr);
  };
  auto addDot1 = [&](int i, int j, const Vec3& a_W, const Vec3& b_W) {
    Primitive pr = newPrimitive(Primitive::Kind::Dot1, i, j);
    pr.a_i_B = toBody(bodyPtr(i), a_W.normalized());
    pr.b_j_B = toBody(bodyPtr(j), b_W.normalized());
    prims_.push_back(pr);
  };
  auto addDot2 = [&](int i, int j, const Vec3& a_W, const Vec3& p_W) {
    Primitive pr = newPrimitive(Primitive::Kind::Dot2, i, j);
    pr.a_i_B = toBody(bodyPtr(i), a_W.normalized());
    pr.s_i_B = pointToBody(bodyPtr(i), p_W);
    pr.s_j_B = pointToBody(bodyPtr(j), p_W);
    prims_.push_back(pr);
  };

  for (const Joint& jt : model_.joints) {
    checkBody(jt.body_i, "joint '" + jt.name + "'");
    checkBody(jt.body_j, "joint '" + jt.name + "'");
    if (jt.body_i == jt.body_j) throw std::invalid_argument("joint '" + jt.name + "' connects a body to itself");
    if (jt.friction && jt.type != JointType::Prismatic)
      throw std::invalid_argument("joint '" + jt.name + "': friction is modelled on prismatic joints only");
    const Vec3 a = jt.axis_W.normalized();
    const Vec3 f = math::anyPerpendicular(a), g = a.cross(f);
    switch (jt.type) {
      case JointType::Spherical: addPoint(jt.body_i, jt.body_j, jt.p_joint_W); break;
      case JointType::Revolute:
        addPoint(jt.body_i, jt.body_j, jt.p_joint_W);
        addDot1(jt.body_i, jt.body_j, a, f);
        addDot1(jt.body_i, jt.body_j, a, g);
        break;
      case JointType::Universal: {
        const Vec3 b = jt.axis_j_W.normalized();
        if (std::abs(a.dot(b)) > 1e-9)
          throw std::invalid_argument("universal joint '" + jt.name + "': its two axes must be perpendicular");
        addPoint(jt.body_i, jt.body_j, jt.p_joint_W);
        addDot1(jt.body_i, jt.body_j, a, b);
        break;
      }
      case JointType::Prismatic:
        addDot1(jt.body_i, jt.body_j, a, f);  // axis of i stays perpendicular to f and g of j: parallel axes
        addDot1(jt.body_i, jt.body_j, a, g);
        addDot1(jt.body_i, jt.body_j, f, g);  // no rotation about the axis
        if (jt.friction) {
          const int row = rowsSoFar();
          GuideRuntime gr;
          gr.body_i = jt.body_i;
          gr.body_j = jt.body_j;
          gr.axis_i_B = toBody(bodyPtr(jt.body_i), a);
          gr.rows[0] = row;
          gr.rows[1] = row + 1;
          gr.friction = *jt.friction;
          guides_.push_back(gr);
        }
        addDot2(jt.body_i, jt.body_j, f, jt.p_joint_W);  // the point of j stays on the axis line of i
        addDot2(jt.body_i, jt.body_j, g, jt.p_joint_W);
        break;
      case JointType::Fixed: {
        addPoint(jt.body_i, jt.body_j, jt.p_joint_W);
        const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
        addDot1(jt.body_i, jt.body_j, ex, ey);
        addDot1(jt.body_i, jt.body_j, ey, ez);
        addDot1(jt.body_i, jt.body_j, ez, ex);
        break;
      }
    }
  }
  for (const ClearanceJoint& cj : model_.clearance_joints) {
    checkBody(cj.ball_body, "clearance joint '" + cj.name + "'");
    checkBody(cj.socket_body, "clearance joint '" + cj.name + "'");
    if (cj.ideal) {
      addPoint(cj.socket_body, cj.ball_body, cj.p_centre_W);
      continue;
    }
    ClearanceRuntime cr{cj.ball_body,
                        cj.socket_body,
                        pointToBody(bodyPtr(cj.ball_body), cj.p_centre_W),
                        pointToBody(bodyPtr(cj.socket_body), cj.p_centre_W),
                        cj.contact,
                        contact::NormalContactLaw(cj.contact),
                        0.0,
                        {},
                        {}};
    cr.impact_velocity_mps = cj.contact.impact_velocity_floor_mps;
    clearances_.push_back(std::move(cr));
  }
  if (model_.driver) {
    const Driver& d = *model_.driver;
    if (d.joint < 0 || d.joint >= static_cast<int>(model_.joints.size()))
      throw std::invalid_argument("the driver references a missing joint");
    const Joint& jt = model_.joints[d.joint];
    if (jt.type != JointType::Revolute)
      throw std::invalid_argument("the driver's joint '" + jt.name + "' must be revolute");
    Primitive pr = newPrimitive(Primitive::Kind::Driver, jt.body_i, jt.body_j);
    const Vec3 a = jt.axis_W.normalized();
    const Vec3 f = math::anyPerpendicular(a);
    pr.a_i_B = toBody(bodyPtr(jt.body_i), a);
    pr.f_i_B = toBody(bodyPtr(jt.body_i), f);
    pr.g_j_B = toBody(bodyPtr(jt.body_j), f);
    driverRow_ = rowsSoFar();
    prims_.push_back(pr);
  }
  m_ = 0;
  rowsOfBody_.assign(nb_, {});
  std::vector<std::vector<int>> groundRowsOfBody(nb_);
  for (const Primitive& p : prims_) {
    for (int r = 0; r < p.rows(); ++r) {
      if (p.body_i >= 0) rowsOfBody_[p.body_i].push_back(m_ + r);
      if (p.body_j >= 0) rowsOfBody_[p.body_j].push_back(m_ + r);
      if (p.body_i < 0 && p.body_j >= 0) groundRowsOfBody[p.body_j].push_back(m_ + r);
      if (p.body_j < 0 && p.body_i >= 0) groundRowsOfBody[p.body_i].push_back(m_ + r);
    }
    m_ += p.rows();
  }
  // Driven bodies: six rows to the ground alone. (More would be redundant and
  // fewer leave it free; six dependent ones fail the rank check below.)
  drivenIndex_.assign(nb_, -1);
  std::vector<char> drivenRow(m_, 0);
  for (int b = 0; b < nb_; ++b) {
    if (groundRowsOfBody[b].size() != 6) continue;
    DrivenBody d;
    d.body = b;
    for (int k = 0; k < 6; ++k) {
      d.rows[k] = groundRowsOfBody[b][k];
      drivenRow[d.rows[k]] = 1;
    }
    drivenIndex_[b] = static_cast<int>(driven_.size());
    driven_.push_back(d);
  }
  compact_.assign(m_, -1);
  freeRows_.clear();
  for (int r = 0; r < m_; ++r)
    if (!drivenRow[r]) {
      compact_[r] = static_cast<int>(freeRows_.size());
      freeRows_.push_back(r);
    }
  mF_ = static_cast<int>(freeRows_.size());
  freeRowsOfBody_.assign(nb_, {});
  drivenBodyOfRow_.assign(mF_, -1);
  for (int b = 0; b < nb_; ++b)
    for (int r : rowsOfBody_[b]) {
      if (compact_[r] < 0) continue;
      if (drivenIndex_[b] >= 0) drivenBodyOfRow_[compact_[r]] = b;
      else freeRowsOfBody_[b].push_back(compact_[r]);
    }
  first_.assign(mF_, 0);
  for (int r = 0; r < mF_; ++r) first_[r] = r;
  for (int b = 0; b < nb_; ++b)
    for (int r : freeRowsOfBody_[b]) first_[r] = std::min(first_[r], freeRowsOfBody_[b].front());
  for (int b = 0; b < nb_; ++b)
    if (static_cast<int>(rowsOfBody_[b].size()) > kMaxRowsPerBody)
      throw std::invalid_argument("body '" + model_.bodies[b].name + "' has more than " +
                                  std::to_string(kMaxRowsPerBody) + " constraint equations");
  if (m_ >= 6 * nb_) throw std::invalid_argument("the joints leave the mechanism no degree of freedom");

  kin_.resize(nb_);
  C_.resize(m_, 6 * nb_);
  Y_.resize(m_, 6 * nb_);
  S_.resize(m_, m_);
  gamma_.resize(m_);
  Q_.resize(6 * nb_);
  rhs_.resize(mF_);
  lambda_.resize(m_);
  gammaF_.resize(mF_);
  lambdaF_.resize(mF_);
  udot_.resize(6 * nb_);
  sbuf_.assign(static_cast<size_t>(mF_) * mF_, 0.0);
  ybuf_.assign(static_cast<size_t>(2 * m_) * 6, 0.0);
  Qf_.resize(6 * nb_);
  if (model_.sensor) {
    checkBody(model_.sensor->body, "the sensor");
    if (model_.sensor->body < 0) throw std::invalid_argument("the sensor must sit on a body, not on the ground");
    if (model_.sensor->resonant && !(model_.sensor->natural_frequency_hz > 0.0 && model_.sensor->damping_ratio > 0.0))
      throw std::invalid_argument("the sensor resonance needs a positive natural frequency and damping ratio");
  }

  // Redundant or conflicting joints make C M^-1 C^T singular: refuse them here, with names.
  fillKinematics(assemblyState(), kin_);
  assemble(assemblyState(), 0.0, kin_, &C_, nullptr, nullptr, nullptr);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(C_);
  lu.setThreshold(1e-10);
  if (lu.rank() < m_)
    throw std::invalid_argument("the joints are redundant: " + std::to_string(m_ - lu.rank()) +
                                " constraint equation(s) repeat others (Jacobian rank " + std::to_string(lu.rank()) +
                                " of " + std::to_string(m_) + ")");
}

State System::assemblyState() const {
  State y(stateSize(), 0.0);
  for (int b = 0; b < nb_; ++b) {
    const Body& bd = model_.bodies[b];
    const Eigen::Quaterniond q(bd.R_WB);
    double* qv = &y[qOffset(b)];
    qv[0] = bd.p_WBo_W.x();
    qv[1] = bd.p_WBo_W.y();
    qv[2] = bd.p_WBo_W.z();
    qv[3] = q.w();
    qv[4] = q.x();
    qv[5] = q.y();
    qv[6] = q.z();
    double* uv = &y[uOffset(b)];
    const Vec3 wB = bd.R_WB.transpose() * bd.w_WB_W;
    for (int k = 0; k < 3; ++k) {
      uv[k] = bd.v_WBo_W[k];
      uv[3 + k] = wB[k];
    }
  }
  if (model_.driver) y[phaseOffset()] = model_.driver->initial_angle_rad;
  return y;
}

void System::fillKinematics(const State& y, std::vector<BodyKinematics>& k) const {
  for (int b = 0; b < nb_; ++b) {
    const double* q = &y[qOffset(b)];
    const double* u = &y[uOffset(b)];
    BodyKinematics& bk = k[b];
    bk.r_W = Vec3(q[0], q[1], q[2]);
    bk.R_WB = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    bk.v_W = Vec3(u[0], u[1], u[2]);
    bk.w_B = Vec3(u[3], u[4], u[5]);
    bk.w_W = bk.R_WB * bk.w_B;
  }
}

BodyKinematics System::kinematics(const State& y, int b) const {
  std::vector<BodyKinematics> k(nb_);
  fillKinematics(y, k);
  return k[b];
}

double System::driverSpeed_radps(double phase_rad, double t) const {
  const Driver& d = *model_.driver;
  switch (d.law) {
    case Driver::Law::ConstantSpeed: return d.speed_radps;
    case Driver::Law::SpeedHarmonicsOfAngle: {
      double s = 1.0;
      for (const auto& h : d.harmonics) s += h.relative_amplitude * std::sin(h.order * phase_rad + h.phase_rad);
      return d.speed_radps * s;
    }
    case Driver::Law::SpeedTableOfTime: {
      const auto& ts = d.table_time_s;
      const auto& ws = d.table_speed_radps;
      if (t <= ts.front()) return ws.front();
      if (t >= ts.back()) return ws.back();
      const size_t i = std::upper_bound(ts.begin(), ts.end(), t) - ts.begin();
      const double f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
      return ws[i - 1] + f * (ws[i] - ws[i - 1]);
    }
  }
  return d.speed_radps;
}

double System::driverAcceleration_radps2(double phase_rad, double t) const {
  const Driver& d = *model_.driver;
  switch (d.law) {
    case Driver::Law::ConstantSpeed: return 0.0;
    case Driver::Law::SpeedHarmonicsOfAngle: {
      double ds = 0.0;  // d(omega)/d(theta)
      for (const auto& h : d.harmonics)
        ds += h.relative_amplitude * h.order * std::cos(h.order * phase_rad + h.phase_rad);
      return d.speed_radps * ds * driverSpeed_radps(phase_rad, t);
    }
    case Driver::Law::SpeedTableOfTime: {
      const auto& ts = d.table_time_s;
      const auto& ws = d.table_speed_radps;
      if (t <= ts.front() || t >= ts.back()) return 0.0;
      const size_t i = std::upper_bound(ts.begin(), ts.end(), t) - ts.begin();
      return (ws[i] - ws[i - 1]) / (ts[i] - ts[i - 1]);
    }
  }
  return 0.0;
}

void System::assemble(const State& y, double t, const std::vector<BodyKinematics>& k, Eigen::MatrixXd* Cp,
                      Eigen::VectorXd* gamma, Eigen::VectorXd* nu, Eigen::VectorXd* phi) const {
  Eigen::MatrixXd& C = Cp ? *Cp : C_;  // only written when asked for (if (Cp) below)
  if (Cp) C.setZero();
  if (gamma) gamma->setZero();
  if (nu) nu->setZero();
  static const BodyKinematics groundKin{};
  auto K = [&](int b) -> const BodyKinematics& { return b >= 0 ? k[b] : groundKin; };
  auto vecW = [&](int b, const Vec3& v_B) -> Vec3 { return b >= 0 ? Vec3(k[b].R_WB * v_B) : v_B; };
  auto pointW = [&](int b, const Vec3& s_B) -> Vec3 { return b >= 0 ? Vec3(k[b].r_W + k[b].R_WB * s_B) : s_B; };
  auto pointVel = [&](int b, const Vec3& s_B) -> Vec3 {
    return b >= 0 ? Vec3(k[b].v_W + k[b].w_W.cross(k[b].R_WB * s_B)) : Vec3::Zero();
  };
  // Jacobian of a body-fixed vector's rate with respect to omega_B: d(R v_B)/dt = -R skew(v_B) omega_B.
  auto rotJ = [&](int b, const Vec3& v_B) -> Mat3 { return -(skew(k[b].R_WB * v_B) * k[b].R_WB); };
  // x^T rotJ(b, v_B) = -((R^T x) x v_B)^T: one matrix-vector product instead of a matrix product.
  auto rowRotJ = [&](int b, const Vec3& x_W, const Vec3& v_B) -> Vec3 {
    return -(k[b].R_WB.transpose() * x_W).cross(v_B);
  };

  int row = 0;
  for (const Primitive& p : prims_) {
    const int i = p.body_i, j = p.body_j;
    const BodyKinematics &ki = K(i), &kj = K(j);
    switch (p.kind) {
      case Primitive::Kind::Point: {
        const Vec3 siW = vecW(i, p.s_i_B), sjW = vecW(j, p.s_j_B);
        if (Cp && j >= 0) {
          C.block<3, 3>(row, 6 * j).setIdentity();
          C.block<3, 3>(row, 6 * j + 3) = rotJ(j, p.s_j_B);
        }
        if (Cp && i >= 0) {
          C.block<3, 3>(row, 6 * i) = -Mat3::Identity();
          C.block<3, 3>(row, 6 * i + 3) = -rotJ(i, p.s_i_B);
        }
        if (gamma)
          gamma->segment<3>(row) = -kj.w_W.cross(kj.w_W.cross(sjW)) + ki.w_W.cross(ki.w_W.cross(siW));
        if (phi) phi->segment<3>(row) = pointW(j, p.s_j_B) - pointW(i, p.s_i_B);
        break;
      }
      case Primitive::Kind::Dot1: {
        const Vec3 aW = vecW(i, p.a_i_B), bW = vecW(j, p.b_j_B);
        if (Cp && i >= 0) C.block<1, 3>(row, 6 * i + 3) = rowRotJ(i, bW, p.a_i_B).transpose();
        if (Cp && j >= 0) C.block<1, 3>(row, 6 * j + 3) = rowRotJ(j, aW, p.b_j_B).transpose();
        const Vec3 adot = ki.w_W.cross(aW), bdot = kj.w_W.cross(bW);
        if (gamma)
          (*gamma)(row) = -(bW.dot(ki.w_W.cross(adot)) + aW.dot(kj.w_W.cross(bdot)) + 2.0 * adot.dot(bdot));
        if (phi) (*phi)(row) = aW.dot(bW);
        break;
      }
      case Primitive::Kind::Dot2: {
        const Vec3 aW = vecW(i, p.a_i_B);
        const Vec3 siW = vecW(i, p.s_i_B), sjW = vecW(j, p.s_j_B);
        const Vec3 d = pointW(j, p.s_j_B) - pointW(i, p.s_i_B);
        const Vec3 ddot = pointVel(j, p.s_j_B) - pointVel(i, p.s_i_B);
        if (Cp && i >= 0) {
          C.block<1, 3>(row, 6 * i) = -aW.transpose();
          C.block<1, 3>(row, 6 * i + 3) = (rowRotJ(i, d, p.a_i_B) + p.a_i_B.cross(p.s_i_B)).transpose();
        }
        if (Cp && j >= 0) {
          C.block<1, 3>(row, 6 * j) = aW.transpose();
          C.block<1, 3>(row, 6 * j + 3) = rowRotJ(j, aW, p.s_j_B).transpose();
        }
        const Vec3 adot = ki.w_W.cross(aW);
        if (gamma)
          (*gamma)(row) = -(d.dot(ki.w_W.cross(adot)) + 2.0 * adot.dot(ddot) +
                            aW.dot(kj.w_W.cross(kj.w_W.cross(sjW)) - ki.w_W.cross(ki.w_W.cross(siW))));
        if (phi) (*phi)(row) = aW.dot(d);
        break;
      }
      case Primitive::Kind::Driver: {
        const Vec3 aW = vecW(i, p.a_i_B);
        if (Cp && j >= 0) C.block<1, 3>(row, 6 * j + 3) = aW.transpose() * kj.R_WB;
        if (Cp && i >= 0) C.block<1, 3>(row, 6 * i + 3) = -aW.transpose() * ki.R_WB;
        const double phase = y[phaseOffset()];
        if (gamma)
          (*gamma)(row) = driverAcceleration_radps2(phase, t) - ki.w_W.cross(aW).dot(kj.w_W - ki.w_W);
        if (nu) (*nu)(row) = driverSpeed_radps(phase, t);
        if (phi) {
          const Vec3 fW = vecW(i, p.f_i_B), gW = vecW(j, p.g_j_B);
          const double theta = std::atan2(aW.dot(fW.cross(gW)), fW.dot(gW)) + model_.driver->initial_angle_rad;
          (*phi)(row) = wrapPi(theta - phase);
        }
        break;
      }
    }
    row += p.rows();
  }
}

double System::clearanceOf(const ClearanceRuntime& cr, const BodyKinematics& ks, const Vec3& n_W) const {
  double c = cr.params.radial_clearance_m;
  if (cr.extra_clearance) c += cr.extra_clearance(cr.socket >= 0 ? Vec3(ks.R_WB.transpose() * n_W) : n_W);
  return c;
}

void System::contactForces(const ClearanceRuntime& cr, const std::vector<BodyKinematics>& k, Eigen::VectorXd& Q,
                           double* powers, ContactSample* out) const {
  static const BodyKinematics groundKin{};
  const BodyKinematics& kb = cr.ball >= 0 ? k[cr.ball] : groundKin;
  const BodyKinematics& ks = cr.socket >= 0 ? k[cr.socket] : groundKin;
  const Vec3 Pb = kb.r_W + kb.R_WB * cr.s_ball_B;
  const Vec3 Ps = ks.r_W + ks.R_WB * cr.s_socket_B;
  const Vec3 e = Pb - Ps;
  const double dist = e.norm();
  if (out) {
    *out = ContactSample{};
    out->e_W_m = e;
    out->R_W_socket = ks.R_WB;
    out->p_socket_W_m = Ps;
  }
  if (dist < 1e-300) {
    if (out) out->penetration_m = -cr.params.radial_clearance_m;
    return;
  }
  const Vec3 n = e / dist;
  const double delta = dist - clearanceOf(cr, ks, n);
  const Vec3 Vb = kb.v_W + kb.w_W.cross(Pb - kb.r_W);
  const Vec3 Vs = ks.v_W + ks.w_W.cross(Ps - ks.r_W);
  const double ddelta = n.dot(Vb - Vs);
  if (out) {
    out->penetration_m = delta;
    out->penetration_rate_mps = ddelta;
    out->n_W = n;
  }
  if (delta <= 0.0) return;

  double Fel, Fn;
  if (cr.shell_force) {  // worn foundation shell: the pressure integral over the shell mesh
    Fel = std::max(0.0, cr.shell_force(cr.socket >= 0 ? Vec3(ks.R_WB.transpose() * e) : e));
    const double v0 = std::max(cr.impact_velocity_mps, cr.params.impact_velocity_floor_mps);
    Fn = std::max(0.0, Fel * (1.0 + cr.law.dampingFactor() * ddelta / v0));
  } else {
    Fel = cr.law.elasticForce_N(delta);
    Fn = cr.law.force_N(delta, ddelta, cr.impact_velocity_mps);
  }
  const Vec3 pc = Pb + (cr.params.ball_radius_m * contactRadiusFactor_) * n;
  const Vec3 vrel = (kb.v_W + kb.w_W.cross(pc - kb.r_W)) - (ks.v_W + ks.w_W.cross(pc - ks.r_W));
  const Vec3 vt = vrel - n.dot(vrel) * n;
  const Vec3 Ft = contact::ambrosioFrictionForce_N(cr.params.friction, Fn, vt);
  const Vec3 F_ball = -Fn * n + Ft;
  if (cr.ball >= 0) {
    Q.segment<3>(6 * cr.ball) += F_ball;
    Q.segment<3>(6 * cr.ball + 3) += kb.R_WB.transpose() * (pc - kb.r_W).cross(F_ball);
  }
  if (cr.socket >= 0) {
    Q.segment<3>(6 * cr.socket) -= F_ball;
    Q.segment<3>(6 * cr.socket + 3) -= ks.R_WB.transpose() * (pc - ks.r_W).cross(F_ball);
  }
  if (powers) {
    powers[kWorkElastic] += -Fel * ddelta;
    powers[kWorkDamping] += -(Fn - Fel) * ddelta;
    powers[kWorkFriction] += Ft.dot(vt);
  }
  if (out) {
    out->in_contact = true;
    out->normal_force_N = Fn;
    out->elastic_force_N = Fel;
    out->friction_force_W_N = Ft;
    out->contact_point_W_m = pc;
    out->slip_velocity_W_mps = vt;
  }
}

void System::operator()(const State& y, State& dydt, double t) const { evaluate(y, dydt, t, nullptr); }

void System::evaluate(const State& y, State& dydt, double t, std::vector<ContactSample>* contacts) const {
  fillKinematics(y, kin_);
  double powers[kWorkCount] = {};
  Q_.setZero();
  for (int b = 0; b < nb_; ++b) {
    const Body& bd = model_.bodies[b];
    Q_.segment<3>(6 * b) = bd.mass_kg * model_.gravity_W_mps2;
    const Vec3& w = kin_[b].w_B;
    Q_.segment<3>(6 * b + 3) = -w.cross(inertia_[b] * w);
  }
  if (model_.base_motion) {
    // In the vibrating ground frame every body feels the inertial force -m a_base(t).
    const Vec3 aBase = model_.base_motion->acceleration_W(t);
    for (int b = 0; b < nb_; ++b) {
      const Vec3 f = -model_.bodies[b].mass_kg * aBase;
      Q_.segment<3>(6 * b) += f;
      powers[kWorkApplied] += f.dot(kin_[b].v_W);
    }
  }
  for (const AppliedLoad& L : model_.loads) {
    if (L.body < 0) continue;
    const BodyKinematics& kb = kin_[L.body];
    const Vec3 arm = kb.R_WB * L.point_B_m;
    Q_.segment<3>(6 * L.body) += L.force_W_N;
    Q_.segment<3>(6 * L.body + 3) += kb.R_WB.transpose() * (arm.cross(L.force_W_N) + L.torque_W_Nm);
    powers[kWorkApplied] += L.force_W_N.dot(kb.v_W + kb.w_W.cross(arm)) + L.torque_W_Nm.dot(kb.w_W);
  }
  if (contacts) contacts->resize(clearances_.size());
  for (size_t c = 0; c < clearances_.size(); ++c)
    contactForces(clearances_[c], kin_, Q_, powers, contacts ? &(*contacts)[c] : nullptr);

  assemble(y, t, kin_, &C_, &gamma_, nullptr, nullptr);
  solveDrivenBodies();
  // S = C M^-1 C^T over the free rows and bodies, summed body by body over the
  // rows that touch each body (a joint row touches at most two bodies: S is
  // mostly sparse). Plain loops on row-major buffers: at this size (about 15 x
  // 15) they beat Eigen's general kernels several times over.
  const int m = mF_;
  double* S = sbuf_.data();
  std::fill(S, S + m * m, 0.0);
  {
    double* Y = ybuf_.data();
    for (int b = 0; b < nb_; ++b) {
      if (drivenIndex_[b] >= 0) continue;
      const std::vector<int>& idx = freeRowsOfBody_[b];
      const int k = static_cast<int>(idx.size());
      const double invMass = 1.0 / model_.bodies[b].mass_kg;
      const Mat3& Ji = inertiaInv_[b];
      for (int r = 0; r < k; ++r, Y += 6) {
        const int row = idx[r];
        double c[6];
        for (int j = 0; j < 6; ++j) c[j] = C_(freeRows_[row], 6 * b + j);
        Y[0] = c[0] * invMass;
        Y[1] = c[1] * invMass;
        Y[2] = c[2] * invMass;
        for (int j = 0; j < 3; ++j) Y[3 + j] = Ji(j, 0) * c[3] + Ji(j, 1) * c[4] + Ji(j, 2) * c[5];
        for (int cc = 0; cc <= r; ++cc) {
          const int col = idx[cc];
          double v = 0.0;
          for (int j = 0; j < 6; ++j) v += Y[j] * C_(freeRows_[col], 6 * b + j);
          S[row * m + col] += v;
          if (col != row) S[col * m + row] += v;
        }
      }
    }
  }
  // Cholesky factorisation S = L L^T in place (lower triangle). Row i of S and
  // of L is zero left of first_[i], the first row sharing a body with it, so
  // the loops start there (envelope Cholesky: joints far apart in the chain
  // cost nothing).
  const int* first = first_.data();
  for (int j = 0; j < m; ++j) {
    double* Lj = S + j * m;
    double d = Lj[j];
    for (int q = first[j]; q < j; ++q) d -= Lj[q] * Lj[q];
    if (!(d > 0.0))
      throw std::runtime_error("the constraint equations became singular (a joint locked up or the state diverged)");
    const double ljj = std::sqrt(d);
    Lj[j] = ljj;
    for (int i = j + 1; i < m; ++i) {
      if (first[i] > j) continue;
      double* Li = S + i * m;
      double v = Li[j];
      for (int q = std::max(first[i], first[j]); q < j; ++q) v -= Li[q] * Lj[q];
      Li[j] = v / ljj;
    }
  }
  if (guides_.empty()) {
    solveMultipliers(Q_);
    Qf_ = Q_;
  } else {
    // Guide friction depends on the normal reaction, which depends on the
    // friction: a fixed point, solved by iteration on the factorised S.
    solveMultipliers(Q_);
    for (int it = 0; it < 30; ++it) {
      Qf_ = Q_;
      const double change = addGuideFriction(Qf_, nullptr);
      solveMultipliers(Qf_);
      if (change < 1e-12 && it > 0) break;
    }
    Qf_ = Q_;
    addGuideFriction(Qf_, &powers[kWorkGuideFriction]);
  }
  for (int b = 0; b < nb_; ++b) {
    if (drivenIndex_[b] >= 0) continue;
    double f[6];
    for (int j = 0; j < 6; ++j) f[j] = Qf_(6 * b + j);
    for (int row : rowsOfBody_[b]) {
      const double l = lambda_(row);
      for (int j = 0; j < 6; ++j) f[j] -= C_(row, 6 * b + j) * l;
    }
    const double invMass = 1.0 / model_.bodies[b].mass_kg;
    for (int j = 0; j < 3; ++j) udot_(6 * b + j) = f[j] * invMass;
    const Mat3& Ji = inertiaInv_[b];
    for (int j = 0; j < 3; ++j) udot_(6 * b + 3 + j) = Ji(j, 0) * f[3] + Ji(j, 1) * f[4] + Ji(j, 2) * f[5];
  }
  // The driven bodies' own multipliers from their equations of motion:
  // A^T lambda_D = Q - M udot - (other rows)^T lambda.
  for (const DrivenBody& dv : driven_) {
    const int b = dv.body;
    Eigen::Matrix<double, 6, 1> f = Qf_.segment<6>(6 * b);
    for (int row : rowsOfBody_[b])
      if (compact_[row] >= 0) f -= C_.block<1, 6>(row, 6 * b).transpose() * lambda_(row);
    f.head<3>() -= model_.bodies[b].mass_kg * udot_.segment<3>(6 * b);
    f.tail<3>() -= inertia_[b] * udot_.segment<3>(6 * b + 3);
    double l[6];
    luSolveTransposed6(dv.lu, dv.perm, f.data(), l);
    for (int k = 0; k < 6; ++k) lambda_(dv.rows[k]) = l[k];
  }

  dydt.resize(y.size());
  for (int b = 0; b < nb_; ++b) {
    const double* q = &y[qOffset(b)];
    const double* u = &y[uOffset(b)];
    double* dq = &dydt[qOffset(b)];
    dq[0] = u[0];
    dq[1] = u[1];
    dq[2] = u[2];
    // dp/dt = 1/2 p (x) (0, omega_B)
    const double w = q[3], x = q[4], yy = q[5], z = q[6];
    const double ox = u[3], oy = u[4], oz = u[5];
    dq[3] = -0.5 * (x * ox + yy * oy + z * oz);
    dq[4] = 0.5 * (w * ox + yy * oz - z * oy);
    dq[5] = 0.5 * (w * oy + z * ox - x * oz);
    dq[6] = 0.5 * (w * oz + x * oy - yy * ox);
    for (int k = 0; k < 6; ++k) dydt[uOffset(b) + k] = udot_(6 * b + k);
  }
  if (model_.driver) {
    const double phase = y[phaseOffset()];
    const double speed = driverSpeed_radps(phase, t);
    dydt[phaseOffset()] = speed;
    // Power of the driver: the only rheonomic constraint, -lambda * nu.
    powers[kWorkDriver] = -lambda_(driverRow_) * speed;
  }
  for (int w = 0; w < kWorkCount; ++w) dydt[workOffset() + w] = powers[w];
  if (hasResonantSensor()) {
    const Sensor& sn = *model_.sensor;
    const double wn = 2.0 * std::numbers::pi * sn.natural_frequency_hz;
    const double s0 = y[sensorOffset()], s1 = y[sensorOffset() + 1];
    dydt[sensorOffset()] = s1;
    dydt[sensorOffset() + 1] = wn * wn * (sensorRaw_mps2(kin_, udot_, t) - s0) - 2.0 * sn.damping_ratio * wn * s1;
  }
}

void System::solveDrivenBodies() const {
  for (const DrivenBody& dv : driven_) {
    double g[6], x[6];
    for (int k = 0; k < 6; ++k) {
      for (int j = 0; j < 6; ++j) dv.lu[6 * k + j] = C_(dv.rows[k], 6 * dv.body + j);
      g[k] = gamma_(dv.rows[k]);
    }
    if (!luFactor6(dv.lu, dv.perm))
      throw std::runtime_error("the constraint equations became singular (a joint locked up or the state diverged)");
    luSolve6(dv.lu, dv.perm, g, x);
    for (int j = 0; j < 6; ++j) udot_(6 * dv.body + j) = x[j];
  }
  for (int r = 0; r < mF_; ++r) {
    gammaF_(r) = gamma_(freeRows_[r]);
    const int b = drivenBodyOfRow_[r];
    if (b >= 0) gammaF_(r) -= C_.block<1, 6>(freeRows_[r], 6 * b).dot(udot_.segment<6>(6 * b));
  }
}

void System::solveMultipliers(const Eigen::VectorXd& Q) const {
  const int m = mF_;
  const double* S = sbuf_.data();
  for (int r = 0; r < m; ++r) rhs_(r) = -gammaF_(r);
  const double* Y = ybuf_.data();
  for (int b = 0; b < nb_; ++b) {
    if (drivenIndex_[b] >= 0) continue;
    const double* Qb = Q.data() + 6 * b;
    for (int row : freeRowsOfBody_[b]) {
      double v = 0.0;
      for (int j = 0; j < 6; ++j) v += Y[j] * Qb[j];
      rhs_(row) += v;
      Y += 6;
    }
  }
  const int* first = first_.data();
  double* lam = lambdaF_.data();
  for (int i = 0; i < m; ++i) {
    double v = rhs_(i);
    const double* Li = S + i * m;
    for (int q = first[i]; q < i; ++q) v -= Li[q] * lam[q];
    lam[i] = v / Li[i];
  }
  for (int i = m - 1; i >= 0; --i) {
    double v = lam[i];
    for (int q = i + 1; q < m; ++q)
      if (first[q] <= i) v -= S[q * m + i] * lam[q];
    lam[i] = v / S[i * m + i];
  }
  for (int r = 0; r < m; ++r) lambda_(freeRows_[r]) = lam[r];
}

double System::addGuideFriction(Eigen::VectorXd& Q, double* power) const {
  double change = 0.0;
  static const BodyKinematics groundKin{};
  for (const GuideRuntime& g : guides_) {
    const BodyKinematics& ki = g.body_i >= 0 ? kin_[g.body_i] : groundKin;
    const BodyKinematics& kj = g.body_j >= 0 ? kin_[g.body_j] : groundKin;
    const Vec3 axis = g.body_i >= 0 ? Vec3(ki.R_WB * g.axis_i_B) : g.axis_i_B;
    // The lateral reaction on body j: minus the translational Jacobian rows (the dot-2 axes) times lambda.
    Vec3 lateral = Vec3::Zero();
    for (int r : g.rows) {
      if (g.body_j >= 0) lateral -= C_.block<1, 3>(r, 6 * g.body_j).transpose() * lambda_(r);
      else lateral += C_.block<1, 3>(r, 6 * g.body_i).transpose() * lambda_(r);
    }
    const double N = (lateral - lateral.dot(axis) * axis).norm();
    change = std::max(change, std::abs(N - g.last_normal_N) / (1.0 + N));
    g.last_normal_N = N;
    const double v = axis.dot(kj.v_W - ki.v_W);
    const double speed = std::abs(v);
    const double cd = speed <= g.friction.stick_velocity_mps ? 0.0
                      : contact::ambrosioBlend(speed, g.friction.stick_velocity_mps, g.friction.slip_velocity_mps);
    const double F = -(g.friction.coulomb_coefficient * N * cd * (v > 0 ? 1.0 : -1.0) + g.friction.viscous_Nspm * v);
    g.last_force_N = F;
    if (g.body_j >= 0) Q.segment<3>(6 * g.body_j) += F * axis;
    if (g.body_i >= 0) Q.segment<3>(6 * g.body_i) -= F * axis;
    if (power) *power += F * v;
  }
  return change;
}

double System::sensorRaw_mps2(const std::vector<BodyKinematics>& k, const Eigen::VectorXd& udot, double t) const {
  const Sensor& sn = *model_.sensor;
  Vec3 a = udot.segment<3>(6 * sn.body);
  if (model_.base_motion) a += model_.base_motion->acceleration_W(t);  // absolute acceleration
  if (sn.measures_gravity) a -= model_.gravity_W_mps2;                   // specific force
  return a.dot(k[sn.body].R_WB * sn.axis_B) + sn.offset_mps2;
}

double System::sensorSignal_mps2(const State& y, const State& dydt, double t) const {
  if (!model_.sensor) return 0.0;
  if (hasResonantSensor()) return y[sensorOffset()];
  return sensorInput_mps2(y, dydt, t);
}

double System::sensorInput_mps2(const State& y, const State& dydt, double t) const {
  if (!model_.sensor) return 0.0;
  // The work space, not new vectors: called at every output sample.
  fillKinematics(y, kin_);
  sensorUdot_.resize(6 * nb_);
  for (int b = 0; b < nb_; ++b)
    for (int j = 0; j < 6; ++j) sensorUdot_(6 * b + j) = dydt[uOffset(b) + j];
  return sensorRaw_mps2(kin_, sensorUdot_, t);
}

Vec3 BaseMotion::acceleration_W(double t) const {
  return acceleration_amplitude_mps2 * std::sin(2.0 * std::numbers::pi * frequency_hz * t + phase_rad) * axis_W.normalized();
}

Eigen::VectorXd System::multipliers(const State& y, double t) const {
  State dydt(y.size());
  evaluate(y, dydt, t, nullptr);
  return lambda_;
}

Eigen::VectorXd System::positionErrors(const State& y) const {
  fillKinematics(y, kin_);
  Eigen::VectorXd phi(m_);
  assemble(y, 0.0, kin_, nullptr, nullptr, nullptr, &phi);  // no Jacobian: called after every step
  return phi;
}

double System::positionDrift(const State& y) const {
  fillKinematics(y, kin_);
  phi_.resize(m_);  // sized once
  assemble(y, 0.0, kin_, nullptr, nullptr, nullptr, &phi_);
  return phi_.lpNorm<Eigen::Infinity>();
}

Eigen::VectorXd System::velocityErrors(const State& y) const {
  fillKinematics(y, kin_);
  Eigen::VectorXd nu(m_);
  assemble(y, 0.0, kin_, &C_, nullptr, &nu, nullptr);
  Eigen::VectorXd u(6 * nb_);
  for (int b = 0; b < nb_; ++b)
    for (int k = 0; k < 6; ++k) u(6 * b + k) = y[uOffset(b) + k];
  return C_ * u - nu;
}

int System::project(State& y, double positionTolerance, int maxIterations) const {
  int it = 0;
  Eigen::VectorXd phi(m_);
  for (; it < maxIterations; ++it) {
    fillKinematics(y, kin_);
    assemble(y, 0.0, kin_, &C_, nullptr, nullptr, &phi);
    if (phi.lpNorm<Eigen::Infinity>() <= positionTolerance) break;
    for (int b = 0; b < nb_; ++b) {
      Y_.middleCols<3>(6 * b) = C_.middleCols<3>(6 * b) / model_.bodies[b].mass_kg;
      Y_.middleCols<3>(6 * b + 3) = C_.middleCols<3>(6 * b + 3) * inertiaInv_[b];
    }
    S_.noalias() = Y_ * C_.transpose();
    const Eigen::VectorXd mu = S_.ldlt().solve(phi);
    const Eigen::VectorXd du = -(Y_.transpose() * mu);  // M^-1 C^T mu, M^-1 symmetric
    for (int b = 0; b < nb_; ++b) {
      double* q = &y[qOffset(b)];
      for (int k = 0; k < 3; ++k) q[k] += du(6 * b + k);
      const Vec3 dth = du.segment<3>(6 * b + 3);
      Eigen::Quaterniond p(q[3], q[4], q[5], q[6]);
      const double ang = dth.norm();
      const Eigen::Quaterniond dq = ang > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(ang, dth / ang))
                                            : Eigen::Quaterniond::Identity();
      p = (p * dq).normalized();
      q[3] = p.w();
      q[4] = p.x();
      q[5] = p.y();
      q[6] = p.z();
    }
  }
  for (int b = 0; b < nb_; ++b) {  // renormalise the Euler parameters in any case
    double* q = &y[qOffset(b)];
    const double nrm = std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
    for (int k = 3; k < 7; ++k) q[k] /= nrm;
  }
  projectVelocities(y);
  return it;
}

void System::projectVelocities(State& y) const {
  fillKinematics(y, kin_);
  Eigen::VectorXd nu(m_);
  assemble(y, 0.0, kin_, &C_, nullptr, &nu, nullptr);
  Eigen::VectorXd u(6 * nb_);
  for (int b = 0; b < nb_; ++b)
    for (int k = 0; k < 6; ++k) u(6 * b + k) = y[uOffset(b) + k];
  for (int b = 0; b < nb_; ++b) {
    Y_.middleCols<3>(6 * b) = C_.middleCols<3>(6 * b) / model_.bodies[b].mass_kg;
    Y_.middleCols<3>(6 * b + 3) = C_.middleCols<3>(6 * b + 3) * inertiaInv_[b];
  }
  S_.noalias() = Y_ * C_.transpose();
  const Eigen::VectorXd mu = S_.ldlt().solve(C_ * u - nu);
  u -= Y_.transpose() * mu;
  for (int b = 0; b < nb_; ++b)
    for (int k = 0; k < 6; ++k) y[uOffset(b) + k] = u(6 * b + k);
}

double System::kineticEnergy_J(const State& y) const {
  double T = 0.0;
  for (int b = 0; b < nb_; ++b) {
    const double* u = &y[uOffset(b)];
    const Vec3 v(u[0], u[1], u[2]), w(u[3], u[4], u[5]);
    T += 0.5 * model_.bodies[b].mass_kg * v.squaredNorm() + 0.5 * w.dot(inertia_[b] * w);
  }
  return T;
}

double System::potentialEnergy_J(const State& y) const {
  double V = 0.0;
  for (int b = 0; b < nb_; ++b) {
    const double* q = &y[qOffset(b)];
    V -= model_.bodies[b].mass_kg * model_.gravity_W_mps2.dot(Vec3(q[0], q[1], q[2]));
  }
  return V;
}

double System::contactElasticEnergy_J(const State& y) const {
  double U = 0.0;
  for (int c = 0; c < clearanceCount(); ++c) U += clearances_[c].law.elasticEnergy_J(penetration_m(y, c));
  return U;
}

double System::penetration_m(const State& y, int k) const {
  const ClearanceRuntime& cr = clearances_[k];
  auto pose = [&](int b, const Vec3& s, Mat3* R) -> Vec3 {
    if (b < 0) {
      if (R) R->setIdentity();
      return s;
    }
    const double* q = &y[qOffset(b)];
    const Mat3 Rb = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    if (R) *R = Rb;
    return Vec3(q[0], q[1], q[2]) + Rb * s;
  };
  BodyKinematics ks;
  const Vec3 e = pose(cr.ball, cr.s_ball_B, nullptr) - pose(cr.socket, cr.s_socket_B, &ks.R_WB);
  const double d = e.norm();
  if (d < 1e-300) return -cr.params.radial_clearance_m;
  return d - clearanceOf(cr, ks, e / d);
}

double System::penetrationRate_mps(const State& y, int k) const {
  std::vector<BodyKinematics> kk(nb_);
  fillKinematics(y, kk);
  ContactSample s;
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(6 * nb_);
  contactForces(clearances_[k], kk, Q, nullptr, &s);
  return s.penetration_rate_mps;
}

}  // namespace jw::mb
