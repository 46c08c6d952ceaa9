// The sweep store: a sweep is found again by its definition (resume), runs
// left running are handed back, an unlinked simulation from an interrupted
// write is deleted, a duplicate outcome is dropped, failed runs keep their
// error, and the results table has one row per run with parameters and outputs.
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include "core/sweep/sweep_plan.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/simulation_store.h"
#include "db/sweep_store.h"

using namespace jw;
using json = nlohmann::json;

namespace {
sweep::SweepDefinition definition(double extraSpeed = 120) {
  json s{{"format", "jointwear-sweep"}, {"name", "store test"},
         {"study", JW_SOURCE_DIR "/resources/studies/rssp-reference.json"}, {"scheme", 2},
         {"parameters", json::array({{{"name", "c"}, {"pointer", "/joints/C/radial_clearance_m"}, {"values", {1e-4, 2e-4}}},
                                     {{"name", "rpm"}, {"pointer", "/driver/speed_rpm"}, {"values", {60, extraSpeed}}}})}};
  return sweep::parseSweep(s.dump(), ".");
}

int count(db::Project& p, const QString& sql) {
  QSqlQuery q(p.db());
  if (!q.exec(sql) || !q.next()) return -1;
  return q.value(0).toInt();
}

sweep::SweepOutcome okOutcome(int idx, double rms) {
  sweep::SweepOutcome o;
  o.run_index = idx;
  o.ok = true;
  o.outputs = {{"accel_rms_mps2", rms}, {"wall_time_s", 0.5}};
  o.result.channels.push_back({"accel_x_mps2", "m/s^2", 1000.0, 0.0, {1.0, 2.0, 3.0}});
  o.result.wall_time_s = 0.5;
  return o;
}
}  // namespace

class TestSweepStore : public QObject {
  Q_OBJECT
 private slots:
  void storesResumesAndTabulates();
};

void TestSweepStore::storesResumesAndTabulates() {
  QTemporaryDir dir;
  const QString path = dir.filePath("s.jwdb");
  auto p = db::Project::open(path);
  const auto def = definition();
  const auto runs = sweep::expandDesign(def);
  QCOMPARE(int(runs.size()), 4);
  const auto a = db::openSweep(*p, def, runs);
  QVERIFY(a.created);
  QVERIFY(a.study_id > 0);
  QCOMPARE(db::runsToDo(*p, a.sweep_id), (std::vector<int>{0, 1, 2, 3}));

  // The same definition is the same sweep; another definition a new one, sharing the stored study.
  const auto b = db::openSweep(*p, def, runs);
  QVERIFY(!b.created);
  QCOMPARE(b.sweep_id, a.sweep_id);
  const auto def2 = definition(90);
  const auto c = db::openSweep(*p, def2, sweep::expandDesign(def2));
  QVERIFY(c.created);
  QVERIFY(c.sweep_id != a.sweep_id);
  QCOMPARE(c.study_id, a.study_id);
  QCOMPARE(count(*p, "SELECT count(*) FROM studies"), 1);

  auto task = [&](int idx) {
    sweep::SweepTask t;
    t.run_index = idx;
    t.study = sweep::runStudyJson(def, runs[idx]);
    return t;
  };
  // Run 0 done, run 1 failed, run 2 handed out and interrupted, run 3 untouched.
  db::markRunIssued(*p, a.sweep_id, 0, "thread 0");
  const qint64 sim0 = db::saveSweepOutcome(*p, a.sweep_id, task(0), okOutcome(0, 3.5), "r0");
  QVERIFY(sim0 > 0);
  QCOMPARE(db::saveSweepOutcome(*p, a.sweep_id, task(0), okOutcome(0, 9.9), "dup"), qint64(0));  // dropped
  sweep::SweepOutcome bad;
  bad.run_index = 1;
  bad.error = "joints.C.radial_clearance_m: must be positive";
  db::markRunIssued(*p, a.sweep_id, 1, "rank 1");
  QVERIFY(db::saveSweepOutcome(*p, a.sweep_id, task(1), bad, "r1") > 0);
  db::markRunIssued(*p, a.sweep_id, 2, "rank 1");
  // An interrupted write: the simulation exists but was never linked.
  db::SimulationRequest orphan;
  orphan.name = "orphan";
  orphan.study_json = "{}";
  orphan.solver_settings_json = json{{"sweep_id", a.sweep_id}, {"run_index", 2}, {"attempt", 1}}.dump();
  const qint64 orphanId = db::queueSimulation(*p, orphan);
  const auto cnt = db::sweepCounts(*p, a.sweep_id);
  QCOMPARE(cnt.done, 1);
  QCOMPARE(cnt.failed, 1);
  QCOMPARE(cnt.running, 1);
  QCOMPARE(cnt.pending, 1);

  p.reset();
  p = db::Project::open(path);  // a new session resumes
  QCOMPARE(db::recoverInterruptedRuns(*p, a.sweep_id), 1);
  QCOMPARE(count(*p, QString("SELECT count(*) FROM simulations WHERE id = %1").arg(orphanId)), 0);
  QCOMPARE(db::runsToDo(*p, a.sweep_id), (std::vector<int>{2, 3}));
  QCOMPARE(db::runsToDo(*p, a.sweep_id, true), (std::vector<int>{1, 2, 3}));
  QCOMPARE(count(*p, "SELECT count(*) FROM simulations"), 2);  // run 0 (done), run 1 (failed)

  // The finished run opens like any simulation.
  const auto info = db::loadSimulation(*p, sim0);
  QCOMPARE(info.status, QString("done"));
  QVERIFY(json::parse(info.study_json.toStdString())["joints"]["C"]["radial_clearance_m"].get<double>() == 1e-4);
  QCOMPARE(db::loadSimulationChannels(*p, sim0).at(0).values, (std::vector<double>{1, 2, 3}));

  const auto t = db::loadSweepTable(*p, a.sweep_id);
  QCOMPARE(t.parameter_names, (std::vector<std::string>{"c", "rpm"}));
  QCOMPARE(t.output_names, (std::vector<std::string>{"accel_rms_mps2", "wall_time_s"}));  // outputNames() order
  QCOMPARE(int(t.rows.size()), 4);
  QCOMPARE(t.rows[0].status, std::string("done"));
  QCOMPARE(t.rows[0].simulation_id, sim0);
  QCOMPARE(t.rows[0].outputs[0], 3.5);  // the first result, not the dropped duplicate
  QCOMPARE(t.rows[1].status, std::string("failed"));
  QCOMPARE(t.rows[1].error, bad.error);
  QVERIFY(std::isnan(t.rows[1].outputs[0]));
  QCOMPARE(t.rows[3].parameters[0].get<double>(), 2e-4);
  QCOMPARE(t.rows[3].parameters[1].get<int>(), 120);
  QCOMPARE(t.rows[2].attempts, 1);
  QVERIFY(t.parameterIsNumeric(1));
  const auto list = db::listSweeps(*p);
  QCOMPARE(int(list.size()), 2);
  QCOMPARE(list[0].counts.total, 4);
}

QTEST_GUILESS_MAIN(TestSweepStore)
#include "test_sweep_store.moc"
