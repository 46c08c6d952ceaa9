#pragma once
// A JointWear project file: one SQLite database holding studies, experiments,
// simulations, comparisons and reports (schema in resources/schema/NNN_*.sql).
//
// Threads: a Project (and its QSqlDatabase connection) belongs to the thread
// that opened it. Another thread opens its own Project on the same path; WAL
// mode and a 5 s busy timeout let them work side by side.
#include <QSqlDatabase>
#include <QString>

#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "db/schema_check.h"

namespace jw::db {

// Any failure of the project database; what() is a sentence for the user.
struct DbError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Another connection held the write lock for the whole busy timeout; nothing
// of the failed statement or transaction was written.
struct BusyError : DbError {
  using DbError::DbError;
};
inline constexpr int kBusyTimeoutMs = 5000;

// The file holds schema objects JointWear did not make (a trigger, a view, an
// extra table or column) or lacks some it did. Nothing was run or changed;
// Project::removeUnknownObjects() can clean it after writing a backup.
struct ForeignSchemaError : DbError {
  ForeignSchemaError(const std::string& what, std::vector<SchemaDeviation> d)
      : DbError(what), deviations(std::move(d)) {}
  std::vector<SchemaDeviation> deviations;
};

class Project {
 public:
  // Opens path, creating a new empty project if the file does not exist.
  // An older project is first copied to "<path>.v<N>.bak" and then migrated,
  // one transaction per schema step. A project written by a newer program, or
  // a file that is not a JointWear project, throws DbError and is left untouched.
  // So is a file whose schema is not what the migrations make (a trigger, view,
  // table, index or column JointWear did not make): ForeignSchemaError lists them.
  // The connection runs with trusted_schema=OFF and SQLite's defensive mode.
  static std::unique_ptr<Project> open(const QString& path);
  // "Remove them and open": copies path to "<path>.before-cleanup[.N].bak",
  // then drops the unknown objects in one transaction. Returns the backup's
  // path. Throws DbError (the file left as it was) when what remains still
  // differs from the schema (a missing or rewritten table).
  static QString removeUnknownObjects(const QString& path);
  ~Project();
  Project(const Project&) = delete;
  Project& operator=(const Project&) = delete;

  QSqlDatabase db() const;
  const QString& path() const { return path_; }
  qint64 projectId() const { return project_id_; }  // the file's one row in `projects`
  int schemaVersion() const;                        // PRAGMA user_version
  static int latestSchemaVersion();                 // highest :/schema/NNN_*.sql
  const QString& backupPath() const { return backup_path_; }  // copy made before a migration, or ""

  // Runs fn inside BEGIN IMMEDIATE ... COMMIT; on any exception rolls back and
  // rethrows, so the file holds all of fn's writes or none.
  void transaction(const std::function<void()>& fn);

 private:
  Project(QString path, QString connection);
  void backupBeforeMigration(int from_version);
  void migrate();
  QString path_;
  QString connection_;
  QString backup_path_;
  qint64 project_id_ = 0;
};

}  // namespace jw::db
