#pragma once
// The default project's demo experiment: for schemes 1-3, three trials of the
// synthetic rig (core/analysis/synthetic_rig: the engine with a small drive
// speed ripple the study does not declare, plus sensor noise), imported through
// the normal import path as experiments named "Synthetic rig, scheme N (demo)"
// whose notes and metadata say they are synthetic, and one stored comparison
// per scheme against the matching simulations. A new user opens a complete
// comparison, and `explain` has a real effect to find.
#include <QByteArray>
#include <QString>

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/analysis/synthetic_rig.h"
#include "db/project.h"

namespace jw::db {

// The schemes that get a demo experiment.
std::vector<int> demoSchemes();

// The undeclared effect of the demo rig: a 2nd-order crank speed ripple of 6 %
// (explain finds it on schemes 2 and 3; on scheme 1, 0.01 mm clearance, the
// impacts move the response more than the ripple does, and explain says so).
nlohmann::json demoRigEffects();

// Everything makeSyntheticRig needs for scheme's demo trials (deterministic:
// fixed noise seeds), so the trials can be regenerated independently.
analysis::SyntheticRigOptions demoRigOptions(int scheme);

QString demoExperimentName(int scheme);  // "Synthetic rig, scheme 2 (demo)"

// Log lines of a long step; returning false cancels before the next engine run
// (what is already stored stays whole: each experiment is one transaction).
using DemoLog = std::function<bool(const QString&)>;

// Generates and imports the demo trials of every demo scheme; returns the
// experiment ids in scheme order. study_id: the stored study the rig runs.
std::vector<qint64> addDemoExperiments(Project& project, qint64 study_id, const DemoLog& log = {});

// The statistics JSON the workbench's Save Comparison writes (rows of Table 7,
// table_text, view) for an experiment against simulations (scheme 0 among
// them is the reference curve, as in the comparison view).
QByteArray comparisonStatisticsJson(Project& project, qint64 experiment_id, const std::vector<qint64>& simulation_ids);

// One comparison per demo experiment against the done simulation of its scheme
// and of scheme 0 (the reference), named after the experiment. Returns the ids.
std::vector<qint64> addDemoComparisons(Project& project, const std::vector<qint64>& experiment_ids,
                                       const std::vector<qint64>& simulation_ids);

struct DemoProject {
  qint64 study_id = 0;
  std::vector<qint64> simulation_ids, experiment_ids, comparison_ids;
};

// createDefaultProject, every scheme simulated and stored, the demo
// experiments and their comparisons (`jointwear-cli demo-project`).
DemoProject createDemoProject(const QString& path, const DemoLog& log = {});

}  // namespace jw::db
