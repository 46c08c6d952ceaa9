#pragma once
// The Table-7 statistics of an imported experiment: each trial trimmed of
// crank start/stop, resampled onto crank angle, averaged over its cycles, then
// over trials; compared with the ideal-joint curve (closed-form R-S-S-P
// kinematics at the measured steady crank speed, with the geometry of the
// study the experiment belongs to).
#include <QString>
#include <QStringList>

#include <optional>
#include <string>

#include "core/rssp/rssp_closed_form.h"
#include "core/signal/accel_statistics.h"
#include "core/signal/crank_trimming.h"
#include "core/signal/phase_averaging.h"
#include "db/project.h"

namespace jw::db {

struct ExperimentCurve {
  QString scheme;
  signal::PhaseAverage average;    // over trials; stddev = spread between trials
  double steady_speed_radps = 0.0; // mean over trials
  std::vector<double> ideal_mps2;  // ideal-joint acceleration on the same grid; empty without a geometry
  signal::CurveStatistics stats;   // msd_from_ideal_m2ps4 NaN without a geometry
  QStringList notes;               // per trial: trimming thresholds, cycles used, angle source; then the ideal curve's source
};

// The ideal curve from the experiment's own study (experimentRsspGeometry);
// without one (no study in the project, or not an RSSP) no MSD, and a note says why.
ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const std::string& channel = "accel_x_mps2",
                                int points_per_rev = 360, const signal::TrimOptions& trim = {});
// The ideal curve from the geometry given (e.g. the study shown beside the experiment).
ExperimentCurve experimentCurve(Project& project, qint64 experiment_id, const rssp::RsspGeometry& geometry,
                                const std::string& channel = "accel_x_mps2", int points_per_rev = 360,
                                const signal::TrimOptions& trim = {});

// The geometry of the study an experiment was measured on. Experiments store
// only a scheme key, so: the project's first stored study that has that scheme,
// resolved with it; else the project's first study as stored (its base).
// nullopt when the project has no study or that study is not an RSSP the
// closed form describes; *why (if given) then says which, and otherwise names
// the study and scheme used.
std::optional<rssp::RsspGeometry> experimentRsspGeometry(Project& project, qint64 experiment_id, QString* why = nullptr);

// Ideal-joint slider acceleration of geometry g on an angle grid at constant crank speed.
std::vector<double> idealJointAcceleration(const rssp::RsspGeometry& g, const std::vector<double>& angle_rad,
                                           double omega_radps);

}  // namespace jw::db
