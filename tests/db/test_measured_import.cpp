// Import into a project: trials of one rig and scheme form one experiment,
// a bad file among good ones stores nothing, and the Table-7 statistics of an
// imported experiment match values known by construction.
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/io/read_options.h"
#include "db/experiment_statistics.h"
#include "db/measured_import.h"
#include "db/project_items.h"

using namespace jw::db;

namespace {
int count(Project& p, const char* table) {
  QSqlQuery q(p.db());
  q.exec(QString("SELECT count(*) FROM %1").arg(table));
  q.next();
  return q.value(0).toInt();
}
// 5 revolutions at 60 rpm, one sample per degree (360 Hz), angle column
// wrapping at 360 deg; accel = ideal-joint curve + offset.
QString writeSteadyCsv(const QTemporaryDir& dir, const char* name, const char* scheme, double offset_mps2) {
  const QString path = dir.filePath(name);
  std::ofstream f(path.toStdString());
  f << "# rig: RSSP-1\n# scheme: " << scheme << "\n# sample_rate_hz: 360\n";
  f << "time_s,crank_angle_deg,accel_x[m/s^2]\n";
  f.precision(17);
  for (int i = 0; i <= 5 * 360; ++i) {
    const double theta = 2 * std::numbers::pi * i / 360.0;
    const double ideal = idealJointAcceleration(jw::rssp::RsspGeometry{}, {theta}, 2 * std::numbers::pi)[0];  // the reference rig
    f << i / 360.0 << "," << (i % 360) << "," << ideal + offset_mps2 << "\n";
  }
  return path;
}
}  // namespace

class TestMeasuredImport : public QObject {
  Q_OBJECT
 private slots:
  void trialsOfOneSchemeFormOneExperiment() {
    QTemporaryDir dir;
    const QString a = dir.filePath("t1.csv"), b = dir.filePath("t2.csv"), w = dir.filePath("wear.csv");
    std::ofstream(a.toStdString()) << "# rig: RSSP-1\n# scheme: 2\n# trial: 1\n# operator: lin\n"
                                      "time_s,crank_angle_deg,accel_x[g]\n0,0,1\n0.5,180,2\n";
    std::ofstream(b.toStdString()) << "# rig: RSSP-1\n# scheme: 2\n# trial: 2\ntime_s,crank_angle_deg,accel_x[g]\n0,0,3\n0.5,180,4\n";
    std::ofstream(w.toStdString()) << "# scheme: 2\nregion_deg_from,region_deg_to,max_depth[mm]\n0,90,0.0073\n90,180,0.0068\n";
    auto p = Project::open(dir.filePath("p.jwdb"));
    const auto rep = importMeasuredFiles(*p, {a, b, w});
    QCOMPARE(rep.experiment_ids.size(), std::size_t(1));
    QCOMPARE(rep.trials, 2);
    QCOMPARE(rep.wear_measurements, 1);
    const qint64 e = rep.experiment_ids[0];
    const auto info = loadExperiment(*p, e);
    QCOMPARE(info.rig, QString("RSSP-1"));
    QCOMPARE(info.scheme, QString("2"));
    QCOMPARE(info.operator_name, QString("lin"));
    const auto trials = listTrials(*p, e);
    QCOMPARE(trials.size(), std::size_t(2));
    QCOMPARE(trials[1].number, 2);
    QCOMPARE(trials[0].angle_source, QString("crank_angle column"));
    const auto ch = loadTrialChannels(*p, trials[1].id);
    QCOMPARE(ch.size(), std::size_t(3));
    QCOMPARE(ch[2].name, std::string("accel_x_mps2"));
    QCOMPARE(ch[2].values, (std::vector<double>{3 * 9.80665, 4 * 9.80665}));
    QCOMPARE(ch[1].values[1], std::numbers::pi);
    const auto wear = listWearMeasurements(*p, e);
    QCOMPARE(wear.size(), std::size_t(1));
    QCOMPARE(wear[0].max_depth_m, 0.0073e-3);
    QCOMPARE(listItems(*p, ItemKind::Experiment).at(0).detail, QString("scheme 2, rig RSSP-1, 2 trials"));
  }
  void badFileAmongGoodOnesStoresNothing() {
    QTemporaryDir dir;
    const QString good = dir.filePath("good.csv"), bad = dir.filePath("bad.csv");
    std::ofstream(good.toStdString()) << "time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n1,1,1\n";
    std::ofstream(bad.toStdString()) << "time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n1,1\n";
    auto p = Project::open(dir.filePath("p.jwdb"));
    try {
      importMeasuredFiles(*p, {good, bad});
      QFAIL("no error");
    } catch (const jw::io::ParseError& e) {
      QCOMPARE(QString::fromStdString(e.file), bad);
      QCOMPARE(e.line, std::size_t(3));
      QCOMPARE(e.column, std::size_t(4));
    }
    QCOMPARE(count(*p, "experiments"), 0);
    QCOMPARE(count(*p, "trials"), 0);
    QCOMPARE(count(*p, "trial_channels"), 0);
  }
  void cancelAfterTheLastFileIsParsedStoresNothing() {
    QTemporaryDir dir;
    const QStringList files{writeSteadyCsv(dir, "a.csv", "2", 0.0), writeSteadyCsv(dir, "b.csv", "3", 0.0)};
    // How often an import of these files reports progress, in a project of its own.
    int calls = 0;
    {
      auto dry = Project::open(dir.filePath("dry.jwdb"));
      ImportOptions o;
      o.read.progress = [&](double) {
        ++calls;
        return true;
      };
      importMeasuredFiles(*dry, files, o);
    }
    QVERIFY(calls > 0);

    auto p = Project::open(dir.filePath("p.jwdb"));
    importMeasuredFiles(*p, {writeSteadyCsv(dir, "before.csv", "1", 0.0)});  // something to keep
    const char* tables[] = {"experiments", "trials", "trial_channels", "wear_measurements"};
    std::vector<int> before;
    for (const char* t : tables) before.push_back(count(*p, t));
    QVERIFY(before[0] == 1 && before[2] > 0);

    // The cancel turns true at the last progress report, after every file is parsed.
    bool cancel = false;
    int seen = 0;
    ImportOptions o;
    o.read.progress = [&](double) {
      if (++seen == calls) cancel = true;
      return true;
    };
    o.cancelled = [&] { return cancel; };
    QVERIFY_THROWS_EXCEPTION(jw::io::Cancelled, importMeasuredFiles(*p, files, o));
    QCOMPARE(seen, calls);
    for (std::size_t i = 0; i < std::size(tables); ++i) QCOMPARE(count(*p, tables[i]), before[i]);
  }
  void statisticsOfAnExperimentKnownByConstruction() {
    QTemporaryDir dir;
    auto p = Project::open(dir.filePath("p.jwdb"));
    const qint64 e2 = importMeasuredFiles(*p, {writeSteadyCsv(dir, "s2.csv", "2", 0.5)}).experiment_ids.at(0);
    const qint64 e3 = importMeasuredFiles(*p, {writeSteadyCsv(dir, "s3.csv", "3", 1.0)}).experiment_ids.at(0);
    // The project has no study: no geometry of its own, so no MSD, and a note says why.
    const auto bare = experimentCurve(*p, e2);
    QVERIFY(std::isnan(bare.stats.msd_from_ideal_m2ps4));
    QVERIFY(bare.ideal_mps2.empty());
    QVERIFY2(bare.notes.back().contains("no study"), qPrintable(bare.notes.back()));
    // The geometry of the rig the files were written for, given explicitly.
    const jw::rssp::RsspGeometry rig;
    const auto c2 = experimentCurve(*p, e2, rig), c3 = experimentCurve(*p, e3, rig);
    QCOMPARE(c2.scheme, QString("2"));
    QCOMPARE(c2.average.curves, std::size_t(1));  // one trial
    QVERIFY(std::abs(c2.steady_speed_radps - 2 * std::numbers::pi) < 1e-9);
    // accel - ideal = 0.5 everywhere: mean square deviation 0.25 m^2/s^4.
    QVERIFY(std::abs(c2.stats.msd_from_ideal_m2ps4 - 0.25) < 1e-9);
    QVERIFY(std::abs(c3.stats.msd_from_ideal_m2ps4 - 1.0) < 1e-9);
    // Offsets shift max by exactly the offset difference.
    QVERIFY(std::abs((c3.stats.max_mps2 - c2.stats.max_mps2) - 0.5) < 1e-9);
    // Five revolutions 0..5: cycles 0..4 complete; the spread over cycles is 0.
    QVERIFY(c2.notes.at(0).contains("5 complete cycles"));
    // 0.25 -> 1.0 is +300 %.
    QVERIFY(std::abs(jw::signal::percentChange(c2.stats, c3.stats).msd_from_ideal_m2ps4 - 300.0) < 1e-6);
  }
};

QTEST_MAIN(TestMeasuredImport)
#include "test_measured_import.moc"
