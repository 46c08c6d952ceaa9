// The cycle jump against cycle-by-cycle integration of the wear loop: 500 crank
// cycles of Scheme 2 with a wear coefficient of 5e-13 m^2/N, 42 times the default (so the
// shell wears micrometres, as many as 21,000 cycles at the default
// coefficient, and the worn shell acts back on the dynamics). Cycle by cycle
// updates the shell after every simulated cycle, carrying the state on; the
// cycle jump simulates a few tens of cycles. The maximum depth must agree within
// 2 %, the worn volume too. (The slow part of this file is the reference.)
// Under the sanitizers it is 200 cycles at 2.5 times the coefficient: the same
// worn depth, so the same feedback, in 2/5 of the time.
#include <QtTest>

#include <chrono>
#include <cmath>

#include "core/study/study.h"
#include "core/wear/wear_prediction.h"

using namespace jw;

namespace {
#ifdef JW_SANITIZED
constexpr long kCycles = 200;
#else
constexpr long kCycles = 500;
#endif
}  // namespace

class TestWearCycleJump : public QObject {
  Q_OBJECT
 private slots:
  void cycleJumpAgreesWithCycleByCycle() {
    study::Study st = study::loadStudyFile(JW_SOURCE_DIR "/resources/studies/rssp-reference.json", 2);
    // Both runs share the dynamics: a looser integration tolerance than the default
    // 1e-6 halves the reference's time and is the same for both.
    st.run.integrator.relative_tolerance = 1e-5;
    wear::WearOptions o;
    o.cycles = kCycles;
    o.mesh_nodes = 98304;
    o.sample_rate_hz = 2000.0;
    o.wear_coefficient_m2_per_N = 5e-13 * 500.0 / kCycles;  // explicit: independent of the study's calibrated default
    auto t0 = std::chrono::steady_clock::now();
    const wear::WearResult jump = wear::predictWear(st, o);
    const double wallJump = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.cycle_by_cycle = true;
    t0 = std::chrono::steady_clock::now();
    const wear::WearResult ref = wear::predictWear(st, o);
    const double wallRef = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    qInfo("cycle jump: %ld cycles in %d jumps, %d cycles simulated, %.1f s: max depth %.5e m, volume %.5e m^3",
          jump.cycles, jump.cycle_jumps, jump.simulated_cycles, wallJump, jump.max_depth_m, jump.worn_volume_m3);
    qInfo("cycle by cycle: %d cycles simulated, %.1f s: max depth %.5e m, volume %.5e m^3", ref.simulated_cycles, wallRef,
          ref.max_depth_m, ref.worn_volume_m3);
    qInfo("max depth differs by %.3f %%, volume by %.3f %%", 100 * (jump.max_depth_m / ref.max_depth_m - 1),
          100 * (jump.worn_volume_m3 / ref.worn_volume_m3 - 1));
    QCOMPARE(ref.cycles, kCycles);
    QCOMPARE(jump.cycles, kCycles);
    QCOMPARE(static_cast<long>(ref.simulated_cycles), kCycles);
    QVERIFY(jump.simulated_cycles < 60);
    QVERIFY(ref.max_depth_m > 1e-6);  // significant: micrometres
    QVERIFY(std::abs(jump.max_depth_m - ref.max_depth_m) < 0.02 * ref.max_depth_m);
    QVERIFY(std::abs(jump.worn_volume_m3 - ref.worn_volume_m3) < 0.02 * ref.worn_volume_m3);
    for (int q = 0; q < 4; ++q)
      QVERIFY(std::abs(jump.quadrant_max_depth_m[q] - ref.quadrant_max_depth_m[q]) <= 0.03 * ref.max_depth_m);
  }
};

QTEST_APPLESS_MAIN(TestWearCycleJump)
#include "test_wear_cycle_jump.moc"
