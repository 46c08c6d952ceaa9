#pragma once
// The project a new user starts with, and running stored simulations.
//
// createDefaultProject: the reference study (:/studies/rssp-reference.json)
// stored once, with its four schemes "0".."3" listed in study_schemes.
// simulateAllSchemes then runs each scheme once and stores it, so a new
// project opens on the clearance curves against the ideal-joint one. Used by
// `jointwear-cli demo-project` and by the GUI on first start (the GUI runs the
// same queueScheme/executeSimulation pair on worker threads).
#include <QByteArray>
#include <QString>

#include <functional>
#include <string>
#include <vector>

#include "core/sim/run_result.h"
#include "db/project.h"
#include "db/simulation_store.h"

namespace jw::db {

// Creates the project file at path; throws DbError if path already exists
// (never overwrites work) or cannot be written. Returns the study id.
qint64 createDefaultProject(const QString& path);

// The reference study JSON compiled into jw_db.
QByteArray referenceStudyJson();

// Solver overrides stored with a simulation (its solver_settings_json) and
// applied when it runs; absent fields keep the study's own settings.
struct RunOverrides {
  int cycles = 0;           // recorded crank cycles; 0 = the study's solver.cycles
  int settling_cycles = -1; // -1 = the study's solver.settling_cycles
  // > 0: after the dynamics, predict the shell's Archard wear over this many hours
  // (core/wear: worn geometry fed back, cycle jump) and store its wear map.
  double wear_hours = 0.0;
  std::string toJson() const;
  static RunOverrides fromJson(const std::string& json);
};

// Stores a "queued" simulation of scheme `scheme_key` of stored study
// `study_id` (the scheme-resolved study JSON is what will run). Throws DbError.
qint64 queueScheme(Project& project, qint64 study_id, const QString& scheme_key, const RunOverrides& overrides = {});

struct ExecuteCallbacks {
  std::function<bool(double fraction)> progress;           // false cancels (within one solver step)
  std::function<void(const sim::RunResult& partial)> sample;  // each recorded sample, for live views
};

struct ExecuteOutcome {
  SimulationStatus status = SimulationStatus::Failed;  // Done, Failed or Cancelled
  QString message;                                     // the reason for Failed; the solver summary for Done
  double wall_time_s = 0.0;
};

// Runs a queued simulation on the calling thread with this thread's Project:
// status "running", then either every channel and "done" in one transaction
// (saveFinishedSimulation), or "cancelled" / "failed" with nothing else
// stored. Never throws for an engine or study error: that is a "failed" run.
ExecuteOutcome executeSimulation(Project& project, qint64 simulation_id, const ExecuteCallbacks& callbacks = {});

// Queues and runs every scheme of the study in key order; returns the simulation ids.
std::vector<qint64> simulateAllSchemes(Project& project, qint64 study_id, const RunOverrides& overrides = {});

// The runs a new project starts with: every scheme once, schemes "2" and "3"
// (uncoated and coated: the paper's pair) with a 7.5 h wear prediction on top of
// their dynamics, so that the wear maps show on first open (about 4 s each).
inline constexpr double kDefaultWearHours = 7.5;
struct DefaultRun {
  QString schemeKey;
  RunOverrides overrides;
};
std::vector<DefaultRun> defaultProjectRuns(Project& project, qint64 study_id);
// Queues and runs defaultProjectRuns in order; returns the simulation ids.
std::vector<qint64> simulateDefaultRuns(Project& project, qint64 study_id);

}  // namespace jw::db
