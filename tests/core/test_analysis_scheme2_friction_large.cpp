// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): guide friction at a coulomb coefficient of 0.4, a
// signature well above the model-form floor: it must be identified (20 %).
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2FrictionLarge : public QObject {
  Q_OBJECT
 private slots:
  void guideFrictionAboveFloor() {
    json e = {{"joints", {{"D", {{"friction", {{"coulomb_coefficient", 0.4}, {"viscous_Nspm", 0.0}}}}}}}};
    auto r = runCase("guide friction 0.4", 2, e);
    const auto* f = findEffect(r.report, "guide_friction");
    QVERIFY(f);
    QVERIFY(std::abs(param(*f, "coulomb_coefficient") - 0.4) < 0.08);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2FrictionLarge)
#include "test_analysis_scheme2_friction_large.moc"
