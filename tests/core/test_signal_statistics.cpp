// The Table-7 statistics on small signals computed by hand.
#include <QtTest>

#include <cmath>

#include "core/signal/accel_statistics.h"

using namespace jw::signal;

class TestSignalStatistics : public QObject {
  Q_OBJECT
 private slots:
  void statisticsOfFourSamples() {
    const std::vector<double> a{1, -3, 2, 0}, ideal{0, -2, 2, 1};
    const auto s = computeCurveStatistics(a, &ideal);
    QCOMPARE(s.max_mps2, 2.0);
    QCOMPARE(s.min_mps2, -3.0);
    QCOMPARE(s.mean_abs_mps2, 1.5);             // (1 + 3 + 2 + 0) / 4
    QCOMPARE(s.rms_mps2, std::sqrt(3.5));       // sqrt((1 + 9 + 4 + 0) / 4)
    QCOMPARE(s.msd_from_ideal_m2ps4, 0.75);     // (1 + 1 + 0 + 1) / 4
  }
  void withoutIdealCurveMsdIsNaN() {
    const auto s = computeCurveStatistics({2, 2}, nullptr);
    QVERIFY(std::isnan(s.msd_from_ideal_m2ps4));
    QCOMPARE(s.rms_mps2, 2.0);
  }
  void percentChangeBetweenSchemes() {
    QCOMPARE(percentChange(4.0, 3.0), -25.0);
    QCOMPARE(percentChange(-2.0, -3.0), -50.0);  // relative to |from|
    QVERIFY(std::isnan(percentChange(0.0, 1.0)));
    // Reference simulator: RMS deviation 0.409 -> 0.259 m/s^2, so the mean
    // square deviation 0.167281 -> 0.067081: -0.1002 / 0.167281 = -59.899 %.
    CurveStatistics s2, s3;
    s2.msd_from_ideal_m2ps4 = 0.409 * 0.409;
    s3.msd_from_ideal_m2ps4 = 0.259 * 0.259;
    QVERIFY(std::abs(percentChange(s2, s3).msd_from_ideal_m2ps4 - (-59.8992)) < 1e-3);
  }
  void tableHasOneLinePerRowAndChange() {
    CurveStatistics a{1, -1, 1, 1, 0.5}, b{2, -2, 2, 2, 0.25};
    const auto text = formatStatisticsTable({{"2", "experiment 1", a}, {"3", "experiment 2", b}}, {{0, 1}});
    QCOMPARE(text.substr(0, 6), std::string("scheme"));
    QVERIFY(text.find("2->3") != std::string::npos);
    QVERIFY(text.find("100.00%") != std::string::npos);
    QVERIFY(text.find("-50.00%") != std::string::npos);
    QCOMPARE(std::count(text.begin(), text.end(), '\n'), 4L);
  }
  void changeRowsGoFromScheme2To3WhateverTheOrder() {
    // Rows as a selection may order them: Scheme 3 before Scheme 2, and a measured Scheme 2.
    CurveStatistics s2{5, -5, 2, 2.5, 0.409 * 0.409}, s3{4, -4, 1.8, 2.2, 0.259 * 0.259}, m2{5.2, -5, 2, 2.6, 0.2};
    const std::vector<StatisticsRow> rows = {
        {"3", "simulation 9", s3}, {"2", "simulation 8", s2}, {"2", "experiment 1", m2}};
    const auto changes = tableChanges(rows, true);
    QCOMPARE(changes.size(), std::size_t(2));
    QVERIFY(changes[0].kind == StatisticsChange::Kind::Coating);
    QCOMPARE(changes[0].from, std::size_t(1));
    QCOMPARE(changes[0].to, std::size_t(0));
    QCOMPARE(changes[0].label, std::string("coating: 2 -> 3"));
    QVERIFY(std::abs(changes[0].percent.msd_from_ideal_m2ps4 - (-59.8992)) < 1e-3);
    QCOMPARE(changes[0].paper_msd_percent, kPaperCoatingMsdChange_percent);
    QCOMPARE(describeChange(changes[0]), std::string("coating (Scheme 2 -> 3): MSD -59.90 % (paper: -57.89 %)"));
    QVERIFY(changes[1].kind == StatisticsChange::Kind::MeasuredToSimulated);
    QCOMPARE(changes[1].from, std::size_t(2));
    QCOMPARE(changes[1].to, std::size_t(1));
    QVERIFY(std::isnan(changes[1].paper_msd_percent));
    // Another rig: no paper figure. The table names the change in words.
    QVERIFY(std::isnan(tableChanges(rows, false)[0].paper_msd_percent));
    const auto text = formatStatisticsTable(rows, changes);
    QVERIFY(text.find("coating: 2 -> 3") != std::string::npos);
    QVERIFY(text.find("(paper: MSD -57.89%)") != std::string::npos);
    QVERIFY(text.find("3 -> 2") == std::string::npos);
    QCOMPARE(std::count(text.begin(), text.end(), '\n'), 6L);
  }
};

QTEST_APPLESS_MAIN(TestSignalStatistics)
#include "test_signal_statistics.moc"
