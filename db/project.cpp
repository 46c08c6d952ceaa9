#include "db/project.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSqlError>
#include <QSqlQuery>
#include <QThread>

#include <atomic>
#include <exception>
#include <map>

#include "db/schema_check.h"
#include "db/schema_steps.h"
#include "db/sql_util.h"
#include "jw/version.h"

namespace jw::db {

using detail::exec;
using detail::scalar;

namespace {

QString newConnectionName() {
  static std::atomic<int> counter{0};
  return QStringLiteral("jw-project-%1-thread-%2")
      .arg(counter.fetch_add(1))
      .arg(reinterpret_cast<quintptr>(QThread::currentThreadId()));
}

}  // namespace

int Project::latestSchemaVersion() {
  const auto steps = detail::schemaSteps();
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
    d.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=%1").arg(kBusyTimeoutMs));
    if (!d.open()) throw DbError(("cannot open project '" + path + "': " + d.lastError().text()).toStdString());
  }
  QSqlDatabase d = p->db();
  hardenConnection(d);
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

  if (version > 0) {
    auto deviations = schemaDeviations(d, version);
    if (!deviations.empty()) {
      QString list;
      for (const auto& dev : deviations) list += QStringLiteral("\n  - ") + dev.describe();
      throw ForeignSchemaError(("project '" + path + "' holds database objects JointWear did not make, which "
                                "could run on the next write; it was not opened and not changed:" + list)
                                   .toStdString(),
                               std::move(deviations));
    }
  }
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

QString Project::removeUnknownObjects(const QString& path) {
  if (!QFileInfo(path).isFile()) throw DbError(("no project file '" + path + "'").toStdString());
  const QString connection = newConnectionName();
  QString backup;
  std::exception_ptr failure;
  {
    QSqlDatabase d = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
    d.setDatabaseName(path);
    d.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=%1").arg(kBusyTimeoutMs));
    try {
      if (!d.open()) throw DbError(("cannot open project '" + path + "': " + d.lastError().text()).toStdString());
      hardenConnection(d);
      const int version = scalar(d, QStringLiteral("PRAGMA user_version")).toInt();
      if (version < 1 || version > latestSchemaVersion())
        throw DbError(("'" + path + "' is not a project this JointWear can clean (schema version " +
                       QString::number(version) + ")")
                          .toStdString());
      // The copy is whole: an un-checkpointed WAL is folded in first.
      exec(d, QStringLiteral("PRAGMA wal_checkpoint(TRUNCATE)"));
      backup = path + QStringLiteral(".before-cleanup.bak");
      for (int n = 2; QFileInfo::exists(backup); ++n) backup = path + QStringLiteral(".before-cleanup.%1.bak").arg(n);
      if (!QFile::copy(path, backup))
        throw DbError(("cannot write the backup '" + backup + "'; nothing was changed").toStdString());
      // Foreign keys off: a dropped extra table may be referenced by nothing we keep,
      // and DROP COLUMN must not cascade.
      exec(d, QStringLiteral("PRAGMA foreign_keys=OFF"));
      exec(d, QStringLiteral("BEGIN IMMEDIATE"));
      try {
        removeUnknownSchemaObjects(d, version);
        const auto left = schemaDeviations(d, version);
        if (!left.empty()) {
          QString list;
          for (const auto& dev : left) list += QStringLiteral("\n  - ") + dev.describe();
          throw DbError(("project '" + path + "' cannot be cleaned: what is left still differs from JointWear's "
                         "schema; it was not changed:" + list)
                            .toStdString());
        }
        exec(d, QStringLiteral("COMMIT"));
      } catch (...) {
        QSqlQuery(d).exec(QStringLiteral("ROLLBACK"));
        QFile::remove(backup);  // the file is as it was: the copy is not needed
        throw;
      }
    } catch (...) {
      failure = std::current_exception();
    }
    d.close();
  }
  QSqlDatabase::removeDatabase(connection);
  if (failure) std::rethrow_exception(failure);
  return backup;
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
  const auto steps = detail::schemaSteps();
  if (steps.empty()) throw DbError("no schema steps compiled in (:/schema/ is empty)");
  if (from >= steps.rbegin()->first) return;
  for (const auto& [number, resource] : steps) {
    if (number <= from) continue;
    transaction([&] {
      detail::applySchemaStep(d, resource);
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
