// The Scheme 2 steady cycle is converged at the study's default tolerance
// (rtol 1e-6): a run 100 times tighter (1e-8) gives the same slider
// acceleration to 1 % of its RMS, sample by sample on the same crank angles
// (the README of the reference cycle: converged integrations agree to 1e-5 m/s^2 RMS).
#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/sim/driven_run.h"
#include "core/study/study.h"

using namespace jw;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

sim::RunResult runAtTolerance(double rtol) {
  std::ifstream in(kStudy);
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc = study::parseStudyJson(ss.str(), kStudy);
  doc["solver"]["relative_tolerance"] = rtol;
  const study::Study st = study::buildStudy(doc, 2);
  QTest::qVerify(st.run.integrator.relative_tolerance == rtol, "rtol", "", __FILE__, __LINE__);
  sim::RunOptions opt;
  opt.settling_cycles = 3;
  opt.cycles = 1;
  opt.sample_rate_hz = 5000.0;
  sim::RunResult r = sim::runStudy(st, opt);
  qInfo("rtol %.0e: %ld steps, wall %.2f s", rtol, r.stats.steps, r.wall_time_s);
  return r;
}

double rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / x.size());
}

}  // namespace

class TestToleranceConvergence : public QObject {
  Q_OBJECT
 private slots:
  void accelerationAtDefaultToleranceMatches100xTighter() {
    const sim::RunResult a = runAtTolerance(1e-6), b = runAtTolerance(1e-8);
    QCOMPARE(a.time_s.size(), b.time_s.size());
    QVERIFY(b.stats.steps > a.stats.steps);  // the tighter run really is tighter
    std::vector<double> d(a.time_s.size());
    for (size_t i = 0; i < d.size(); ++i) {
      QCOMPARE(a.time_s[i], b.time_s[i]);
      d[i] = a.slider_a_mps2[i] - b.slider_a_mps2[i];
    }
    const double ra = rms(a.slider_a_mps2), rb = rms(b.slider_a_mps2), rd = rms(d);
    qInfo("acceleration RMS %.6f vs %.6f m/s^2; RMS of the difference %.3g m/s^2 (%.3g %%)", ra, rb, rd, 100.0 * rd / rb);
    QVERIFY2(std::abs(ra - rb) <= 0.01 * rb, qPrintable(QString("%1 vs %2").arg(ra).arg(rb)));
    QVERIFY2(rd <= 0.01 * rb, qPrintable(QString::number(rd)));
    // The README's RMS of the cycle: 1.561 m/s^2.
    QVERIFY(std::abs(rb - 1.561) < 0.005);
  }
};

QTEST_APPLESS_MAIN(TestToleranceConvergence)
#include "test_tolerance_convergence.moc"
