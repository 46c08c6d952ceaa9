#pragma once
// Simulations in a project: queued -> running -> done | failed | cancelled.
// A finished run (its channels, wear maps, wall time, log and status "done")
// is written in one transaction: after a crash the project holds either all
// of it or none of it (the simulation is then still "running" or "queued").
#include <QString>

#include <string>

#include "core/results/simulation_result.h"
#include "db/project.h"

namespace jw::db {

enum class SimulationStatus { Queued, Running, Done, Failed, Cancelled };
QString toString(SimulationStatus s);  // "queued", "running", "done", "failed", "cancelled"

struct SimulationRequest {
  qint64 study_id = 0;            // 0: not linked to a stored study
  QString scheme_key;             // "0".."3", or "" for the base study
  QString name;
  std::string study_json;         // the exact (scheme-resolved) study the engine runs
  QString engine_version;
  std::string solver_settings_json = "{}";
};

qint64 queueSimulation(Project& project, const SimulationRequest& request);  // status "queued"
void setSimulationStatus(Project& project, qint64 simulation_id, SimulationStatus status, const QString& log = {});
void saveFinishedSimulation(Project& project, qint64 simulation_id, const results::SimulationResult& result);

}  // namespace jw::db
