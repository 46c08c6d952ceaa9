#include "db/default_project.h"

#include <QFile>
#include <QFileInfo>

#include <chrono>
#include <nlohmann/json.hpp>

#include "core/sim/driven_run.h"
#include "core/sim/result_channels.h"
#include "core/study/study.h"
#include "core/wear/wear_prediction.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "jw/version.h"

namespace jw::db {

QByteArray referenceStudyJson() {
  QFile f(QStringLiteral(":/studies/rssp-reference.json"));
  if (!f.open(QIODevice::ReadOnly)) throw DbError("the reference study resource is missing from jw_db");
  return f.readAll();
}

qint64 createDefaultProject(const QString& path) {
  if (QFileInfo::exists(path)) throw DbError(("'" + path + "' already exists; not overwritten").toStdString());
  auto project = Project::open(path);
  return addStudy(*project, QStringLiteral("RSSP reference platform"), referenceStudyJson(),
                  QStringLiteral("Reference study with schemes 0-3 (docs/model.md)"));
}

std::string RunOverrides::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  if (cycles > 0) j["cycles"] = cycles;
  if (settling_cycles >= 0) j["settling_cycles"] = settling_cycles;
  if (wear_hours > 0) j["wear_hours"] = wear_hours;
  return j.dump();
}

RunOverrides RunOverrides::fromJson(const std::string& json) {
  RunOverrides o;
  try {
    const auto j = nlohmann::json::parse(json.empty() ? std::string("{}") : json);
    if (j.contains("cycles") && j["cycles"].is_number_integer()) o.cycles = j["cycles"].get<int>();
    if (j.contains("settling_cycles") && j["settling_cycles"].is_number_integer())
      o.settling_cycles = j["settling_cycles"].get<int>();
    if (j.contains("wear_hours") && j["wear_hours"].is_number()) o.wear_hours = j["wear_hours"].get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw DbError(std::string("solver settings are not valid JSON: ") + e.what());
  }
  return o;
}

qint64 queueScheme(Project& project, qint64 study_id, const QString& scheme_key, const RunOverrides& overrides) {
  const QByteArray base = loadStudyJson(project, study_id);
  QString name = scheme_key;
  for (const auto& s : listSchemes(project, study_id))
    if (s.key == scheme_key) name = s.name;
  SimulationRequest r;
  r.study_id = study_id;
  r.scheme_key = scheme_key;
  r.name = overrides.wear_hours > 0 ? QStringLiteral("%1 + wear %2 h").arg(name).arg(overrides.wear_hours) : name;
  r.study_json = scheme_key.isEmpty() ? base.toStdString() : schemeStudyJson(base.toStdString(), scheme_key.toStdString());
  r.engine_version = QString::fromLatin1(jw::kEngineName);
  r.solver_settings_json = overrides.toJson();
  return queueSimulation(project, r);
}

ExecuteOutcome executeSimulation(Project& project, qint64 id, const ExecuteCallbacks& cb) {
  ExecuteOutcome out;
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  const SimulationInfo info = loadSimulation(project, id);
  setSimulationStatus(project, id, SimulationStatus::Running);
  sim::RunResult run;
  double fs = 0.0;
  std::vector<results::WearMap> wearMaps;
  std::string wearLog;
  try {
    const nlohmann::json doc = study::parseStudyJson(info.study_json.toStdString(), info.name.toStdString());
    const study::Study st = study::buildStudy(doc, std::nullopt);
    const RunOverrides o = RunOverrides::fromJson(info.solver_settings_json.toStdString());
    sim::RunOptions opt;
    if (o.cycles > 0) opt.cycles = o.cycles;
    if (o.settling_cycles >= 0) opt.settling_cycles = o.settling_cycles;
    // With a wear prediction the dynamics are the first 10 % of the progress.
    const double dynShare = o.wear_hours > 0 ? 0.1 : 1.0;
    if (cb.progress) opt.progress = [&](double f) { return cb.progress(dynShare * f); };
    opt.sample = cb.sample;
    fs = st.outputs.sample_rate_hz;
    run = sim::runStudy(st, opt);
    if (o.wear_hours > 0 && !run.cancelled) {
      wear::WearOptions wo;
      wo.hours = o.wear_hours;
      if (cb.progress) wo.progress = [&](double f, const std::string&) { return cb.progress(dynShare + (1 - dynShare) * f); };
      const wear::WearResult w = wear::predictWear(st, wo);
      if (w.cancelled) {
        run.cancelled = true;
      } else {
        wearMaps.push_back(wear::toWearMap(w.mesh, 181, 360));  // 1 deg: the wear track is a few degrees wide
        wearLog = QStringLiteral("wear over %1 h (%2 cycles, %3 simulated, %4 jumps): max depth %5 um, quadrants "
                                 "[%6, %7, %8, %9] um\n")
                      .arg(w.hours)
                      .arg(w.cycles)
                      .arg(w.simulated_cycles)
                      .arg(w.cycle_jumps)
                      .arg(w.max_depth_m * 1e6, 0, 'g', 4)
                      .arg(w.quadrant_max_depth_m[0] * 1e6, 0, 'g', 4)
                      .arg(w.quadrant_max_depth_m[1] * 1e6, 0, 'g', 4)
                      .arg(w.quadrant_max_depth_m[2] * 1e6, 0, 'g', 4)
                      .arg(w.quadrant_max_depth_m[3] * 1e6, 0, 'g', 4)
                      .toStdString();
      }
    }
  } catch (const std::exception& e) {
    out.status = SimulationStatus::Failed;
    out.message = QString::fromStdString(e.what());
    out.wall_time_s = elapsed();
    setSimulationStatus(project, id, SimulationStatus::Failed, out.message);
    return out;
  }
  out.wall_time_s = elapsed();
  if (run.cancelled) {
    out.status = SimulationStatus::Cancelled;
    out.message = QStringLiteral("cancelled after %1 s").arg(out.wall_time_s, 0, 'f', 2);
    setSimulationStatus(project, id, SimulationStatus::Cancelled, out.message);
    return out;
  }
  results::SimulationResult result = sim::toSimulationResult(run, fs);
  result.wear_maps = std::move(wearMaps);
  result.log = wearLog + result.log;
  saveFinishedSimulation(project, id, result);
  out.status = SimulationStatus::Done;
  out.message = QString::fromStdString(result.log);
  return out;
}

std::vector<qint64> simulateAllSchemes(Project& project, qint64 study_id, const RunOverrides& overrides) {
  std::vector<qint64> ids;
  for (const auto& s : listSchemes(project, study_id)) {
    const qint64 id = queueScheme(project, study_id, s.key, overrides);
    executeSimulation(project, id);
    ids.push_back(id);
  }
  return ids;
}

std::vector<DefaultRun> defaultProjectRuns(Project& project, qint64 study_id) {
  std::vector<DefaultRun> runs;
  for (const auto& s : listSchemes(project, study_id)) {
    DefaultRun r{s.key, {}};
    if (s.key == QLatin1String("2") || s.key == QLatin1String("3")) r.overrides.wear_hours = kDefaultWearHours;
    runs.push_back(r);
  }
  return runs;
}

std::vector<qint64> simulateDefaultRuns(Project& project, qint64 study_id) {
  std::vector<qint64> ids;
  for (const auto& r : defaultProjectRuns(project, study_id)) {
    const qint64 id = queueScheme(project, study_id, r.schemeKey, r.overrides);
    executeSimulation(project, id);
    ids.push_back(id);
  }
  return ids;
}

}  // namespace jw::db
