// As the clearance shrinks toward zero (stiff Hertz contact), the clearance
// joint's slider acceleration converges to the ideal-joint curve in the band
// the crank drives: keep the first 20 crank harmonics of one steady cycle at
// 60 r/min (below 20 Hz, a DFT over the cycle) and compare with the closed-form
// ideal curve (jw::rssp::sliderKinematics) filtered the same way.
#include <QtTest>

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
constexpr int kHarmonics = 20;

// Keeps harmonics 0..kHarmonics of a signal sampled uniformly over exactly one period.
std::vector<double> crankHarmonicBand(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<double> out(n, 0.0);
  for (int k = 0; k <= kHarmonics; ++k) {
    double re = 0.0, im = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double ph = 2.0 * std::numbers::pi * k * static_cast<double>(i) / n;
      re += x[i] * std::cos(ph);
      im -= x[i] * std::sin(ph);
    }
    re /= n;
    im /= n;
    const double w = k == 0 ? 1.0 : 2.0;
    for (size_t i = 0; i < n; ++i) {
      const double ph = 2.0 * std::numbers::pi * k * static_cast<double>(i) / n;
      out[i] += w * (re * std::cos(ph) - im * std::sin(ph));
    }
  }
  return out;
}

double rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / x.size());
}

struct BandDeviation {
  double relative = 0.0;  // RMS(band(a) - band(a_ideal)) / RMS(band(a_ideal))
  double wall_s = 0.0;
};

BandDeviation bandDeviationAtClearance(double clearance_m) {
  std::ifstream in(kStudy);
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc = study::parseStudyJson(ss.str(), kStudy);
  doc["joints"]["C"]["radial_clearance_m"] = clearance_m;
  const study::Study st = study::buildStudy(doc, 2);
  sim::RunOptions opt;
  opt.settling_cycles = 3;
  opt.cycles = 1;
  // The contact vibrates at kHz (about 2.3 kHz at 1e-6 m: k = 1.5 K delta^0.5 = 4e8 N/m on
  // the 2 kg slider); point samples alias it into the crank band unless the rate is well
  // above it (at 2 kHz the 1e-6 m deviation reads 2 %, at 5 kHz 0.07 %, at 10-20 kHz 0.007 %).
  opt.sample_rate_hz = 20000.0;
  const sim::RunResult r = sim::runStudy(st, opt);
  const rssp::RsspGeometry g;
  std::vector<double> ideal;
  for (double t : r.time_s) ideal.push_back(rssp::sliderKinematics(g, kOmega * t, kOmega).a_mps2);
  const auto bs = crankHarmonicBand(r.slider_a_mps2), bi = crankHarmonicBand(ideal);
  std::vector<double> d(bs.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = bs[i] - bi[i];
  qInfo("clearance %.2g m: band deviation %.4g m/s^2 RMS of %.4g (%.4f %%), raw deviation %.4g m/s^2 RMS, %ld steps, wall %.2f s",
        clearance_m, rms(d), rms(bi), 100.0 * rms(d) / rms(bi), [&] {
          double s = 0.0;
          for (size_t i = 0; i < ideal.size(); ++i) s += std::pow(r.slider_a_mps2[i] - ideal[i], 2);
          return std::sqrt(s / ideal.size());
        }(), r.stats.steps, r.wall_time_s);
  return {rms(d) / rms(bi), r.wall_time_s};
}

}  // namespace

class TestClearanceConvergence : public QObject {
  Q_OBJECT
 private slots:
  void harmonicBandFilterKeepsLowAndRemovesHighHarmonics() {
    // (Only the filter; the physics test is below.)
    // The filter itself on a synthetic signal: 1 + cos(3 theta) + sin(20 theta) + cos(21 theta) + sin(200 theta).
    const int n = 2000;
    std::vector<double> x(n), keep(n);
    for (int i = 0; i < n; ++i) {
      const double th = 2.0 * std::numbers::pi * i / n;
      keep[i] = 1.0 + std::cos(3 * th) + std::sin(20 * th);
      x[i] = keep[i] + std::cos(21 * th) + std::sin(200 * th);
    }
    const auto b = crankHarmonicBand(x);
    for (int i = 0; i < n; ++i) QVERIFY(std::abs(b[i] - keep[i]) < 1e-9);
  }

  void accelerationConvergesToIdealCurveAsClearanceShrinks() {
    const BandDeviation d2 = bandDeviationAtClearance(2.5e-4);  // Scheme 2 itself
    const BandDeviation d4 = bandDeviationAtClearance(1e-4);
    const BandDeviation d5 = bandDeviationAtClearance(1e-5);
    const BandDeviation d6 = bandDeviationAtClearance(1e-6);
    QVERIFY2(d4.relative < d2.relative, qPrintable(QString("%1 vs %2").arg(d4.relative).arg(d2.relative)));
    QVERIFY2(d5.relative < d4.relative, qPrintable(QString("%1 vs %2").arg(d5.relative).arg(d4.relative)));
    QVERIFY2(d6.relative < d5.relative, qPrintable(QString("%1 vs %2").arg(d6.relative).arg(d5.relative)));
    QVERIFY2(d6.relative <= 2e-3, qPrintable(QString::number(d6.relative)));  // about 0.1 % expected
  }
};

QTEST_APPLESS_MAIN(TestClearanceConvergence)
#include "test_clearance_convergence.moc"
