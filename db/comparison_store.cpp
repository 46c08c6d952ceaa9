#include "db/comparison_store.h"

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/io/rig_recording.h"
#include "db/project_items.h"
#include "db/sql_util.h"

namespace jw::db {

QByteArray comparisonStatisticsDocument(const std::vector<signal::StatisticsRow>& rows, const std::string& tableText,
                                        double fromDeg, double toDeg, int tab) {
  QJsonArray arr;
  for (const auto& r : rows)
    arr.append(QJsonObject{{"scheme", QString::fromStdString(r.scheme)},
                           {"source", QString::fromStdString(r.source)},
                           {"max_mps2", r.stats.max_mps2},
                           {"min_mps2", r.stats.min_mps2},
                           {"mean_abs_mps2", r.stats.mean_abs_mps2},
                           {"rms_mps2", r.stats.rms_mps2},
                           {"msd_from_ideal_m2ps4", std::isfinite(r.stats.msd_from_ideal_m2ps4)
                                                        ? QJsonValue(r.stats.msd_from_ideal_m2ps4)
                                                        : QJsonValue()}});
  const QJsonObject view{{"from_deg", fromDeg}, {"to_deg", toDeg}, {"tab", tab}};
  const QJsonObject doc{{"rows", arr}, {"table_text", QString::fromStdString(tableText)}, {"view", view}};
  return QJsonDocument(doc).toJson(QJsonDocument::Compact);
}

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

// ---- loop closure -----------------------------------------------------------

namespace jw::db {

ComparisonInfo loadComparison(Project& project, qint64 comparison_id) {
  QSqlQuery q = exec(project.db(),
                     QStringLiteral("SELECT id, name, ifnull(experiment_id, 0), statistics_json FROM comparisons WHERE id = ?"),
                     {comparison_id});
  if (!q.next()) throw DbError("no comparison " + std::to_string(comparison_id) + " in the project");
  ComparisonInfo c;
  c.id = q.value(0).toLongLong();
  c.name = q.value(1).toString();
  c.experiment_id = q.value(2).toLongLong();
  c.statistics_json = q.value(3).toString().toUtf8();
  c.simulation_ids = comparisonSimulations(project, comparison_id);
  return c;
}

void storeLoopClosure(Project& project, qint64 comparison_id, const QByteArray& report_json) {
  QJsonParseError err{};
  const QJsonDocument rep = QJsonDocument::fromJson(report_json, &err);
  if (err.error != QJsonParseError::NoError || !rep.isObject())
    throw DbError("the loop-closure report is not a JSON object: " + err.errorString().toStdString());
  QSqlDatabase d = project.db();
  project.transaction([&] {
    QSqlQuery q = exec(d, QStringLiteral("SELECT statistics_json FROM comparisons WHERE id = ?"), {comparison_id});
    if (!q.next()) throw DbError("no comparison " + std::to_string(comparison_id) + " in the project");
    const QByteArray old = q.value(0).toString().toUtf8();
    QJsonObject stats = QJsonDocument::fromJson(old).object();
    if (!old.trimmed().isEmpty() && !QJsonDocument::fromJson(old).isObject())
      throw DbError("comparison " + std::to_string(comparison_id) + " has statistics that are not a JSON object; not overwritten");
    stats.insert(QStringLiteral("loop_closure"), rep.object());
    exec(d, QStringLiteral("UPDATE comparisons SET statistics_json = ? WHERE id = ?"),
         {QString::fromUtf8(QJsonDocument(stats).toJson(QJsonDocument::Compact)), comparison_id});
  });
}

std::vector<analysis::MeasuredTrial> experimentTrials(Project& project, qint64 experiment_id, const std::string& channel) {
  std::vector<analysis::MeasuredTrial> out;
  for (const auto& t : listTrials(project, experiment_id)) {
    io::RigRecording rec;
    rec.file = QFileInfo(t.source_file).fileName().toStdString();
    io::RigTrial tr;
    tr.number = t.number;
    tr.angle_source = t.angle_source.toStdString();
    tr.channels = loadTrialChannels(project, t.id);
    rec.trials.push_back(std::move(tr));
    try {
      for (auto& m : analysis::trialsFromRecording(rec, channel)) out.push_back(std::move(m));
    } catch (const std::exception& e) {
      throw DbError("experiment " + std::to_string(experiment_id) + ", trial " + std::to_string(t.number) + ": " + e.what());
    }
  }
  if (out.empty()) throw DbError("experiment " + std::to_string(experiment_id) + " has no trials");
  return out;
}

LoopClosureInput loopClosureInput(Project& project, qint64 comparison_id, qint64 simulation_id, const std::string& channel) {
  const ComparisonInfo c = loadComparison(project, comparison_id);
  if (c.experiment_id <= 0)
    throw DbError("comparison " + std::to_string(comparison_id) + " has no experiment: nothing measured to explain");
  const ExperimentInfo e = loadExperiment(project, c.experiment_id);
  if (simulation_id == 0) {
    for (qint64 s : c.simulation_ids) {
      const SimulationInfo si = loadSimulation(project, s);
      if (si.status != QLatin1String("done")) continue;
      if (si.scheme_key == e.scheme) simulation_id = s;
      else if (simulation_id == 0 && si.scheme_key != QLatin1String("0")) simulation_id = s;
    }
    if (simulation_id == 0 && !c.simulation_ids.empty()) simulation_id = c.simulation_ids.back();
  }
  if (simulation_id == 0)
    throw DbError("comparison " + std::to_string(comparison_id) + " has no simulation: no study to explain against");
  return loopClosureInputFor(project, c.experiment_id, simulation_id, channel);
}

LoopClosureInput loopClosureInputFor(Project& project, qint64 experiment_id, qint64 simulation_id,
                                     const std::string& channel) {
  LoopClosureInput in;
  const ExperimentInfo e = loadExperiment(project, experiment_id);
  in.experiment_id = e.id;
  in.experiment_name = e.name;
  const SimulationInfo s = loadSimulation(project, simulation_id);
  if (s.status != QLatin1String("done"))
    throw DbError("simulation " + std::to_string(simulation_id) + " is " + s.status.toStdString() + ", not done");
  in.simulation_id = s.id;
  in.simulation_name = s.name;
  in.scheme_key = s.scheme_key;
  bool ok = false;
  const int scheme = s.scheme_key.toInt(&ok);
  QByteArray study;
  if (s.study_id > 0 && ok) {
    try {
      study = loadStudyJson(project, s.study_id);
    } catch (const DbError&) {
      study.clear();  // the study was deleted: the simulation's own resolved study
    }
  }
  if (!study.isEmpty()) {
    in.study_json = study.toStdString();
    in.scheme = scheme;
  } else {
    // The run's own (scheme-resolved) study, as a study with one empty scheme so
    // explain resolves it the same way.
    nlohmann::json doc = nlohmann::json::parse(s.study_json.toStdString(), nullptr, false);
    if (!doc.is_object()) throw DbError("simulation " + std::to_string(s.id) + " has no valid study JSON");
    const int key = ok ? scheme : 0;
    doc["schemes"] = {{std::to_string(key), {{"name", s.name.toStdString()}}}};
    in.study_json = doc.dump();
    in.scheme = key;
  }
  in.trials = experimentTrials(project, experiment_id, channel);
  return in;
}

}  // namespace jw::db
