#pragma once
// Phase-locked averaging on the crank angle: the mean curve over cycles (or
// over trials) and, at every angle, the sample standard deviation (n - 1) as
// the spread; 0 when there is a single curve.
#include <cstddef>
#include <vector>

#include "core/signal/crank_resampling.h"

namespace jw::signal {

struct PhaseAverage {
  std::vector<double> angle_rad;
  std::vector<double> mean;
  std::vector<double> stddev;
  std::size_t curves = 0;  // cycles (or trials) averaged
};

PhaseAverage averageCycles(const CycleSet& cycles);

// Each trial's mean curve weighs the same; the spread is between trial means.
PhaseAverage averageTrials(const std::vector<PhaseAverage>& trials);

// The shift s (in grid steps, 0..N-1) that maximises sum_k measured[k + s] * reference[k]
// (circular): used to find the phase of a signal whose angle came from the
// nominal crank speed. The angle offset is s * 2 pi / N.
int bestPhaseShift(const std::vector<double>& measured, const std::vector<double>& reference);

}  // namespace jw::signal
