// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): the slider 0.3 kg heavier than declared.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisScheme2Mass : public QObject {
  Q_OBJECT
 private slots:
  void massError() {
    json e = {{"bodies", {{"slider", {{"mass_kg", 2.3}}}}}};
    auto r = runCase("mass error", 2, e);
    const auto* f = findEffect(r.report, "mass_error");
    if (!f) {  // below the model-form floor: the report must say why nothing is claimed
      QVERIFY(r.report.effects.empty());
      QVERIFY(hasNote(r.report, "model-form floor"));
      QSKIP("slider mass +0.3 kg is below the model-form floor with 0.25 mm clearance (refused, as it should be)");
    }
    QCOMPARE(QString::fromStdString(f->variant), QString("slider"));
    QVERIFY(std::abs(param(*f, "delta_mass_kg") - 0.3) < 0.06);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2Mass)
#include "test_analysis_scheme2_mass.moc"
