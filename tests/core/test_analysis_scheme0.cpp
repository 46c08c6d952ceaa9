// The measured-data analysis on synthetic Scheme 0 rig data (ideal joints, the
// fast engine case): noise only, drive speed ripple (with and without a crank
// angle column), sensor misalignment. Tolerances are stated per case.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme0 : public QObject {
  Q_OBJECT
 private slots:
  void noiseOnlyFindsNothing() {
    auto r = runCase("noise only", 0, json::object());
    QVERIFY(r.report.effects.empty());
    QVERIFY(r.report.unexplained.empty());
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
    QVERIFY(std::abs(r.report.noise_floor_mps2 - 0.05) < 0.005);  // the noise floor estimates the sensor noise
  }
  void driveSpeedRipple_data() {
    QTest::addColumn<bool>("angleColumn");
    QTest::newRow("crank angle column") << true;
    QTest::newRow("nominal speed, phase by correlation") << false;
  }
  void driveSpeedRipple() {
    QFETCH(bool, angleColumn);
    json e = {{"driver", {{"type", "speed_harmonics_of_angle"},
                          {"harmonics", json::array({{{"order", 2}, {"relative_amplitude", 0.03}, {"phase_deg", 40.0}}})}}}};
    auto r = runCase("ripple", 0, e, angleColumn);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, "drive_speed_ripple");
    QVERIFY(f);
    QCOMPARE(f->patch["order"].get<int>(), 2);
    QVERIFY(std::abs(param(*f, "relative_amplitude") - 0.03) < 0.003);  // 10 %
    if (angleColumn) QVERIFY(std::abs(param(*f, "phase_deg") - 40.0) < 5.0);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void sensorMisalignment() {
    json e = {{"sensor", {{"tilt_deg", {12.0, 0.0}}, {"offset_mps2", 0.1}}}};
    auto r = runCase("misalignment", 0, e);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, "sensor_misalignment");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "tilt_deg") - 12.0) < 2.0);
    QVERIFY(std::abs(param(*f, "offset_mps2") - 0.1) < 0.01);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
};

QTEST_GUILESS_MAIN(TestAnalysisScheme0)
#include "test_analysis_scheme0.moc"
