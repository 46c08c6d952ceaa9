// Scheme 2 (0.25 mm clearance, Hertz + Flores, Ambrosio friction) at 60 r/min:
// one steady cycle after 3 settling cycles against the independent reference
// cycle tests/data/rssp-scheme2-steady-cycle/reference.csv, resampled on crank
// angle. Criteria (tests/data/README.md): match to 1e-3 m/s^2 RMS (acceleration)
// and 1e-2 N RMS (contact force); at 60 r/min the ball never leaves the wall
// (force >= ~1.9 N).
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "core/sim/driven_run.h"
#include "core/study/study.h"
#include "reference_csv.h"

using namespace jw;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
const std::string kRef = std::string(JW_TEST_DATA_DIR) + "/rssp-scheme2-steady-cycle/reference.csv";

struct Reference {
  std::vector<double> angle_deg, a_mps2, x_m, ideal_a_mps2, force_N;
};

Reference readReference() {
  auto c = jwtest::readReferenceCsv(kRef);
  return {c.at("crank_angle_deg"), c.at("slider_a_mps2"), c.at("slider_x_m"), c.at("ideal_a_mps2"),
          c.at("contact_force_N")};
}

// Linear interpolation of y(angle) at angle q, periodic over 360 degrees.
class PeriodicCurve {
 public:
  PeriodicCurve(const std::vector<double>& angle_deg, const std::vector<double>& y) {
    std::vector<size_t> idx(angle_deg.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return angle_deg[a] < angle_deg[b]; });
    for (size_t i : idx) {
      a_.push_back(angle_deg[i]);
      y_.push_back(y[i]);
    }
  }
  double operator()(double q) const {
    q = std::fmod(std::fmod(q, 360.0) + 360.0, 360.0);
    const size_t n = a_.size();
    size_t hi = std::upper_bound(a_.begin(), a_.end(), q) - a_.begin();
    const double aLo = hi == 0 ? a_[n - 1] - 360.0 : a_[hi - 1];
    const double yLo = hi == 0 ? y_[n - 1] : y_[hi - 1];
    const double aHi = hi == n ? a_[0] + 360.0 : a_[hi];
    const double yHi = hi == n ? y_[0] : y_[hi];
    return yLo + (yHi - yLo) * (q - aLo) / (aHi - aLo);
  }

 private:
  std::vector<double> a_, y_;
};

double rmsDifference(const PeriodicCurve& sim, const std::vector<double>& angle, const std::vector<double>& ref) {
  double s = 0.0;
  for (size_t i = 0; i < angle.size(); ++i) s += std::pow(sim(angle[i]) - ref[i], 2);
  return std::sqrt(s / angle.size());
}

}  // namespace

class TestScheme2ReferenceCycle : public QObject {
  Q_OBJECT
  sim::RunResult run_;
  Reference ref_;

 private slots:
  void initTestCase() {
    ref_ = readReference();
    QCOMPARE(ref_.angle_deg.size(), size_t(5000));  // 0.072 degree steps over one cycle
    const study::Study st = study::loadStudyFile(kStudy, 2);
    sim::RunOptions opt;
    opt.settling_cycles = 3;
    opt.cycles = 1;
    opt.sample_rate_hz = 5000.0;
    run_ = sim::runStudy(st, opt);
    QVERIFY(!run_.cancelled);
    QCOMPARE(run_.time_s.size(), size_t(5000));
    qInfo("%s", run_.log.c_str());
  }

  void referenceFileMatchesItsReadme() {
    // tests/data/README.md: max 5.46, min -2.216, RMS 1.561 m/s^2; force between about 1.9 and 18.6 N.
    const auto [mn, mx] = std::minmax_element(ref_.a_mps2.begin(), ref_.a_mps2.end());
    QVERIFY(std::abs(*mx - 5.46) < 0.01 && std::abs(*mn + 2.216) < 0.001);
    const double fmin = *std::min_element(ref_.force_N.begin(), ref_.force_N.end());
    QVERIFY(std::abs(fmin - 1.9) < 0.1);
  }

  void accelerationMatchesReferenceWithin1mmps2Rms() {
    const double d = rmsDifference(PeriodicCurve(run_.crank_angle_deg, run_.slider_a_mps2), ref_.angle_deg, ref_.a_mps2);
    qInfo("RMS acceleration difference: %.3g m/s^2", d);
    QVERIFY2(d <= 1e-3, qPrintable(QString::number(d)));
  }

  void contactForceMatchesReferenceWithin10mNRms() {
    const double d = rmsDifference(PeriodicCurve(run_.crank_angle_deg, run_.contact_force_N), ref_.angle_deg, ref_.force_N);
    qInfo("RMS contact force difference: %.3g N", d);
    QVERIFY2(d <= 1e-2, qPrintable(QString::number(d)));
  }

  void sliderPositionMatchesReference() {
    // Not among the reference's criteria (tests/data/README.md); the position is smooth, so 1e-3 m/s^2 RMS in
    // acceleration bounds it far below a micrometre.
    const double d = rmsDifference(PeriodicCurve(run_.crank_angle_deg, run_.slider_x_m), ref_.angle_deg, ref_.x_m);
    QVERIFY2(d <= 1e-7, qPrintable(QString::number(d)));
  }

  void ballStaysOnTheWallAt60Rpm() {
    const double fmin = *std::min_element(run_.contact_force_N.begin(), run_.contact_force_N.end());
    const double fref = *std::min_element(ref_.force_N.begin(), ref_.force_N.end());
    qInfo("min contact force %.4g N (reference %.4g N)", fmin, fref);
    QVERIFY(fmin > 0.0);
    QVERIFY2(std::abs(fmin - fref) < 0.02, qPrintable(QString::number(fmin)));
    for (int s : run_.contact_state) QCOMPARE(s, 2);
    // No contact event in the recorded cycle (t >= 3 s).
    for (const auto& ev : run_.events) QVERIFY2(ev.time_s < 3.0, qPrintable(QString::number(ev.time_s)));
  }
};

QTEST_APPLESS_MAIN(TestScheme2ReferenceCycle)
#include "test_scheme2_reference_cycle.moc"
