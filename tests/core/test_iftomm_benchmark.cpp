// The IFToMM spatial rigid slider-crank benchmark (tests/data/iftomm-spatial-slider-crank/,
// provenance in tests/data/README.md):
// free motion under gravity for 5 s; slider x against the project's high-precision
// reference (match to 1e-7 m) and the published solution by M. Gonzalez (1.5e-4 m).
#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/sim/driven_run.h"
#include "core/study/study.h"
#include "reference_csv.h"

using namespace jw;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/iftomm-spatial-slider-crank.json";
const std::string kBench = std::string(JW_TEST_DATA_DIR) + "/iftomm-spatial-slider-crank/";

struct Series {
  std::vector<double> t, x;
};

Series readReference(const std::string& path) {
  auto c = jwtest::readReferenceCsv(path);
  return {c.at("time_s"), c.at("slider_x_m")};
}

}  // namespace

class TestIftommBenchmark : public QObject {
  Q_OBJECT
  sim::RunResult run_;

  // max |x - x_ref| over the reference times (matched to the output samples).
  double maxDeviation(const Series& ref) const {
    double worst = 0.0;
    size_t j = 0, matched = 0;
    for (size_t i = 0; i < ref.t.size(); ++i) {
      while (j < run_.time_s.size() && run_.time_s[j] < ref.t[i] - 1e-9) ++j;
      if (j == run_.time_s.size() || std::abs(run_.time_s[j] - ref.t[i]) > 1e-9) continue;
      worst = std::max(worst, std::abs(run_.slider_x_m[j] - ref.x[i]));
      ++matched;
    }
    return matched == ref.t.size() ? worst : INFINITY;  // every reference time must have a sample
  }

 private slots:
  void initTestCase() {
    const study::Study st = study::loadStudyFile(kStudy, std::nullopt);
    QVERIFY(!st.model.driver.has_value());
    run_ = sim::runStudy(st);
    QVERIFY(!run_.cancelled);
    QVERIFY(std::abs(run_.time_s.back() - 5.0) < 1e-9);
    qInfo("%s", run_.log.c_str());
  }

  void referenceFilesAreComplete() {
    const Series hp = readReference(kBench + "reference-high-precision.csv");
    const Series gz = readReference(kBench + "reference-gonzalez.csv");
    QCOMPARE(hp.t.size(), size_t(501));  // 0 .. 5 s every 0.01 s
    QCOMPARE(gz.t.size(), size_t(501));
    QCOMPARE(hp.x.front(), 0.2);  // xD = sqrt(0.09 - 0.01 - 0.04)
  }

  void sliderMatchesHighPrecisionReferenceWithin1e7m() {
    const double d = maxDeviation(readReference(kBench + "reference-high-precision.csv"));
    qInfo("max |x - x_ref| vs high-precision reference: %.3g m", d);
    QVERIFY2(d <= 1e-7, qPrintable(QString::number(d)));
  }

  void sliderMatchesGonzalezReferenceWithin150um() {
    const double d = maxDeviation(readReference(kBench + "reference-gonzalez.csv"));
    qInfo("max |x - x_ref| vs Gonzalez: %.3g m", d);
    QVERIFY2(d <= 1.5e-4, qPrintable(QString::number(d)));
  }

  void energyIsConservedInTheFreeRun() {
    // No driver, no friction, no contact: T + V is constant; the balance residual
    // is the whole energy error. Initial T by hand from the benchmark's initial
    // velocities (tests/data/README.md):
    // crank 1/2 1e-4 6^2 + 1/2 0.12 0.24^2 = 0.0018 + 0.003456 = 0.005256 J;
    // slider 1/2 * 2 * 0.24^2 = 0.0576 J; rod translation 1/2 * 0.5 * (0.12^2 + 0.24^2) = 0.018 J;
    // rod rotation: w = (1.92, -0.96, 0.48), axis (0.2, -0.1, -0.2)/0.3, w.x = 1.28 rad/s,
    // |w|^2 = 4.8384, transverse part 4.8384 - 1.6384 = 3.2: 1/2 (4e-4 * 1.6384 + 4e-3 * 3.2)
    // = 0.00672768 J. Total 0.08758368 J.
    const auto& E = run_.energy;
    QVERIFY2(std::abs(E.kinetic_start_J - 0.08758368) < 1e-9, qPrintable(QString::number(E.kinetic_start_J, 'g', 12)));
    QCOMPARE(E.work_driver_J, 0.0);
    QCOMPARE(E.work_friction_J, 0.0);
    const double rel = std::abs(E.relativeResidual());
    qInfo("energy residual %.3g J, relative %.3g", E.residual_J, rel);
    QVERIFY2(rel < 1e-8, qPrintable(QString::number(rel)));
    // Independently of the residual bookkeeping: (T + V) at the end equals the start.
    const double drift = (E.kinetic_end_J + E.potential_end_J) - (E.kinetic_start_J + E.potential_start_J);
    QVERIFY2(std::abs(drift) < 1e-8 * E.scale_J, qPrintable(QString::number(drift)));
  }
};

QTEST_APPLESS_MAIN(TestIftommBenchmark)
#include "test_iftomm_benchmark.moc"
