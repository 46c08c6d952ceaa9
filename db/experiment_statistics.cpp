#include "db/experiment_statistics.h"

#include <cmath>

#include "core/rssp/rssp_closed_form.h"
#include "core/signal/crank_resampling.h"
#include "db/project_items.h"

namespace jw::db {

std::vector<double> idealJointAcceleration(const std::vector<double>& angle_rad, double omega_radps) {
  std::vector<double> out;
  const rssp::RsspGeometry g;
  for (double a : angle_rad) out.push_back(rssp::sliderKinematics(g, a, omega_radps).a_mps2);
  return out;
}

ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const std::string& channel,
                                int points_per_rev, const signal::TrimOptions& trim) {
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
  out.ideal_mps2 = idealJointAcceleration(out.average.angle_rad, out.steady_speed_radps);
  out.stats = signal::computeCurveStatistics(out.average.mean, &out.ideal_mps2);
  return out;
}

}  // namespace jw::db
