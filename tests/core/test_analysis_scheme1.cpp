// The measured-data analysis on synthetic Scheme 1 rig data (0.01 mm
// clearance, the demo project's rig): a 6 % second-order crank speed ripple.
// The ball's impacts in so small a clearance are chaotic (the simulated
// cycle-to-cycle variation is several times the ripple's signature), so the
// analysis may refuse the ripple as below the model-form floor; what it must
// not do is claim another effect, such as a base vibration at a tone of the
// impacts that the fitted model's own response has near that frequency.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme1 : public QObject {
  Q_OBJECT
 private slots:
  void rippleInChaoticImpacts() {
    const json e = {{"driver", {{"type", "speed_harmonics_of_angle"},
                                {"harmonics", json::array({{{"order", 2}, {"relative_amplitude", 0.06}, {"phase_deg", 40.0}}})}}}};
    auto r = runCase("ripple in chaotic impacts (scheme 1)", 1, e, true, {}, 0.05, 110u);
    for (const auto& f : r.report.effects) {
      QVERIFY2(f.id == "drive_speed_ripple", f.id.c_str());
      QCOMPARE(f.patch["order"].get<int>(), 2);
      QVERIFY(std::abs(param(f, "relative_amplitude") - 0.06) < 0.01);
    }
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme1)
#include "test_analysis_scheme1.moc"
