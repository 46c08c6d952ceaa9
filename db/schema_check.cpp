#include "db/schema_check.h"

#include <QSqlDriver>
#include <QSqlError>
#include <QSqlQuery>
#include <QStringList>

#include <atomic>
#include <map>
#include <mutex>
#include <set>

#include <sqlite3.h>

#include "db/project.h"
#include "db/schema_steps.h"
#include "db/sql_util.h"

namespace jw::db {

namespace {

struct SchemaObject {
  QString type, name, table, sql;
  std::set<QString> columns;  // tables only
};
using Schema = std::map<QString, SchemaObject>;  // by name (SQLite names are unique across types)

// SQLite keeps the CREATE text as it was typed; only runs of white space are
// folded, so a file made by the same statements compares equal.
QString normalised(const QString& sql) { return sql.simplified(); }

QString quoted(const QString& identifier) {
  return QLatin1Char('"') + QString(identifier).replace(QLatin1Char('"'), QStringLiteral("\"\"")) + QLatin1Char('"');
}

std::set<QString> columnsOf(const QSqlDatabase& d, const QString& table) {
  std::set<QString> out;
  QSqlQuery q(d);
  if (!q.exec(QStringLiteral("PRAGMA table_info(%1)").arg(quoted(table)))) return out;
  while (q.next()) out.insert(q.value(1).toString());
  return out;
}

Schema readSchema(const QSqlDatabase& d) {
  Schema out;
  QSqlQuery q(d);
  // SQLite's own tables (sqlite_sequence, sqlite_stat1) and its autoindexes
  // are not ours to check; nothing else may have a sqlite_ name, so a trigger
  // or view written under one with writable_schema is still listed.
  if (!q.exec(QStringLiteral("SELECT type, name, tbl_name, coalesce(sql, '') FROM sqlite_master WHERE NOT "
                             "((type = 'table' AND name LIKE 'sqlite\\_%' ESCAPE '\\') OR "
                             "(type = 'index' AND name LIKE 'sqlite\\_autoindex\\_%' ESCAPE '\\'))")))
    throw DbError(("cannot read the schema of the project: " + q.lastError().text()).toStdString());
  while (q.next())
    out[q.value(1).toString()] = {q.value(0).toString(), q.value(1).toString(), q.value(2).toString(),
                                  q.value(3).toString(), {}};
  for (auto& [name, obj] : out)
    if (obj.type == QLatin1String("table")) obj.columns = columnsOf(d, name);
  return out;
}

// What the migrations make at `version`, built once per version in an
// in-memory database.
const Schema& expectedSchema(int version) {
  static std::mutex mutex;
  static std::map<int, Schema> cache;
  const std::lock_guard lock(mutex);
  if (auto it = cache.find(version); it != cache.end()) return it->second;
  static std::atomic<int> counter{0};
  const QString connection = QStringLiteral("jw-expected-schema-%1").arg(counter.fetch_add(1));
  Schema schema;
  {
    QSqlDatabase mem = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
    mem.setDatabaseName(QStringLiteral(":memory:"));
    if (!mem.open()) throw DbError("cannot open an in-memory database to check a project's schema");
    for (const auto& [number, resource] : detail::schemaSteps())
      if (number <= version) detail::applySchemaStep(mem, resource);
    schema = readSchema(mem);
    mem.close();
  }
  QSqlDatabase::removeDatabase(connection);
  return cache.emplace(version, std::move(schema)).first->second;
}

}  // namespace

QString SchemaDeviation::describe() const {
  const QString on = (type == QLatin1String("table") || table.isEmpty() || table == name)
                         ? QString()
                         : QStringLiteral(" on table '%1'").arg(table);
  switch (kind) {
    case Kind::Unknown:
      return QStringLiteral("%1 '%2'%3 (not made by JointWear): %4").arg(type, name, on, normalised(sql));
    case Kind::Missing:
      return QStringLiteral("%1 '%2'%3 is missing").arg(type, name, on);
    case Kind::Altered:
      return QStringLiteral("%1 '%2'%3 differs from JointWear's: %4").arg(type, name, on, normalised(sql));
  }
  return name;
}

std::vector<SchemaDeviation> schemaDeviations(const QSqlDatabase& d, int version) {
  const Schema& expected = expectedSchema(version);
  const Schema actual = readSchema(d);
  std::vector<SchemaDeviation> out;
  for (const auto& [name, obj] : actual) {
    const auto it = expected.find(name);
    if (it == expected.end() || it->second.type != obj.type)
      out.push_back({SchemaDeviation::Kind::Unknown, obj.type, obj.name, obj.table, obj.sql});
    else if (normalised(it->second.sql) != normalised(obj.sql) || it->second.table != obj.table)
      out.push_back({SchemaDeviation::Kind::Altered, obj.type, obj.name, obj.table, obj.sql});
  }
  for (const auto& [name, obj] : expected)
    if (!actual.count(name)) out.push_back({SchemaDeviation::Kind::Missing, obj.type, obj.name, obj.table, obj.sql});
  return out;
}

void removeUnknownSchemaObjects(const QSqlDatabase& d, int version) {
  const Schema& expected = expectedSchema(version);
  // Triggers and views first: they may name the tables and columns dropped after them.
  static const QStringList kOrder{QStringLiteral("trigger"), QStringLiteral("view"), QStringLiteral("index"),
                                  QStringLiteral("table")};
  const auto deviations = schemaDeviations(d, version);
  for (const QString& type : kOrder)
    for (const auto& dev : deviations)
      if (dev.kind == SchemaDeviation::Kind::Unknown && dev.type == type)
        detail::exec(d, QStringLiteral("DROP %1 IF EXISTS %2").arg(type.toUpper(), quoted(dev.name)));
  // A known table with extra columns: drop the columns JointWear did not make
  // (SQLite 3.35+ edits the CREATE text back). Other alterations stay and are
  // refused by the check that follows.
  for (const auto& dev : deviations) {
    if (dev.kind != SchemaDeviation::Kind::Altered || dev.type != QLatin1String("table")) continue;
    const std::set<QString>& known = expected.at(dev.name).columns;
    for (const QString& c : columnsOf(d, dev.name))
      if (!known.count(c))
        detail::exec(d, QStringLiteral("ALTER TABLE %1 DROP COLUMN %2").arg(quoted(dev.name), quoted(c)));
  }
}

void hardenConnection(const QSqlDatabase& d) {
  detail::exec(d, QStringLiteral("PRAGMA trusted_schema=OFF"));
  const QVariant handle = d.driver()->handle();
  if (!handle.isValid() || qstrcmp(handle.typeName(), "sqlite3*") != 0)
    throw DbError("the SQLite driver gives no handle: cannot turn on SQLite's defensive mode");
  sqlite3* h = *static_cast<sqlite3* const*>(handle.constData());
  int on = 0;
  if (!h || sqlite3_db_config(h, SQLITE_DBCONFIG_DEFENSIVE, 1, &on) != SQLITE_OK || on != 1)
    throw DbError("cannot turn on SQLite's defensive mode for the project");
}

}  // namespace jw::db
