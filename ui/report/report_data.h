#pragma once
// Everything a report prints, gathered from one comparison stored in a project:
// the comparison's experiment and simulations as the database holds them, the
// curves over one crank cycle, the Table-7 rows (as stored with the comparison,
// or computed when the comparison stored none), the wear maps with their
// quadrant depths against the measured ones, and the loop-closure block (and its
// curves) when the comparison's statistics JSON carries one. The curves, residuals
// and wear quadrants come from ui::buildComparison (the comparison view's code).
// Reads only; no widgets. Every number the report prints is in here, so the
// summary page and the body cannot disagree.
#include <QColor>
#include <QDateTime>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <array>
#include <optional>
#include <vector>

#include "core/analysis/explain.h"
#include "core/results/simulation_result.h"
#include "core/signal/accel_statistics.h"
#include "db/project.h"
#include "db/project_items.h"

namespace jw::report {

// One study parameter: its path in the study JSON ("joints.C.radial_clearance_m"),
// the unit its name carries ("m"), and its value as printed.
struct Parameter {
  QString path, unit, value;
};

// Flattens a study JSON into parameters, sorted by path; descriptions are left out.
std::vector<Parameter> flattenStudy(const QByteArray& studyJson);
// The unit spelled by a key's suffix: "_m" -> "m", "_mps2" -> "m/s^2", ... ; "1" for a
// plain number (dimensionless), "" for text.
QString unitOfKey(const QString& key, bool numeric);

// One row of a parameter table: a parameter and its value in each of several studies
// ("" where a study lacks it).
struct ParameterRow {
  QString path, unit;
  std::vector<QString> values;
  bool differs = false;  // not every value is the same
};
// The union of the parameter lists, sorted by path; with onlyDiffering, just the rows
// whose values differ (what the report's body shows; the appendix shows them all).
std::vector<ParameterRow> parameterTable(const std::vector<std::vector<Parameter>>& perStudy, bool onlyDiffering);

struct SimulationPart {
  db::SimulationInfo info;
  std::vector<Parameter> parameters;
  QString studyName;  // the study JSON's "name" (the rig it models)
  std::vector<results::WearMap> wearMaps;
  int socketMap = -1;  // index into wearMaps of the socket map the comparison shows; -1 without one
  double maxDepth_m = NAN;  // of that map (report::maxDepth_m); NaN without one
  std::array<double, 4> quadrantMax_m{NAN, NAN, NAN, NAN};  // of that map; NaN without one
};

struct MeasuredPart {
  db::ExperimentInfo info;
  std::vector<db::TrialSummary> trials;
  QStringList processing;  // trimming, cycles, angle source per trial; averaging
  std::vector<db::WearMeasurementSummary> wear;
  std::array<double, 4> quadrantMax_m{NAN, NAN, NAN, NAN};  // from a "regions" measurement; NaN where not measured
  double maxDepth_m = NAN;
};

// One plotted curve over a crank cycle.
struct Series {
  QString label;
  QString kind;  // "ideal", "experiment", "simulation", "residual"
  QString schemeKey;
  qint64 id = 0;
  QColor colour;
  bool dashed = false;
  std::vector<double> angle_deg;
  std::vector<double> accel_mps2;   // for "residual": measured (or simulated) minus reference
  std::vector<double> spread_mps2;  // experiment: standard deviation between trials
  double rms_mps2 = NAN;  // residual: its RMS over the cycle (core's Table-7 rms of the residual curve)
};

struct StatisticsRow {
  QString scheme, source;  // source: "experiment 3", "simulation 7"
  signal::CurveStatistics stats;
};

struct ReportData {
  qint64 comparisonId = 0;
  QString comparisonName, comparisonCreated, comparisonNotes;
  QString projectPath;
  QDateTime generated;
  QString engineVersion;  // of this program (jw::kVersion)
  std::vector<SimulationPart> simulations;
  std::optional<MeasuredPart> measured;
  std::vector<Series> accel;      // the reference first
  std::vector<Series> residuals;  // measured - simulation, or simulation - reference; id = the simulation's
  std::vector<StatisticsRow> rows;
  bool rowsFromDatabase = false;  // true: the rows are the ones stored with the comparison
  std::vector<signal::StatisticsChange> changes;  // % change rows: core's rule (signal::tableChanges)
  bool referenceRig = false;  // the comparison is of the paper's rig: the paper's figures beside ours
  QJsonObject loopClosure;  // the explain block (rms_before_mps2, ...), empty if none
  analysis::LoopClosureCurves loopClosureCurves;  // its ["curves"]: before/after residual curves; empty if none
  QStringList notes;        // what was missing or skipped
  double crankSpeed_rpm = 60.0;
};

// Throws db::DbError if the comparison does not exist.
ReportData gatherReport(db::Project& project, qint64 comparisonId);

}  // namespace jw::report
