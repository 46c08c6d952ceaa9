// Warm starts (issue 16, core/sim/driven_run.h RunOptions::warm_start): a run
// started from the stored steady state of a nearby run reaches the same steady
// cycle as a cold start (assembly pose + settling cycles) within the solver's
// own error (each is within the default tolerance's error of the converged
// cycle, that error measured against a run at 100 times tighter tolerance; so
// they are apart by at most twice it), on the same time axis and in less time; a warm start that does not
// settle, or whose state does not fit the model, is detected and the run falls
// back to a cold start, whose result is then the cold run's exactly.
#include <QtTest>

#include <cmath>

#include "core/sim/driven_run.h"
#include "core/study/study.h"
#include "tests/core/other_rig.h"

using namespace jw;

namespace {
const std::string kReference = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

sim::RunResult run(const study::Study& st, std::optional<sim::SteadyState> warm = std::nullopt, int checks = 1) {
  sim::RunOptions opt;
  opt.warm_check_cycles = checks;
  opt.settling_cycles = 3;
  opt.cycles = 1;
  opt.sample_rate_hz = 2000.0;
  opt.warm_start = std::move(warm);
  return sim::runStudy(st, opt);
}

using testing::rmsDifference;

study::Study withFriction(double mu) {
  study::Study st = study::loadStudyFile(kReference, 2);
  st.model.clearance_joints[0].contact.friction.coefficient = mu;
  return st;
}
}  // namespace

class TestEngineWarmStart : public QObject {
  Q_OBJECT
  sim::RunResult cold_;
  double solverError_ = 0.0;  // the cold cycle against one at 100 times tighter tolerance, RMS m/s^2

  double solverError(const study::Study& st, const sim::RunResult& cold) {
    study::Study tight = st;
    tight.run.integrator.relative_tolerance /= 100.0;
    return rmsDifference(cold.slider_a_mps2, run(tight).slider_a_mps2);
  }

 private slots:
  void initTestCase() {
    cold_ = run(study::loadStudyFile(kReference, 2));
    QVERIFY(!cold_.warm_started);
    const double period = 1.0;  // 60 r/min
    QCOMPARE_LE(std::abs(cold_.steady_state.time_s - 3.0 * period), 1e-9);
    QCOMPARE(cold_.steady_state.impact_velocity_mps.size(), size_t(1));
    QVERIFY(!cold_.steady_state.y.empty());
    solverError_ = solverError(study::loadStudyFile(kReference, 2), cold_);
    qInfo("Scheme 2, slider acceleration RMS, rtol 1e-6 vs 1e-8: %.3g m/s^2", solverError_);
  }

  void warmStartFromItsOwnSteadyState() {
    const sim::RunResult warm = run(study::loadStudyFile(kReference, 2), cold_.steady_state);
    qInfo("%s", warm.warm_start_note.c_str());
    QVERIFY2(warm.warm_started, warm.warm_start_note.c_str());
    // The cycle after the cold run's recorded one: the steady cycle repeats.
    const double diff = rmsDifference(warm.slider_a_mps2, cold_.slider_a_mps2);
    qInfo("slider acceleration RMS, next cycle vs recorded cycle: %.3g m/s^2", diff);
    // Each cycle is within the solver's error of the converged one: apart by at most twice that.
    QCOMPARE_LE(diff, 2.0 * solverError_);
  }

  void warmStartOfANearbyRunMatchesItsColdStart() {
    // The change a sweep or an explain makes: friction 0.15 -> 0.16.
    const study::Study nearby = withFriction(0.16);
    const sim::RunResult cold = run(nearby);
    // Two check cycles: the ball's place in the socket moves with the friction, and takes a cycle to get there.
    const sim::RunResult warm = run(nearby, cold_.steady_state, 2);
    qInfo("%s; cold %.3f s, warm %.3f s", warm.warm_start_note.c_str(), cold.wall_time_s, warm.wall_time_s);
    QVERIFY2(warm.warm_started, warm.warm_start_note.c_str());
    QCOMPARE(warm.time_s.size(), cold.time_s.size());
    QCOMPARE_LE(std::abs(warm.time_s.front() - cold.time_s.front()), 1e-12);
    // The solver's own error at this tolerance: the cold run against one at 100 times tighter tolerance.
    const double solverError = this->solverError(nearby, cold);
    const double warmError = rmsDifference(warm.slider_a_mps2, cold.slider_a_mps2);
    qInfo("slider acceleration RMS: warm vs cold %.3g m/s^2, cold vs rtol/100 %.3g m/s^2", warmError, solverError);
    QCOMPARE_LE(warmError, 2.0 * solverError);  // both within the solver's error of the converged cycle
    QCOMPARE_LE(rmsDifference(warm.contact_force_N, cold.contact_force_N), 1e-2);  // N, of about 10 N
    QCOMPARE_LE(warm.wall_time_s, cold.wall_time_s);  // two check cycles instead of three settling cycles
  }

  void warmStartThatDoesNotSettleFallsBackToCold() {
    // Scheme 1's steady state (ball centred within 0.01 mm) in Scheme 2's 0.25 mm
    // socket: the ball flies free and bounces; not a steady cycle after one check cycle.
    const sim::RunResult s1 = run(study::loadStudyFile(kReference, 1));
    const sim::RunResult r = run(study::loadStudyFile(kReference, 2), s1.steady_state);
    qInfo("%s", r.warm_start_note.c_str());
    QVERIFY(!r.warm_started);
    QVERIFY(r.warm_start_note.find("fell back") != std::string::npos);
    QCOMPARE(r.slider_a_mps2, cold_.slider_a_mps2);  // the cold run, to the bit
  }

  void warmStartThatDoesNotFitFallsBackToCold() {
    sim::SteadyState bad = cold_.steady_state;
    bad.y.pop_back();
    const sim::RunResult r = run(study::loadStudyFile(kReference, 2), bad);
    QVERIFY(!r.warm_started);
    QVERIFY(r.warm_start_note.find("layout") != std::string::npos);
    QCOMPARE(r.slider_a_mps2, cold_.slider_a_mps2);
  }
};

QTEST_APPLESS_MAIN(TestEngineWarmStart)
#include "test_engine_warm_start.moc"
