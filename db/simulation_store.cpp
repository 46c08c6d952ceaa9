#include "db/simulation_store.h"

#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

QString toString(SimulationStatus s) {
  switch (s) {
    case SimulationStatus::Queued: return QStringLiteral("queued");
    case SimulationStatus::Running: return QStringLiteral("running");
    case SimulationStatus::Done: return QStringLiteral("done");
    case SimulationStatus::Failed: return QStringLiteral("failed");
    case SimulationStatus::Cancelled: return QStringLiteral("cancelled");
  }
  return {};
}

qint64 queueSimulation(Project& project, const SimulationRequest& r) {
  qint64 id = 0;
  QSqlDatabase d = project.db();
  project.transaction([&] {
    exec(d, QStringLiteral("INSERT INTO simulations (project_id, study_id, scheme_key, name, status, study_json, "
                           "engine_version, solver_settings_json, created_at) VALUES (?, ?, ?, ?, 'queued', ?, ?, ?, ?)"),
         {project.projectId(), r.study_id > 0 ? QVariant(r.study_id) : QVariant(QMetaType(QMetaType::LongLong)),
          detail::text(r.scheme_key), detail::text(r.name), QString::fromStdString(r.study_json), detail::text(r.engine_version),
          QString::fromStdString(r.solver_settings_json), detail::nowIso()});
    id = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
  });
  return id;
}

void setSimulationStatus(Project& project, qint64 id, SimulationStatus s, const QString& log) {
  if (s == SimulationStatus::Done) throw DbError("use saveFinishedSimulation to mark a simulation done");
  QSqlDatabase d = project.db();
  project.transaction([&] {
    const bool final_state = s == SimulationStatus::Failed || s == SimulationStatus::Cancelled;
    QSqlQuery q = exec(d, QStringLiteral("UPDATE simulations SET status = ?, log = log || ?, finished_at = ? WHERE id = ?"),
                       {toString(s), detail::text(log), final_state ? QVariant(detail::nowIso()) : QVariant(QMetaType(QMetaType::QString)), id});
    if (q.numRowsAffected() != 1) throw DbError("no simulation " + std::to_string(id));
  });
}

void saveFinishedSimulation(Project& project, qint64 id, const results::SimulationResult& r) {
  QSqlDatabase d = project.db();
  project.transaction([&] {
    exec(d, QStringLiteral("DELETE FROM simulation_channels WHERE simulation_id = ?"), {id});
    exec(d, QStringLiteral("DELETE FROM wear_maps WHERE simulation_id = ?"), {id});
    for (const auto& c : r.channels)
      exec(d, QStringLiteral("INSERT INTO simulation_channels (simulation_id, name, unit, sample_rate_hz, start_time_s, "
                             "sample_count, samples) VALUES (?, ?, ?, ?, ?, ?, ?)"),
           {id, QString::fromStdString(c.name), QString::fromStdString(c.unit), c.sample_rate_hz, c.start_time_s,
            static_cast<qint64>(c.values.size()), detail::encodeFloat64(c.values)});
    for (const auto& w : r.wear_maps) {
      if (static_cast<std::size_t>(w.rows) * static_cast<std::size_t>(w.columns) != w.depth_m.size())
        throw DbError("wear map '" + w.name + "' has rows*columns != number of depths");
      exec(d, QStringLiteral("INSERT INTO wear_maps (simulation_id, name, surface, rows, columns, depth_m) "
                             "VALUES (?, ?, ?, ?, ?, ?)"),
           {id, QString::fromStdString(w.name), QString::fromStdString(w.surface), w.rows, w.columns,
            detail::encodeFloat64(w.depth_m)});
    }
    // Status last, in the same transaction: "done" implies every row above exists.
    QSqlQuery q = exec(d, QStringLiteral("UPDATE simulations SET status = 'done', wall_time_s = ?, log = log || ?, "
                                         "finished_at = ? WHERE id = ?"),
                       {r.wall_time_s, detail::text(QString::fromStdString(r.log)), detail::nowIso(), id});
    if (q.numRowsAffected() != 1) throw DbError("no simulation " + std::to_string(id));
  });
}

}  // namespace jw::db
