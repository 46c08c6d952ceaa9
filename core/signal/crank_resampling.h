#pragma once
// Resampling of a time signal onto a regular crank-angle grid, one row per
// complete revolution, by linear interpolation in angle. The grid is locked to
// the absolute crank angle (theta mod 2 pi = k * 2 pi / N), so cycles of
// different trials line up.
#include <cstddef>
#include <limits>
#include <vector>

namespace jw::signal {

struct CycleSet {
  int points_per_rev = 0;
  std::vector<double> angle_rad;             // the grid: k * 2 pi / points_per_rev, k = 0..N-1
  std::vector<std::vector<double>> cycles;   // cycles[c][k]
  std::vector<long> revolution;              // floor(theta / 2 pi) of each cycle
};

// angle_rad: unwrapped and non-decreasing over [begin, end). Only complete
// revolutions inside the range are returned.
CycleSet resampleOnCrankAngle(const std::vector<double>& angle_rad, const std::vector<double>& values,
                              int points_per_rev, std::size_t begin = 0,
                              std::size_t end = std::numeric_limits<std::size_t>::max());

}  // namespace jw::signal
