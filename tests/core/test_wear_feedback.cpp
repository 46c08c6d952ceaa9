// The worn shell acts back on the dynamics (the loop of the paper's Figure 5):
// with the shell mesh plugged into the engine (System::setShellClearance and,
// for foundation models, System::setShellElasticForce), a uniformly worn shell
// (depth h0) lowers the penetration by exactly h0, the Hertz force becomes
// K (delta - h0)^1.5 with K = (4/3) E* sqrt(R1 R2 / c), and the foundation force
// becomes docs/model.md's closed form at clearance c + h0; a local wear patch under
// the contact point does the same there, and nothing where the ball is not.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/contact/elastic_foundation.h"
#include "core/multibody/integrator.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"
#include "core/wear/archard_wear.h"
#include "core/wear/shell_mesh.h"

using namespace jw;
using jw::math::Vec3;

class TestWearFeedback : public QObject {
  Q_OBJECT
 private:
  study::Study st_;
  mb::State y_;  // a steady Scheme 2 state, ball on the wall

 private slots:
  void initTestCase() {
    st_ = study::loadStudyFile(JW_SOURCE_DIR "/resources/studies/rssp-reference.json", 2);
    mb::System sys(st_.model);
    y_ = sim::consistentInitialState(st_, sys);
    mb::Integrator integ(sys, st_.run.integrator);
    integ.initialiseContactStates(y_);
    double t = 0.0;
    integ.integrate(y_, t, 3.25, {}, {});
    QVERIFY(sys.penetration_m(y_, 0) > 0.0);
  }

  void wornClearanceLowersPenetrationAndHertzForce() {
    mb::System sys(st_.model);
    const auto& p = st_.model.clearance_joints[0].contact;
    std::vector<mb::ContactSample> cs;
    mb::State dydt;
    sys.evaluate(y_, dydt, 3.25, &cs);
    const double delta0 = cs[0].penetration_m;
    wear::ShellMesh mesh = wear::ShellMesh::withNodes(p.socketRadius_m(), 100000);
    sys.setShellClearance(0, [&](const Vec3& n) { return mesh.depthAt_m(n); });
    const double h0 = 0.4 * delta0;
    std::fill(mesh.depth_m().begin(), mesh.depth_m().end(), h0);
    sys.evaluate(y_, dydt, 3.25, &cs);
    QVERIFY(std::abs(cs[0].penetration_m - (delta0 - h0)) < 1e-15);
    // Hertz by hand: E* = 1 / (2 (1 - 0.3^2) / 206e9), K = 4/3 E* sqrt(R1 R2 / c).
    const double Es = 1.0 / (2 * (1 - 0.09) / 206e9);
    const double K = 4.0 / 3.0 * Es * std::sqrt(0.010 * 0.01025 / 0.00025);
    QVERIFY2(std::abs(cs[0].elastic_force_N - K * std::pow(delta0 - h0, 1.5)) < 1e-9 * cs[0].elastic_force_N,
             qPrintable(QString("%1 vs %2").arg(cs[0].elastic_force_N).arg(K * std::pow(delta0 - h0, 1.5))));
    // Local wear: a patch of depth h0 around the contact direction, nothing elsewhere.
    std::fill(mesh.depth_m().begin(), mesh.depth_m().end(), 0.0);
    const Vec3 nS = cs[0].R_W_socket.transpose() * cs[0].n_W;
    std::vector<int> near;
    mesh.nodesWithin(nS, 0.02, near);
    for (int i : near) mesh.depth_m()[i] = h0;
    sys.evaluate(y_, dydt, 3.25, &cs);
    QVERIFY(std::abs(cs[0].penetration_m - (delta0 - h0)) < 1e-15);
    std::fill(mesh.depth_m().begin(), mesh.depth_m().end(), 0.0);
    mesh.nodesWithin(-nS, 0.02, near);  // the opposite side of the shell
    for (int i : near) mesh.depth_m()[i] = h0;
    sys.evaluate(y_, dydt, 3.25, &cs);
    QVERIFY(std::abs(cs[0].penetration_m - delta0) < 1e-15);
  }

  void wornFoundationShellIsTheClosedFormAtLargerClearance() {
    mb::Model m = st_.model;
    m.clearance_joints[0].contact.elastic = contact::ElasticModel::ElasticFoundation;
    mb::System sys(m);
    const auto& p = m.clearance_joints[0].contact;
    const double kf = sys.contactLaw(0).foundationStiffness_Npm3(), c = p.radial_clearance_m, R2 = p.socketRadius_m();
    wear::ShellMesh mesh = wear::ShellMesh::withNodes(R2, 1500000);
    sys.setShellClearance(0, [&](const Vec3& n) { return mesh.depthAt_m(n); });
    sys.setShellElasticForce(0, [&](const Vec3& e) { return wear::wornFoundationForce_N(mesh, kf, c, e); });
    std::vector<mb::ContactSample> cs;
    mb::State dydt;
    sys.evaluate(y_, dydt, 3.25, &cs);
    const double delta0 = cs[0].penetration_m;
    const double F0 = contact::elasticFoundationForce_N(kf, R2, c, delta0);
    QVERIFY2(std::abs(cs[0].elastic_force_N - F0) < 0.02 * F0, qPrintable(QString("%1 vs %2").arg(cs[0].elastic_force_N).arg(F0)));
    const double h0 = 0.4 * delta0;
    std::fill(mesh.depth_m().begin(), mesh.depth_m().end(), h0);
    sys.evaluate(y_, dydt, 3.25, &cs);
    const double F1 = contact::elasticFoundationForce_N(kf, R2, c + h0, delta0 - h0);
    QVERIFY2(std::abs(cs[0].elastic_force_N - F1) < 0.02 * F1, qPrintable(QString("%1 vs %2").arg(cs[0].elastic_force_N).arg(F1)));
    QVERIFY(F1 < 0.5 * F0);  // the wear really changed the force
  }
};

QTEST_APPLESS_MAIN(TestWearFeedback)
#include "test_wear_feedback.moc"
