#include "core/io/wear_measurement.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "core/io/text_table.h"
#include "core/io/units.h"

namespace jw::io {

std::string WearMeasurement::meta(const std::string& key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return {};
}

namespace {

struct NamedUnit {
  std::string base;
  std::string unit;  // "" if none
};

NamedUnit splitName(const std::string& header) {
  NamedUnit out{header, ""};
  if (const auto open = header.find('['); open != std::string::npos) {
    const auto close = header.find(']', open);
    out.unit = header.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
    out.base = header.substr(0, open);
  } else if (auto s = unitFromNameSuffix(header)) {
    out.unit = s->unit;
    out.base = header.substr(0, header.size() - s->suffix_length);
  }
  return out;
}

bool isNumber(const std::string& s) {
  double v;
  return parseNumber(s, false, v) || parseNumber(s, true, v);
}

bool isGridHeader(const std::vector<std::string>& h) {
  if (h.size() < 3 || isNumber(h[0])) return false;
  for (std::size_t i = 1; i < h.size(); ++i)
    if (!isNumber(h[i])) return false;
  return true;
}

double lengthFactor(const TextTable& t, std::size_t col, const std::string& unit) {
  const std::string u = unit.empty() ? metadataValue(t, "unit") : unit;
  if (u.empty())
    throw ParseError(t.file, t.header_line, t.header_column[col],
                     "no length unit for '" + t.header[col] + "' (write e.g. [mm] or '# unit: mm')");
  const auto info = parseUnit(u);
  if (!info || info->quantity != Quantity::Length)
    throw ParseError(t.file, t.header_line, t.header_column[col], "unknown length unit '" + u + "'");
  return info->to_si;
}

}  // namespace

bool isWearHeader(const std::vector<std::string>& h) {
  if (isGridHeader(h)) return true;
  std::vector<std::string> bases;
  for (const auto& c : h) bases.push_back(splitName(c).base);
  auto has = [&](const char* n) { return std::find(bases.begin(), bases.end(), n) != bases.end(); };
  return (has("region_deg_from") && has("region_deg_to")) || (h.size() == 3 && has("x") && has("y") && has("z"));
}

double wornDepthBelowReference(const HeightMap& m) {
  const std::size_t n = m.z_m.size();
  std::vector<bool> use(n, true);
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();
  std::vector<double> r(n);
  for (int iter = 0; iter < 20; ++iter) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atz = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) {
        const Eigen::Vector3d a(1.0, m.x_m[i], m.y_m[i]);
        ata += a * a.transpose();
        atz += a * m.z_m[i];
      }
    coef = ata.ldlt().solve(atz);
    std::vector<double> ru;
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = m.z_m[i] - (coef[0] + coef[1] * m.x_m[i] + coef[2] * m.y_m[i]);
      if (use[i]) ru.push_back(std::abs(r[i]));
    }
    std::nth_element(ru.begin(), ru.begin() + ru.size() / 2, ru.end());
    const double sigma = 1.4826 * ru[ru.size() / 2];
    // A floor keeps round-off on a perfectly flat surface from counting as wear.
    const double cut = -3.0 * sigma - 1e-12;
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      const bool keep = r[i] >= cut;
      if (keep != use[i]) changed = true;
      use[i] = keep;
    }
    if (!changed || std::count(use.begin(), use.end(), true) < 3) break;
  }
  const double lowest = *std::min_element(r.begin(), r.end());
  return std::max(0.0, -lowest);
}

WearMeasurement parseWearMeasurement(std::string_view text, const std::string& file, const ReadOptions& options) {
  const TextTable t = parseTextTable(text, file, options);
  WearMeasurement w;
  w.file = file;
  w.metadata = t.metadata;
  if (isGridHeader(t.header)) {
    w.kind = WearMeasurement::Kind::HeightMap;
    const double f = lengthFactor(t, 0, splitName(t.header[0]).unit);
    std::vector<double> xs;
    for (std::size_t c = 1; c < t.header.size(); ++c) {
      double v;
      if (!parseNumber(t.header[c], false, v)) parseNumber(t.header[c], true, v);
      xs.push_back(v * f);
    }
    for (std::size_t r = 0; r < t.rows(); ++r)
      for (std::size_t c = 1; c < t.header.size(); ++c) {
        w.height_map.x_m.push_back(xs[c - 1]);
        w.height_map.y_m.push_back(t.columns[0][r] * f);
        w.height_map.z_m.push_back(t.columns[c][r] * f);
      }
    w.max_depth_m = wornDepthBelowReference(w.height_map);
    return w;
  }
  std::vector<NamedUnit> names;
  for (const auto& h : t.header) names.push_back(splitName(h));
  auto col = [&](const char* base) -> int {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i].base == base) return static_cast<int>(i);
    return -1;
  };
  if (col("region_deg_from") >= 0 && col("region_deg_to") >= 0) {
    const int depth = col("max_depth");
    if (depth < 0) throw ParseError(file, t.header_line, 0, "no max_depth[unit] column");
    const double f = lengthFactor(t, depth, names[depth].unit);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      WearRegion reg{t.columns[col("region_deg_from")][r], t.columns[col("region_deg_to")][r], t.columns[depth][r] * f};
      if (!(reg.to_deg > reg.from_deg)) {
        const auto [line, column] = t.cellPosition(r, col("region_deg_to"));
        throw ParseError(file, line, column, "region end is not after its start");
      }
      if (reg.max_depth_m < 0) {
        const auto [line, column] = t.cellPosition(r, depth);
        throw ParseError(file, line, column, "negative wear depth");
      }
      w.max_depth_m = std::max(w.max_depth_m, reg.max_depth_m);
      w.regions.push_back(reg);
    }
    return w;
  }
  if (t.header.size() == 3 && col("x") >= 0 && col("y") >= 0 && col("z") >= 0) {
    w.kind = WearMeasurement::Kind::HeightMap;
    const int cx = col("x"), cy = col("y"), cz = col("z");
    const double fx = lengthFactor(t, cx, names[cx].unit), fy = lengthFactor(t, cy, names[cy].unit),
                 fz = lengthFactor(t, cz, names[cz].unit);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      w.height_map.x_m.push_back(t.columns[cx][r] * fx);
      w.height_map.y_m.push_back(t.columns[cy][r] * fy);
      w.height_map.z_m.push_back(t.columns[cz][r] * fz);
    }
    if (t.rows() < 3) throw ParseError(file, t.header_line, 0, "a height map needs at least three points");
    w.max_depth_m = wornDepthBelowReference(w.height_map);
    return w;
  }
  throw ParseError(file, t.header_line, 1, "not a wear-measurement layout (region table, x/y/z or grid)");
}

WearMeasurement readWearMeasurement(const std::string& path, const ReadOptions& options) {
  const std::string text = readTextFile(path, options);
  return parseWearMeasurement(text, path, options);
}

}  // namespace jw::io
