#pragma once
// The equations of motion of a spatial rigid multibody system in body
// (absolute) coordinates with Lagrange multipliers:
//   M du/dt + C^T lambda = Q(q, u, t),   C du/dt = gamma - Baumgarte terms,
// position q_b = [r (world), Euler parameters p], velocity u_b = [v (world),
// omega (body frame)], M_b = diag(m I, J_B). The multipliers are eliminated
// per evaluation through the Schur complement C M^-1 C^T (M is block
// diagonal), so one evaluation costs one small dense factorisation.
//
// Why this formulation: it is general (any tree or loop of joints, no
// topology analysis), the constraint reactions come out directly (the guide
// friction effect needs the prismatic joint's normal reaction), and drift is
// removed by coordinate projection (mass-weighted, Newton) when it exceeds a
// tolerance, so the accuracy does not depend on tuning Baumgarte gains.
//
// The integrator state y = [q (7n), u (6n), driver phase, work integrals].
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "core/contact/normal_contact_law.h"
#include "core/multibody/constraint_rows.h"
#include "core/multibody/model.h"

namespace jw::mb {

using State = std::vector<double>;

// The work integrals carried in the state so the energy balance can be closed.
// kWorkApplied includes the inertial forces of a vibrating base.
enum WorkIndex { kWorkDriver = 0, kWorkElastic, kWorkDamping, kWorkFriction, kWorkGuideFriction, kWorkApplied, kWorkCount };

// What a clearance joint does at one instant (for outputs and events).
struct ContactSample {
  double penetration_m = 0.0;     // delta = |e| - c (negative: gap)
  double penetration_rate_mps = 0.0;
  double normal_force_N = 0.0;
  double elastic_force_N = 0.0;
  Vec3 friction_force_W_N = Vec3::Zero();  // on the ball
  Vec3 e_W_m = Vec3::Zero();               // ball centre minus socket centre
  Vec3 n_W = Vec3::Zero();
  Vec3 contact_point_W_m = Vec3::Zero();
  Vec3 slip_velocity_W_mps = Vec3::Zero();  // tangential velocity of ball relative to socket at the contact point
  Mat3 R_W_socket = Mat3::Identity();
  Vec3 p_socket_W_m = Vec3::Zero();
  bool in_contact = false;
};

// A hook for a worn shell: extra clearance (m) in direction n_S of the socket frame.
using ShellClearanceFn = std::function<double(const Vec3& n_S)>;
// A hook for a worn elastic-foundation shell: the elastic normal force (N) for the
// ball-centre offset e_S (socket frame), integrated over the worn shell; when set it
// replaces the contact law's closed form (damping still multiplies it).
using ShellElasticForceFn = std::function<double(const Vec3& e_S_m)>;

class System {
 public:
  explicit System(const Model& model);

  const Model& model() const { return model_; }
  int bodyCount() const { return nb_; }
  int constraintCount() const { return m_; }
  int stateSize() const { return sensorOffset() + (hasResonantSensor() ? 2 : 0); }
  int sensorOffset() const { return workOffset() + kWorkCount; }  // sensor filter states s, ds/dt
  bool hasResonantSensor() const { return model_.sensor && model_.sensor->resonant; }
  int qOffset(int b) const { return 7 * b; }
  int uOffset(int b) const { return 7 * nb_ + 6 * b; }
  int phaseOffset() const { return 13 * nb_; }  // only meaningful with a driver
  int workOffset() const { return 13 * nb_ + (model_.driver ? 1 : 0); }
  bool hasDriver() const { return model_.driver.has_value(); }

  // The state at assembly, t = 0, with the initial velocities of the model (not yet projected).
  State assemblyState() const;

  // Right-hand side dy/dt = f(y, t); the form odeint calls.
  void operator()(const State& y, State& dydt, double t) const;
  // The same, also returning the accelerations and contact samples.
  void evaluate(const State& y, State& dydt, double t, std::vector<ContactSample>* contacts) const;

  // Position constraint errors (m or rad) and velocity constraint errors.
  Eigen::VectorXd positionErrors(const State& y) const;
  // The largest position constraint error, without allocating (checked after every step).
  double positionDrift(const State& y) const;
  Eigen::VectorXd velocityErrors(const State& y) const;
  // Mass-weighted projection of positions (Newton) then velocities onto the
  // constraint manifold; quaternions renormalised. Returns iterations used.
  int project(State& y, double positionTolerance, int maxIterations = 10) const;
  void projectVelocities(State& y) const;

  // Energies: kinetic, gravitational potential, elastic contact.
  double kineticEnergy_J(const State& y) const;
  double potentialEnergy_J(const State& y) const;
  double contactElasticEnergy_J(const State& y) const;

  // Clearance joints.
  int clearanceCount() const { return static_cast<int>(clearances_.size()); }
  double penetration_m(const State& y, int k) const;
  double penetrationRate_mps(const State& y, int k) const;
  const contact::NormalContactLaw& contactLaw(int k) const { return clearances_[k].law; }
  // Discrete state of each clearance joint: impact velocity recorded at onset.
  void setImpactVelocity(int k, double v0_mps) const { clearances_[k].impact_velocity_mps = v0_mps; }
  double impactVelocity(int k) const { return clearances_[k].impact_velocity_mps; }
  void setShellClearance(int k, ShellClearanceFn fn) { clearances_[k].extra_clearance = std::move(fn); }
  void setShellElasticForce(int k, ShellElasticForceFn fn) { clearances_[k].shell_force = std::move(fn); }

  // The accelerometer's signal at a state whose derivative dydt was just evaluated (m/s^2).
  double sensorSignal_mps2(const State& y, const State& dydt, double t) const;
  // What the sensor element receives (before its resonance), m/s^2.
  double sensorInput_mps2(const State& y, const State& dydt, double t) const;
  // Guide friction force along the axis on each prismatic joint with friction, last evaluation (N).
  double guideFrictionForce_N(int g) const { return guides_[g].last_force_N; }
  double guideNormalForce_N(int g) const { return guides_[g].last_normal_N; }
  int guideCount() const { return static_cast<int>(guides_.size()); }

  // Driver constraint row (for the driver torque) and the reaction multipliers.
  BodyKinematics kinematics(const State& y, int b) const;
  Eigen::VectorXd multipliers(const State& y, double t) const;
  double driverSpeed_radps(double phase_rad, double t) const;
  double driverAcceleration_radps2(double phase_rad, double t) const;

  // Fraction of the contact point along n from the ball centre: rho = R1 (ball surface).
  void setContactPointRadiusFactor(double f) { contactRadiusFactor_ = f; }

 private:
  struct ClearanceRuntime {
    int ball = -1, socket = -1;
    Vec3 s_ball_B = Vec3::Zero(), s_socket_B = Vec3::Zero();
    contact::ClearanceContactParams params;
    contact::NormalContactLaw law;
    mutable double impact_velocity_mps = 0.0;
    ShellClearanceFn extra_clearance;
    ShellElasticForceFn shell_force;
  };

  struct GuideRuntime {
    int body_i = -1, body_j = -1;
    Vec3 axis_i_B = Vec3::UnitX();
    int rows[2] = {0, 0};  // the two dot-2 rows: their multipliers carry the lateral reaction
    GuideFriction friction;
    mutable double last_force_N = 0.0, last_normal_N = 0.0;
  };

  void fillKinematics(const State& y, std::vector<BodyKinematics>& k) const;
  double sensorRaw_mps2(const std::vector<BodyKinematics>& k, const Eigen::VectorXd& udot, double t) const;
  void solveMultipliers(const Eigen::VectorXd& Q) const;  // lambda_ from the factorised S and rhs of Q
  // Adds guide friction forces for normal reactions taken from lambda_; returns the largest normal force change.
  double addGuideFriction(Eigen::VectorXd& Q, double* power) const;
  // Jacobian C (m x 6n, skipped when null), velocity right-hand side nu, gamma; optionally position errors.
  void assemble(const State& y, double t, const std::vector<BodyKinematics>& k, Eigen::MatrixXd* C,
                Eigen::VectorXd* gamma, Eigen::VectorXd* nu, Eigen::VectorXd* phi) const;
  // Accelerations of the driven bodies from their own rows; the other rows' gamma less their share (gammaF_).
  void solveDrivenBodies() const;
  double clearanceOf(const ClearanceRuntime& cr, const BodyKinematics& ks, const Vec3& n_W) const;
  void contactForces(const ClearanceRuntime& cr, const std::vector<BodyKinematics>& k, Eigen::VectorXd& Q,
                     double* powers, ContactSample* out) const;

  Model model_;
  int nb_ = 0;
  int m_ = 0;
  static constexpr int kMaxRowsPerBody = 36;
  std::vector<Primitive> prims_;
  std::vector<std::vector<int>> rowsOfBody_;  // constraint rows that involve each body (ascending)
  // A driven body: exactly six rows tie it to the ground alone (a crank on a
  // revolute joint with its driver; a body fixed to the ground), so those rows
  // fix its acceleration by themselves and the Schur complement needs only the
  // other rows and bodies: the KKT system splits into blocks. Same solution,
  // about half the work for the RSSP (14 rows -> 8, in two diagonal blocks).
  struct DrivenBody {
    int body = -1;
    int rows[6] = {};
    // LU with partial pivoting of the rows' 6 x 6 Jacobian block, row-major in place, and its row order.
    mutable double lu[36] = {};
    mutable int perm[6] = {};
  };
  std::vector<DrivenBody> driven_;
  std::vector<int> drivenIndex_;              // per body: index in driven_, or -1 (a free body)
  std::vector<int> compact_;                  // per row: index among the free rows (in S), -1 for a driven row
  std::vector<int> freeRows_;                 // per free row (compact): its row
  std::vector<int> drivenBodyOfRow_;          // per free row (compact): the driven body it also touches, or -1
  int mF_ = 0;                                // free rows: the size of S
  std::vector<std::vector<int>> freeRowsOfBody_;  // per free body: its rows, compact indices (ascending)
  std::vector<int> first_;                     // per free row: first free row sharing a body with it, the envelope of S
  int driverRow_ = -1;
  std::vector<ClearanceRuntime> clearances_;
  std::vector<GuideRuntime> guides_;
  std::vector<Mat3> inertia_, inertiaInv_;
  double contactRadiusFactor_ = 1.0;

  // Work space reused by every evaluation (one System per run; not thread-safe).
  mutable std::vector<BodyKinematics> kin_;
  mutable Eigen::MatrixXd C_, Y_, S_;
  mutable Eigen::VectorXd gamma_, Q_, rhs_, lambda_, udot_;
  mutable Eigen::VectorXd gammaF_, lambdaF_;  // over the free rows (compact)
  mutable std::vector<double> ybuf_;  // rows of C M^-1, per body, 6 values each
  mutable Eigen::VectorXd Qf_;
  mutable Eigen::VectorXd phi_;         // position errors, for positionDrift
  mutable Eigen::VectorXd sensorUdot_;  // for sensorInput_mps2
  mutable std::vector<double> sbuf_;  // C M^-1 C^T, row-major, factorised in place (SPD: joints not redundant)
};

}  // namespace jw::mb
