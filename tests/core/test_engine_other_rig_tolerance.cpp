// Accuracy of the solver tolerance on a rig of other dimensions (issue 16):
// crank 0.07 m, rod 0.28 m, pivot (0, 0.09, 0.11) m, 50 r/min, 0.20 mm
// clearance, Scheme 2's contact. The steady cycle's slider acceleration at
// rtol 1e-7 is within 2e-4 m/s^2 RMS of a converged run (rtol 1e-9); the
// default's (the study's 1e-6) error is reported, not asserted: on this rig it
// is above that bar, which is why the issue asks for a tolerance chosen from the
// contact (not done yet; see the issue).
#include <QtTest>

#include <cmath>
#include <fstream>

#include "core/sim/driven_run.h"
#include "core/study/rssp_geometry_edit.h"
#include "core/study/study.h"
#include "tests/core/other_rig.h"

using namespace jw;

namespace {
const std::string kReference = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

study::Study otherRig() {
  const rssp::RsspGeometry g = testing::otherRigGeometry();
  std::ifstream in(kReference);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json doc = study::withRsspGeometry(study::parseStudyJson(text, kReference), g);
  doc["driver"]["speed_rpm"] = 50.0;
  doc["joints"]["C"]["radial_clearance_m"] = 0.20e-3;
  return study::buildStudy(doc, 2);
}

sim::RunResult steadyCycle(study::Study st, double rtol) {
  st.run.integrator.relative_tolerance = rtol;
  sim::RunOptions opt;
  opt.settling_cycles = 3;
  opt.cycles = 1;
  opt.sample_rate_hz = 2000.0;
  return sim::runStudy(st, opt);
}

using testing::rmsDifference;
}  // namespace

class TestEngineOtherRigTolerance : public QObject {
  Q_OBJECT

 private slots:
  void tighterToleranceConvergesOnTheOtherRig() {
    const study::Study st = otherRig();
    const sim::RunResult ref = steadyCycle(st, 1e-9);
    const sim::RunResult r7 = steadyCycle(st, 1e-7);
    const sim::RunResult r6 = steadyCycle(st, st.run.integrator.relative_tolerance);
    const double e7 = rmsDifference(r7.slider_a_mps2, ref.slider_a_mps2);
    const double e6 = rmsDifference(r6.slider_a_mps2, ref.slider_a_mps2);
    qInfo("other rig, slider acceleration RMS from rtol 1e-9: rtol %g (default) %.3g m/s^2 (%ld evaluations), "
          "rtol 1e-7 %.3g m/s^2 (%ld evaluations); rtol 1e-9: %ld evaluations",
          st.run.integrator.relative_tolerance, e6, r6.recorded_stats.rhs_evaluations, e7,
          r7.recorded_stats.rhs_evaluations, ref.recorded_stats.rhs_evaluations);
    QCOMPARE_LE(e7, 2e-4);
  }
};

QTEST_APPLESS_MAIN(TestEngineOtherRigTolerance)
#include "test_engine_other_rig_tolerance.moc"
