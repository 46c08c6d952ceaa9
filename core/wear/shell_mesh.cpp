#include "core/wear/shell_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jw::wear {

namespace {
constexpr double kQuarterPi = std::numbers::pi / 4.0;
// Solid angle of the gnomonic rectangle [0, X] x [0, Y] on the unit sphere.
double gnomonicCorner(double X, double Y) { return std::atan(X * Y / std::sqrt(1.0 + X * X + Y * Y)); }
}  // namespace

ShellMesh::ShellMesh(double R2_m, int cellsPerEdge) : R2_(R2_m), N_(cellsPerEdge) {
  if (!(R2_m > 0.0)) throw std::invalid_argument("shell mesh: the radius must be positive");
  if (cellsPerEdge < 1 || cellsPerEdge > 2000) throw std::invalid_argument("shell mesh: cells per edge must be in 1..2000");
  dAngle_ = (std::numbers::pi / 2.0) / N_;
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  // Face axis a and tangents u, v (u x v = a for every face).
  a_ = {X, -X, Y, -Y, Z, -Z};
  u_ = {Y, Z, Z, X, X, Y};
  v_ = {Z, Y, X, Z, Y, X};
  const size_t n = static_cast<size_t>(6) * N_ * N_;
  dir_.resize(n);
  area_.resize(n);
  depth_.assign(n, 0.0);
  std::vector<double> edgeTan(N_ + 1), centreTan(N_);
  for (int i = 0; i <= N_; ++i) edgeTan[i] = std::tan(-kQuarterPi + i * dAngle_);
  for (int i = 0; i < N_; ++i) centreTan[i] = std::tan(-kQuarterPi + (i + 0.5) * dAngle_);
  std::vector<double> faceArea(static_cast<size_t>(N_) * N_);
  for (int j = 0; j < N_; ++j)
    for (int i = 0; i < N_; ++i) {
      const double X1 = edgeTan[i], X2 = edgeTan[i + 1], Y1 = edgeTan[j], Y2 = edgeTan[j + 1];
      faceArea[j * N_ + i] = R2_ * R2_ *
                             (gnomonicCorner(X2, Y2) - gnomonicCorner(X1, Y2) - gnomonicCorner(X2, Y1) +
                              gnomonicCorner(X1, Y1));
    }
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < N_; ++j)
      for (int i = 0; i < N_; ++i) {
        const size_t k = (static_cast<size_t>(f) * N_ + j) * N_ + i;
        dir_[k] = (a_[f] + centreTan[i] * u_[f] + centreTan[j] * v_[f]).normalized();
        area_[k] = faceArea[j * N_ + i];
      }
}

ShellMesh ShellMesh::withNodes(double R2_m, int nodes) {
  const int N = std::max(1, static_cast<int>(std::ceil(std::sqrt(nodes / 6.0) - 1e-9)));
  return ShellMesh(R2_m, N);
}

double ShellMesh::meanSpacing_m() const {
  return std::sqrt(4.0 * std::numbers::pi * R2_ * R2_ / static_cast<double>(nodeCount()));
}

ShellMesh::FaceCoords ShellMesh::faceCoords(const Vec3& n) const {
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  int f;
  if (ax >= ay && ax >= az) f = n.x() >= 0 ? 0 : 1;
  else if (ay >= az) f = n.y() >= 0 ? 2 : 3;
  else f = n.z() >= 0 ? 4 : 5;
  const double na = n.dot(a_[f]);
  return {f, std::atan(n.dot(u_[f]) / na), std::atan(n.dot(v_[f]) / na)};
}

double ShellMesh::depthAt_m(const Vec3& n_S) const {
  const FaceCoords c = faceCoords(n_S);
  const double si = std::clamp((c.xi + kQuarterPi) / dAngle_ - 0.5, 0.0, N_ - 1.0);
  const double sj = std::clamp((c.eta + kQuarterPi) / dAngle_ - 0.5, 0.0, N_ - 1.0);
  const int i0 = std::min(static_cast<int>(si), std::max(N_ - 2, 0)), j0 = std::min(static_cast<int>(sj), std::max(N_ - 2, 0));
  const int i1 = std::min(i0 + 1, N_ - 1), j1 = std::min(j0 + 1, N_ - 1);
  const double fi = si - i0, fj = sj - j0;
  const double* d = depth_.data() + static_cast<size_t>(c.face) * N_ * N_;
  return (1 - fj) * ((1 - fi) * d[j0 * N_ + i0] + fi * d[j0 * N_ + i1]) +
         fj * ((1 - fi) * d[j1 * N_ + i0] + fi * d[j1 * N_ + i1]);
}

void ShellMesh::forEachNodeWithin(const Vec3& n_S, double angle_rad, const std::function<void(int, double)>& fn) const {
  const double cosMax = std::cos(angle_rad);
  // Along a face the arc length is at least 0.707 of the change in xi or eta: a
  // window of 1.5 angle_rad (plus a cell) in each holds every node of the cap.
  const double window = 1.5 * angle_rad + dAngle_;
  for (int f = 0; f < 6; ++f) {
    const double na = n_S.dot(a_[f]);
    if (na < 0.5) continue;  // a face holds directions with n.a >= 1/sqrt(3); small caps cannot reach it
    const double xi = std::atan(n_S.dot(u_[f]) / na), eta = std::atan(n_S.dot(v_[f]) / na);
    if (xi - window > kQuarterPi || xi + window < -kQuarterPi || eta - window > kQuarterPi || eta + window < -kQuarterPi)
      continue;
    const int i0 = std::max(0, static_cast<int>(std::floor((xi - window + kQuarterPi) / dAngle_)));
    const int i1 = std::min(N_ - 1, static_cast<int>(std::floor((xi + window + kQuarterPi) / dAngle_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((eta - window + kQuarterPi) / dAngle_)));
    const int j1 = std::min(N_ - 1, static_cast<int>(std::floor((eta + window + kQuarterPi) / dAngle_)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int k = (f * N_ + j) * N_ + i;
        const double c = dir_[k].dot(n_S);
        if (c >= cosMax) fn(k, c);
      }
  }
}

void ShellMesh::nodesWithin(const Vec3& n_S, double angle_rad, std::vector<int>& out) const {
  out.clear();
  forEachNodeWithin(n_S, angle_rad, [&](int k, double) { out.push_back(k); });
}

double ShellMesh::maxDepth_m() const { return depth_.empty() ? 0.0 : *std::max_element(depth_.begin(), depth_.end()); }

double ShellMesh::wornVolume_m3() const {
  double v = 0.0;
  for (size_t i = 0; i < depth_.size(); ++i) v += depth_[i] * area_[i];
  return v;
}

int ShellMesh::quadrantOf(const Vec3& n_S) {
  double psi = std::atan2(n_S.z(), n_S.y());
  if (psi < 0) psi += 2.0 * std::numbers::pi;
  return std::min(3, static_cast<int>(psi / (std::numbers::pi / 2.0)));
}

std::array<double, 4> ShellMesh::quadrantMaxDepth_m() const {
  std::array<double, 4> q{0, 0, 0, 0};
  for (size_t i = 0; i < depth_.size(); ++i) {
    const int k = quadrantOf(dir_[i]);
    q[k] = std::max(q[k], depth_[i]);
  }
  return q;
}

}  // namespace jw::wear
