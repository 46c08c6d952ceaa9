// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): a sensor resonance at 180 Hz (damping 0.08), excited by the impacts.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2Resonance : public QObject {
  Q_OBJECT
 private slots:
  void sensorResonance() {
    json e = {{"sensor", {{"resonance", {{"natural_frequency_hz", 180.0}, {"damping_ratio", 0.08}}}}}};
    auto r = runCase("sensor resonance", 2, e);
    const auto* f = findEffect(r.report, "sensor_resonance");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "natural_frequency_hz") - 180.0) < 9.0);
    QVERIFY(std::abs(param(*f, "damping_ratio") - 0.08) < 0.02);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2Resonance)
#include "test_analysis_scheme2_resonance.moc"
