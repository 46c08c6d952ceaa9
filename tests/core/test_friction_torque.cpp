// Friction in the clearance joint acts at the contact point, with the slip
// velocity of the two bodies' material points there (angular velocities
// included), so it puts a torque on both bodies (docs/model.md, "Friction").
// A hand-built model of two free bodies, no joints, no gravity: a ball carried
// 0.1 m from its body's centre of mass, pressed into a socket, evaluated once
// with System::evaluate on a crafted state.
#include <QtTest>

#include <cmath>

#include "core/multibody/system.h"

using namespace jw;
using math::Vec3;

namespace {

constexpr double kR1 = 0.010, kC = 0.00025, kDelta = 2e-7, kMu = 0.15;
constexpr double kMassBall = 0.5, kJBall = 2e-3;      // isotropic: no gyroscopic term
constexpr double kMassSocket = 2.0, kJSocket = 1e-3;
// Hertz steel on steel, R1 = 10 mm, R2 = 10.25 mm at delta = 2e-7 m: F = 8.643139 N (test_contact_models).
constexpr double kFn = 8.643139;

mb::Model twoBodies() {
  mb::Model m;
  m.gravity_W_mps2 = Vec3::Zero();
  mb::Body ball;
  ball.name = "rod";
  ball.mass_kg = kMassBall;
  ball.inertia_B_kgm2 = kJBall * math::Mat3::Identity();
  ball.p_WBo_W = Vec3(0, 0, 0.1);  // the ball centre is at the origin, 0.1 m below
  mb::Body socket;
  socket.name = "slider";
  socket.mass_kg = kMassSocket;
  socket.inertia_B_kgm2 = kJSocket * math::Mat3::Identity();
  socket.p_WBo_W = Vec3(0, 0, -0.05);  // socket centre at the origin, 0.05 m above
  m.bodies = {ball, socket};
  mb::ClearanceJoint cj;
  cj.name = "C";
  cj.ball_body = 0;
  cj.socket_body = 1;
  cj.p_centre_W = Vec3::Zero();
  auto& p = cj.contact;
  p.ball_radius_m = kR1;
  p.radial_clearance_m = kC;
  p.ball_material = p.shell_material = {"steel", 206e9, 0.30, 2.2e9};
  p.elastic = contact::ElasticModel::Hertz;
  p.damping = contact::DampingModel::Flores;
  p.restitution = 0.9;
  p.friction.enabled = true;
  p.friction.coefficient = kMu;
  p.friction.stick_velocity_mps = 1e-4;
  p.friction.slip_velocity_mps = 1e-3;
  m.clearance_joints = {cj};
  return m;
}

struct Expected {
  Vec3 pc, vt, Ft, Fball, torqueBall, torqueSocket;
};

// The ball centre is moved to (0, 0, -(c + delta)): n = (0, 0, -1), penetration delta.
// Velocities have no component along n at the centres, so d(delta)/dt = 0 and Fn = F_el.
struct Case {
  Vec3 v_ball, w_ball, v_socket, w_socket;
};

mb::State craftedState(const mb::System& sys, const Case& c) {
  mb::State y = sys.assemblyState();
  y[sys.qOffset(0) + 2] = 0.1 - (kC + kDelta);
  for (int k = 0; k < 3; ++k) {
    y[sys.uOffset(0) + k] = c.v_ball[k];
    y[sys.uOffset(0) + 3 + k] = c.w_ball[k];  // body frame = world frame (identity orientation)
    y[sys.uOffset(1) + k] = c.v_socket[k];
    y[sys.uOffset(1) + 3 + k] = c.w_socket[k];
  }
  return y;
}

// The hand computation: pc = ball centre + R1 n; slip = difference of the material-point
// velocities at pc, tangential part; Ft = -mu cd Fn vt/|vt|; F_ball = -Fn n + Ft;
// torques about each centre of mass (pc - r) x F.
Expected handComputed(const Case& c, double cd) {
  Expected e;
  const Vec3 n(0, 0, -1), Pb(0, 0, -(kC + kDelta));
  const Vec3 rBall = Pb + Vec3(0, 0, 0.1), rSocket(0, 0, -0.05);
  e.pc = Pb + kR1 * n;  // (0, 0, -0.0102502)
  const Vec3 vBall = c.v_ball + c.w_ball.cross(e.pc - rBall);
  const Vec3 vSocket = c.v_socket + c.w_socket.cross(e.pc - rSocket);
  const Vec3 v = vBall - vSocket;
  e.vt = v - v.dot(n) * n;
  e.Ft = -kMu * cd * kFn * e.vt.normalized();
  e.Fball = -kFn * n + e.Ft;
  e.torqueBall = (e.pc - rBall).cross(e.Fball);
  e.torqueSocket = (e.pc - rSocket).cross(-e.Fball);
  return e;
}

bool near(const Vec3& a, const Vec3& b, double tol) { return (a - b).norm() <= tol; }

QString str(const Vec3& v) { return QString("(%1, %2, %3)").arg(v.x(), 0, 'g', 9).arg(v.y(), 0, 'g', 9).arg(v.z(), 0, 'g', 9); }

}  // namespace

class TestFrictionTorque : public QObject {
  Q_OBJECT

  void checkCase(const Case& c, double cd) {
    const mb::System sys(twoBodies());
    QCOMPARE(sys.constraintCount(), 0);
    const mb::State y = craftedState(sys, c);
    QVERIFY(std::abs(sys.penetration_m(y, 0) - kDelta) < 1e-15);
    QVERIFY(std::abs(sys.penetrationRate_mps(y, 0)) < 1e-15);
    mb::State dydt(y.size());
    std::vector<mb::ContactSample> cs;
    sys.evaluate(y, dydt, 0.0, &cs);
    const Expected e = handComputed(c, cd);
    QVERIFY(cs.at(0).in_contact);
    QVERIFY(std::abs(cs[0].normal_force_N - kFn) < 1e-5);
    QVERIFY2(near(cs[0].contact_point_W_m, e.pc, 1e-15), qPrintable(str(cs[0].contact_point_W_m)));
    QVERIFY2(near(cs[0].slip_velocity_W_mps, e.vt, 1e-14), qPrintable(str(cs[0].slip_velocity_W_mps) + " vs " + str(e.vt)));
    QVERIFY2(near(cs[0].friction_force_W_N, e.Ft, 1e-6), qPrintable(str(cs[0].friction_force_W_N) + " vs " + str(e.Ft)));
    // Newton-Euler of free bodies: a = F / m, dw/dt = J^-1 torque (body frame = world here).
    auto lin = [&](int b) { return Vec3(dydt[sys.uOffset(b)], dydt[sys.uOffset(b) + 1], dydt[sys.uOffset(b) + 2]); };
    auto ang = [&](int b) { return Vec3(dydt[sys.uOffset(b) + 3], dydt[sys.uOffset(b) + 4], dydt[sys.uOffset(b) + 5]); };
    QVERIFY2(near(lin(0), e.Fball / kMassBall, 1e-5), qPrintable(str(lin(0)) + " vs " + str(e.Fball / kMassBall)));
    QVERIFY2(near(lin(1), -e.Fball / kMassSocket, 1e-5), qPrintable(str(lin(1))));
    QVERIFY2(near(ang(0), e.torqueBall / kJBall, 1e-4), qPrintable(str(ang(0)) + " vs " + str(e.torqueBall / kJBall)));
    QVERIFY2(near(ang(1), e.torqueSocket / kJSocket, 1e-4), qPrintable(str(ang(1)) + " vs " + str(e.torqueSocket / kJSocket)));
    // The friction power is Ft . vt = -mu cd Fn |vt| (negative: dissipation).
    const double P = dydt[sys.workOffset() + mb::kWorkFriction];
    QVERIFY2(std::abs(P - (-kMu * cd * kFn * e.vt.norm())) < 1e-6, qPrintable(QString::number(P)));
  }

 private slots:
  void slidingBallFrictionActsAtTheContactPoint() {
    // v_ball = (0.01, 0, 0), no rotation: vt = (0.01, 0, 0), Ft = (-0.15 * 8.643139, 0, 0)
    // = (-1.2964709, 0, 0) N; F_ball = (-1.2964709, 0, 8.643139) N. Arm from the ball's
    // centre of mass to pc: (0, 0, -0.11): torque (0, -0.11 * -1.2964709, 0) = (0, 0.1426118, 0) N m
    // (the normal force, along the arm, gives none). Socket: arm (0, 0, 0.0397498),
    // force (1.2964709, 0, -8.643139): torque (0, 0.0515345, 0) N m.
    const Case c{Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    const Expected e = handComputed(c, 1.0);
    QVERIFY(near(e.torqueBall, Vec3(0, 0.1426118, 0), 1e-6));
    QVERIFY(near(e.torqueSocket, Vec3(0, 0.0515345, 0), 1e-6));
    checkCase(c, 1.0);
  }

  void spinningBallSlipIncludesAngularVelocities() {
    // v_ball = (0.2, 0, 0), w_ball = (1, 2, 3): at pc (arm (0, 0, -0.11)) the ball's point
    // moves at (0.2, 0, 0) + (-0.22, 0.11, 0) = (-0.02, 0.11, 0) m/s, not like its centre
    // (0.2, 0, 0) + (-0.2, 0.1, 0) = (0, 0.1, 0). The socket spins at w = (0.5, 0, 0) about its
    // centre of mass: its point at pc (arm (0, 0, 0.0397498)) moves at (0, -0.0198749, 0).
    // vt = (-0.02, 0.1298749, 0) m/s.
    const Case c{Vec3(0.2, 0, 0), Vec3(1, 2, 3), Vec3::Zero(), Vec3(0.5, 0, 0)};
    const Expected e = handComputed(c, 1.0);
    QVERIFY(near(e.vt, Vec3(-0.02, 0.1298749, 0), 1e-7));
    checkCase(c, 1.0);
  }

  void slowSlipUsesTheAmbrosioBlend() {
    // |vt| = 5.5e-4 m/s: s = 0.5, cd = 0.5; Ft = -0.5 * 0.15 * 8.643139 = -0.6482354 N along x.
    checkCase(Case{Vec3(5.5e-4, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, 0.5);
  }
};

QTEST_APPLESS_MAIN(TestFrictionTorque)
#include "test_friction_torque.moc"
