#pragma once
// The schema check of a project file before it is used. Project files are made
// to be shared, so a file from someone else must not run anything the
// workbench did not write: an SQLite trigger runs on the next INSERT, a view
// runs when read. The check compares the file's schema with the one the
// migrations (resources/schema/NNN_*.sql) create at the file's version:
// every table, index, trigger and view, by name and by its SQL text.
#include <QSqlDatabase>
#include <QString>

#include <vector>

namespace jw::db {

// One difference between a file's schema and the expected one.
struct SchemaDeviation {
  enum class Kind { Unknown, Missing, Altered };
  Kind kind = Kind::Unknown;
  QString type;   // "table", "index", "trigger", "view"
  QString name;   // the object's name
  QString table;  // the table it belongs to (sqlite_master.tbl_name)
  QString sql;    // the file's SQL text (Unknown, Altered) or the expected one (Missing)
  // One line for the user: "trigger 'x' on table 'trials' (not made by JointWear)".
  QString describe() const;
};

// The deviations of d's schema from what the migrations make at `version`
// (1..latest). Reads sqlite_master only; writes nothing.
std::vector<SchemaDeviation> schemaDeviations(const QSqlDatabase& d, int version);

// Removes what the check found and JointWear did not make: unknown triggers,
// views, indexes and tables are dropped; a column added to a known table is
// dropped. Missing objects cannot be made up and are left as they are (the
// caller checks again). Runs in the caller's transaction.
void removeUnknownSchemaObjects(const QSqlDatabase& d, int version);

// Turns the connection's defences on: PRAGMA trusted_schema=OFF (no SQL
// function with side effects is called from a schema object) and SQLite's
// defensive mode (no writable_schema, no direct write to shadow tables).
void hardenConnection(const QSqlDatabase& d);

}  // namespace jw::db
