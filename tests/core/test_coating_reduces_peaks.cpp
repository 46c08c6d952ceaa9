// The PTFE coating (Scheme 3: published equivalent modulus, PTFE restitution
// and friction) lowers the peak contact force and the deviation of the slider
// acceleration from the ideal-joint curve, compared with the bare steel socket
// (Scheme 2). Reference values of the independent reference simulator "for
// orientation" (docs/model.md, "Acceleration statistics (Table 7)"): peak
// slider acceleration 5.46 -> 3.80 m/s^2, RMS deviation from the ideal curve
// 0.409 -> 0.259 m/s^2 (mean square deviation about -60 %), peak contact force
// 18.6 -> 14.5 N.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/rssp/rssp_closed_form.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

using namespace jw;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
constexpr double kOmega = 2.0 * std::numbers::pi;  // 60 r/min

struct CycleFigures {
  double peak_accel = 0.0;      // max of a (the positive peak; docs/model.md's "peak slider acceleration")
  double peak_abs_dev = 0.0;    // max |a - a_ideal|
  double rms_dev = 0.0;         // RMS of a - a_ideal
  double peak_force = 0.0;      // max contact force
  double min_force = 0.0;
};

CycleFigures steadyCycle(int scheme, double frictionOverride = -1.0) {
  std::ifstream in(kStudy);
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc = study::parseStudyJson(ss.str(), kStudy);
  if (frictionOverride >= 0.0) doc["schemes"][std::to_string(scheme)]["patch"]["joints"]["C"]["friction"]["coefficient"] = frictionOverride;
  const study::Study st = study::buildStudy(doc, scheme);
  sim::RunOptions opt;
  opt.settling_cycles = 3;
  opt.cycles = 1;
  opt.sample_rate_hz = 5000.0;
  const sim::RunResult r = sim::runStudy(st, opt);
  const rssp::RsspGeometry g;
  CycleFigures f;
  f.peak_accel = *std::max_element(r.slider_a_mps2.begin(), r.slider_a_mps2.end());
  f.peak_force = *std::max_element(r.contact_force_N.begin(), r.contact_force_N.end());
  f.min_force = *std::min_element(r.contact_force_N.begin(), r.contact_force_N.end());
  double s = 0.0;
  for (size_t i = 0; i < r.time_s.size(); ++i) {
    const double d = r.slider_a_mps2[i] - rssp::sliderKinematics(g, kOmega * r.time_s[i], kOmega).a_mps2;
    f.peak_abs_dev = std::max(f.peak_abs_dev, std::abs(d));
    s += d * d;
  }
  f.rms_dev = std::sqrt(s / r.time_s.size());
  qInfo("Scheme %d%s: peak a %.3f m/s^2, peak |a - a_ideal| %.3f m/s^2, RMS deviation %.4f m/s^2, contact force %.3f .. %.3f N, "
        "wall %.2f s",
        scheme, frictionOverride >= 0.0 ? " with steel friction" : "", f.peak_accel, f.peak_abs_dev, f.rms_dev, f.min_force, f.peak_force, r.wall_time_s);
  return f;
}

bool within(double v, double ref, double rel) { return std::abs(v - ref) <= rel * std::abs(ref); }

}  // namespace

class TestCoatingReducesPeaks : public QObject {
  Q_OBJECT
  CycleFigures s2_, s3_;

 private slots:
  void initTestCase() {
    s2_ = steadyCycle(2);
    s3_ = steadyCycle(3);
    const double msd = 100.0 * (s3_.rms_dev * s3_.rms_dev - s2_.rms_dev * s2_.rms_dev) / (s2_.rms_dev * s2_.rms_dev);
    qInfo("Scheme 2 -> 3: peak a %.3f -> %.3f m/s^2, RMS deviation %.4f -> %.4f m/s^2 (mean square deviation %+.1f %%), "
          "peak force %.2f -> %.2f N",
          s2_.peak_accel, s3_.peak_accel, s2_.rms_dev, s3_.rms_dev, msd, s2_.peak_force, s3_.peak_force);
  }

  void coatingLowersPeakContactForce() { QVERIFY(s3_.peak_force < s2_.peak_force); }

  void coatingLowersPeakAccelerationDeviation() {
    QVERIFY(s3_.peak_abs_dev < s2_.peak_abs_dev);
    QVERIFY(s3_.peak_accel < s2_.peak_accel);
  }

  void coatingLowersRmsDeviation() { QVERIFY(s3_.rms_dev < s2_.rms_dev); }

  void scheme2FiguresMatchReferenceSimulator() {
    // 5.46 m/s^2, 0.409 m/s^2, 18.6 N, quoted to 3 figures.
    QVERIFY2(within(s2_.peak_accel, 5.46, 0.01), qPrintable(QString::number(s2_.peak_accel)));
    QVERIFY2(within(s2_.rms_dev, 0.409, 0.01), qPrintable(QString::number(s2_.rms_dev)));
    QVERIFY2(within(s2_.peak_force, 18.6, 0.01), qPrintable(QString::number(s2_.peak_force)));
  }

  void scheme3FiguresMatchReferenceSimulator() {
    // RMS deviation 0.259 m/s^2; the mean square deviation falls by about 60 %
    // (1 - 0.259^2 / 0.409^2 = 59.9 %; the paper measured 57.89 %).
    QVERIFY2(within(s3_.rms_dev, 0.259, 0.03), qPrintable(QString::number(s3_.rms_dev)));
    const double fall = 1.0 - std::pow(s3_.rms_dev / s2_.rms_dev, 2);
    QVERIFY2(std::abs(fall - 0.599) < 0.03, qPrintable(QString::number(fall)));
    // Peaks 3.80 m/s^2 and 14.5 N. docs/model.md gives these "for orientation" without a
    // reference cycle; the engine's peaks sit 7-8 % above them (reported), so only a
    // 10 % band is asserted here.
    QVERIFY2(within(s3_.peak_accel, 3.80, 0.10), qPrintable(QString::number(s3_.peak_accel)));
    QVERIFY2(within(s3_.peak_force, 14.5, 0.10), qPrintable(QString::number(s3_.peak_force)));
  }

  void coatingGainComesFromItsLowerFriction() {
    // docs/model.md, "The coating, double elastic layer": with the coating's
    // stiffness and restitution but steel's friction the deviation stays at about
    // 0.42 m/s^2 (an orientation figure: the engine gives 0.45, see above).
    const CycleFigures f = steadyCycle(3, 0.15);
    QVERIFY2(within(f.rms_dev, 0.42, 0.10), qPrintable(QString::number(f.rms_dev)));
    QVERIFY(f.rms_dev > s2_.rms_dev * 0.97);
  }
};

QTEST_APPLESS_MAIN(TestCoatingReducesPeaks)
#include "test_coating_reduces_peaks.moc"
