#include "core/signal/accel_statistics.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace jw::signal {

CurveStatistics computeCurveStatistics(const std::vector<double>& a, const std::vector<double>* ideal) {
  CurveStatistics s;
  if (a.empty()) return s;
  if (ideal && ideal->size() != a.size()) throw std::invalid_argument("statistics: ideal curve on a different grid");
  const double n = static_cast<double>(a.size());
  s.max_mps2 = *std::max_element(a.begin(), a.end());
  s.min_mps2 = *std::min_element(a.begin(), a.end());
  double sum_abs = 0.0, sum_sq = 0.0, sum_dev = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sum_abs += std::abs(a[k]);
    sum_sq += a[k] * a[k];
    if (ideal) sum_dev += (a[k] - (*ideal)[k]) * (a[k] - (*ideal)[k]);
  }
  s.mean_abs_mps2 = sum_abs / n;
  s.rms_mps2 = std::sqrt(sum_sq / n);
  if (ideal) s.msd_from_ideal_m2ps4 = sum_dev / n;
  return s;
}

double percentChange(double from, double to) { return from == 0.0 ? NAN : 100.0 * (to - from) / std::abs(from); }

CurveStatistics percentChange(const CurveStatistics& f, const CurveStatistics& t) {
  return {percentChange(f.max_mps2, t.max_mps2), percentChange(f.min_mps2, t.min_mps2),
          percentChange(f.mean_abs_mps2, t.mean_abs_mps2), percentChange(f.rms_mps2, t.rms_mps2),
          percentChange(f.msd_from_ideal_m2ps4, t.msd_from_ideal_m2ps4)};
}

namespace {

// "simulation 7" -> "simulation": rows of one kind are compared with each other.
std::string sourceKind(const std::string& source) { return source.substr(0, source.find(' ')); }

std::string tableHead(const std::vector<StatisticsRow>& rows) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-8s %-18s %12s %12s %12s %12s %14s\n", "scheme", "source", "max[m/s^2]",
                "min[m/s^2]", "mean|a|", "rms[m/s^2]", "msd[m2/s4]");
  out += buf;
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%-8s %-18s %12.5g %12.5g %12.5g %12.5g %14.5g\n", r.scheme.c_str(),
                  r.source.c_str(), r.stats.max_mps2, r.stats.min_mps2, r.stats.mean_abs_mps2, r.stats.rms_mps2,
                  r.stats.msd_from_ideal_m2ps4);
    out += buf;
  }
  return out;
}

}  // namespace

std::vector<StatisticsChange> tableChanges(const std::vector<StatisticsRow>& rows, bool referenceRig) {
  std::vector<StatisticsChange> out;
  auto add = [&](StatisticsChange::Kind kind, std::size_t from, std::size_t to, std::string label) {
    StatisticsChange c;
    c.kind = kind;
    c.from = from;
    c.to = to;
    c.label = std::move(label);
    c.percent = percentChange(rows[from].stats, rows[to].stats);
    if (kind == StatisticsChange::Kind::Coating && referenceRig) c.paper_msd_percent = kPaperCoatingMsdChange_percent;
    out.push_back(std::move(c));
  };
  // Always from Scheme 2 to Scheme 3: the rows' order (selection, storage) must not flip the sign.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].scheme != "2") continue;
    for (std::size_t j = 0; j < rows.size(); ++j)
      if (rows[j].scheme == "3" && sourceKind(rows[j].source) == sourceKind(rows[i].source))
        add(StatisticsChange::Kind::Coating, i, j, "coating: 2 -> 3");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (sourceKind(rows[i].source) != "experiment") continue;
    for (std::size_t j = 0; j < rows.size(); ++j)
      if (sourceKind(rows[j].source) == "simulation" && rows[j].scheme == rows[i].scheme)
        add(StatisticsChange::Kind::MeasuredToSimulated, i, j, "measured -> simulation: " + rows[i].scheme);
  }
  return out;
}

std::string describeChange(const StatisticsChange& c) {
  char buf[160];
  if (c.kind == StatisticsChange::Kind::Coating)
    std::snprintf(buf, sizeof buf, "coating (Scheme 2 -> 3): MSD %+.2f %%", c.percent.msd_from_ideal_m2ps4);
  else
    std::snprintf(buf, sizeof buf, "%s: MSD %+.2f %%", c.label.c_str(), c.percent.msd_from_ideal_m2ps4);
  std::string out = buf;
  if (std::isfinite(c.paper_msd_percent)) {
    std::snprintf(buf, sizeof buf, " (paper: %.2f %%)", c.paper_msd_percent);
    out += buf;
  }
  return out;
}

std::string formatStatisticsTable(const std::vector<StatisticsRow>& rows, const std::vector<StatisticsChange>& changes) {
  std::string out = tableHead(rows);
  char buf[320];
  for (const auto& ch : changes) {
    const auto& c = ch.percent;
    std::snprintf(buf, sizeof buf, "%-27s %11.2f%% %11.2f%% %11.2f%% %11.2f%% %13.2f%%", ch.label.c_str(), c.max_mps2,
                  c.min_mps2, c.mean_abs_mps2, c.rms_mps2, c.msd_from_ideal_m2ps4);
    out += buf;
    if (std::isfinite(ch.paper_msd_percent)) {
      std::snprintf(buf, sizeof buf, "  (paper: MSD %.2f%%)", ch.paper_msd_percent);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

std::string formatStatisticsTable(const std::vector<StatisticsRow>& rows,
                                  const std::vector<std::pair<std::size_t, std::size_t>>& changes) {
  std::string out = tableHead(rows);
  char buf[256];
  for (const auto& [from, to] : changes) {
    const auto c = percentChange(rows.at(from).stats, rows.at(to).stats);
    const std::string label = rows[from].scheme + "->" + rows[to].scheme;
    std::snprintf(buf, sizeof buf, "%-8s %-18s %11.2f%% %11.2f%% %11.2f%% %11.2f%% %13.2f%%\n", label.c_str(),
                  "change", c.max_mps2, c.min_mps2, c.mean_abs_mps2, c.rms_mps2, c.msd_from_ideal_m2ps4);
    out += buf;
  }
  return out;
}

}  // namespace jw::signal
