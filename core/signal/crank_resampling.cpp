#include "core/signal/crank_resampling.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jw::signal {

CycleSet resampleOnCrankAngle(const std::vector<double>& theta, const std::vector<double>& v, int n_grid,
                              std::size_t begin, std::size_t end) {
  if (theta.size() != v.size()) throw std::invalid_argument("resampleOnCrankAngle: angle and values differ in length");
  if (n_grid < 2) throw std::invalid_argument("resampleOnCrankAngle: need at least 2 points per revolution");
  end = std::min(end, theta.size());
  CycleSet out;
  out.points_per_rev = n_grid;
  const double two_pi = 2.0 * std::numbers::pi;
  for (int k = 0; k < n_grid; ++k) out.angle_rad.push_back(two_pi * k / n_grid);
  if (end < begin + 2) return out;
  const long first = static_cast<long>(std::ceil(theta[begin] / two_pi));
  // The revolution [2 pi c, 2 pi (c+1)) is complete if theta reaches 2 pi (c+1).
  const long last = static_cast<long>(std::floor(theta[end - 1] / two_pi)) - 1;
  std::size_t i = begin;
  for (long c = first; c <= last; ++c) {
    std::vector<double> cycle(n_grid);
    for (int k = 0; k < n_grid; ++k) {
      const double phi = two_pi * static_cast<double>(c) + out.angle_rad[k];
      while (i + 2 < end && theta[i + 1] <= phi) ++i;
      const double span = theta[i + 1] - theta[i];
      const double f = span > 0 ? (phi - theta[i]) / span : 0.0;
      cycle[k] = v[i] + f * (v[i + 1] - v[i]);
    }
    out.cycles.push_back(std::move(cycle));
    out.revolution.push_back(c);
  }
  return out;
}

}  // namespace jw::signal
