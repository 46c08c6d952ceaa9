// The energy balance of a run closes: (T + V + U)_end - (T + V + U)_start equals
// the work of the driver, contact damping and friction (run_result.h). Checked
// for Scheme 2 (clearance, friction) and Scheme 0 (ideal joints), and against
// closed-form values of the energies of Scheme 0.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

using namespace jw;
using math::Vec3;

namespace {
const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
constexpr double kOmega = 2.0 * std::numbers::pi;  // 60 r/min
constexpr double kG = 9.81;

sim::RunResult runOneCycle(int scheme, int settling) {
  const study::Study st = study::loadStudyFile(kStudy, scheme);
  sim::RunOptions opt;
  opt.settling_cycles = settling;
  opt.cycles = 1;
  opt.sample_rate_hz = 500.0;
  return sim::runStudy(st, opt);
}
}  // namespace

class TestEnergyBalance : public QObject {
  Q_OBJECT
  sim::RunResult s2_, s0_;

 private slots:
  void initTestCase() {
    s2_ = runOneCycle(2, 0);  // from assembly: includes the first onset and the bounces that follow
    s0_ = runOneCycle(0, 0);
    qInfo("Scheme 2: %s", s2_.log.c_str());
    qInfo("Scheme 0: %s", s0_.log.c_str());
  }

  void scheme2BalanceClosesWithDriverFrictionAndDamping() {
    const auto& E = s2_.energy;
    qInfo("W_driver %.6g J, W_friction %.6g J, W_damping %.6g J, residual %.3g J (relative %.3g)", E.work_driver_J,
          E.work_friction_J, E.work_damping_J, E.residual_J, E.relativeResidual());
    QVERIFY2(std::abs(E.relativeResidual()) < 1e-4, qPrintable(QString::number(E.relativeResidual())));
    // Dissipation: friction only takes energy out, hysteresis damping never adds it.
    QVERIFY(E.work_friction_J < 0.0);
    QVERIFY(E.work_damping_J <= 0.0);
    QVERIFY(E.work_damping_J < 0.0);  // there are impacts after the start from the centred ball
    // Over one cycle from the start the motor must supply what friction and damping took.
    QVERIFY(E.work_driver_J > 0.0);
    // Without these terms the balance would be off by more than the tolerance: the
    // residual check is meaningful only if the dissipated energy is large against it.
    QVERIFY(std::abs(E.work_friction_J) > 100.0 * std::abs(E.residual_J));
  }

  void scheme0BalanceClosesTo1e9() {
    const auto& E = s0_.energy;
    qInfo("Scheme 0 residual %.3g J, relative %.3g", E.residual_J, E.relativeResidual());
    QVERIFY2(std::abs(E.relativeResidual()) < 1e-9, qPrintable(QString::number(E.relativeResidual())));
    QCOMPARE(E.work_friction_J, 0.0);
    QCOMPARE(E.work_damping_J, 0.0);
  }

  void scheme0EnergiesMatchClosedForm() {
    // T and V of the ideal mechanism at crank angle theta (2 pi rad/s), by hand:
    // crank about A: I_A = 1e-4 + 0.12 * 0.04^2 = 2.92e-4 kg m^2, T = 1/2 I_A omega^2 = 5.7643e-3 J;
    // slider: T = 1/2 * 2 * v^2 with v from the closed form (at theta = 0: 0.04 * 2 pi m/s);
    // rod: B = A + 0.08 (0, -sin, cos), vB = 0.08 omega (0, -cos, -sin), vC = (v, 0, 0),
    // v_cm = (vB + vC)/2, e = (C - B)/L; the projection from zero velocities leaves no
    // spin about e (and nothing changes it), so w = e x (vC - vB) / L and
    // T = 1/2 0.5 |v_cm|^2 + 1/2 4e-3 |w|^2. V = g (0.12 z_crank + 0.5 z_rod), z_rod = zB / 2.
    const rssp::RsspGeometry g;
    auto energies = [&](double th, double& T, double& V) {
      const auto k = rssp::sliderKinematics(g, th, kOmega);
      const Vec3 B(0, 0.10 - 0.08 * std::sin(th), 0.12 + 0.08 * std::cos(th)), C(k.x_m, 0, 0);
      const Vec3 vB = 0.08 * kOmega * Vec3(0, -std::cos(th), -std::sin(th)), vC(k.v_mps, 0, 0);
      const Vec3 e = (C - B) / 0.3, vcm = 0.5 * (vB + vC), w = e.cross(vC - vB) / 0.3;
      T = 0.5 * (1e-4 + 0.12 * 0.04 * 0.04) * kOmega * kOmega + 0.5 * 2.0 * k.v_mps * k.v_mps +
          0.5 * 0.5 * vcm.squaredNorm() + 0.5 * 4e-3 * w.squaredNorm();
      V = kG * (0.12 * (0.12 + 0.04 * std::cos(th)) + 0.5 * 0.5 * B.z());
    };
    double T0, V0, T1, V1;
    energies(0.0, T0, V0);
    QVERIFY(std::abs(V0 - kG * (0.12 * 0.16 + 0.5 * 0.10)) < 1e-15);  // crank cm at z 0.16, rod cm at z 0.10
    // The run ends at the last output sample (one sample interval short of the full cycle).
    const double tEnd = s0_.time_s.back();
    energies(kOmega * tEnd, T1, V1);
    const auto& E = s0_.energy;
    QVERIFY2(std::abs(E.kinetic_start_J - T0) < 1e-10, qPrintable(QString("%1 vs %2").arg(E.kinetic_start_J, 0, 'g', 12).arg(T0, 0, 'g', 12)));
    QVERIFY(std::abs(E.potential_start_J - V0) < 1e-12);
    QVERIFY2(std::abs(E.kinetic_end_J - T1) < 1e-10, qPrintable(QString("%1 vs %2").arg(E.kinetic_end_J, 0, 'g', 12).arg(T1, 0, 'g', 12)));
    QVERIFY(std::abs(E.potential_end_J - V1) < 1e-10);
    // With ideal joints the driver's work is the whole change of T + V.
    const double dE = (T1 + V1) - (T0 + V0);
    QVERIFY2(std::abs(E.work_driver_J - dE) < 1e-10, qPrintable(QString("%1 vs %2").arg(E.work_driver_J).arg(dE)));
  }
};

QTEST_APPLESS_MAIN(TestEnergyBalance)
#include "test_energy_balance.moc"
