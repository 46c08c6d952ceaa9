#include "ui/report/wear_map_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace jw::report {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : a;
}

// The grid node (row, column) as a unit vector.
Vec3 nodeDirection(const results::WearMap& m, int r, int c) {
  const double t = kPi * r / (m.rows - 1), p = 2.0 * kPi * c / m.columns;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}
}  // namespace

bool validGrid(const results::WearMap& m) {
  return m.rows >= 2 && m.columns >= 2 && m.depth_m.size() == static_cast<size_t>(m.rows) * static_cast<size_t>(m.columns);
}

Vec3 directionFromSocketAngles(double psi_deg, double polarFromX_deg) {
  const double a = polarFromX_deg * kDeg, psi = psi_deg * kDeg;
  return {std::cos(a), std::sin(a) * std::cos(psi), std::sin(a) * std::sin(psi)};
}

std::array<double, 2> socketAnglesOf(const Vec3& d) {
  const Vec3 u = normalized(d);
  double psi = std::atan2(u[2], u[1]) / kDeg;
  if (psi < 0) psi += 360.0;
  if (psi >= 360.0) psi -= 360.0;
  return {psi, std::acos(std::clamp(u[0], -1.0, 1.0)) / kDeg};
}

double sampleDepth_m(const results::WearMap& m, const Vec3& direction) {
  if (!validGrid(m)) return NAN;
  const Vec3 u = normalized(direction);
  const double t = std::acos(std::clamp(u[2], -1.0, 1.0));
  double p = std::atan2(u[1], u[0]);
  if (p < 0) p += 2.0 * kPi;
  const double fr = t / kPi * (m.rows - 1);
  const int r0 = std::clamp(static_cast<int>(std::floor(fr)), 0, m.rows - 2);
  const double wr = std::clamp(fr - r0, 0.0, 1.0);
  const double fc = p / (2.0 * kPi) * m.columns;
  const int c0 = static_cast<int>(std::floor(fc)) % m.columns;
  const int c1 = (c0 + 1) % m.columns;  // the seam: the last column joins the first
  const double wc = std::clamp(fc - std::floor(fc), 0.0, 1.0);
  auto at = [&m](int r, int c) { return m.depth_m[static_cast<size_t>(r) * m.columns + c]; };
  const double top = (1.0 - wc) * at(r0, c0) + wc * at(r0, c1);
  const double bottom = (1.0 - wc) * at(r0 + 1, c0) + wc * at(r0 + 1, c1);
  return (1.0 - wr) * top + wr * bottom;
}

std::optional<Vec3> wornDirection(const std::vector<const results::WearMap*>& maps) {
  double deepest = 0.0;
  Vec3 deepestAt{0, 0, 0};
  for (const results::WearMap* m : maps) {
    if (!m || !validGrid(*m)) continue;
    for (int r = 0; r < m->rows; ++r)
      for (int c = 0; c < m->columns; ++c) {
        const double d = m->depth_m[static_cast<size_t>(r) * m->columns + c];
        if (std::isfinite(d) && d > deepest) {
          deepest = d;
          deepestAt = nodeDirection(*m, r, c);
        }
      }
  }
  if (!(deepest > 0.0)) return std::nullopt;
  // The grid crowds its nodes towards the poles: each node weighs its area (sin t) too.
  Vec3 sum{0, 0, 0};
  double weights = 0.0;
  for (const results::WearMap* m : maps) {
    if (!m || !validGrid(*m)) continue;
    for (int r = 0; r < m->rows; ++r) {
      const double area = std::sin(kPi * r / (m->rows - 1));
      for (int c = 0; c < m->columns; ++c) {
        const double d = m->depth_m[static_cast<size_t>(r) * m->columns + c];
        if (!std::isfinite(d) || d < 0.5 * deepest) continue;
        const Vec3 n = nodeDirection(*m, r, c);
        const double w = d * area;
        for (int k = 0; k < 3; ++k) sum[k] += w * n[k];
        weights += w;
      }
    }
  }
  const double len = std::sqrt(dot(sum, sum));
  if (!(weights > 0.0) || len < 0.3 * weights) return deepestAt;
  return normalized(sum);
}

ViewFrame viewFrameTowards(const Vec3& towardsViewer) {
  ViewFrame f;
  f.towardsViewer = normalized(towardsViewer);
  const Vec3& d = f.towardsViewer;
  // The part of +z across the line of sight; +x when looking (nearly) along z.
  Vec3 up{-d[2] * d[0], -d[2] * d[1], 1.0 - d[2] * d[2]};
  if (dot(up, up) < 0.09) up = {1.0 - d[0] * d[0], -d[0] * d[1], -d[0] * d[2]};
  f.up = normalized(up);
  // VTK: right = direction of projection x view up, the projection being -towardsViewer.
  f.right = normalized(cross(f.up, d));
  return f;
}

Vec3 defaultViewDirection() { return normalized({1.0, -1.6, 0.9}); }

std::array<QuadrantPeak, 4> quadrantPeaks(const results::WearMap& m) {
  std::array<QuadrantPeak, 4> q{};
  for (int k = 0; k < 4; ++k) q[k].psi_deg = 45.0 + 90.0 * k;
  if (!validGrid(m)) {
    for (auto& p : q) p.depth_m = NAN;
    return q;
  }
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.columns; ++c) {
      const double d = m.depth_m[static_cast<size_t>(r) * m.columns + c];
      const auto [psi, a] = socketAnglesOf(nodeDirection(m, r, c));
      const int k = std::clamp(static_cast<int>(psi / 90.0), 0, 3);
      if (d > q[k].depth_m) q[k] = {d, psi, a};
    }
  return q;
}

}  // namespace jw::report
