#include "db/project.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSqlError>
#include <QSqlQuery>
#include <QThread>

#include <atomic>
#include <map>

#include "db/sql_util.h"
#include "jw/version.h"

namespace jw::db {

using detail::exec;
using detail::scalar;

namespace {

// Schema steps compiled in as :/schema/NNN_name.sql, by number.
std::map<int, QString> schemaSteps() {
  std::map<int, QString> steps;
  static const QRegularExpression re(QStringLiteral("^(\\d{3})_.*\\.sql$"));
  for (const QString& f : QDir(QStringLiteral(":/schema")).entryList(QDir::Files)) {
    const auto m = re.match(f);
    if (m.hasMatch()) steps[m.captured(1).toInt()] = QStringLiteral(":/schema/") + f;
  }
  return steps;
}

// Splits a schema file into statements: drops "--" comments, splits at ';'
// outside quotes. Schema files use no triggers, so this is enough.
QStringList splitStatements(const QString& sql) {
  QStringList out;
  QString cur;
  bool in_quote = false;
  for (qsizetype i = 0; i < sql.size(); ++i) {
    const QChar c = sql[i];
    if (!in_quote && c == '-' && i + 1 < sql.size() && sql[i + 1] == '-') {
      while (i < sql.size() && sql[i] != '\n') ++i;
      cur += '\n';
      continue;
    }
    if (c == '\'') in_quote = !in_quote;
    if (!in_quote && c == ';') {
      if (!cur.trimmed().isEmpty()) out << cur.trimmed();
      cur.clear();
      continue;
    }
    cur += c;
  }
  if (!cur.trimmed().isEmpty()) out << cur.trimmed();
  return out;
}

QString newConnectionName() {
  static std::atomic<int> counter{0};
  return QStringLiteral("jw-project-%1-thread-%2")
      .arg(counter.fetch_add(1))
      .arg(reinterpret_cast<quintptr>(QThread::currentThreadId()));
}

}  // namespace

int Project::latestSchemaVersion() {
  const auto steps = schemaSteps();
  return steps.empty() ? 0 : steps.rbegin()->first;
}

Project::Project(QString path, QString connection) : path_(std::move(path)), connection_(std::move(connection)) {}

Project::~Project() {
  {
    QSqlDatabase d = QSqlDatabase::database(connection_, false);
    if (d.isOpen()) d.close();
  }
  QSqlDatabase::removeDatabase(connection_);
}

QSqlDatabase Project::db() const { return QSqlDatabase::database(connection_, false); }

int Project::schemaVersion() const { return scalar(db(), QStringLiteral("PRAGMA user_version")).toInt(); }

std::unique_ptr<Project> Project::open(const QString& path) {
  const bool existed = QFileInfo::exists(path);
  if (existed && !QFileInfo(path).isFile()) throw DbError(("'" + path + "' is not a file").toStdString());
  std::unique_ptr<Project> p(new Project(path, newConnectionName()));
  {
    QSqlDatabase d = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), p->connection_);
    d.setDatabaseName(path);
    d.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=5000"));
    if (!d.open()) throw DbError(("cannot open project '" + path + "': " + d.lastError().text()).toStdString());
  }
  QSqlDatabase d = p->db();
  // Read-only checks first, so a file we refuse is not changed in any way.
  int version = 0;
  {
    QSqlQuery q(d);
    if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
      throw DbError(("'" + path + "' is not a JointWear project (not an SQLite database)").toStdString());
    version = q.value(0).toInt();
  }
  const int latest = latestSchemaVersion();
  if (version > latest)
    throw DbError(("project '" + path + "' was written by a newer JointWear (schema version " +
                   QString::number(version) + "; this program reads up to " + QString::number(latest) +
                   "). It was not opened and not changed.")
                      .toStdString());
  if (version == 0 && existed &&
      scalar(d, QStringLiteral("SELECT count(*) FROM sqlite_master")).toInt() > 0)
    throw DbError(("'" + path + "' is an SQLite database but not a JointWear project; it was not changed").toStdString());

  if (version > 0 && version < latest) p->backupBeforeMigration(version);
  exec(d, QStringLiteral("PRAGMA journal_mode=WAL"));
  exec(d, QStringLiteral("PRAGMA synchronous=FULL"));  // a committed simulation survives a power cut
  exec(d, QStringLiteral("PRAGMA foreign_keys=ON"));
  p->migrate();
  p->transaction([&] {
    const QVariant id = scalar(d, QStringLiteral("SELECT id FROM projects ORDER BY id LIMIT 1"));
    if (id.isValid()) {
      p->project_id_ = id.toLongLong();
    } else {
      exec(d, QStringLiteral("INSERT INTO projects (name, created_at, app_version) VALUES (?, ?, ?)"),
           {QFileInfo(path).completeBaseName(), detail::nowIso(), QString::fromLatin1(jw::kVersion)});
      p->project_id_ = scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
    }
  });
  return p;
}

void Project::backupBeforeMigration(int from) {
  // Copy the file before anything touches it (even the journal mode); an
  // un-checkpointed WAL is folded in first so the copy is whole.
  exec(db(), QStringLiteral("PRAGMA wal_checkpoint(TRUNCATE)"));
  QString backup = path_ + QStringLiteral(".v%1.bak").arg(from);
  for (int n = 2; QFileInfo::exists(backup); ++n) backup = path_ + QStringLiteral(".v%1.%2.bak").arg(from).arg(n);
  if (!QFile::copy(path_, backup))
    throw DbError(("cannot copy '" + path_ + "' to '" + backup + "' before migrating; nothing changed").toStdString());
  backup_path_ = backup;
}

void Project::migrate() {
  QSqlDatabase d = db();
  const int from = schemaVersion();
  const auto steps = schemaSteps();
  if (steps.empty()) throw DbError("no schema steps compiled in (:/schema/ is empty)");
  if (from >= steps.rbegin()->first) return;
  for (const auto& [number, resource] : steps) {
    if (number <= from) continue;
    QFile f(resource);
    if (!f.open(QIODevice::ReadOnly)) throw DbError(("cannot read schema step " + resource).toStdString());
    const QString sql = QString::fromUtf8(f.readAll());
    transaction([&] {
      for (const QString& statement : splitStatements(sql)) exec(d, statement);
      // PRAGMA takes no bound parameters; the step number is an int we own.
      exec(d, QStringLiteral("PRAGMA user_version = %1").arg(number));
    });
  }
}

void Project::transaction(const std::function<void()>& fn) {
  QSqlDatabase d = db();
  exec(d, QStringLiteral("BEGIN IMMEDIATE"));
  try {
    fn();
    exec(d, QStringLiteral("COMMIT"));
  } catch (...) {
    QSqlQuery(d).exec(QStringLiteral("ROLLBACK"));
    throw;
  }
}

}  // namespace jw::db
