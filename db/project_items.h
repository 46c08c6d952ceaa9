#pragma once
// Read API for the project tree and the views: what a project holds, by kind,
// and the sample channels of a trial or a simulation. All reads are plain
// SELECTs on the calling thread's Project.
#include <QByteArray>
#include <QString>

#include <vector>

#include "core/results/simulation_result.h"
#include "db/project.h"

namespace jw::db {

enum class ItemKind { Study, Experiment, Simulation, Comparison, Report, Sweep };
QString toString(ItemKind k);  // "study", "experiment", ...
QString tableOf(ItemKind k);   // "studies", "experiments", ... (the item's table)

struct ItemSummary {
  qint64 id = 0;
  ItemKind kind = ItemKind::Study;
  QString name;
  QString detail;  // study: "4 schemes"; experiment: "scheme 2, rig RSSP-1, 3 trials";
                   // simulation: "scheme 2, done"; comparison: "experiment 1, 2 simulations";
                   // sweep: "12 runs, full_factorial"
};

std::vector<ItemSummary> listItems(Project& project, ItemKind kind);  // by id

struct SchemeSummary {
  QString key;  // "0".."3"
  QString name;
  QString description;
};
std::vector<SchemeSummary> listSchemes(Project& project, qint64 study_id);
QByteArray loadStudyJson(Project& project, qint64 study_id);  // as stored, with its schemes

struct ExperimentInfo {
  qint64 id = 0;
  QString name, rig, scheme, date, operator_name, notes;
  QByteArray metadata_json;  // every metadata line of the imported files
};
ExperimentInfo loadExperiment(Project& project, qint64 experiment_id);

struct TrialSummary {
  qint64 id = 0;
  int number = 0;
  QString source_file;
  QString angle_source;  // how the crank angle was obtained
};
std::vector<TrialSummary> listTrials(Project& project, qint64 experiment_id);
std::vector<results::Channel> loadTrialChannels(Project& project, qint64 trial_id);

struct WearMeasurementSummary {
  qint64 id = 0;
  QString kind;  // "regions" or "height_map"
  QString source_file;
  double max_depth_m = 0.0;
};
std::vector<WearMeasurementSummary> listWearMeasurements(Project& project, qint64 experiment_id);

struct SimulationInfo {
  qint64 id = 0;
  qint64 study_id = 0;
  QString scheme_key, name, status, engine_version, log;
  QByteArray study_json, solver_settings_json;
  double wall_time_s = 0.0;
};
SimulationInfo loadSimulation(Project& project, qint64 simulation_id);
std::vector<results::Channel> loadSimulationChannels(Project& project, qint64 simulation_id);
std::vector<results::WearMap> loadWearMaps(Project& project, qint64 simulation_id);

}  // namespace jw::db
