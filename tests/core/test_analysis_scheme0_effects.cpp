// The measured-data analysis on synthetic Scheme 0 rig data (ideal joints,
// prescribed crank speed) for the effects that act through forces: a sensor
// resonance changes what the accelerometer reports and must be found; guide
// friction and a wrong slider mass change only forces, not the prescribed
// kinematics, so the accelerometer cannot see them on Scheme 0 (checked on the
// synthetic data themselves) and nothing may be claimed.
#include <sstream>

#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

namespace {

// The largest difference of the accelerometer column between the synthetic
// files with and without the effect (no noise), m/s^2.
double signalChange(const json& effects) {
  jw::analysis::SyntheticRigOptions o;
  o.trials = 1;
  o.cycles = 1;
  o.noise_mps2 = 0.0;
  const auto doc = referenceStudy();
  const auto a = jw::analysis::makeSyntheticRig(doc, o);
  o.effects = effects;
  const auto b = jw::analysis::makeSyntheticRig(doc, o);
  auto accel = [](const std::string& csv) {
    std::vector<double> v;
    std::istringstream in(csv.substr(csv.find('\n', csv.find("time_s")) + 1));
    for (std::string line; std::getline(in, line);) {
      std::istringstream ls(line);
      std::string cell;
      for (int c = 0; c < 3 && std::getline(ls, cell, ','); ++c)
        if (c == 2) v.push_back(std::stod(cell));  // time, angle, accel
    }
    return v;
  };
  const auto va = accel(a[0].csv), vb = accel(b[0].csv);
  if (va.size() != vb.size() || va.empty()) return 1e300;
  double m = 0;
  for (std::size_t i = 0; i < va.size(); ++i) m = std::max(m, std::abs(va[i] - vb[i]));
  return m;
}

}  // namespace

class TestAnalysisScheme0Effects : public QObject {
  Q_OBJECT
 private slots:
  void sensorResonance() {
    // A low resonance (25 Hz, damping 0.1): on the smooth Scheme 0 cycle it
    // shows as a gain (1/fn^2) and a lag (damping/fn) of the crank harmonics.
    json e = {{"sensor", {{"resonance", {{"natural_frequency_hz", 25.0}, {"damping_ratio", 0.1}}}}}};
    auto r = runCase("sensor resonance (scheme 0)", 0, e);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, "sensor_resonance");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "natural_frequency_hz") - 25.0) < 2.5);  // 10 %
    QVERIFY(std::abs(param(*f, "damping_ratio") - 0.1) < 0.03);        // 30 %
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
  }
  void guideFrictionIsNotObservable_data() {
    QTest::addColumn<QString>("patch");
    QTest::newRow("coulomb 0.3") << R"({"joints":{"D":{"friction":{"coulomb_coefficient":0.3,"viscous_Nspm":0.0}}}})";
    QTest::newRow("viscous 40 N s/m") << R"({"joints":{"D":{"friction":{"coulomb_coefficient":0.0,"viscous_Nspm":40.0}}}})";
    QTest::newRow("slider mass +0.3 kg") << R"({"bodies":{"slider":{"mass_kg":2.3}}})";
  }
  void guideFrictionIsNotObservable() {
    QFETCH(QString, patch);
    const json e = json::parse(patch.toStdString());
    // the physics: a prescribed crank and ideal joints fix the slider's motion
    // (differences at the level of the integrator's tolerance only)
    const double change = signalChange(e);
    std::cout << "largest change of the noise-free signal: " << change << " m/s^2\n";
    QVERIFY(change < 1e-3);
    auto r = runCase("force-only effect on scheme 0: " + patch.toStdString(), 0, e);
    QVERIFY(r.report.effects.empty());
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
    for (const auto& c : r.report.candidates)
      if (c.id == "guide_friction" || c.id == "mass_error") QVERIFY(!c.significant);
  }
};

QTEST_GUILESS_MAIN(TestAnalysisScheme0Effects)
#include "test_analysis_scheme0_effects.moc"
