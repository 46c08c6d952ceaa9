// Crank-angle resampling and phase-locked averaging, on signals whose
// resampled values and spreads are known by hand.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/signal/crank_resampling.h"
#include "core/signal/crank_trimming.h"
#include "core/signal/phase_averaging.h"

using namespace jw::signal;

class TestSignalAveraging : public QObject {
  Q_OBJECT
 private slots:
  void resamplesCompleteRevolutionsOnly() {
    // theta = 2 pi t from t = 0.3 to 3.3 s: revolutions 1 and 2 are complete.
    // A value linear in theta interpolates exactly: v = theta.
    std::vector<double> th, v;
    for (int i = 30; i <= 330; ++i) {
      th.push_back(2 * std::numbers::pi * i / 100.0);
      v.push_back(th.back());
    }
    const auto set = resampleOnCrankAngle(th, v, 8);
    QCOMPARE(set.cycles.size(), std::size_t(2));
    QCOMPARE(set.revolution, (std::vector<long>{1, 2}));
    for (int c = 0; c < 2; ++c)
      for (int k = 0; k < 8; ++k)
        QVERIFY(std::abs(set.cycles[c][k] - 2 * std::numbers::pi * ((c + 1) + k / 8.0)) < 1e-9);
  }
  void wrappedAngleGivesTheSameCycles() {
    std::vector<double> th, wrapped, v;
    for (int i = 0; i <= 250; ++i) {
      th.push_back(2 * std::numbers::pi * i / 100.0);
      wrapped.push_back(std::fmod(th.back(), 2 * std::numbers::pi));
      v.push_back(std::sin(th.back()) + i);
    }
    const auto a = resampleOnCrankAngle(th, v, 10);
    const auto b = resampleOnCrankAngle(unwrapAngle(wrapped), v, 10);
    QCOMPARE(a.cycles.size(), std::size_t(2));
    for (std::size_t c = 0; c < 2; ++c)
      for (int k = 0; k < 10; ++k) QVERIFY(std::abs(a.cycles[c][k] - b.cycles[c][k]) < 1e-9);
  }
  void averagesCyclesWithSampleStandardDeviation() {
    CycleSet s;
    s.angle_rad = {0, 1, 2};
    s.cycles = {{1, 2, 3}, {3, 4, 5}, {5, 6, 7}};
    const auto avg = averageCycles(s);
    QCOMPARE(avg.curves, std::size_t(3));
    QCOMPARE(avg.mean, (std::vector<double>{3, 4, 5}));
    // deviations -2, 0, 2: variance 8 / (3 - 1) = 4
    QCOMPARE(avg.stddev, (std::vector<double>{2, 2, 2}));
  }
  void averagesTrialsWithSpreadBetweenTrials() {
    PhaseAverage t1{{0, 1}, {1, 1}, {0.5, 0.5}, 4}, t2{{0, 1}, {3, 5}, {0.1, 0.1}, 9};
    const auto avg = averageTrials({t1, t2});
    QCOMPARE(avg.mean, (std::vector<double>{2, 3}));
    QVERIFY(std::abs(avg.stddev[0] - std::sqrt(2.0)) < 1e-12);  // (1 + 1) / 1
    QVERIFY(std::abs(avg.stddev[1] - std::sqrt(8.0)) < 1e-12);  // (4 + 4) / 1
    QCOMPARE(avg.curves, std::size_t(2));
  }
  void singleCycleHasZeroSpread() {
    CycleSet s;
    s.angle_rad = {0, 1};
    s.cycles = {{4, 5}};
    QCOMPARE(averageCycles(s).stddev, (std::vector<double>{0, 0}));
  }
  void findsThePhaseShift() {
    QCOMPARE(bestPhaseShift({0, 0, 0, 1}, {0, 0, 1, 0}), 1);
    QCOMPARE(bestPhaseShift({1, 0, 0, 0}, {0, 0, 1, 0}), 2);
  }
};

QTEST_APPLESS_MAIN(TestSignalAveraging)
#include "test_signal_averaging.moc"
