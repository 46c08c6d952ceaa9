#include "db/comparison_store.h"

#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

namespace {
QVariant idOrNull(qint64 id) { return id > 0 ? QVariant(id) : QVariant(QMetaType(QMetaType::LongLong)); }
}  // namespace

qint64 addComparison(Project& project, const QString& name, qint64 experiment_id,
                     const std::vector<qint64>& simulation_ids, const QByteArray& statistics_json) {
  qint64 id = 0;
  QSqlDatabase d = project.db();
  project.transaction([&] {
    exec(d, QStringLiteral("INSERT INTO comparisons (project_id, name, experiment_id, statistics_json, created_at) "
                           "VALUES (?, ?, ?, ?, ?)"),
         {project.projectId(), detail::text(name), idOrNull(experiment_id), detail::text(QString::fromUtf8(statistics_json)), detail::nowIso()});
    id = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
    for (qint64 s : simulation_ids)
      exec(d, QStringLiteral("INSERT INTO comparison_simulations (comparison_id, simulation_id) VALUES (?, ?)"), {id, s});
  });
  return id;
}

std::vector<qint64> comparisonSimulations(Project& project, qint64 comparison_id) {
  std::vector<qint64> out;
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT simulation_id FROM comparison_simulations WHERE comparison_id = ? "
                                    "ORDER BY simulation_id"),
                     {comparison_id});
  while (q.next()) out.push_back(q.value(0).toLongLong());
  return out;
}

qint64 addReport(Project& project, const QString& name, qint64 comparison_id, const QString& format,
                 const QByteArray& content) {
  qint64 id = 0;
  QSqlDatabase d = project.db();
  project.transaction([&] {
    exec(d, QStringLiteral("INSERT INTO reports (project_id, comparison_id, name, format, content, created_at) "
                           "VALUES (?, ?, ?, ?, ?, ?)"),
         {project.projectId(), idOrNull(comparison_id), detail::text(name), detail::text(format), content, detail::nowIso()});
    id = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
  });
  return id;
}

}  // namespace jw::db
