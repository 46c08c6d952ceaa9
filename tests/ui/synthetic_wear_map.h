#pragma once
// Wear maps made by hand for the wear-image and wear-panel tests: a Gaussian patch of
// known depth and place on the stored grid (rows = polar angle from +z over [0, pi],
// columns = azimuth about z over [0, 2 pi)), computed here from the grid's definition,
// independently of the code under test.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/results/simulation_result.h"

namespace jw::test {

// The direction at azimuth psi about the socket x axis (from +y towards +z) and polar
// angle a from +x: (cos a, sin a cos psi, sin a sin psi).
inline std::array<double, 3> socketDirection(double psi_deg, double polarFromX_deg) {
  const double d = std::numbers::pi / 180.0;
  const double a = polarFromX_deg * d, psi = psi_deg * d;
  return {std::cos(a), std::sin(a) * std::cos(psi), std::sin(a) * std::sin(psi)};
}

// depth(n) = peak exp(-angle(n, centre)^2 / (2 sigma^2)) at every grid node n.
inline results::WearMap gaussianWearMap(double peak_m, const std::array<double, 3>& centre, double sigma_deg,
                                        int rows = 181, int columns = 360) {
  results::WearMap m;
  m.name = "socket_wear_depth_m";
  m.surface = "socket";
  m.rows = rows;
  m.columns = columns;
  m.depth_m.resize(static_cast<size_t>(rows) * columns);
  const double n = std::hypot(centre[0], centre[1], centre[2]);
  const double sigma = sigma_deg * std::numbers::pi / 180.0;
  for (int r = 0; r < rows; ++r) {
    const double t = std::numbers::pi * r / (rows - 1);
    for (int c = 0; c < columns; ++c) {
      const double p = 2.0 * std::numbers::pi * c / columns;
      const double cosAngle = (std::sin(t) * std::cos(p) * centre[0] + std::sin(t) * std::sin(p) * centre[1] +
                               std::cos(t) * centre[2]) / n;
      const double angle = std::acos(std::clamp(cosAngle, -1.0, 1.0));
      m.depth_m[static_cast<size_t>(r) * columns + c] = peak_m * std::exp(-angle * angle / (2.0 * sigma * sigma));
    }
  }
  return m;
}

// Largest per-channel difference between two colours.
inline int colourDistance(unsigned a, unsigned b) {
  const int dr = std::abs(int((a >> 16) & 0xff) - int((b >> 16) & 0xff));
  const int dg = std::abs(int((a >> 8) & 0xff) - int((b >> 8) & 0xff));
  const int db = std::abs(int(a & 0xff) - int(b & 0xff));
  return std::max({dr, dg, db});
}

}  // namespace jw::test
