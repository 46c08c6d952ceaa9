#pragma once
// The acceleration statistics of the paper's Table 7 (docs/model.md,
// "Acceleration statistics (Table 7)"), over one steady crank
// cycle sampled uniformly in crank angle:
//   max = max a_k, min = min a_k, mean_abs = (1/N) sum |a_k|,
//   rms = sqrt((1/N) sum a_k^2), msd = (1/N) sum (a_k - ideal_k)^2,
// and the percentage change of each from one scheme to another,
//   100 (to - from) / |from|.
#include <cmath>
#include <string>
#include <vector>

namespace jw::signal {

struct CurveStatistics {
  double max_mps2 = NAN;
  double min_mps2 = NAN;
  double mean_abs_mps2 = NAN;
  double rms_mps2 = NAN;
  double msd_from_ideal_m2ps4 = NAN;  // NaN without an ideal-joint curve
};

// ideal may be null; otherwise it must have values.size() entries.
CurveStatistics computeCurveStatistics(const std::vector<double>& accel_mps2, const std::vector<double>* ideal_mps2);

double percentChange(double from, double to);  // NaN if from == 0
CurveStatistics percentChange(const CurveStatistics& from, const CurveStatistics& to);

struct StatisticsRow {
  std::string scheme;  // "2", "3", ...
  std::string source;  // "experiment 4", "simulation 7"
  CurveStatistics stats;
};

// The paper's coating effect: in the experiment the coating cut the MSD from the
// ideal curve by 57.89 % from Scheme 2 to Scheme 3 (docs/model.md, "The paper's figures").
inline constexpr double kPaperCoatingMsdChange_percent = -57.89;

// One change row of Table 7: 100 (to - from) / |from| per column, from row `from` to row `to`.
struct StatisticsChange {
  enum class Kind { Coating, MeasuredToSimulated };
  Kind kind = Kind::Coating;
  std::size_t from = 0, to = 0;  // indices into the rows
  std::string label;             // "coating: 2 -> 3", "measured -> simulation: 2"
  CurveStatistics percent;
  double paper_msd_percent = NAN;  // the paper's figure for this change; NaN where it has none
};

// The change rows of Table 7, the one rule every table uses (workbench, report, exports):
// - coating: Scheme 2 (uncoated, 0.25 mm) -> Scheme 3 (coated) of the same source kind
//   ("simulation", "experiment": the source's first word), (S3 - S2) / |S2|, in the paper's
//   direction whatever the rows' order; with the paper's -57.89 % MSD beside it when
//   `referenceRig` (the comparison is of the paper's rig);
// - measured -> simulation of the same scheme.
// Coating rows come first, then measured -> simulation, each in row order.
std::vector<StatisticsChange> tableChanges(const std::vector<StatisticsRow>& rows, bool referenceRig);

// "coating (Scheme 2 -> 3): MSD -57.50 % (paper: -57.89 %)": the change in words.
std::string describeChange(const StatisticsChange& change);

// A plain-text table: one line per row, then one line per change row.
std::string formatStatisticsTable(const std::vector<StatisticsRow>& rows, const std::vector<StatisticsChange>& changes);
// The same with change rows given as (from, to) pairs, labelled "from->to" (the CLI's tables).
std::string formatStatisticsTable(const std::vector<StatisticsRow>& rows,
                                  const std::vector<std::pair<std::size_t, std::size_t>>& changes);

}  // namespace jw::signal
