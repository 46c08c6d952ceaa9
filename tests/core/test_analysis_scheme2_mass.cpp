// The measured-data analysis on synthetic Scheme 2 rig data (0.25 mm
// clearance): the slider 0.3 kg heavier than declared (15 %). With the crank
// driven at constant speed the mass shows only through the sliding of the ball
// in the socket: in the power per revolution above about 20 Hz. The response
// is periodic (the trials repeat one simulation), so the fit to the robust
// features must lock on to it: with the mass right to 0.5 % the residual of
// every sample falls to the sensor noise (docs/model.md: 5 % changes it by about
// 0.7 m/s^2 RMS).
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
    QVERIFY(std::abs(param(*f, "delta_mass_kg") - 0.3) < 0.0115);
    QVERIFY(hasNote(r.report, "phase-locked"));
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
    QVERIFY(std::abs(r.report.noise_floor_mps2 - 0.05) < 0.005);  // the sensor noise
  }
  // The same mass error on a rig whose clearance is 3 % larger than the
  // study's (a model-form difference, not a candidate): the model cannot
  // reproduce it sample by sample, so no phase lock; the mass comes from the
  // robust features, and its uncertainty must cover the truth (the plausible
  // variations, clearance +4 % among them, propagated through the fit).
  void massErrorClearanceOff() {
    json e = {{"bodies", {{"slider", {{"mass_kg", 2.3}}}}}, {"joints", {{"C", {{"radial_clearance_m", 0.0002575}}}}}};
    auto r = runCase("mass error, clearance +3 %", 2, e);
    QCOMPARE(int(r.report.effects.size()), 1);
    const auto* f = findEffect(r.report, "mass_error");
    QVERIFY(f);
    QCOMPARE(QString::fromStdString(f->variant), QString("slider"));
    QVERIFY(!hasNote(r.report, "phase-locked"));
    const double sigma = f->parameters.at(0).sigma;
    QVERIFY2(std::abs(param(*f, "delta_mass_kg") - 0.3) < 3.0 * sigma, qPrintable(QString::number(sigma)));
    QVERIFY(sigma < 0.03);  // and still says something: 10 % of the error
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisScheme2Mass)
#include "test_analysis_scheme2_mass.moc"
