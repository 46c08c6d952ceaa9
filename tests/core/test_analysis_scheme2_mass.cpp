// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): the slider 0.3 kg heavier than declared (15 %). With the crank
// driven at constant speed the mass shows only through the sliding of the ball
// in the socket: in the power per revolution above about 20 Hz.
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
    QVERIFY(f);
    QCOMPARE(QString::fromStdString(f->variant), QString("slider"));
    QVERIFY(std::abs(param(*f, "delta_mass_kg") - 0.3) < 0.06);
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2Mass)
#include "test_analysis_scheme2_mass.moc"
