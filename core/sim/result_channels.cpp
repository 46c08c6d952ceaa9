#include "core/sim/result_channels.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jw::sim {

namespace {
results::Channel channel(const std::string& name, const std::string& unit, double fs, double t0,
                         std::vector<double> values) {
  return {name, unit, fs, t0, std::move(values)};
}
}  // namespace

results::SimulationResult toSimulationResult(const RunResult& r, double fs) {
  results::SimulationResult out;
  const double t0 = r.time_s.empty() ? 0.0 : r.time_s.front();
  std::vector<double> angle_rad;
  angle_rad.reserve(r.crank_angle_deg.size());
  for (double a : r.crank_angle_deg) angle_rad.push_back(a * std::numbers::pi / 180.0);
  std::vector<double> state(r.contact_state.begin(), r.contact_state.end());
  out.channels.push_back(channel("time_s", "s", fs, t0, r.time_s));
  out.channels.push_back(channel("crank_angle_rad", "rad", fs, t0, std::move(angle_rad)));
  if (!r.slider_x_m.empty()) {
    out.channels.push_back(channel("disp_x_m", "m", fs, t0, r.slider_x_m));
    out.channels.push_back(channel("vel_x_mps", "m/s", fs, t0, r.slider_v_mps));
    out.channels.push_back(channel("accel_x_mps2", "m/s^2", fs, t0, r.slider_a_mps2));
  }
  out.channels.push_back(channel("contact_force_N", "N", fs, t0, r.contact_force_N));
  out.channels.push_back(channel("penetration_m", "m", fs, t0, r.penetration_m));
  out.channels.push_back(channel("friction_force_N", "N", fs, t0, r.friction_force_N));
  out.channels.push_back(channel("e_x_m", "m", fs, t0, r.e_x_m));
  out.channels.push_back(channel("e_y_m", "m", fs, t0, r.e_y_m));
  out.channels.push_back(channel("e_z_m", "m", fs, t0, r.e_z_m));
  out.channels.push_back(channel("contact_state", "", fs, t0, std::move(state)));
  out.wall_time_s = r.wall_time_s;
  out.log = r.log;
  return out;
}

const results::Channel* findChannel(const std::vector<results::Channel>& channels, const std::string& name) {
  for (const auto& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

CrankCycle lastCrankCycle(const std::vector<results::Channel>& channels) {
  const results::Channel* angle = findChannel(channels, "crank_angle_rad");
  const results::Channel* accel = findChannel(channels, "accel_x_mps2");
  if (!angle || !accel || angle->values.size() != accel->values.size() || angle->values.size() < 2)
    throw std::invalid_argument("the run has no crank_angle_rad and accel_x_mps2 channels of equal length");
  const results::Channel* disp = findChannel(channels, "disp_x_m");
  const results::Channel* vel = findChannel(channels, "vel_x_mps");
  const auto& a = angle->values;
  const double two_pi = 2.0 * std::numbers::pi;
  // Revolution boundaries: where the wrapped angle falls back by more than half a turn.
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 1; i < a.size(); ++i)
    if (a[i] < a[i - 1] - std::numbers::pi) starts.push_back(i);
  std::size_t begin = starts.back(), end = a.size();
  if (starts.size() >= 2 && (end - begin) * 10 < (starts.back() - starts[starts.size() - 2]) * 9) {
    // The last piece is a fragment: take the revolution before it.
    end = starts.back();
    begin = starts[starts.size() - 2];
  }
  CrankCycle c;
  std::vector<std::size_t> order;
  for (std::size_t i = begin; i < end; ++i) order.push_back(i);
  auto wrapped = [&](std::size_t i) { return std::fmod(std::fmod(a[i], two_pi) + two_pi, two_pi) * 180.0 / std::numbers::pi; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return wrapped(x) < wrapped(y); });
  for (std::size_t i : order) {
    const double deg = wrapped(i);
    if (!c.angle_deg.empty() && deg <= c.angle_deg.back()) continue;  // keep angles strictly increasing
    c.angle_deg.push_back(deg);
    c.accel_mps2.push_back(accel->values[i]);
    if (disp && disp->values.size() == a.size()) c.disp_m.push_back(disp->values[i]);
    if (vel && vel->values.size() == a.size()) c.vel_mps.push_back(vel->values[i]);
  }
  return c;
}

std::vector<double> sampleAtAngles(const std::vector<double>& x, const std::vector<double>& v,
                                   const std::vector<double>& grid) {
  std::vector<double> out(grid.size(), NAN);
  const std::size_t n = std::min(x.size(), v.size());
  if (n == 0) return out;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double g = std::fmod(std::fmod(grid[k], 360.0) + 360.0, 360.0);
    const auto it = std::upper_bound(x.begin(), x.begin() + static_cast<long>(n), g);
    const std::size_t hi = static_cast<std::size_t>(it - x.begin());
    // Neighbours across the 0/360 seam are joined periodically.
    const std::size_t i1 = hi == n ? 0 : hi;
    const std::size_t i0 = hi == 0 ? n - 1 : hi - 1;
    double x0 = x[i0], x1 = x[i1];
    double gg = g;
    if (x1 <= x0) {  // the interval wraps
      x1 += 360.0;
      if (gg < x0) gg += 360.0;
    }
    const double span = x1 - x0;
    const double f = span > 0 ? (gg - x0) / span : 0.0;
    out[k] = v[i0] + f * (v[i1] - v[i0]);
  }
  return out;
}

std::vector<double> crankGrid_deg(int n) {
  std::vector<double> g(static_cast<std::size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) g[static_cast<std::size_t>(k)] = 360.0 * k / n;
  return g;
}

}  // namespace jw::sim
