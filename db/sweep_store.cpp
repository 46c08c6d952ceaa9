#include "db/sweep_store.h"

#include <QSqlQuery>

#include <algorithm>
#include <cmath>
#include <set>

#include "db/simulation_store.h"
#include "db/sql_util.h"
#include "db/study_store.h"
#include "jw/version.h"

namespace jw::db {

using detail::exec;
using detail::scalar;
using json = nlohmann::json;

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

json parseOr(const QString& s, json fallback) {
  try {
    return json::parse(s.toStdString());
  } catch (...) {
    return fallback;
  }
}

std::string simulationTag(qint64 sweep_id, int run_index, int attempt) {
  return json{{"sweep_id", sweep_id}, {"run_index", run_index}, {"attempt", attempt}}.dump();
}

}  // namespace

SweepOpenResult openSweep(Project& p, const sweep::SweepDefinition& def, const std::vector<sweep::SweepRunSpec>& runs) {
  QSqlDatabase d = p.db();
  SweepOpenResult r;
  const QString hash = q(sweep::definitionHash(def));
  {
    QSqlQuery e = exec(d, QStringLiteral("SELECT id, study_id FROM sweeps WHERE project_id = ? AND definition_hash = ?"),
                       {p.projectId(), hash});
    if (e.next()) {
      r.sweep_id = e.value(0).toLongLong();
      r.study_id = e.value(1).toLongLong();
      return r;
    }
  }
  const QString studyText = q(def.study_doc.dump(2));
  const QVariant existing = scalar(d, QStringLiteral("SELECT id FROM studies WHERE project_id = ? AND study_json = ? ORDER BY id LIMIT 1"),
                                   {p.projectId(), studyText});
  r.study_id = existing.isValid() ? existing.toLongLong()
                                  : addStudy(p, q(def.study_doc.value("name", def.name)), studyText.toUtf8(),
                                             QStringLiteral("base study of sweep '%1'").arg(q(def.name)));
  p.transaction([&] {
    exec(d, QStringLiteral("INSERT INTO sweeps (project_id, study_id, name, definition_hash, definition_json, design, run_count, "
                           "created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
         {p.projectId(), r.study_id, q(def.name), hash, q(sweep::canonicalDefinition(def).dump(2)),
          def.design.type == sweep::SweepDesign::Type::FullFactorial ? QStringLiteral("full_factorial") : QStringLiteral("latin_hypercube"),
          static_cast<qint64>(runs.size()), detail::nowIso()});
    r.sweep_id = scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
    QSqlQuery ins(d);
    ins.prepare(QStringLiteral("INSERT INTO sweep_runs (sweep_id, run_index, parameters_json, status) VALUES (?, ?, ?, 'pending')"));
    for (const auto& run : runs) {
      ins.addBindValue(r.sweep_id);
      ins.addBindValue(run.index);
      ins.addBindValue(q(sweep::runParametersJson(def, run).dump()));
      if (!ins.exec()) throw DbError("cannot store the sweep's runs");
    }
  });
  r.created = true;
  return r;
}

int recoverInterruptedRuns(Project& p, qint64 sweep_id) {
  QSqlDatabase d = p.db();
  int reset = 0;
  p.transaction([&] {
    QSqlQuery u = exec(d, QStringLiteral("UPDATE sweep_runs SET status = 'pending', worker = '' WHERE sweep_id = ? AND status = 'running'"),
                       {sweep_id});
    reset = u.numRowsAffected();
    // Simulations of this sweep no run links to: written by a sweep that stopped between the two writes.
    exec(d, QStringLiteral("DELETE FROM simulations WHERE json_extract(solver_settings_json, '$.sweep_id') = ? AND id NOT IN "
                           "(SELECT simulation_id FROM sweep_runs WHERE sweep_id = ? AND simulation_id IS NOT NULL)"),
         {sweep_id, sweep_id});
  });
  return reset;
}

std::vector<int> runsToDo(Project& p, qint64 sweep_id, bool retry_failed) {
  std::vector<int> out;
  QSqlQuery s = exec(p.db(),
                     retry_failed ? QStringLiteral("SELECT run_index FROM sweep_runs WHERE sweep_id = ? AND status IN ('pending', 'failed') ORDER BY run_index")
                                  : QStringLiteral("SELECT run_index FROM sweep_runs WHERE sweep_id = ? AND status = 'pending' ORDER BY run_index"),
                     {sweep_id});
  while (s.next()) out.push_back(s.value(0).toInt());
  return out;
}

void markRunIssued(Project& p, qint64 sweep_id, int run_index, const QString& worker) {
  p.transaction([&] {
    exec(p.db(), QStringLiteral("UPDATE sweep_runs SET status = 'running', attempts = attempts + 1, worker = ? "
                                "WHERE sweep_id = ? AND run_index = ? AND status IN ('pending', 'failed', 'running')"),
         {detail::text(worker), sweep_id, run_index});
  });
}

void markRunPending(Project& p, qint64 sweep_id, int run_index, bool cancelled) {
  p.transaction([&] {
    exec(p.db(), QStringLiteral("UPDATE sweep_runs SET status = 'pending', worker = '', attempts = max(attempts - ?, 0) "
                                "WHERE sweep_id = ? AND run_index = ? AND status = 'running'"),
         {cancelled ? 1 : 0, sweep_id, run_index});
  });
}

qint64 saveSweepOutcome(Project& p, qint64 sweep_id, const sweep::SweepTask& task, const sweep::SweepOutcome& o,
                        const QString& name) {
  QSqlDatabase d = p.db();
  const QString status = scalar(d, QStringLiteral("SELECT status FROM sweep_runs WHERE sweep_id = ? AND run_index = ?"),
                                {sweep_id, task.run_index}).toString();
  if (status.isEmpty()) throw DbError("sweep " + std::to_string(sweep_id) + " has no run " + std::to_string(task.run_index));
  if (status == QLatin1String("done")) return 0;  // a late duplicate (e.g. from a worker presumed lost)
  SimulationRequest req;
  req.study_id = scalar(d, QStringLiteral("SELECT study_id FROM sweeps WHERE id = ?"), {sweep_id}).toLongLong();
  req.name = name;
  req.study_json = task.study.dump(2);
  req.engine_version = QString::fromLatin1(jw::kVersion);
  req.solver_settings_json = simulationTag(sweep_id, task.run_index, task.attempt);
  // Three commits: the simulation, its results (saveFinishedSimulation: all or nothing), then the
  // link. A stop in between leaves an unlinked simulation that recoverInterruptedRuns deletes.
  const qint64 sim = queueSimulation(p, req);
  if (o.ok) {
    saveFinishedSimulation(p, sim, o.result);
  } else {
    setSimulationStatus(p, sim, SimulationStatus::Failed, q(o.error));
  }
  p.transaction([&] {
    exec(d, QStringLiteral("UPDATE sweep_runs SET status = ?, simulation_id = ?, outputs_json = ?, error = ?, worker = ?, "
                           "wall_time_s = ?, finished_at = ? WHERE sweep_id = ? AND run_index = ?"),
         {o.ok ? QStringLiteral("done") : QStringLiteral("failed"), sim, q(o.outputs.dump()), detail::text(q(o.error)),
          detail::text(q(o.worker)), o.result.wall_time_s, detail::nowIso(), sweep_id, task.run_index});
  });
  return sim;
}

SweepCounts sweepCounts(Project& p, qint64 sweep_id) {
  SweepCounts c;
  QSqlQuery s = exec(p.db(), QStringLiteral("SELECT status, count(*) FROM sweep_runs WHERE sweep_id = ? GROUP BY status"), {sweep_id});
  while (s.next()) {
    const QString st = s.value(0).toString();
    const int n = s.value(1).toInt();
    c.total += n;
    if (st == QLatin1String("done")) c.done = n;
    else if (st == QLatin1String("failed")) c.failed = n;
    else if (st == QLatin1String("pending")) c.pending = n;
    else if (st == QLatin1String("running")) c.running = n;
  }
  return c;
}

std::vector<SweepSummary> listSweeps(Project& p) {
  std::vector<SweepSummary> out;
  QSqlQuery s = exec(p.db(), QStringLiteral("SELECT id, study_id, name, design, definition_hash, created_at FROM sweeps "
                                            "WHERE project_id = ? ORDER BY id"),
                     {p.projectId()});
  while (s.next()) {
    SweepSummary x;
    x.id = s.value(0).toLongLong();
    x.study_id = s.value(1).toLongLong();
    x.name = s.value(2).toString();
    x.design = s.value(3).toString();
    x.definition_hash = s.value(4).toString();
    x.created_at = s.value(5).toString();
    out.push_back(x);
  }
  for (auto& x : out) x.counts = sweepCounts(p, x.id);
  return out;
}

std::string loadSweepDefinitionJson(Project& p, qint64 sweep_id) {
  const QVariant v = scalar(p.db(), QStringLiteral("SELECT definition_json FROM sweeps WHERE id = ?"), {sweep_id});
  if (!v.isValid()) throw DbError("no sweep " + std::to_string(sweep_id));
  return v.toString().toStdString();
}

sweep::SweepTable loadSweepTable(Project& p, qint64 sweep_id) {
  sweep::SweepTable t;
  t.sweep_id = sweep_id;
  const json def = parseOr(q(loadSweepDefinitionJson(p, sweep_id)), json::object());
  t.name = def.value("name", "");
  for (const auto& pj : def.value("parameters", json::array())) {
    t.parameter_names.push_back(pj.value("name", ""));
    t.parameter_pointers.push_back(pj.value("pointer", ""));
  }
  std::vector<json> outputs;
  std::set<std::string> present;
  QSqlQuery s = exec(p.db(), QStringLiteral("SELECT run_index, simulation_id, status, error, attempts, parameters_json, outputs_json "
                                            "FROM sweep_runs WHERE sweep_id = ? ORDER BY run_index"),
                     {sweep_id});
  while (s.next()) {
    sweep::SweepTable::Row r;
    r.run_index = s.value(0).toInt();
    r.simulation_id = s.value(1).isNull() ? 0 : s.value(1).toLongLong();
    r.status = s.value(2).toString().toStdString();
    r.error = s.value(3).toString().toStdString();
    r.attempts = s.value(4).toInt();
    const json params = parseOr(s.value(5).toString(), json::object());
    for (const auto& n : t.parameter_names) r.parameters.push_back(params.contains(n) ? params[n] : json());
    outputs.push_back(parseOr(s.value(6).toString(), json::object()));
    for (const auto& [k, v] : outputs.back().items()) present.insert(k);
    t.rows.push_back(std::move(r));
  }
  for (const auto& n : sweep::outputNames())
    if (present.count(n)) t.output_names.push_back(n);
  for (const auto& n : present)  // outputs this build does not know, after the known ones
    if (std::find(t.output_names.begin(), t.output_names.end(), n) == t.output_names.end()) t.output_names.push_back(n);
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    for (const auto& n : t.output_names) {
      const json& o = outputs[i];
      t.rows[i].outputs.push_back(o.contains(n) && o[n].is_number() ? o[n].get<double>() : NAN);
    }
  return t;
}

}  // namespace jw::db
