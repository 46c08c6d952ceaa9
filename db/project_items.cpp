#include "db/project_items.h"

#include <QSqlQuery>

#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

QString toString(ItemKind k) {
  switch (k) {
    case ItemKind::Study: return QStringLiteral("study");
    case ItemKind::Experiment: return QStringLiteral("experiment");
    case ItemKind::Simulation: return QStringLiteral("simulation");
    case ItemKind::Comparison: return QStringLiteral("comparison");
    case ItemKind::Report: return QStringLiteral("report");
    case ItemKind::Sweep: return QStringLiteral("sweep");
  }
  return {};
}

QString tableOf(ItemKind k) {
  switch (k) {
    case ItemKind::Study: return QStringLiteral("studies");
    case ItemKind::Experiment: return QStringLiteral("experiments");
    case ItemKind::Simulation: return QStringLiteral("simulations");
    case ItemKind::Comparison: return QStringLiteral("comparisons");
    case ItemKind::Report: return QStringLiteral("reports");
    case ItemKind::Sweep: return QStringLiteral("sweeps");
  }
  return {};
}

std::vector<ItemSummary> listItems(Project& project, ItemKind kind) {
  QString sql;
  switch (kind) {
    case ItemKind::Study:
      sql = QStringLiteral("SELECT s.id, s.name, (SELECT count(*) FROM study_schemes WHERE study_id = s.id) || ' schemes' "
                           "FROM studies s ORDER BY s.id");
      break;
    case ItemKind::Experiment:
      sql = QStringLiteral("SELECT e.id, e.name, 'scheme ' || e.scheme || ', rig ' || e.rig || ', ' || "
                           "(SELECT count(*) FROM trials WHERE experiment_id = e.id) || ' trials' "
                           "FROM experiments e ORDER BY e.id");
      break;
    case ItemKind::Simulation:
      sql = QStringLiteral("SELECT id, name, 'scheme ' || scheme_key || ', ' || status FROM simulations ORDER BY id");
      break;
    case ItemKind::Comparison:
      sql = QStringLiteral("SELECT c.id, c.name, 'experiment ' || ifnull(c.experiment_id, '-') || ', ' || "
                           "(SELECT count(*) FROM comparison_simulations WHERE comparison_id = c.id) || ' simulations' "
                           "FROM comparisons c ORDER BY c.id");
      break;
    case ItemKind::Report:
      sql = QStringLiteral("SELECT id, name, format FROM reports ORDER BY id");
      break;
    case ItemKind::Sweep:
      sql = QStringLiteral("SELECT id, name, run_count || ' runs, ' || design FROM sweeps ORDER BY id");
      break;
  }
  std::vector<ItemSummary> out;
  QSqlQuery q = exec(project.db(), sql);
  while (q.next()) out.push_back({q.value(0).toLongLong(), kind, q.value(1).toString(), q.value(2).toString()});
  return out;
}

std::vector<SchemeSummary> listSchemes(Project& project, qint64 study_id) {
  std::vector<SchemeSummary> out;
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT scheme_key, name, description FROM study_schemes WHERE study_id = ? "
                                    "ORDER BY scheme_key"),
                     {study_id});
  while (q.next()) out.push_back({q.value(0).toString(), q.value(1).toString(), q.value(2).toString()});
  return out;
}

QByteArray loadStudyJson(Project& project, qint64 study_id) {
  const QVariant v = detail::scalar(project.db(), QStringLiteral("SELECT study_json FROM studies WHERE id = ?"), {study_id});
  if (!v.isValid()) throw DbError("no study " + std::to_string(study_id));
  return v.toString().toUtf8();
}

ExperimentInfo loadExperiment(Project& project, qint64 id) {
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT name, rig, scheme, date, operator, notes, metadata_json FROM experiments "
                                    "WHERE id = ?"),
                     {id});
  if (!q.next()) throw DbError("no experiment " + std::to_string(id));
  return {id,
          q.value(0).toString(),
          q.value(1).toString(),
          q.value(2).toString(),
          q.value(3).toString(),
          q.value(4).toString(),
          q.value(5).toString(),
          q.value(6).toString().toUtf8()};
}

std::vector<TrialSummary> listTrials(Project& project, qint64 experiment_id) {
  std::vector<TrialSummary> out;
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT id, number, source_file, angle_source FROM trials WHERE experiment_id = ? "
                                    "ORDER BY number, id"),
                     {experiment_id});
  while (q.next())
    out.push_back({q.value(0).toLongLong(), q.value(1).toInt(), q.value(2).toString(), q.value(3).toString()});
  return out;
}

namespace {
std::vector<results::Channel> loadChannels(Project& project, const QString& table, const QString& key, qint64 id) {
  std::vector<results::Channel> out;
  // Table and key names are ours, never user input.
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT name, unit, sample_rate_hz, start_time_s, sample_count, samples FROM %1 "
                                    "WHERE %2 = ? ORDER BY id")
                         .arg(table, key),
                     {id});
  while (q.next()) {
    results::Channel c;
    c.name = q.value(0).toString().toStdString();
    c.unit = q.value(1).toString().toStdString();
    c.sample_rate_hz = q.value(2).toDouble();
    c.start_time_s = q.value(3).toDouble();
    c.values = detail::decodeFloat64(q.value(5).toByteArray());
    if (static_cast<qint64>(c.values.size()) != q.value(4).toLongLong())
      throw DbError("channel '" + c.name + "' holds " + std::to_string(c.values.size()) + " samples, expected " +
                    std::to_string(q.value(4).toLongLong()));
    out.push_back(std::move(c));
  }
  return out;
}
}  // namespace

std::vector<results::Channel> loadTrialChannels(Project& project, qint64 trial_id) {
  return loadChannels(project, QStringLiteral("trial_channels"), QStringLiteral("trial_id"), trial_id);
}

std::vector<WearMeasurementSummary> listWearMeasurements(Project& project, qint64 experiment_id) {
  std::vector<WearMeasurementSummary> out;
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT id, kind, source_file, max_depth_m FROM wear_measurements "
                                    "WHERE experiment_id = ? ORDER BY id"),
                     {experiment_id});
  while (q.next())
    out.push_back({q.value(0).toLongLong(), q.value(1).toString(), q.value(2).toString(), q.value(3).toDouble()});
  return out;
}

SimulationInfo loadSimulation(Project& project, qint64 id) {
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT ifnull(study_id, 0), scheme_key, name, status, engine_version, log, "
                                    "study_json, solver_settings_json, ifnull(wall_time_s, 0) FROM simulations WHERE id = ?"),
                     {id});
  if (!q.next()) throw DbError("no simulation " + std::to_string(id));
  SimulationInfo s;
  s.id = id;
  s.study_id = q.value(0).toLongLong();
  s.scheme_key = q.value(1).toString();
  s.name = q.value(2).toString();
  s.status = q.value(3).toString();
  s.engine_version = q.value(4).toString();
  s.log = q.value(5).toString();
  s.study_json = q.value(6).toString().toUtf8();
  s.solver_settings_json = q.value(7).toString().toUtf8();
  s.wall_time_s = q.value(8).toDouble();
  return s;
}

std::vector<results::Channel> loadSimulationChannels(Project& project, qint64 simulation_id) {
  return loadChannels(project, QStringLiteral("simulation_channels"), QStringLiteral("simulation_id"), simulation_id);
}

std::vector<results::WearMap> loadWearMaps(Project& project, qint64 simulation_id) {
  std::vector<results::WearMap> out;
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT name, surface, rows, columns, depth_m FROM wear_maps WHERE simulation_id = ? "
                                    "ORDER BY id"),
                     {simulation_id});
  while (q.next()) {
    results::WearMap w;
    w.name = q.value(0).toString().toStdString();
    w.surface = q.value(1).toString().toStdString();
    w.rows = q.value(2).toInt();
    w.columns = q.value(3).toInt();
    w.depth_m = detail::decodeFloat64(q.value(4).toByteArray());
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace jw::db
