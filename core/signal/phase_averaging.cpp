#include "core/signal/phase_averaging.h"

#include <cmath>
#include <stdexcept>

namespace jw::signal {

namespace {
PhaseAverage averageCurves(const std::vector<double>& angle, const std::vector<const std::vector<double>*>& curves) {
  PhaseAverage out;
  out.angle_rad = angle;
  out.curves = curves.size();
  const std::size_t n = angle.size();
  out.mean.assign(n, 0.0);
  out.stddev.assign(n, 0.0);
  if (curves.empty()) return out;
  for (const auto* c : curves) {
    if (c->size() != n) throw std::invalid_argument("phase averaging: curves on different grids");
    for (std::size_t k = 0; k < n; ++k) out.mean[k] += (*c)[k];
  }
  for (auto& m : out.mean) m /= static_cast<double>(curves.size());
  if (curves.size() > 1) {
    for (const auto* c : curves)
      for (std::size_t k = 0; k < n; ++k) out.stddev[k] += ((*c)[k] - out.mean[k]) * ((*c)[k] - out.mean[k]);
    for (auto& s : out.stddev) s = std::sqrt(s / static_cast<double>(curves.size() - 1));
  }
  return out;
}
}  // namespace

PhaseAverage averageCycles(const CycleSet& set) {
  std::vector<const std::vector<double>*> curves;
  for (const auto& c : set.cycles) curves.push_back(&c);
  return averageCurves(set.angle_rad, curves);
}

PhaseAverage averageTrials(const std::vector<PhaseAverage>& trials) {
  if (trials.empty()) return {};
  std::vector<const std::vector<double>*> curves;
  for (const auto& t : trials) curves.push_back(&t.mean);
  return averageCurves(trials.front().angle_rad, curves);
}

int bestPhaseShift(const std::vector<double>& measured, const std::vector<double>& reference) {
  const std::size_t n = measured.size();
  if (n == 0 || reference.size() != n) throw std::invalid_argument("bestPhaseShift: curves on different grids");
  int best = 0;
  double best_sum = -INFINITY;
  for (std::size_t s = 0; s < n; ++s) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) sum += measured[(k + s) % n] * reference[k];
    if (sum > best_sum) {
      best_sum = sum;
      best = static_cast<int>(s);
    }
  }
  return best;
}

}  // namespace jw::signal
