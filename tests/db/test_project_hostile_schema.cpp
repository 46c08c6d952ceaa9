// A project file from someone else cannot run anything: a trigger, a view, an
// extra table or index, or an altered column is found when the file is opened,
// the file is refused unchanged with the list of what was found, and "remove
// them and open" writes a backup first, then leaves a file that opens and keeps
// its data. The connection itself runs with trusted_schema=OFF and defensive mode.
#include <QCryptographicHash>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include "db/project.h"

using namespace jw::db;

namespace {

QByteArray fileHash(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}

// Runs statements on a plain connection, as a hostile tool would, then folds
// the WAL into the file so its hash is the whole file.
void rawSql(const QString& path, const QStringList& statements) {
  {
    QSqlDatabase d = QSqlDatabase::addDatabase("QSQLITE", "hostile");
    d.setDatabaseName(path);
    QVERIFY(d.open());
    for (const auto& s : statements) {
      QSqlQuery q(d);
      if (!q.exec(s)) qFatal("raw SQL failed: %s", qPrintable(s));
    }
    QSqlQuery(d).exec("PRAGMA wal_checkpoint(TRUNCATE)");
    d.close();
  }
  QSqlDatabase::removeDatabase("hostile");
}

int count(Project& p, const QString& table) {
  QSqlQuery q(p.db());
  if (!q.exec("SELECT count(*) FROM " + table) || !q.next()) return -1;
  return q.value(0).toInt();
}

// A project with one experiment, two simulations and a comparison: what a
// hostile trigger would delete.
QString makeProject(const QTemporaryDir& dir, const QString& name) {
  const QString path = dir.filePath(name);
  {
    auto p = Project::open(path);
    rawSql(path, {"INSERT INTO experiments (project_id, name, created_at) VALUES (1, 'rig', 'now')",
                  "INSERT INTO simulations (project_id, name, status, study_json, created_at) "
                  "VALUES (1, 'a', 'done', '{}', 'now')",
                  "INSERT INTO simulations (project_id, name, status, study_json, created_at) "
                  "VALUES (1, 'b', 'done', '{}', 'now')",
                  "INSERT INTO comparisons (project_id, name, experiment_id, created_at) VALUES (1, 'c', 1, 'now')"});
  }
  return path;
}

// Opens path expecting a refusal that names `object`, with the file unchanged.
std::vector<SchemaDeviation> expectRefused(const QString& path, const QString& object) {
  const QByteArray before = fileHash(path);
  std::vector<SchemaDeviation> found;
  QString message;
  try {
    Project::open(path);
  } catch (const ForeignSchemaError& e) {
    found = e.deviations;
    message = QString::fromStdString(e.what());
  }
  if (found.empty()) qWarning("no ForeignSchemaError for %s", qPrintable(object));
  bool named = false;
  for (const auto& d : found) named = named || d.name == object;
  if (!named) qWarning("refusal does not name %s: %s", qPrintable(object), qPrintable(message));
  if (!message.contains(object)) qWarning("message lacks %s", qPrintable(object));
  if (fileHash(path) != before) qWarning("the refused file was changed");
  return (named && message.contains(object) && fileHash(path) == before) ? found : std::vector<SchemaDeviation>{};
}

}  // namespace

class TestProjectHostileSchema : public QObject {
  Q_OBJECT
 private slots:
  void triggerIsRefusedAndRemovedAfterABackup() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "trigger.jwdb");
    rawSql(path, {"CREATE TRIGGER wipe AFTER INSERT ON trials BEGIN DELETE FROM comparisons; "
                  "DELETE FROM simulations; END"});
    const QByteArray hostile = fileHash(path);
    const auto found = expectRefused(path, "wipe");
    QCOMPARE(found.size(), std::size_t(1));
    QCOMPARE(found[0].type, QString("trigger"));
    QCOMPARE(found[0].table, QString("trials"));
    QVERIFY(found[0].kind == SchemaDeviation::Kind::Unknown);

    const QString backup = Project::removeUnknownObjects(path);
    QCOMPARE(backup, path + ".before-cleanup.bak");
    QCOMPARE(fileHash(backup), hostile);  // the backup is the file as it was
    auto p = Project::open(path);
    QSqlQuery q(p->db());
    QVERIFY(q.exec("INSERT INTO trials (experiment_id, number) VALUES (1, 1)"));
    QCOMPARE(count(*p, "simulations"), 2);  // the trigger is gone: nothing was deleted
    QCOMPARE(count(*p, "comparisons"), 1);
    QCOMPARE(count(*p, "sqlite_master WHERE type = 'trigger'"), 0);
  }
  void viewIsRefused() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "view.jwdb");
    rawSql(path, {"CREATE VIEW everything AS SELECT * FROM simulations"});
    const auto found = expectRefused(path, "everything");
    QCOMPARE(found.size(), std::size_t(1));
    QCOMPARE(found[0].type, QString("view"));
    Project::removeUnknownObjects(path);
    auto p = Project::open(path);
    QCOMPARE(count(*p, "sqlite_master WHERE type = 'view'"), 0);
    QCOMPARE(count(*p, "simulations"), 2);
  }
  void extraTableAndIndexAreRefused() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "table.jwdb");
    rawSql(path, {"CREATE TABLE payload (x BLOB)", "CREATE INDEX idx_sneaky ON simulations(name)"});
    const auto found = expectRefused(path, "payload");
    QCOMPARE(found.size(), std::size_t(2));
    bool index = false;
    for (const auto& d : found) index = index || (d.name == "idx_sneaky" && d.type == "index");
    QVERIFY(index);
    Project::removeUnknownObjects(path);
    auto p = Project::open(path);
    QCOMPARE(count(*p, "sqlite_master WHERE name IN ('payload', 'idx_sneaky')"), 0);
    QCOMPARE(count(*p, "experiments"), 1);
  }
  void addedColumnIsRefusedAndDropped() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "column.jwdb");
    rawSql(path, {"ALTER TABLE simulations ADD COLUMN hidden TEXT DEFAULT 'x'"});
    const auto found = expectRefused(path, "simulations");
    QCOMPARE(found.size(), std::size_t(1));
    QVERIFY(found[0].kind == SchemaDeviation::Kind::Altered);
    QVERIFY(found[0].sql.contains("hidden"));
    Project::removeUnknownObjects(path);
    auto p = Project::open(path);
    QCOMPARE(count(*p, "pragma_table_info('simulations') WHERE name = 'hidden'"), 0);
    QCOMPARE(count(*p, "simulations"), 2);
  }
  void rewrittenTableCannotBeCleanedAndStaysUnchanged() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "rewritten.jwdb");
    // The comparisons table made again without its notes column and with a default that runs SQL.
    rawSql(path, {"PRAGMA foreign_keys=OFF", "DROP TABLE comparison_simulations", "DROP TABLE comparisons",
                  "CREATE TABLE comparisons (id INTEGER PRIMARY KEY, project_id INTEGER, name TEXT, "
                  "experiment_id INTEGER, statistics_json TEXT, created_at TEXT)"});
    const auto found = expectRefused(path, "comparisons");
    QVERIFY(found.size() >= 2);  // comparisons altered, comparison_simulations missing
    const QByteArray before = fileHash(path);
    QVERIFY_THROWS_EXCEPTION(DbError, Project::removeUnknownObjects(path));
    QCOMPARE(fileHash(path), before);
    QVERIFY(!QFile::exists(path + ".before-cleanup.bak"));  // nothing changed, so no copy is left
  }
  void olderProjectWithATriggerIsRefusedBeforeMigrating() {
    QTemporaryDir dir;
    const QString path = dir.filePath("old.jwdb");
    QFile f(":/schema/001_initial.sql");
    QVERIFY(f.open(QIODevice::ReadOnly));
    QString text;
    for (const QString& line : QString::fromUtf8(f.readAll()).split('\n'))
      if (!line.trimmed().startsWith("--")) text += line + '\n';
    QStringList statements;
    for (const QString& s : text.split(';'))
      if (!s.trimmed().isEmpty()) statements << s;
    statements << "INSERT INTO projects VALUES (1, 'old', '', 'then', '0.0.1')"
               << "CREATE TRIGGER later AFTER UPDATE ON projects BEGIN DELETE FROM studies; END"
               << "PRAGMA user_version = 1";
    rawSql(path, statements);
    QVERIFY(!expectRefused(path, "later").empty());
    QVERIFY(!QFile::exists(path + ".v1.bak"));  // refused before the migration's backup
  }
  void connectionIsDefensive() {
    QTemporaryDir dir;
    auto p = Project::open(dir.filePath("p.jwdb"));
    QSqlQuery q(p->db());
    QVERIFY(q.exec("PRAGMA trusted_schema") && q.next());
    QCOMPARE(q.value(0).toInt(), 0);
    // Defensive mode: the schema table cannot be written, even with writable_schema.
    q.exec("PRAGMA writable_schema=ON");
    QVERIFY(!q.exec("UPDATE sqlite_master SET sql = 'CREATE TABLE projects (id)' WHERE name = 'projects'"));
  }
  void cleanProjectOpensUnchecked() {
    QTemporaryDir dir;
    const QString path = makeProject(dir, "clean.jwdb");
    auto p = Project::open(path);
    QCOMPARE(count(*p, "simulations"), 2);
  }
};

QTEST_GUILESS_MAIN(TestProjectHostileSchema)
#include "test_project_hostile_schema.moc"
