#pragma once
// What the comparison view and the report show, gathered from the project database and core: the
// curves of an experiment (mean with the trial spread) and of simulations over one
// crank cycle, the reference (ideal-joint) curve, residuals and the Table-7
// statistics. Everything here is read or computed by db/core functions; the view
// and the report only draw it. Compiled into jw_report (no widgets), which jw_ui links.
#include <QColor>
#include <QString>
#include <QStringList>

#include <array>
#include <cmath>
#include <vector>

#include "core/results/simulation_result.h"
#include "core/signal/accel_statistics.h"
#include "db/project.h"

namespace jw::ui {

struct ComparisonSelection {
  qint64 experimentId = 0;            // 0: none
  std::vector<qint64> simulationIds;  // shown in this order
};

struct SourceCurves {
  QString label;      // legend text
  QString kind;       // "ideal", "simulation", "experiment"
  QString schemeKey;  // "0".."3", "" if unknown
  qint64 id = 0;
  QColor colour;
  bool dashed = false;
  std::vector<double> angle_deg;
  std::vector<double> accel_mps2, disp_m, vel_mps;  // empty when the source lacks the quantity
  std::vector<double> accelSpread_mps2;             // experiment: spread between trials
  // Experiment: how the mean was formed (the importer's and trimmer's notes, trials averaged,
  // mean steady crank speed), for the report's provenance.
  QStringList processingNotes;
  int trialsAveraged = 0;
  double steadySpeed_radps = 0.0;
};

struct ResidualCurve {
  QString label;
  QColor colour;
  std::vector<double> angle_deg, residual_mps2;
};

struct ShellWearMap {
  QString label;      // "Scheme 3: 0.25 mm clearance + PTFE coating (sim 7)"
  QString schemeKey;
  qint64 simulationId = 0;
  results::WearMap map;
  std::array<double, 4> quadrantMax_m{NAN, NAN, NAN, NAN};
};

struct ComparisonData {
  std::vector<SourceCurves> sources;  // the reference first
  std::vector<ResidualCurve> residuals;
  std::vector<signal::StatisticsRow> rows;
  std::vector<signal::StatisticsChange> changes;  // % change rows: core's rule (signal::tableChanges)
  bool referenceRig = false;  // the study shown is the paper's rig: the paper's figures go beside ours
  QString tableText;  // core's plain-text Table 7
  QStringList notes;  // what was used, what was missing
  // The socket wear maps of the selected simulations (one per simulation that has one, in
  // selection order: e.g. uncoated and coated side by side) and the rig's measured quadrant
  // depths (NaN where not measured), for the 3D view and the quadrant table.
  std::vector<ShellWearMap> shellMaps;
  std::array<double, 4> measuredQuadrantMax_m{NAN, NAN, NAN, NAN};
  QString measuredWearSource;  // the wear-measurement file, "" without one
  double shellRadius_m = 0.01025;
  double crankSpeed_rpm = 60.0;
};

// The colour of a scheme everywhere in the workbench (legend, table, runs).
QColor schemeColour(const QString& schemeKey, bool measured = false);

ComparisonData buildComparison(db::Project& project, const ComparisonSelection& selection);

// What a project shows on open: ui/comparison_defaults.h (jw_ui).

// Maximum depth per quadrant of the shell around its x axis (azimuth atan2(z, y)
// from +y towards +z: [0,90), [90,180), [180,270), [270,360) degrees) of a map
// stored on the polar/azimuth grid about the socket's z axis.
std::array<double, 4> quadrantMaxDepth_m(const results::WearMap& map);
// The quadrant depths of an experiment's "regions" wear measurements (NaN where none).
std::array<double, 4> measuredQuadrantDepths_m(db::Project& project, qint64 experimentId, QString* sourceFile = nullptr);

// Whether a study JSON is the paper's rig: its geometry and crank speed
// (study::isPaperRig, core/study/paper_rig.h), not its name.
bool isReferenceStudy(const QByteArray& studyJson);

// Table 7 as CSV (header, rows, change rows; change rows name what they compare, and
// carry the paper's MSD change where it has one).
QString statisticsCsv(const ComparisonData& data);

}  // namespace jw::ui
