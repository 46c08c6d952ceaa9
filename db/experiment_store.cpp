#include "db/experiment_store.h"

#include <QDate>

#include "db/sql_util.h"

namespace jw::db {

std::optional<std::pair<QString, QString>> checkExperimentSetup(Project& project, const ExperimentInfo& s,
                                                                const ExperimentInfo* stored) {
  if (s.name.trimmed().isEmpty()) return std::pair{QStringLiteral("name"), QStringLiteral("must not be empty")};
  if (!s.date.isEmpty() && !(stored && stored->date == s.date) && !QDate::fromString(s.date, Qt::ISODate).isValid())
    return std::pair{QStringLiteral("date"), QStringLiteral("must be a date as YYYY-MM-DD (got '%1')").arg(s.date)};
  if (!s.scheme.isEmpty() && !(stored && stored->scheme == s.scheme)) {
    const QVariant n = detail::scalar(project.db(), QStringLiteral("SELECT count(*) FROM study_schemes WHERE scheme_key = ?"),
                                      {s.scheme});
    if (n.toLongLong() == 0)
      return std::pair{QStringLiteral("scheme"), QStringLiteral("no stored study has scheme '%1'").arg(s.scheme)};
  }
  return std::nullopt;
}

namespace {
void refuseBad(Project& project, const ExperimentInfo& s, const ExperimentInfo* stored = nullptr) {
  if (const auto bad = checkExperimentSetup(project, s, stored))
    throw DbError(("experiment " + bad->first + ": " + bad->second).toStdString());
}
}  // namespace

qint64 addExperiment(Project& project, const ExperimentInfo& s) {
  refuseBad(project, s);
  detail::exec(project.db(),
               QStringLiteral("INSERT INTO experiments (project_id, name, rig, scheme, date, operator, notes, created_at) "
                              "VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
               {project.projectId(), s.name.trimmed(), detail::text(s.rig), detail::text(s.scheme), detail::text(s.date),
                detail::text(s.operator_name), detail::text(s.notes), detail::nowIso()});
  return detail::scalar(project.db(), QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
}

void updateExperimentSetup(Project& project, const ExperimentInfo& s) {
  const ExperimentInfo stored = loadExperiment(project, s.id);  // throws for a missing experiment
  refuseBad(project, s, &stored);
  const QSqlQuery q = detail::exec(
      project.db(),
      QStringLiteral("UPDATE experiments SET name = ?, rig = ?, scheme = ?, date = ?, operator = ?, notes = ? WHERE id = ?"),
      {s.name.trimmed(), detail::text(s.rig), detail::text(s.scheme), detail::text(s.date), detail::text(s.operator_name),
       detail::text(s.notes), s.id});
  if (q.numRowsAffected() != 1) throw DbError("no experiment " + std::to_string(s.id) + " in the project");
}

}  // namespace jw::db
