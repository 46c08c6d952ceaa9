#pragma once
// Page 1 of a report: what was compared and the key figures, taken from ReportData
// (never recomputed: the body prints the same fields), and one sentence of verdict
// built from those figures. Pure: no database, no drawing.
#include <QString>
#include <QStringList>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "ui/report/report_data.h"

namespace jw::report {

struct SummaryResidual {
  QString simulation;  // "sim 3 (scheme 2)"
  QString schemeKey;
  double rms_mps2 = NAN;
};

struct SummaryChange {
  bool coating = false;  // the coating's effect (Scheme 2 -> 3), else measured -> simulated
  QString text;          // core's describeChange: "coating (Scheme 2 -> 3): MSD -57.50 % (paper: -57.89 %)"
  QString sourceKind;    // "simulation" or "experiment": what the changed rows are
  double msd_percent = NAN, paperMsd_percent = NAN;
};

struct SummaryEffect {
  QString id, variant;
  double explained_fraction = NAN;  // of the excess residual mean square
};

struct SummaryLoopClosure {
  QString schemeKey;  // of the simulation analysed ("" if the block does not say)
  double rmsBefore_mps2 = NAN, rmsAfter_mps2 = NAN, noiseFloor_mps2 = NAN;
  std::vector<SummaryEffect> effects;
  QStringList unexplained;  // descriptions
  double beforeOverNoise() const { return noiseFloor_mps2 > 0 ? rmsBefore_mps2 / noiseFloor_mps2 : NAN; }
  double afterOverNoise() const { return noiseFloor_mps2 > 0 ? rmsAfter_mps2 / noiseFloor_mps2 : NAN; }
};

struct SummaryWear {
  QString simulation, schemeKey;
  double max_m = NAN;
  std::array<double, 4> quadrantMax_m{NAN, NAN, NAN, NAN};
};

struct ReportSummary {
  QString rig;                // the simulations' study names ("RSSP reference platform")
  QStringList simulations;    // "sim 3: Scheme 2: 0.25 mm clearance"
  QStringList schemes;        // scheme keys, in order
  bool measured = false;
  QString measuredScheme;     // the experiment's scheme key
  QString experiment;         // "2 \"Rig run\" (scheme 2, rig RSSP-1, 2026-12-01)"
  QStringList trials;         // "trial 1: rig_trial1.csv"
  QString comparison, comparisonSaved, reportGenerated;
  std::vector<SummaryResidual> residuals;  // measured - simulation (or simulation - reference without a rig)
  std::vector<SummaryChange> changes;
  std::optional<SummaryLoopClosure> loopClosure;
  std::vector<SummaryWear> wear;  // simulations with a wear map
  std::array<double, 4> measuredQuadrantMax_m{NAN, NAN, NAN, NAN};
  double measuredMax_m = NAN;
};

ReportSummary summarise(const ReportData& data);

// A loop-closure effect in words for a sentence: "drive_speed_ripple" -> "a drive speed ripple".
QString effectInWords(const QString& id);

// One sentence from the summary's figures, e.g. "Scheme 2 simulation matches the rig within
// 1.3 x the noise floor after adding a drive speed ripple; the coating cuts the simulated MSD
// by 57.5 % (paper 57.89 %)."
QString verdictSentence(const ReportSummary& summary);

}  // namespace jw::report
