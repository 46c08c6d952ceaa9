#include "core/signal/crank_trimming.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace jw::signal {

std::vector<double> unwrapAngle(const std::vector<double>& a) {
  std::vector<double> out(a.size());
  double offset = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i > 0 && a[i] - a[i - 1] < -std::numbers::pi) offset += 2.0 * std::numbers::pi;
    if (i > 0 && a[i] - a[i - 1] > std::numbers::pi) offset -= 2.0 * std::numbers::pi;
    out[i] = a[i] + offset;
  }
  return out;
}

std::string TrimResult::describe() const {
  std::ostringstream os;
  os << "kept samples " << begin << ".." << end << ": crank speed within [" << low_threshold_radps << ", "
     << high_threshold_radps << "] rad/s around the steady " << steady_speed_radps << " rad/s";
  return os.str();
}

TrimResult detectSteadyCrank(const std::vector<double>& t, const std::vector<double>& a, const TrimOptions& o) {
  const std::size_t n = t.size();
  if (n < 3 || a.size() != n) throw std::invalid_argument("detectSteadyCrank: need at least 3 samples of time and angle");
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  const std::size_t h = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.5 * o.speed_window_s / dt)));
  std::vector<double> speed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= h ? i - h : 0, hi = std::min(n - 1, i + h);
    speed[i] = (a[hi] - a[lo]) / (t[hi] - t[lo]);
  }
  std::vector<double> sorted = speed;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  TrimResult r;
  r.steady_speed_radps = sorted[n / 2];
  const double band = o.speed_tolerance * std::abs(r.steady_speed_radps);
  r.low_threshold_radps = r.steady_speed_radps - band;
  r.high_threshold_radps = r.steady_speed_radps + band;
  auto inBand = [&](std::size_t i) { return speed[i] >= r.low_threshold_radps && speed[i] <= r.high_threshold_radps; };
  r.begin = 0;
  while (r.begin < n && !inBand(r.begin)) ++r.begin;
  r.end = n;
  while (r.end > r.begin && !inBand(r.end - 1)) --r.end;
  return r;
}

}  // namespace jw::signal
