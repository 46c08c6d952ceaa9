// The wear building blocks against closed forms: the shell mesh's areas, the
// Hertz patch pressure integrating to the force, the global Archard form
// V = K_W F S / H against the integral of the local form dh = k p |v_t| dt on a
// constant load and sliding speed (stationary and travelling patch), the depth
// at the patch centre k p0 v T, the foundation pressure integral on the mesh
// against the closed form of docs/model.md (unworn, and uniformly worn = larger
// clearance), the cycle jump on a wear law with a known solution, and the
// calibration against the closed-form least-squares optimum.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/contact/elastic_foundation.h"
#include "core/contact/hertz_sphere_in_socket.h"
#include "core/contact/normal_contact_law.h"
#include "core/wear/archard_wear.h"
#include "core/wear/cycle_jump.h"
#include "core/wear/shell_mesh.h"
#include "core/wear/wear_calibration.h"

using namespace jw;
using jw::math::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR1 = 0.010, kC = 0.00025, kR2 = kR1 + kC;
constexpr double kK = 5e-16;  // m^2/N

contact::ClearanceContactParams params(contact::ElasticModel model) {
  contact::ClearanceContactParams p;
  p.ball_radius_m = kR1;
  p.radial_clearance_m = kC;
  p.ball_material = {"steel", 206e9, 0.30, 2.2e9};
  p.shell_material = {"steel", 206e9, 0.30, 2.2e9};
  p.elastic = model;
  p.wear_coefficient_m2_per_N = kK;
  return p;
}

// A contact instant with the ball pressed along n with force F, sliding at v along t (no rotation).
wear::ContactInstant instant(const Vec3& n, double F, const Vec3& v) {
  wear::ContactInstant c;
  c.n_S = n.normalized();
  c.e_S_m = (kC + 1e-7) * c.n_S;
  c.normal_force_N = F;
  c.elastic_force_N = F;
  c.slip_S_mps = v - v.dot(c.n_S) * c.n_S;
  return c;
}

}  // namespace

class TestWearArchard : public QObject {
  Q_OBJECT
 private slots:
  void meshAreasSumToTheSphere() {
    for (int N : {1, 7, 64}) {
      const wear::ShellMesh m(kR2, N);
      double A = 0.0;
      for (int i = 0; i < m.nodeCount(); ++i) A += m.area_m2(i);
      QVERIFY2(std::abs(A - 4 * kPi * kR2 * kR2) < 1e-12 * A, qPrintable(QString::number(A)));
      QCOMPARE(m.nodeCount(), 6 * N * N);
    }
    // Uniform depth: the worn volume is depth times the sphere's area.
    wear::ShellMesh m(kR2, 32);
    std::fill(m.depth_m().begin(), m.depth_m().end(), 2e-6);
    QVERIFY(std::abs(m.wornVolume_m3() - 2e-6 * 4 * kPi * kR2 * kR2) < 1e-12 * m.wornVolume_m3());
    QVERIFY(std::abs(m.depthAt_m(Vec3(0.3, -0.2, 0.9).normalized()) - 2e-6) < 1e-18);
  }

  void quadrantsAreAzimuthsAboutX() {
    // psi = atan2(z, y): +y is 0 deg, +z 90, -y 180, -z 270.
    QCOMPARE(wear::ShellMesh::quadrantOf(Vec3(0.2, 1, 0.1).normalized()), 0);
    QCOMPARE(wear::ShellMesh::quadrantOf(Vec3(0.2, -0.1, 1).normalized()), 1);
    QCOMPARE(wear::ShellMesh::quadrantOf(Vec3(-0.2, -1, -0.1).normalized()), 2);
    QCOMPARE(wear::ShellMesh::quadrantOf(Vec3(0.0, 0.1, -1).normalized()), 3);
    wear::ShellMesh m(kR2, 16);
    std::vector<int> near;
    m.nodesWithin(Vec3(0, 0.6, 0.8), 0.05, near);
    QVERIFY(!near.empty());
    for (int i : near) m.depth_m()[i] = 1e-6;
    const auto q = m.quadrantMaxDepth_m();
    QCOMPARE(q[0], 1e-6);
    QCOMPARE(q[1] + q[2] + q[3], 0.0);
  }

  void nodesWithinFindsEveryNodeOfTheCap() {
    // Brute force against the windowed search, across a face edge and a cube corner.
    const wear::ShellMesh m(kR2, 40);
    for (const Vec3& n : {Vec3(1, 1, 0).normalized(), Vec3(1, 1, 1).normalized(), Vec3(0.2, -0.1, 1).normalized()}) {
      std::vector<int> got;
      m.nodesWithin(n, 0.08, got);
      int brute = 0;
      for (int i = 0; i < m.nodeCount(); ++i) brute += m.direction(i).dot(n) >= std::cos(0.08);
      QCOMPARE(static_cast<int>(got.size()), brute);
    }
  }

  void hertzPatchPressureIntegratesToTheForce() {
    // integral of p0 sqrt(1 - r^2/a^2) over the disc = (2/3) pi a^2 p0 = F.
    const auto p = params(contact::ElasticModel::Hertz);
    const contact::NormalContactLaw law(p);
    const wear::ShellMesh m = wear::ShellMesh::withNodes(kR2, 400000);
    wear::ArchardWear w(m, p, law);
    const double F = 10.0;
    const auto c = instant(Vec3(0.3, -0.4, -0.8), F, Vec3(0.01, 0, 0));
    const double a = contact::hertzContactRadius_m(F, law.effectiveModulus_Pa(), kR1, kR2);
    QVERIFY(a > 4 * m.meanSpacing_m());  // resolved
    double sum = 0.0;
    std::vector<int> nodes;
    m.nodesWithin(c.n_S, 1.1 * a / kR2, nodes);
    for (int i : nodes) sum += w.pressure_Pa(c, i) * m.area_m2(i);
    QVERIFY2(std::abs(sum - F) < 0.01 * F, qPrintable(QString("sum p A = %1 N").arg(sum)));
  }

  void globalArchardEqualsTheIntegralOfTheLocalForm() {
    // Constant F = 8 N, slip speed v = 0.02 m/s for T = 0.5 s: S = v T = 0.01 m;
    // V = K_W F S / H with K_W = k H: V = k F S = 5e-16 * 8 * 0.01 = 4e-17 m^3.
    const auto p = params(contact::ElasticModel::Hertz);
    const contact::NormalContactLaw law(p);
    const double F = 8.0, v = 0.02, T = 0.5, H = p.shell_material.hardness_Pa, KW = kK * H;
    const double Vglobal = KW * F * (v * T) / H;
    const wear::ShellMesh mesh = wear::ShellMesh::withNodes(kR2, 400000);
    const int steps = 2000;
    const double dt = T / steps;
    {  // stationary patch
      wear::ShellMesh m = mesh;
      wear::ArchardWear w(m, p, law);
      std::vector<double> dh(m.nodeCount(), 0.0);
      const Vec3 n = m.direction(m.nodeCount() / 3);  // a node at the patch centre
      double V = 0.0;
      for (int s = 0; s < steps; ++s) V += w.accumulate(instant(n, F, Vec3(v, v, 0)), dt, dh);
      // The slip speed is the tangential part of (v, v, 0): V = k F |v_t| T.
      const Vec3 vt = instant(n, F, Vec3(v, v, 0)).slip_S_mps;
      const double Vexp = kK * F * vt.norm() * T;
      QVERIFY2(std::abs(V - Vexp) < 0.01 * Vexp, qPrintable(QString("V %1 vs %2").arg(V).arg(Vexp)));
      double Vmesh = 0.0;
      for (int i = 0; i < m.nodeCount(); ++i) Vmesh += dh[i] * m.area_m2(i);
      QVERIFY(std::abs(Vmesh - V) < 1e-9 * V);
      // Depth at the centre: k p0 |v_t| T, p0 = 3 F / (2 pi a^2).
      const double a = contact::hertzContactRadius_m(F, law.effectiveModulus_Pa(), kR1, kR2);
      const double hc = kK * 3 * F / (2 * kPi * a * a) * vt.norm() * T;
      const double hmax = *std::max_element(dh.begin(), dh.end());
      QVERIFY2(std::abs(hmax - hc) < 1e-3 * hc, qPrintable(QString("h %1 vs %2").arg(hmax).arg(hc)));
    }
    {  // the patch travels along a great circle at the sliding speed (the ball slides over the shell)
      wear::ShellMesh m = mesh;
      wear::ArchardWear w(m, p, law);
      std::vector<double> dh(m.nodeCount(), 0.0);
      const Vec3 e1 = Vec3(1, 0, -1).normalized(), e2 = Vec3(0, 1, 0);
      double V = 0.0;
      for (int s = 0; s < steps; ++s) {
        const double phi = v * (s + 0.5) * dt / kR2;
        const Vec3 n = std::cos(phi) * e1 + std::sin(phi) * e2;
        const Vec3 t = -std::sin(phi) * e1 + std::cos(phi) * e2;
        V += w.accumulate(instant(n, F, v * t), dt, dh);
      }
      QVERIFY2(std::abs(V - Vglobal) < 0.01 * Vglobal, qPrintable(QString("V %1 vs %2").arg(V).arg(Vglobal)));
      // On the centre line of the track a node sees the whole chord of the patch pass:
      // h = k integral p |v| dt = k integral p dx = k (pi/2) a p0.
      const double a = contact::hertzContactRadius_m(F, law.effectiveModulus_Pa(), kR1, kR2);
      const double p0 = 3 * F / (2 * kPi * a * a);
      const double hTrack = kK * 0.5 * kPi * a * p0;
      const Vec3 mid = (std::cos(0.5 * v * T / kR2) * e1 + std::sin(0.5 * v * T / kR2) * e2);
      double hmax = 0.0;
      std::vector<int> near;
      m.nodesWithin(mid, 0.2 * a / kR2, near);
      for (int i : near) hmax = std::max(hmax, dh[i]);
      QVERIFY2(std::abs(hmax - hTrack) < 0.03 * hTrack, qPrintable(QString("track %1 vs %2").arg(hmax).arg(hTrack)));
    }
  }

  void spinWearsTheRimNotTheCentre() {
    // Pure spin omega about n: |v_t| = omega r, volume = k omega T * integral p r dA
    // = k omega T * 2 pi p0 a^3 * (pi/16) = k omega T F a * 3 pi / 16.
    const auto p = params(contact::ElasticModel::Hertz);
    const contact::NormalContactLaw law(p);
    wear::ShellMesh m = wear::ShellMesh::withNodes(kR2, 400000);
    wear::ArchardWear w(m, p, law);
    std::vector<double> dh(m.nodeCount(), 0.0);
    const double F = 8.0, om = 20.0, T = 0.1;
    auto c = instant(Vec3(0, 0.6, -0.8), F, Vec3::Zero());
    c.w_rel_S_radps = om * c.n_S;
    const double V = w.accumulate(c, T, dh);
    const double a = contact::hertzContactRadius_m(F, law.effectiveModulus_Pa(), kR1, kR2);
    const double Vexp = kK * om * T * F * a * 3 * kPi / 16;
    QVERIFY2(std::abs(V - Vexp) < 0.02 * Vexp, qPrintable(QString("V %1 vs %2").arg(V).arg(Vexp)));
  }

  void foundationMeshIntegralMatchesTheClosedForm() {
    auto p = params(contact::ElasticModel::ElasticFoundation);
    const contact::NormalContactLaw law(p);
    const double kf = law.foundationStiffness_Npm3();
    const wear::ShellMesh fine = wear::ShellMesh::withNodes(kR2, 1500000);
    const Vec3 n = Vec3(0.2, -0.5, -0.8).normalized();
    for (double delta : {2e-7, 1e-6}) {
      const double Fc = contact::elasticFoundationForce_N(kf, kR2, kC, delta);
      const double Fm = wear::wornFoundationForce_N(fine, kf, kC, (kC + delta) * n);
      QVERIFY2(std::abs(Fm - Fc) < 0.02 * Fc, qPrintable(QString("delta %1: mesh %2 N, closed %3 N").arg(delta).arg(Fm).arg(Fc)));
    }
    // A uniformly worn shell (depth h0 everywhere) is a shell of clearance c + h0:
    // F(e) = closed form with c' = c + h0 and delta' = |e| - c'.
    wear::ShellMesh worn = fine;
    const double h0 = 3e-6, delta = 5e-7;
    std::fill(worn.depth_m().begin(), worn.depth_m().end(), h0);
    const double Fc = contact::elasticFoundationForce_N(kf, kR2, kC + h0, delta);
    const double Fm = wear::wornFoundationForce_N(worn, kf, kC, (kC + h0 + delta) * n);
    QVERIFY2(std::abs(Fm - Fc) < 0.02 * Fc, qPrintable(QString("worn: mesh %1 N, closed %2 N").arg(Fm).arg(Fc)));
    // The wear pressure of the foundation model sums to the elastic force on the worn surface.
    wear::ArchardWear w(worn, p, law);
    wear::ContactInstant c;
    c.e_S_m = (kC + h0 + delta) * n;
    c.n_S = n;
    c.normal_force_N = c.elastic_force_N = Fm;
    double sum = 0.0;
    std::vector<int> nodes;
    worn.nodesWithin(n, w.patchAngle_rad(c), nodes);
    for (int i : nodes) sum += w.pressure_Pa(c, i) * worn.area_m2(i) * worn.direction(i).dot(n);
    QVERIFY(std::abs(sum - Fm) < 1e-9 * Fm);
  }

  void cycleJumpFollowsAKnownWearLaw() {
    // dh/dN = r0 / (1 + h / hs) per node (wear slowing as the shell conforms):
    // h(N) = hs (sqrt(1 + 2 r0 N / hs) - 1). Two nodes with different rates.
    const double hs = 2e-6;
    const std::vector<double> r0{1e-9, 4e-10};
    auto rate = [&](const std::vector<double>& h, std::vector<double>& inc) {
      for (size_t i = 0; i < h.size(); ++i) inc[i] = r0[i] / (1 + h[i] / hs);
    };
    const long total = 27000;
    wear::CycleJumpSettings s;
    s.total_cycles = total;
    s.tolerance = 0.01;
    std::vector<double> h(2, 0.0);
    const auto st = wear::runCycleJump(h, s, rate);
    const double exact = hs * (std::sqrt(1 + 2 * r0[0] * total / hs) - 1);
    QCOMPARE(st.cycles, total);
    QVERIFY2(std::abs(h[0] - exact) < 0.02 * exact, qPrintable(QString("%1 vs %2").arg(h[0]).arg(exact)));
    QVERIFY2(st.simulated_cycles < 200, qPrintable(QString::number(st.simulated_cycles)));
    // A tighter tolerance is closer, and costs more cycles.
    s.tolerance = 0.001;
    std::vector<double> h2(2, 0.0);
    const auto st2 = wear::runCycleJump(h2, s, rate);
    QVERIFY(std::abs(h2[0] - exact) < std::abs(h[0] - exact));
    QVERIFY(st2.simulated_cycles > st.simulated_cycles);
    // Cycle by cycle is forward Euler with N = 1, summed by hand.
    s.cycle_by_cycle = true;
    s.total_cycles = 50;
    std::vector<double> h3(2, 0.0);
    wear::runCycleJump(h3, s, rate);
    double e = 0.0;
    for (int k = 0; k < 50; ++k) e += r0[0] / (1 + e / hs);
    QCOMPARE(h3[0], e);
  }

  void calibrationFindsTheLeastSquaresCoefficient() {
    // d_q(k) = g_q (k / k0)^0.9: ln d = ln g + 0.9 ln(k/k0); the least-squares ln k on
    // measured m_q is ln k0 + mean(ln m_q - ln g_q) / 0.9, the residual the RMS of the rest.
    const double k0 = 5e-16;
    const std::array<double, 4> g{0, 2e-6, 3e-6, 1e-6};
    const std::array<double, 4> meas{std::nan(""), 7.3e-6, 6.8e-6, 5e-6};
    auto predict = [&](double k) {
      std::array<double, 4> d;
      for (int q = 0; q < 4; ++q) d[q] = g[q] * std::pow(k / k0, 0.9);
      return d;
    };
    double mean = 0.0;
    for (int q = 1; q < 4; ++q) mean += std::log(meas[q] / g[q]) / 3.0;
    const double kExp = k0 * std::exp(mean / 0.9);
    double ss = 0.0;
    for (int q = 1; q < 4; ++q) ss += std::pow(std::log(meas[q] / g[q]) - mean, 2);
    const auto r = wear::calibrateWearCoefficient(meas, predict, k0, k0 / 100, k0 * 100, 1e-6);
    QVERIFY2(std::abs(r.k_m2_per_N - kExp) < 1e-4 * kExp, qPrintable(QString("%1 vs %2").arg(r.k_m2_per_N).arg(kExp)));
    QVERIFY(std::abs(r.residual_log - std::sqrt(ss / 3)) < 1e-4);
    QCOMPARE(r.quadrants_used, 3);
  }
};

QTEST_APPLESS_MAIN(TestWearArchard)
#include "test_wear_archard.moc"
