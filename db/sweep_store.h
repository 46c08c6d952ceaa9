#pragma once
// Sweeps (design studies) in a project: the sweep's canonical definition and
// one row per run (resources/schema/003_sweeps.sql). A finished run is a
// simulation like any other (study JSON, channels, wear maps, log), linked
// from its sweep_runs row, so the workbench opens it by simulation id.
//
// Resume: openSweep finds a sweep by its definition hash; recoverInterruptedRuns
// hands back runs a stopped or crashed sweep left "running" and deletes
// simulations of the sweep that were written but never linked (a crash between
// the two writes); runsToDo then lists only what is not done. One writer per
// sweep at a time (the sweep command's rank 0 / main thread).
#include <QString>

#include <string>
#include <vector>

#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_run.h"
#include "core/sweep/sweep_table.h"
#include "db/project.h"

namespace jw::db {

struct SweepOpenResult {
  qint64 sweep_id = 0;
  qint64 study_id = 0;
  bool created = false;  // false: the same definition was already in the project (resume)
};

// Finds the sweep with def's definition hash, or stores def (and its base
// study, unless an identical study is already stored) with every run pending.
SweepOpenResult openSweep(Project& project, const sweep::SweepDefinition& def, const std::vector<sweep::SweepRunSpec>& runs);

// Runs left "running" go back to "pending"; unlinked simulations of the sweep are deleted. Returns the runs handed back.
int recoverInterruptedRuns(Project& project, qint64 sweep_id);

// Run indices still to do: pending (and failed, if retry_failed), by index.
std::vector<int> runsToDo(Project& project, qint64 sweep_id, bool retry_failed = false);

void markRunIssued(Project& project, qint64 sweep_id, int run_index, const QString& worker);  // running, attempts + 1
// Handed back (a lost worker's run); cancelled = true: the run was stopped before it finished and
// its hand-out is not counted as an attempt.
void markRunPending(Project& project, qint64 sweep_id, int run_index, bool cancelled = false);

// Stores a run's outcome: a done simulation with its results and the run's
// outputs, or a failed simulation with its error. A run already done is left
// as it is (a late duplicate result is dropped): returns 0 then, else the simulation id.
qint64 saveSweepOutcome(Project& project, qint64 sweep_id, const sweep::SweepTask& task, const sweep::SweepOutcome& outcome,
                        const QString& simulation_name);

struct SweepCounts {
  int total = 0, done = 0, failed = 0, pending = 0, running = 0;
};
SweepCounts sweepCounts(Project& project, qint64 sweep_id);

struct SweepSummary {
  qint64 id = 0;
  qint64 study_id = 0;
  QString name, design, definition_hash, created_at;
  SweepCounts counts;
};
std::vector<SweepSummary> listSweeps(Project& project);  // by id
std::string loadSweepDefinitionJson(Project& project, qint64 sweep_id);

// The results table: one row per run (by run index) with its varied
// parameters and outputs; the data behind the CSV export and the workbench's
// output-against-parameter plot.
sweep::SweepTable loadSweepTable(Project& project, qint64 sweep_id);

}  // namespace jw::db
