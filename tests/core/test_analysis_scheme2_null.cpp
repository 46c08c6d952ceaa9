// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance) with no missing effect: noise only, and a clearance 3 % larger
// than declared (a plausible variation of an uncertain parameter, which moves
// the sliding in the socket a lot: model sensitivity, not a missing effect).
// Neither may be attributed to any effect of the library.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2Null : public QObject {
  Q_OBJECT
 private slots:
  void noiseOnly() {
    auto r = runCase("noise only", 2, json::object());
    QVERIFY(r.report.effects.empty());
    QVERIFY(r.report.rms_after_mps2 <= 1.3 * r.report.noise_floor_mps2);
  }
  void clearanceWithinTolerance() {
    json e = {{"joints", {{"C", {{"radial_clearance_m", 0.25e-3 * 1.03}}}}}};
    auto r = runCase("clearance +3 % (model sensitivity)", 2, e);
    QVERIFY(r.report.effects.empty());
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2Null)
#include "test_analysis_scheme2_null.moc"
