// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): guide friction at a coulomb coefficient of 0.2. With 0.25 mm clearance the
// impacts make the model-form floor (plausible variations of clearance,
// friction, restitution, masses, drawing tolerances) of the same size as the
// whole residual: the signature of this friction is below it, and the analysis
// must refuse to attribute the residual to any effect, and say why.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2 : public QObject {
  Q_OBJECT
 private slots:
  void guideFrictionBelowModelFormFloor() {
    json e = {{"joints", {{"D", {{"friction", {{"coulomb_coefficient", 0.2}, {"viscous_Nspm", 0.0}}}}}}}};
    auto r = runCase("guide friction 0.2 (below the model-form floor)", 2, e);
    QVERIFY(r.report.model_form_floor_mps2 > 10.0 * r.report.cycle_noise_floor_mps2);
    QVERIFY(r.report.effects.empty());  // neither the friction nor a wrong effect is claimed
    QVERIFY(hasNote(r.report, "model-form floor"));
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2)
#include "test_analysis_scheme2.moc"
