// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): guide friction at a Coulomb coefficient of 0.2. Above about
// 20 Hz the sliding of the ball in the socket is too sensitive to the
// uncertain parameters for the phase of the response to be predicted, so the
// analysis compares the power per revolution there; the friction must be
// found (within 20 %) and the cycle-averaged residual brought to the noise floor.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2 : public QObject {
  Q_OBJECT
 private slots:
  void guideFriction() {
    json e = {{"joints", {{"D", {{"friction", {{"coulomb_coefficient", 0.2}, {"viscous_Nspm", 0.0}}}}}}}};
    auto r = runCase("guide friction 0.2", 2, e);
    const auto* f = findEffect(r.report, "guide_friction");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "coulomb_coefficient") - 0.2) < 0.04);
    QVERIFY(hasNote(r.report, "does not predict the phase"));
    QVERIFY(r.report.cycle_rms_after_mps2 <= 1.3 * r.report.cycle_noise_floor_mps2);
    QVERIFY(r.report.rms_after_mps2 < 0.5 * r.report.rms_before_mps2);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2)
#include "test_analysis_scheme2.moc"
