// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance), where guide friction, body masses and the sensor's resonance act
// on the slider acceleration: each is found with the others undeclared.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2 : public QObject {
  Q_OBJECT
 private slots:
  void guideFriction() {
    json e = {{"joints", {{"D", {{"friction", {{"coulomb_coefficient", 0.2}, {"viscous_Nspm", 0.0}}}}}}}};
    auto r = runCase("guide friction", 2, e);
    const auto* f = findEffect(r.report, "guide_friction");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "coulomb_coefficient") - 0.2) < 0.04);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void massError() {
    json e = {{"bodies", {{"slider", {{"mass_kg", 2.3}}}}}};
    auto r = runCase("mass error", 2, e);
    const auto* f = findEffect(r.report, "mass_error");
    QVERIFY(f);
    QCOMPARE(QString::fromStdString(f->variant), QString("slider"));
    QVERIFY(std::abs(param(*f, "delta_mass_kg") - 0.3) < 0.06);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void sensorResonance() {
    json e = {{"sensor", {{"resonance", {{"natural_frequency_hz", 180.0}, {"damping_ratio", 0.08}}}}}};
    auto r = runCase("sensor resonance", 2, e);
    const auto* f = findEffect(r.report, "sensor_resonance");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "natural_frequency_hz") - 180.0) < 9.0);
    QVERIFY(std::abs(param(*f, "damping_ratio") - 0.08) < 0.02);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
};

QTEST_GUILESS_MAIN(TestAnalysisScheme2)
#include "test_analysis_scheme2.moc"
