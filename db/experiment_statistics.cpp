#include "db/experiment_statistics.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/rssp/rssp_closed_form.h"
#include "core/signal/crank_resampling.h"
#include "core/study/rssp_geometry.h"
#include "db/project_items.h"
#include "db/study_store.h"

namespace jw::db {

std::vector<double> idealJointAcceleration(const rssp::RsspGeometry& g, const std::vector<double>& angle_rad,
                                           double omega_radps) {
  std::vector<double> out;
  out.reserve(angle_rad.size());
  for (double a : angle_rad) out.push_back(rssp::sliderKinematics(g, a, omega_radps).a_mps2);
  return out;
}

std::optional<rssp::RsspGeometry> experimentRsspGeometry(Project& project, qint64 experiment_id, QString* why) {
  const QString scheme = loadExperiment(project, experiment_id).scheme;
  const auto studies = listItems(project, ItemKind::Study);
  if (studies.empty()) {
    if (why) *why = QStringLiteral("the project has no study");
    return std::nullopt;
  }
  qint64 chosen = studies.front().id;
  bool withScheme = false;
  for (const auto& s : studies) {
    for (const auto& sc : listSchemes(project, s.id))
      if (!scheme.isEmpty() && sc.key == scheme) withScheme = true;
    if (withScheme) {
      chosen = s.id;
      break;
    }
  }
  const std::string stored = loadStudyJson(project, chosen).toStdString();
  const QString source = withScheme ? QStringLiteral("study %1, scheme %2").arg(chosen).arg(scheme)
                                    : QStringLiteral("study %1 (base)").arg(chosen);
  try {
    nlohmann::json resolved = nlohmann::json::parse(withScheme ? schemeStudyJson(stored, scheme.toStdString()) : stored);
    resolved.erase("schemes");
    const rssp::RsspGeometry g = study::readRsspGeometry(resolved);
    if (why) *why = source;
    return g;
  } catch (const std::exception& e) {  // invalid JSON, or not an RSSP the closed form describes
    if (why) *why = source + QStringLiteral(": ") + QString::fromStdString(e.what());
    return std::nullopt;
  }
}

namespace {

ExperimentCurve curveWith(Project& project, qint64 experiment_id, const std::optional<rssp::RsspGeometry>& geometry,
                          const std::string& channel, int points_per_rev, const signal::TrimOptions& trim) {
  ExperimentCurve out;
  out.scheme = loadExperiment(project, experiment_id).scheme;
  std::vector<signal::PhaseAverage> per_trial;
  double speed_sum = 0.0;
  for (const auto& t : listTrials(project, experiment_id)) {
    const auto channels = loadTrialChannels(project, t.id);
    const results::Channel *time = nullptr, *angle = nullptr, *accel = nullptr;
    for (const auto& c : channels) {
      if (c.name == "time_s") time = &c;
      if (c.name == "crank_angle_rad") angle = &c;
      if (c.name == channel) accel = &c;
    }
    if (!time || !angle || !accel)
      throw DbError("trial " + std::to_string(t.id) + " has no time_s, crank_angle_rad or " + channel + " channel");
    const auto unwrapped = signal::unwrapAngle(angle->values);
    const auto kept = signal::detectSteadyCrank(time->values, unwrapped, trim);
    const auto cycles = signal::resampleOnCrankAngle(unwrapped, accel->values, points_per_rev, kept.begin, kept.end);
    out.notes << QStringLiteral("trial %1: %2; %3 complete cycles; angle from %4")
                     .arg(t.number)
                     .arg(QString::fromStdString(kept.describe()))
                     .arg(cycles.cycles.size())
                     .arg(t.angle_source);
    if (cycles.cycles.empty()) continue;
    per_trial.push_back(signal::averageCycles(cycles));
    speed_sum += kept.steady_speed_radps;
  }
  if (per_trial.empty()) throw DbError("experiment " + std::to_string(experiment_id) + " has no complete steady cycle");
  out.average = signal::averageTrials(per_trial);
  out.steady_speed_radps = speed_sum / static_cast<double>(per_trial.size());
  if (geometry) out.ideal_mps2 = idealJointAcceleration(*geometry, out.average.angle_rad, out.steady_speed_radps);
  out.stats = signal::computeCurveStatistics(out.average.mean, geometry ? &out.ideal_mps2 : nullptr);
  return out;
}

}  // namespace

ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const std::string& channel,
                                int points_per_rev, const signal::TrimOptions& trim) {
  QString source;
  const auto g = experimentRsspGeometry(project, experiment_id, &source);
  ExperimentCurve out = curveWith(project, experiment_id, g, channel, points_per_rev, trim);
  out.notes << (g ? QStringLiteral("ideal curve: closed form with the geometry of %1").arg(source)
                  : QStringLiteral("no ideal curve (no MSD): %1").arg(source));
  return out;
}

ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const rssp::RsspGeometry& geometry,
                                const std::string& channel, int points_per_rev, const signal::TrimOptions& trim) {
  return curveWith(project, experiment_id, geometry, channel, points_per_rev, trim);
}

}  // namespace jw::db
