#pragma once
// The Table-7 statistics of an imported experiment: each trial trimmed of
// crank start/stop, resampled onto crank angle, averaged over its cycles, then
// over trials; compared with the ideal-joint curve (closed-form R-S-S-P
// kinematics at the measured steady crank speed).
#include <QString>
#include <QStringList>

#include <string>

#include "core/signal/accel_statistics.h"
#include "core/signal/crank_trimming.h"
#include "core/signal/phase_averaging.h"
#include "db/project.h"

namespace jw::db {

struct ExperimentCurve {
  QString scheme;
  signal::PhaseAverage average;    // over trials; stddev = spread between trials
  double steady_speed_radps = 0.0; // mean over trials
  std::vector<double> ideal_mps2;  // ideal-joint acceleration on the same grid
  signal::CurveStatistics stats;
  QStringList notes;               // per trial: trimming thresholds, cycles used, angle source
};

ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const std::string& channel = "accel_x_mps2",
                                int points_per_rev = 360, const signal::TrimOptions& trim = {});

// Ideal-joint slider acceleration on an angle grid at constant crank speed.
std::vector<double> idealJointAcceleration(const std::vector<double>& angle_rad, double omega_radps);

}  // namespace jw::db
