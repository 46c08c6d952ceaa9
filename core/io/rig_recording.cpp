#include "core/io/rig_recording.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "core/io/units.h"
#include "core/signal/pulse_angle.h"

namespace jw::io {

const results::Channel* RigTrial::find(const std::string& name) const {
  for (const auto& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

std::string RigRecording::meta(const std::string& key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return {};
}

namespace {

enum class Role { Time, Angle, Pulse, Trial, Data };

struct ColumnSpec {
  Role role = Role::Data;
  std::string name;  // SI channel name
  std::string si_unit;
  double to_si = 1.0;
  Quantity quantity = Quantity::Dimensionless;
};

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A line break inside a quoted header cell ("Accel X\n(g)") counts as a space.
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

void trimBack(std::string& s, bool underscores) {
  while (!s.empty() && (blank(s.back()) || (underscores && s.back() == '_'))) s.pop_back();
}

// A name written with spaces, as spreadsheets and LabVIEW do ("Accel X",
// "Crank angle"), becomes ours: lower case, blanks as one '_' ("accel_x").
std::string normalizeSpacedName(const std::string& name) {
  if (name.find_first_of(" \t\r\n") == std::string::npos) return name;
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (blank(name[i])) {
      if (!out.empty() && out.back() != '_') out += '_';
      while (i + 1 < name.size() && blank(name[i + 1])) ++i;
    } else {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
    }
  }
  return out;
}

ColumnSpec interpret(const std::string& file, const RawColumn& col) {
  std::string base = col.header;
  trimBack(base, false);
  std::string unit;
  bool has_unit = false;
  if (const auto open = base.find('['); open != std::string::npos) {
    const auto close = base.find(']', open);
    if (close == std::string::npos)
      throw ParseError(file, col.header_line, col.header_column + open, "unclosed '[' in column name '" + col.header + "'");
    unit = base.substr(open + 1, close - open - 1);
    base = base.substr(0, open);
    trimBack(base, true);
    has_unit = true;
  } else if (const auto paren = base.rfind('('); paren != std::string::npos && base.back() == ')') {
    // "accel_x (g)", "Time (s)": a unit in round brackets closing the name.
    unit = base.substr(paren + 1, base.size() - paren - 2);
    while (!unit.empty() && blank(unit.front())) unit.erase(0, 1);
    trimBack(unit, false);
    base = base.substr(0, paren);
    trimBack(base, true);
    has_unit = true;
  } else if (auto suffix = unitFromNameSuffix(base)) {
    unit = suffix->unit;
    base = base.substr(0, base.size() - suffix->suffix_length);
    has_unit = true;
  } else if (const auto space = base.find_last_of(" \t\r\n"); space != std::string::npos && space > 0 &&
                                                               parseUnit(std::string_view(base).substr(space + 1))) {
    // "accel_x m/s^2": a known unit after the last space (anything else stays
    // part of the name: "Accel X" has no unit).
    unit = base.substr(space + 1);
    base = base.substr(0, space);
    trimBack(base, true);
    has_unit = true;
  }
  base = normalizeSpacedName(base);
  ColumnSpec spec;
  const std::string key = lower(base);
  if (key == "trial") {
    spec.role = Role::Trial;
    spec.name = "trial";
    return spec;
  }
  if (key == "tach" || key == "pulse" || key.rfind("tach", 0) == 0) {
    spec.role = Role::Pulse;
    spec.name = base;
    return spec;  // a pulse level in volts or counts: any unit, kept as written
  }
  std::optional<UnitInfo> info;
  if (has_unit) {
    info = parseUnit(unit);
    if (!info) throw ParseError(file, col.header_line, col.header_column, "unknown unit '" + unit + "' in column '" + col.header + "'");
  }
  if (key.rfind("time", 0) == 0) {
    if (!info) info = parseUnit("s");  // a bare "time" column is in seconds
    if (info->quantity != Quantity::Time)
      throw ParseError(file, col.header_line, col.header_column, "unit '" + unit + "' is not a time unit");
    spec.role = Role::Time;
  } else if (key == "crank_angle" || key == "angle" || key == "crank") {
    if (!info || info->quantity != Quantity::Angle)
      throw ParseError(file, col.header_line, col.header_column, "the crank angle column needs a unit deg or rad");
    spec.role = Role::Angle;
    base = "crank_angle";
  }
  if (info) {
    spec.quantity = info->quantity;
    spec.si_unit = info->si_unit;
    spec.to_si = info->to_si;
    spec.name = base + "_" + info->si_suffix;
  } else {
    spec.name = base;
  }
  return spec;
}

double metaNumber(const std::vector<std::pair<std::string, std::string>>& metadata, const std::string& key) {
  for (const auto& [k, v] : metadata)
    if (k == key) {
      try {
        std::size_t used = 0;
        const double x = std::stod(v, &used);
        if (std::isfinite(x)) return x;
      } catch (const std::exception&) {
      }
    }
  return std::nan("");
}

}  // namespace

RigRecording buildRigRecording(const std::string& file, std::vector<std::pair<std::string, std::string>> metadata,
                               std::vector<RawColumn> columns, const CellLocator& where) {
  RigRecording rec;
  rec.file = file;
  rec.metadata = std::move(metadata);
  const std::size_t header_line = columns.empty() ? 1 : columns.front().header_line;

  std::vector<ColumnSpec> specs;
  int time_col = -1, angle_col = -1, pulse_col = -1, trial_col = -1;
  bool has_accel = false;
  std::map<std::string, std::size_t> seen;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    specs.push_back(interpret(file, columns[c]));
    const auto& s = specs.back();
    if (seen.count(s.name))
      throw ParseError(file, columns[c].header_line, columns[c].header_column,
                       "column '" + columns[c].header + "' repeats column '" + columns[seen[s.name]].header + "'");
    seen[s.name] = c;
    const int ci = static_cast<int>(c);
    if (s.role == Role::Time) time_col = ci;
    if (s.role == Role::Angle) angle_col = ci;
    if (s.role == Role::Pulse && pulse_col < 0) pulse_col = ci;
    if (s.role == Role::Trial) trial_col = ci;
    if (s.quantity == Quantity::Acceleration) has_accel = true;
  }
  if (time_col < 0) throw ParseError(file, header_line, 0, "no time column (time_s, time[unit] or time (unit))");
  if (!has_accel) throw ParseError(file, header_line, 0, "no acceleration channel (e.g. accel_x[m/s^2])");

  const std::size_t nrows = columns[time_col].values.size();
  // Trials: contiguous runs of the trial column, or the whole file.
  struct Run { std::size_t begin, end; int number; };
  std::vector<Run> runs;
  if (trial_col >= 0) {
    const auto& tv = columns[trial_col].values;
    std::map<int, bool> used;
    std::size_t b = 0;
    for (std::size_t r = 0; r <= nrows; ++r) {
      if (r < nrows && tv[r] != std::round(tv[r])) {
        const auto [l, cc] = where.locate(r, trial_col);
        throw ParseError(file, l, cc, "trial number must be an integer");
      }
      if (r < nrows && !(std::abs(tv[r]) <= 1e9)) {  // an int (found by fuzz/fuzz_rig_csv: 1e11 overflowed)
        const auto [l, cc] = where.locate(r, trial_col);
        throw ParseError(file, l, cc, "trial number out of range");
      }
      if (r == nrows || tv[r] != tv[b]) {
        const int n = static_cast<int>(tv[b]);
        if (used[n]) {
          const auto [l, cc] = where.locate(b, trial_col);
          throw ParseError(file, l, cc, "trial " + std::to_string(n) + " appears in two separate blocks of rows");
        }
        used[n] = true;
        runs.push_back({b, r, n});
        b = r;
      }
    }
  } else {
    const double n = metaNumber(rec.metadata, "trial");
    runs.push_back({0, nrows, std::isfinite(n) ? static_cast<int>(n) : 1});
  }

  const double meta_rate_hz = metaNumber(rec.metadata, "sample_rate_hz");
  const double rpm = metaNumber(rec.metadata, "crank_speed_rpm");
  const auto& time_raw = columns[time_col].values;
  const double time_to_s = specs[time_col].to_si;

  for (const auto& run : runs) {
    const std::size_t n = run.end - run.begin;
    if (n < 2) {
      const auto [l, cc] = where.locate(run.begin, time_col);
      throw ParseError(file, l, cc, "trial " + std::to_string(run.number) + " has fewer than two samples");
    }
    std::vector<double> time_s(n);
    for (std::size_t i = 0; i < n; ++i) {
      time_s[i] = time_raw[run.begin + i] * time_to_s;
      if (i > 0 && !(time_s[i] > time_s[i - 1])) {
        const auto [l, cc] = where.locate(run.begin + i, time_col);
        throw ParseError(file, l, cc, "time is not strictly increasing");
      }
    }
    RigTrial trial;
    trial.number = run.number;
    const double rate_hz = std::isfinite(meta_rate_hz) && meta_rate_hz > 0
                               ? meta_rate_hz
                               : static_cast<double>(n - 1) / (time_s.back() - time_s.front());
    auto make = [&](std::string name, std::string unit, std::vector<double> v) {
      results::Channel ch;
      ch.name = std::move(name);
      ch.unit = std::move(unit);
      ch.sample_rate_hz = rate_hz;
      ch.start_time_s = time_s.front();
      ch.values = std::move(v);
      return ch;
    };
    std::vector<double> angle_rad;
    if (angle_col >= 0) {
      angle_rad.assign(columns[angle_col].values.begin() + run.begin, columns[angle_col].values.begin() + run.end);
      for (auto& a : angle_rad) a *= specs[angle_col].to_si;
      trial.angle_source = "crank_angle column";
    }
    if (angle_rad.empty() && pulse_col >= 0) {
      std::vector<double> p(columns[pulse_col].values.begin() + run.begin, columns[pulse_col].values.begin() + run.end);
      if (auto pa = signal::angleFromOncePerRevPulse(time_s, p)) {
        angle_rad = std::move(pa->angle_rad);
        trial.angle_source = "tach pulse (" + std::to_string(pa->edge_time_s.size()) + " pulses, threshold " +
                             std::to_string(pa->threshold) + ")";
      }
    }
    if (angle_rad.empty() && std::isfinite(rpm) && rpm > 0) {
      const double omega_radps = rpm * 2.0 * std::numbers::pi / 60.0;
      angle_rad.resize(n);
      for (std::size_t i = 0; i < n; ++i) angle_rad[i] = omega_radps * (time_s[i] - time_s.front());
      trial.angle_source = "nominal crank speed " + std::to_string(rpm) +
                           " rpm, phase 0 (to be found by correlation with a simulation)";
    }
    if (angle_rad.empty())
      throw ParseError(file, header_line, 0,
                       "no crank angle: no crank_angle column, no usable tach pulse and no crank_speed_rpm metadata");
    trial.channels.push_back(make("time_s", "s", time_s));
    trial.channels.push_back(make("crank_angle_rad", "rad", std::move(angle_rad)));
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (static_cast<int>(c) == time_col || static_cast<int>(c) == angle_col || static_cast<int>(c) == trial_col) continue;
      std::vector<double> v(columns[c].values.begin() + run.begin, columns[c].values.begin() + run.end);
      if (specs[c].to_si != 1.0)
        for (auto& x : v) x *= specs[c].to_si;
      trial.channels.push_back(make(specs[c].name, specs[c].si_unit, std::move(v)));
    }
    rec.trials.push_back(std::move(trial));
  }
  return rec;
}


}  // namespace jw::io
