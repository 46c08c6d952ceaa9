// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): the kinematic and sensor effects, which show in the crank
// harmonics below the clearance joint's sliding, with the sliding going on
// above them: a crank 1 mm longer than drawn; a drive speed ripple together
// with a sensor offset (two effects at once); a base vibration at 23.7 Hz; and
// a slow drift that is none of the candidates.
#include "test_analysis_common.h"
#include "core/study/rssp_geometry.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2More : public QObject {
  Q_OBJECT
 private slots:
  void geometryError() {
    auto doc = referenceStudy();
    json resolved = jw::study::buildStudy(doc, 2).resolved;
    resolved.erase("schemes");
    auto g = jw::study::readRsspGeometry(resolved);
    g.crank_length_m += 1e-3;
    json patched = jw::study::applyRsspAssembly(resolved, g);
    json e = {{"bodies", patched["bodies"]}, {"joints", patched["joints"]}};
    auto r = runCase("geometry (scheme 2)", 2, e);
    const auto* f = findEffect(r.report, "geometry_error");
    QVERIFY(f);
    QCOMPARE(QString::fromStdString(f->variant), QString("crank_length"));
    QVERIFY(std::abs(param(*f, "delta_mm") - 1.0) < 0.15);
  }
  void rippleAndMisalignment() {
    json e = {{"driver", {{"type", "speed_harmonics_of_angle"},
                          {"harmonics", json::array({{{"order", 3}, {"relative_amplitude", 0.02}, {"phase_deg", -60.0}}})}}},
              {"sensor", {{"offset_mps2", -0.12}}}};
    auto r = runCase("ripple + misalignment (scheme 2)", 2, e);
    const auto* f = findEffect(r.report, "drive_speed_ripple");
    const auto* m = findEffect(r.report, "sensor_misalignment");
    QVERIFY(f && m);
    QCOMPARE(f->patch["order"].get<int>(), 3);
    QVERIFY(std::abs(param(*f, "relative_amplitude") - 0.02) < 0.003);
    QVERIFY(std::abs(param(*m, "offset_mps2") + 0.12) < 0.015);
  }
  void baseVibration() {
    json e = {{"base_motion", {{"axis", {1.0, 0.0, 0.0}}, {"frequency_hz", 23.7}, {"acceleration_amplitude_mps2", 0.08}}}};
    auto r = runCase("base vibration (scheme 2)", 2, e);
    const auto* f = findEffect(r.report, "base_vibration");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "frequency_hz") - 23.7) < 0.05);
    QVERIFY(std::abs(param(*f, "acceleration_amplitude_mps2") - 0.08) < 0.012);
    // The base motion also moves the ball's sliding in the socket, which
    // changes the cycle-averaged response a little: no synchronous effect may
    // take that for itself (it makes the residual of all samples worse).
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    // The mechanism's response to the base motion is modulated by the crank
    // angle: its sidebands at 23.7 +- k Hz are the vibration's, not unexplained.
    for (const auto& u : r.report.unexplained) QVERIFY2(std::abs(u.frequency_hz - 23.7) > 5.0, u.description.c_str());
  }
  void componentThatIsNoneOfThem() {
    auto drift = [](int trial, double t) { return 0.08 * std::sin(2 * M_PI * 0.3 * t + 2.1 * trial + 0.4); };
    auto r = runCase("drift (none of the candidates, scheme 2)", 2, json::object(), true, drift);
    QVERIFY(r.report.effects.empty());
    bool lowFrequency = false;
    for (const auto& u : r.report.unexplained) lowFrequency |= u.frequency_hz < 1.0;
    QVERIFY(lowFrequency);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2More)
#include "test_analysis_scheme2_more.moc"
