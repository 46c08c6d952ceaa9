// The measured-data analysis on synthetic Scheme 0 rig data: geometry error,
// base vibration, two effects together (ripple + misalignment), and a signal
// component that is none of the candidates (a slow drift below the crank
// frequency, different in every trial), which must be described, not forced.
#include <cmath>

#include "core/study/rssp_geometry.h"
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme0More : public QObject {
  Q_OBJECT
 private slots:
  void geometryError() {
    // the crank is 1 mm longer than drawn: the assembly is regenerated
    auto doc = referenceStudy();
    auto g = jw::study::readRsspGeometry(jw::study::buildStudy(doc, 0).resolved);
    g.crank_length_m += 1e-3;
    json resolved = jw::study::buildStudy(doc, 0).resolved;
    resolved.erase("schemes");
    json patched = jw::study::applyRsspAssembly(resolved, g);
    json e = {{"bodies", patched["bodies"]}, {"joints", patched["joints"]}};
    auto r = runCase("geometry", 0, e);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, "geometry_error");
    QVERIFY(f);
    QCOMPARE(QString::fromStdString(f->variant), QString("crank_length"));
    QVERIFY(std::abs(param(*f, "delta_mm") - 1.0) < 0.15);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void baseVibration() {
    json e = {{"base_motion", {{"axis", {1.0, 0.0, 0.0}}, {"frequency_hz", 23.7}, {"acceleration_amplitude_mps2", 0.08}}}};
    auto r = runCase("base vibration", 0, e);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, "base_vibration");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "frequency_hz") - 23.7) < 0.05);
    QVERIFY(std::abs(param(*f, "acceleration_amplitude_mps2") - 0.08) < 0.008);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void rippleAndMisalignment() {
    json e = {{"driver", {{"type", "speed_harmonics_of_angle"},
                          {"harmonics", json::array({{{"order", 3}, {"relative_amplitude", 0.02}, {"phase_deg", -60.0}}})}}},
              {"sensor", {{"offset_mps2", -0.12}}}};
    auto r = runCase("ripple + misalignment", 0, e);
    QCOMPARE(r.report.effects.size(), std::size_t(2));
    const auto* f = findEffect(r.report, "drive_speed_ripple");
    const auto* m = findEffect(r.report, "sensor_misalignment");
    QVERIFY(f && m);
    QCOMPARE(f->patch["order"].get<int>(), 3);
    QVERIFY(std::abs(param(*f, "relative_amplitude") - 0.02) < 0.002);
    QVERIFY(std::abs(param(*f, "phase_deg") + 60.0) < 6.0);
    QVERIFY(std::abs(param(*m, "offset_mps2") + 0.12) < 0.01);
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void componentThatIsNoneOfThem() {
    // slow drift at 0.3 Hz with a different phase in every trial
    auto drift = [](int trial, double t) { return 0.08 * std::sin(2 * M_PI * 0.3 * t + 2.1 * trial + 0.4); };
    auto r = runCase("drift (none of the candidates)", 0, json::object(), true, drift);
    QVERIFY(r.report.effects.empty());
    QVERIFY(!r.report.unexplained.empty());
    bool lowFrequency = false;
    for (const auto& u : r.report.unexplained) lowFrequency |= u.frequency_hz < 1.0;
    QVERIFY(lowFrequency);
  }
};

QTEST_GUILESS_MAIN(TestAnalysisScheme0More)
#include "test_analysis_scheme0_more.moc"
