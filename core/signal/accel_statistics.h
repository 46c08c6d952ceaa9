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

// A plain-text table: one line per row, then one "change" line per pair of
// consecutive schemes of the same source kind when asked.
std::string formatStatisticsTable(const std::vector<StatisticsRow>& rows,
                                  const std::vector<std::pair<std::size_t, std::size_t>>& changes);

}  // namespace jw::signal
