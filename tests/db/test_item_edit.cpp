// Rename and delete of project items with undo: dependents refuse a plain
// delete, a delete with them leaves no row referring to what went (checked
// through every table's columns and foreign keys), and undo puts every row
// back byte for byte.
#include <QSqlQuery>
#include <QSqlRecord>
#include <QTemporaryDir>
#include <QtTest>
#include <cstring>
#include <map>

#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/experiment_store.h"
#include "db/item_edit.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/simulation_store.h"
#include "db/study_files.h"
#include "db/study_store.h"

using namespace jw::db;

namespace {

QVariant one(Project& p, const QString& sql) {
  QSqlQuery q(p.db());
  if (!q.exec(sql) || !q.next()) qFatal("query failed: %s", qPrintable(sql));
  return q.value(0);
}
qint64 count(Project& p, const QString& table) {
  return one(p, "SELECT count(*) FROM " + table).toLongLong();
}
void sql(Project& p, const QString& s, const QVariantList& values = {}) {
  QSqlQuery q(p.db());
  q.prepare(s);
  for (const auto& v : values) q.addBindValue(v);
  if (!q.exec()) qFatal("SQL failed: %s", qPrintable(s));
}

QStringList tables(Project& p) {
  QStringList out;
  QSqlQuery q(p.db());
  q.exec("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  while (q.next()) out << q.value(0).toString();
  return out;
}

// Every row of every table as text (type, value; blobs in hex): the project's whole content.
std::map<QString, QStringList> dump(Project& p) {
  std::map<QString, QStringList> out;
  for (const QString& t : tables(p)) {
    QSqlQuery q(p.db());
    q.exec("SELECT rowid, * FROM " + t + " ORDER BY rowid");
    while (q.next()) {
      QStringList row;
      for (int i = 0; i < q.record().count(); ++i) {
        const QVariant v = q.value(i);
        if (q.isNull(i))
          row << "NULL";
        else if (v.typeId() == QMetaType::QByteArray)
          row << "blob:" + v.toByteArray().toHex();
        else
          row << QString(v.typeName()) + ":" + v.toString();
      }
      out[t] << row.join('|');
    }
  }
  return out;
}
std::map<QString, qint64> counts(Project& p) {
  std::map<QString, qint64> out;
  for (const QString& t : tables(p)) out[t] = count(p, t);
  return out;
}

// The little-endian float64 bytes of values, built here rather than by the store.
QByteArray le64(const std::vector<double>& values) {
  QByteArray out;
  for (double v : values) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    if constexpr (QSysInfo::ByteOrder == QSysInfo::BigEndian) std::reverse(b, b + 8);
    out.append(reinterpret_cast<const char*>(b), 8);
  }
  return out;
}

// Rows of any table whose column `column` (found through pragma_table_info) equals id.
qint64 rowsReferring(Project& p, const QString& column, qint64 id) {
  qint64 n = 0;
  for (const QString& t : tables(p))
    if (one(p, QString("SELECT count(*) FROM pragma_table_info('%1') WHERE name = '%2'").arg(t, column)).toInt() == 1)
      n += one(p, QString("SELECT count(*) FROM %1 WHERE %2 = %3").arg(t, column).arg(id)).toLongLong();
  return n;
}
// Rows whose foreign key into `parent` names id, for every foreign key in the schema.
qint64 rowsReferringTo(Project& p, const QString& parent, qint64 id) {
  qint64 n = 0;
  for (const QString& t : tables(p)) {
    QSqlQuery f(p.db());
    f.exec(QString("SELECT \"from\" FROM pragma_foreign_key_list('%1') WHERE \"table\" = '%2'").arg(t, parent));
    while (f.next())
      n += one(p, QString("SELECT count(*) FROM %1 WHERE %2 = %3").arg(t, f.value(0).toString()).arg(id)).toLongLong();
  }
  return n;
}
void checkConsistent(Project& p) {
  QSqlQuery fk(p.db());
  QVERIFY(fk.exec("PRAGMA foreign_key_check"));
  if (fk.next())
    QFAIL(qPrintable("foreign_key_check: a row of " + fk.value(0).toString() + " refers to a missing " +
                     fk.value(2).toString()));
  QCOMPARE(one(p, "PRAGMA integrity_check").toString(), QString("ok"));
}

const std::vector<double> kSim2Accel{0.5, -1.25, 1e-300, 3.0, -0.0};

struct Fixture {
  qint64 study = 0, otherStudy = 0, e1 = 0, e2 = 0;
  qint64 sim0 = 0, sim2 = 0, sim3 = 0, simOther = 0, simSweep = 0;
  qint64 c1 = 0, c2 = 0, c3 = 0, report = 0, sweep = 0;
};

qint64 finishedSimulation(Project& p, qint64 study, const QString& key, const std::vector<double>& accel,
                          const std::string& settings = "{}") {
  SimulationRequest r;
  r.study_id = study;
  r.scheme_key = key;
  r.name = "scheme " + key;
  r.study_json = "{\"format\":\"jointwear-study\",\"name\":\"run\"}";
  r.solver_settings_json = settings;
  const qint64 id = queueSimulation(p, r);
  jw::results::SimulationResult res;
  res.channels.push_back({"accel_x_mps2", "m/s^2", 5000.0, 0.0, accel});
  res.channels.push_back({"crank_angle_rad", "rad", 5000.0, 0.0, {0.0, 0.1, 0.2, 0.3, 0.4}});
  res.wear_maps.push_back({"socket_wear_depth_m", "socket", 1, 2, {1e-9, 2e-9}});
  res.log = "";  // an empty text column must come back as '' (NOT NULL)
  saveFinishedSimulation(p, id, res);
  return id;
}

qint64 experiment(Project& p, const QString& name, int trials) {
  ExperimentInfo e;
  e.name = name;
  e.rig = "RSSP-1";
  const qint64 id = addExperiment(p, e);
  for (int k = 1; k <= trials; ++k) {
    sql(p, "INSERT INTO trials (experiment_id, number, source_file) VALUES (?, ?, ?)",
        {id, k, QString("trial%1.csv").arg(k)});
    const qint64 trial = one(p, "SELECT last_insert_rowid()").toLongLong();
    for (const char* ch : {"accel_x_mps2", "crank_angle_rad"})
      sql(p,
          "INSERT INTO trial_channels (trial_id, name, unit, sample_rate_hz, sample_count, samples) VALUES (?, ?, 'x', "
          "1000, 3, ?)",
          {trial, QString(ch), le64({1.0 * k, 2.0, 3.0})});
  }
  sql(p,
      "INSERT INTO wear_measurements (experiment_id, kind, data_json, max_depth_m) VALUES (?, 'regions', '{}', 4.1e-6)",
      {id});
  return id;
}

// Two studies, two experiments, runs, three comparisons, a report and a sweep with one run done.
Fixture build(Project& p) {
  Fixture f;
  f.study = addStudy(p, "reference", referenceStudyJson());
  f.otherStudy = addStudy(p, "blank", blankStudyJson());
  f.e1 = experiment(p, "rig scheme 2", 2);
  f.e2 = experiment(p, "rig scheme 3", 1);
  f.sim0 = finishedSimulation(p, f.study, "0", {0, 0, 0, 0, 0});
  f.sim2 = finishedSimulation(p, f.study, "2", kSim2Accel);
  f.sim3 = finishedSimulation(p, f.study, "3", {1, 1, 1, 1, 1});
  f.simOther = finishedSimulation(p, f.otherStudy, "2", {2, 2, 2, 2, 2});
  f.c1 = addComparison(p, "scheme 2 vs rig", f.e1, {f.sim0, f.sim2}, "{}");
  f.c2 = addComparison(p, "scheme 2 vs rig 3", f.e2, {f.sim2}, "{}");
  f.c3 = addComparison(p, "blank", 0, {f.simOther}, "{}");
  f.report = addReport(p, "report", f.c1, "html", QByteArray("<html/>"));
  sql(p,
      "INSERT INTO sweeps (project_id, study_id, name, definition_hash, definition_json, design, run_count, "
      "created_at) "
      "VALUES (?, ?, 'clearance', 'h1', '{}', 'full_factorial', 2, 'now')",
      {p.projectId(), f.study});
  f.sweep = one(p, "SELECT last_insert_rowid()").toLongLong();
  f.simSweep =
      finishedSimulation(p, f.study, "2", {3, 3, 3, 3, 3},
                         QString("{\"sweep_id\":%1,\"run_index\":0,\"attempt\":1}").arg(f.sweep).toStdString());
  sql(p,
      "INSERT INTO sweep_runs (sweep_id, run_index, parameters_json, status, simulation_id, outputs_json, wall_time_s, "
      "finished_at) "
      "VALUES (?, 0, '{}', 'done', ?, '{\"rms\":1.5}', 0.25, 'then')",
      {f.sweep, f.simSweep});
  sql(p, "INSERT INTO sweep_runs (sweep_id, run_index, parameters_json, status) VALUES (?, 1, '{}', 'pending')",
      {f.sweep});
  return f;
}

}  // namespace

class TestItemEdit : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  int n_ = 0;
  std::unique_ptr<Project> fresh() { return Project::open(dir_.filePath(QString("p%1.jwdb").arg(++n_))); }

 private slots:
  void renameEveryKind() {
    auto p = fresh();
    const Fixture f = build(*p);
    const std::pair<ItemKind, qint64> items[] = {{ItemKind::Study, f.study},     {ItemKind::Experiment, f.e1},
                                                 {ItemKind::Simulation, f.sim2}, {ItemKind::Comparison, f.c1},
                                                 {ItemKind::Sweep, f.sweep},     {ItemKind::Report, f.report}};
    for (const auto& [kind, id] : items) {
      renameItem(*p, kind, id, "  renamed " + toString(kind) + "  ");
      const auto list = listItems(*p, kind);
      const auto it = std::find_if(list.begin(), list.end(), [id = id](const ItemSummary& s) { return s.id == id; });
      QVERIFY(it != list.end());
      QCOMPARE(it->name, "renamed " + toString(kind));  // trimmed
    }
    try {
      renameItem(*p, ItemKind::Study, f.study, "   ");
      QFAIL("an empty name was accepted");
    } catch (const DbError& e) {
      QVERIFY2(QString(e.what()).contains("must not be empty"), e.what());
    }
    QCOMPARE(one(*p, QString("SELECT name FROM studies WHERE id = %1").arg(f.study)).toString(),
             QString("renamed study"));
    QVERIFY_THROWS_EXCEPTION(DbError, renameItem(*p, ItemKind::Simulation, 999, "x"));
  }

  void experimentUsedByAComparisonNeedsDependents() {
    auto p = fresh();
    const Fixture f = build(*p);
    const auto before = dump(*p);
    const auto n0 = counts(*p);
    const QString question = QString("experiment %1 is used by 1 comparison; delete it too?").arg(f.e1);
    QCOMPARE(deleteDependents(*p, ItemKind::Experiment, f.e1), question);
    try {
      deleteItem(*p, ItemKind::Experiment, f.e1, false);
      QFAIL("deleted without its dependents");
    } catch (const DependentsError& e) {
      QCOMPARE(QString(e.what()), question);
    }
    QVERIFY(dump(*p) == before);  // nothing changed

    const DeleteTicket t = deleteItem(*p, ItemKind::Experiment, f.e1, true);
    auto n1 = counts(*p);
    QCOMPARE(n1["experiments"], n0.at("experiments") - 1);
    QCOMPARE(n1["trials"], n0.at("trials") - 2);
    QCOMPARE(n1["trial_channels"], n0.at("trial_channels") - 4);
    QCOMPARE(n1["wear_measurements"], n0.at("wear_measurements") - 1);
    QCOMPARE(n1["comparisons"], n0.at("comparisons") - 1);
    QCOMPARE(n1["comparison_simulations"], n0.at("comparison_simulations") - 2);
    QCOMPARE(n1["simulations"], n0.at("simulations"));  // the runs stay
    QCOMPARE(n1["reports"], n0.at("reports"));          // the report stays, unlinked
    QCOMPARE(rowsReferring(*p, "experiment_id", f.e1), qint64(0));
    QCOMPARE(rowsReferringTo(*p, "experiments", f.e1), qint64(0));
    QCOMPARE(rowsReferringTo(*p, "comparisons", f.c1), qint64(0));
    QVERIFY(one(*p, QString("SELECT comparison_id FROM reports WHERE id = %1").arg(f.report)).isNull());
    checkConsistent(*p);

    undoDelete(*p, t);
    QVERIFY(counts(*p) == n0);
    QVERIFY(dump(*p) == before);
    checkConsistent(*p);
    QVERIFY_THROWS_EXCEPTION(DbError, undoDelete(*p, t));  // the rows are back: a second undo is refused
    QVERIFY(dump(*p) == before);
  }

  void studyWithItsRunsAndUndo() {
    auto p = fresh();
    const Fixture f = build(*p);
    const auto before = dump(*p);
    const auto n0 = counts(*p);
    const QByteArray blob = one(*p, QString("SELECT samples FROM simulation_channels WHERE simulation_id = %1 AND "
                                            "name = 'accel_x_mps2'")
                                        .arg(f.sim2))
                                .toByteArray();
    QCOMPARE(blob, le64(kSim2Accel));
    QCOMPARE(before.at("simulation_channels").size(), 10);  // the dump holds every row: 5 runs, 2 channels each
    // sim0, sim2, sim3 and the sweep's run; comparisons 1 and 2 show only its runs.
    const QString question =
        QString("study %1 has 4 simulations, 1 sweep and 2 comparisons; delete them too?").arg(f.study);
    try {
      deleteItem(*p, ItemKind::Study, f.study, false);
      QFAIL("deleted without its dependents");
    } catch (const DependentsError& e) {
      QCOMPARE(QString(e.what()), question);
    }
    QVERIFY(dump(*p) == before);

    const DeleteTicket t = deleteItem(*p, ItemKind::Study, f.study, true);
    auto n1 = counts(*p);
    QCOMPARE(n1["studies"], n0.at("studies") - 1);
    QCOMPARE(n1["study_schemes"], n0.at("study_schemes") - 4);
    QCOMPARE(n1["simulations"], n0.at("simulations") - 4);
    QCOMPARE(n1["simulation_channels"], n0.at("simulation_channels") - 8);
    QCOMPARE(n1["wear_maps"], n0.at("wear_maps") - 4);
    QCOMPARE(n1["sweeps"], n0.at("sweeps") - 1);
    QCOMPARE(n1["sweep_runs"], n0.at("sweep_runs") - 2);
    QCOMPARE(n1["comparisons"], n0.at("comparisons") - 2);
    QCOMPARE(n1["comparison_simulations"], n0.at("comparison_simulations") - 3);
    QCOMPARE(n1["experiments"], n0.at("experiments"));
    QCOMPARE(rowsReferring(*p, "study_id", f.study), qint64(0));
    for (qint64 s : {f.sim0, f.sim2, f.sim3, f.simSweep}) QCOMPARE(rowsReferring(*p, "simulation_id", s), qint64(0));
    QCOMPARE(listSchemes(*p, f.otherStudy).size(), std::size_t(2));  // the other study is untouched
    QCOMPARE(comparisonSimulations(*p, f.c3), std::vector<qint64>{f.simOther});
    checkConsistent(*p);

    undoDelete(*p, t);
    QVERIFY(counts(*p) == n0);
    QVERIFY(dump(*p) == before);
    QCOMPARE(
        one(*p, QString("SELECT samples FROM simulation_channels WHERE simulation_id = %1 AND name = 'accel_x_mps2'")
                    .arg(f.sim2))
            .toByteArray(),
        le64(kSim2Accel));
    QCOMPARE(loadSimulationChannels(*p, f.sim2).at(0).values, kSim2Accel);
    QCOMPARE(one(*p, QString("SELECT log FROM simulations WHERE id = %1").arg(f.sim2)).toString(), QString(""));
    checkConsistent(*p);
  }

  void simulationDropsOutOfComparisons() {
    auto p = fresh();
    const Fixture f = build(*p);
    const auto before = dump(*p);
    // Comparison 2 shows only sim2 (it goes); comparison 1 also shows sim0 (it drops sim2).
    const QString question = QString(
                                 "simulation %1 is used by 1 comparison with no other simulation and 1 comparison that "
                                 "would drop it; delete and update them too?")
                                 .arg(f.sim2);
    QCOMPARE(deleteDependents(*p, ItemKind::Simulation, f.sim2), question);
    QVERIFY_THROWS_EXCEPTION(DependentsError, deleteItem(*p, ItemKind::Simulation, f.sim2, false));
    QVERIFY(dump(*p) == before);
    const DeleteTicket t = deleteItem(*p, ItemKind::Simulation, f.sim2, true);
    QCOMPARE(comparisonSimulations(*p, f.c1), std::vector<qint64>{f.sim0});
    QCOMPARE(one(*p, QString("SELECT count(*) FROM comparisons WHERE id = %1").arg(f.c2)).toInt(), 0);
    QCOMPARE(rowsReferring(*p, "simulation_id", f.sim2), qint64(0));
    checkConsistent(*p);
    undoDelete(*p, t);
    QVERIFY(dump(*p) == before);
  }

  void sweepRunSimulationGoesBackToPending() {
    auto p = fresh();
    const Fixture f = build(*p);
    const auto before = dump(*p);
    QCOMPARE(deleteDependents(*p, ItemKind::Simulation, f.simSweep),
             QString("simulation %1 is used by 1 sweep run that would go back to pending; delete and update them too?")
                 .arg(f.simSweep));
    const DeleteTicket t = deleteItem(*p, ItemKind::Simulation, f.simSweep, true);
    QSqlQuery q(p->db());
    QVERIFY(
        q.exec(
            QString("SELECT status, simulation_id, outputs_json FROM sweep_runs WHERE sweep_id = %1 AND run_index = 0")
                .arg(f.sweep)) &&
        q.next());
    QCOMPARE(q.value(0).toString(), QString("pending"));
    QVERIFY(q.isNull(1));
    QCOMPARE(q.value(2).toString(), QString("{}"));
    checkConsistent(*p);
    undoDelete(*p, t);
    QVERIFY(dump(*p) == before);  // done again, linked, with its outputs
  }

  void sweepTakesItsRunsWithoutAsking() {
    auto p = fresh();
    const Fixture f = build(*p);
    const auto before = dump(*p);
    const auto n0 = counts(*p);
    QCOMPARE(deleteDependents(*p, ItemKind::Sweep, f.sweep), QString());  // its runs are its own
    const DeleteTicket t = deleteItem(*p, ItemKind::Sweep, f.sweep, false);
    auto n1 = counts(*p);
    QCOMPARE(n1["sweeps"], n0.at("sweeps") - 1);
    QCOMPARE(n1["sweep_runs"], n0.at("sweep_runs") - 2);
    QCOMPARE(n1["simulations"], n0.at("simulations") - 1);
    QCOMPARE(n1["studies"], n0.at("studies"));
    QCOMPARE(rowsReferring(*p, "simulation_id", f.simSweep), qint64(0));
    checkConsistent(*p);
    undoDelete(*p, t);
    QVERIFY(dump(*p) == before);
  }

  void undoRefusedWhenAnIdWasTakenAgain() {
    auto p = fresh();
    const Fixture f = build(*p);
    const DeleteTicket t =
        deleteItem(*p, ItemKind::Comparison, f.c3, false);  // the newest comparison: its id is free again
    const qint64 again = addComparison(*p, "new", 0, {f.sim0}, "{}");
    QCOMPARE(again, f.c3);
    const auto before = dump(*p);
    try {
      undoDelete(*p, t);
      QFAIL("undo overwrote a newer comparison");
    } catch (const DbError& e) {
      QVERIFY2(QString(e.what()).contains("nothing was restored"), e.what());
    }
    QVERIFY(dump(*p) == before);
  }

  void missingItemIsRefused() {
    auto p = fresh();
    build(*p);
    try {
      deleteItem(*p, ItemKind::Experiment, 77, true);
      QFAIL("no error");
    } catch (const DbError& e) {
      QCOMPARE(QString(e.what()), QString("no experiment 77 in the project"));
    }
  }
};

QTEST_MAIN(TestItemEdit)
#include "test_item_edit.moc"
