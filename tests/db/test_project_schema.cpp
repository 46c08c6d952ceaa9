// The project file: creation at the latest schema, WAL and foreign keys,
// refusal of newer or foreign files without touching them, migration of an
// older file with a backup copy, the default project, and the stores.
#include <QCryptographicHash>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/simulation_store.h"
#include "db/study_store.h"

using namespace jw::db;

namespace {
QByteArray fileHash(const QString& path) {
  QFile f(path);
  f.open(QIODevice::ReadOnly);
  return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}
QVariant one(Project& p, const QString& sql) {
  QSqlQuery q(p.db());
  if (!q.exec(sql) || !q.next()) return {};
  return q.value(0);
}
// Runs sql statements on a plain connection, outside the Project class.
void rawSql(const QString& path, const QStringList& statements) {
  {
    QSqlDatabase d = QSqlDatabase::addDatabase("QSQLITE", "raw");
    d.setDatabaseName(path);
    QVERIFY(d.open());
    for (const auto& s : statements) {
      QSqlQuery q(d);
      if (!q.exec(s)) qFatal("raw SQL failed: %s", qPrintable(s));
    }
    d.close();
  }
  QSqlDatabase::removeDatabase("raw");
}
}  // namespace

class TestProjectSchema : public QObject {
  Q_OBJECT
 private slots:
  void newProjectIsAtLatestSchemaWithWalAndForeignKeys() {
    QTemporaryDir dir;
    auto p = Project::open(dir.filePath("new.jwdb"));
    QCOMPARE(Project::latestSchemaVersion(), 3);
    QCOMPARE(p->schemaVersion(), 3);
    QCOMPARE(one(*p, "PRAGMA journal_mode").toString(), QString("wal"));
    QCOMPARE(one(*p, "PRAGMA foreign_keys").toInt(), 1);
    QCOMPARE(one(*p, "SELECT count(*) FROM projects").toInt(), 1);
    QCOMPARE(one(*p, "SELECT name FROM projects").toString(), QString("new"));
    QVERIFY(p->backupPath().isEmpty());
    // A trial of a missing experiment violates the foreign key.
    QSqlQuery q(p->db());
    QVERIFY(!q.exec("INSERT INTO trials (experiment_id, number) VALUES (999, 1)"));
    // A status outside the five is refused.
    QVERIFY(!q.exec("INSERT INTO simulations (project_id, name, status, study_json, created_at) "
                    "VALUES (1, 's', 'paused', '{}', 'now')"));
  }
  void reopeningKeepsTheSameProject() {
    QTemporaryDir dir;
    const QString path = dir.filePath("p.jwdb");
    qint64 id;
    { id = Project::open(path)->projectId(); }
    auto p = Project::open(path);
    QCOMPARE(p->projectId(), id);
    QCOMPARE(one(*p, "SELECT count(*) FROM projects").toInt(), 1);
  }
  void newerProjectIsRefusedAndUnchanged() {
    QTemporaryDir dir;
    const QString path = dir.filePath("future.jwdb");
    rawSql(path, {"CREATE TABLE projects (id INTEGER PRIMARY KEY, name TEXT)", "INSERT INTO projects VALUES (1, 'x')",
                  "PRAGMA user_version = 99"});
    const QByteArray before = fileHash(path);
    try {
      Project::open(path);
      QFAIL("no error");
    } catch (const DbError& e) {
      const QString msg = e.what();
      QVERIFY2(msg.contains("newer JointWear (schema version 99; this program reads up to 3)"), e.what());
      QVERIFY(msg.contains("not changed"));
    }
    QCOMPARE(fileHash(path), before);
    QVERIFY(!QFile::exists(path + "-wal"));
  }
  void foreignSqliteFileIsRefusedAndUnchanged() {
    QTemporaryDir dir;
    const QString path = dir.filePath("other.sqlite");
    rawSql(path, {"CREATE TABLE songs (id INTEGER PRIMARY KEY)"});
    const QByteArray before = fileHash(path);
    QVERIFY_THROWS_EXCEPTION(DbError, Project::open(path));
    QCOMPARE(fileHash(path), before);
  }
  void olderProjectIsCopiedThenMigrated() {
    QTemporaryDir dir;
    const QString path = dir.filePath("old.jwdb");
    // A version-1 project, built from schema step 1 alone.
    QFile f(":/schema/001_initial.sql");
    QVERIFY(f.open(QIODevice::ReadOnly));
    QStringList statements;
    QString text;
    for (const QString& line : QString::fromUtf8(f.readAll()).split('\n'))
      if (!line.trimmed().startsWith("--")) text += line + '\n';
    for (const QString& s : text.split(';'))
      if (!s.trimmed().isEmpty()) statements << s;
    statements << "INSERT INTO projects VALUES (1, 'old', '', 'then', '0.0.1')"
               << "INSERT INTO studies (project_id, name, study_json, created_at) VALUES (1, 'kept', '{}', 'then')"
               << "PRAGMA user_version = 1";
    rawSql(path, statements);
    const QByteArray v1 = fileHash(path);

    auto p = Project::open(path);
    QCOMPARE(p->schemaVersion(), 3);
    QCOMPARE(p->backupPath(), path + ".v1.bak");
    QCOMPARE(fileHash(p->backupPath()), v1);  // the copy is the file as it was
    QCOMPARE(one(*p, "SELECT name FROM studies").toString(), QString("kept"));
    QCOMPARE(one(*p, "SELECT count(*) FROM pragma_table_info('simulations') WHERE name = 'notes'").toInt(), 1);
  }
  void defaultProjectHoldsTheReferenceStudyAndItsSchemes() {
    QTemporaryDir dir;
    const QString path = dir.filePath("default.jwdb");
    const qint64 study = createDefaultProject(path);
    QVERIFY_THROWS_EXCEPTION(DbError, createDefaultProject(path));  // never overwrites
    auto p = Project::open(path);
    const auto studies = listItems(*p, ItemKind::Study);
    QCOMPARE(studies.size(), std::size_t(1));
    QCOMPARE(studies[0].id, study);
    QCOMPARE(studies[0].name, QString("RSSP reference platform"));
    QCOMPARE(studies[0].detail, QString("4 schemes"));
    const auto schemes = listSchemes(*p, study);
    QCOMPARE(schemes.size(), std::size_t(4));
    QCOMPARE(schemes[0].key, QString("0"));
    QCOMPARE(schemes[0].name, QString("Scheme 0: ideal joints"));
    QCOMPARE(schemes[3].name, QString("Scheme 3: 0.25 mm clearance + PTFE coating"));
    const std::string json = loadStudyJson(*p, study).toStdString();
    const auto s0 = nlohmann::json::parse(schemeStudyJson(json, "0"));
    QVERIFY(!s0.contains("schemes"));
    QCOMPARE(s0["joints"]["C"]["ideal"].get<bool>(), true);
    const auto s3 = nlohmann::json::parse(schemeStudyJson(json, "3"));
    QCOMPARE(s3["joints"]["C"]["coating"]["thickness_m"].get<double>(), 0.0001);
    QCOMPARE(s3["joints"]["C"]["friction"]["coefficient"].get<double>(), 0.08);
    QCOMPARE(s3["joints"]["C"]["friction"]["model"].get<std::string>(), std::string("ambrosio"));  // kept from base
    QCOMPARE(s3["joints"]["C"]["ball_radius_m"].get<double>(), 0.010);
    QVERIFY_THROWS_EXCEPTION(DbError, schemeStudyJson(json, "7"));
  }
  void finishedSimulationRoundTrips() {
    QTemporaryDir dir;
    auto p = Project::open(dir.filePath("sim.jwdb"));
    SimulationRequest r;
    r.scheme_key = "2";
    r.name = "scheme 2, 1 cycle";
    r.study_json = "{\"format\":\"jointwear-study\"}";
    r.engine_version = "0.1.0";
    const qint64 id = queueSimulation(*p, r);
    QCOMPARE(loadSimulation(*p, id).status, QString("queued"));
    setSimulationStatus(*p, id, SimulationStatus::Running);
    jw::results::SimulationResult res;
    res.channels.push_back({"accel_x_mps2", "m/s^2", 5000.0, 0.5, {1.0, -2.5, 1e-300, 3.25}});
    res.wear_maps.push_back({"socket_wear_depth_m", "socket", 2, 3, {0, 1e-9, 2e-9, 3e-9, 4e-9, 5e-9}});
    res.wall_time_s = 1.5;
    res.log = "ok\n";
    saveFinishedSimulation(*p, id, res);
    const auto info = loadSimulation(*p, id);
    QCOMPARE(info.status, QString("done"));
    QCOMPARE(info.wall_time_s, 1.5);
    QCOMPARE(info.study_json, QByteArray("{\"format\":\"jointwear-study\"}"));
    const auto ch = loadSimulationChannels(*p, id);
    QCOMPARE(ch.size(), std::size_t(1));
    QCOMPARE(ch[0].values, (std::vector<double>{1.0, -2.5, 1e-300, 3.25}));
    QCOMPARE(ch[0].sample_rate_hz, 5000.0);
    QCOMPARE(ch[0].start_time_s, 0.5);
    const auto wm = loadWearMaps(*p, id);
    QCOMPARE(wm.at(0).columns, 3);
    QCOMPARE(wm[0].depth_m[5], 5e-9);
    const auto sims = listItems(*p, ItemKind::Simulation);
    QCOMPARE(sims.at(0).detail, QString("scheme 2, done"));
    // A bad wear map rolls the whole write back: the simulation stays as it was.
    const qint64 id2 = queueSimulation(*p, r);
    res.wear_maps[0].rows = 5;
    QVERIFY_THROWS_EXCEPTION(DbError, saveFinishedSimulation(*p, id2, res));
    QCOMPARE(loadSimulation(*p, id2).status, QString("queued"));
    QVERIFY(loadSimulationChannels(*p, id2).empty());

    const qint64 cmp = addComparison(*p, "scheme 2 vs rig", 0, {id, id2}, "{}");
    QCOMPARE(comparisonSimulations(*p, cmp), (std::vector<qint64>{id, id2}));
    QCOMPARE(listItems(*p, ItemKind::Comparison).at(0).detail, QString("experiment -, 2 simulations"));
  }
};

QTEST_MAIN(TestProjectSchema)
#include "test_project_schema.moc"
