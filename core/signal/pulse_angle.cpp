#include "core/signal/pulse_angle.h"

#include <algorithm>
#include <numbers>

namespace jw::signal {

std::optional<PulseAngle> angleFromOncePerRevPulse(const std::vector<double>& time_s,
                                                   const std::vector<double>& pulse) {
  if (time_s.size() != pulse.size() || pulse.size() < 3) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(pulse.begin(), pulse.end());
  if (*hi <= *lo) return std::nullopt;
  PulseAngle out;
  out.threshold = 0.5 * (*lo + *hi);
  for (std::size_t i = 1; i < pulse.size(); ++i)
    if (pulse[i - 1] < out.threshold && pulse[i] >= out.threshold) {
      const double f = (out.threshold - pulse[i - 1]) / (pulse[i] - pulse[i - 1]);
      out.edge_time_s.push_back(time_s[i - 1] + f * (time_s[i] - time_s[i - 1]));
    }
  const auto& e = out.edge_time_s;
  if (e.size() < 2) return std::nullopt;
  out.angle_rad.resize(time_s.size());
  const double two_pi = 2.0 * std::numbers::pi;
  std::size_t k = 0;  // edge interval [e[k], e[k+1]] used for time_s[i]
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    const double t = time_s[i];
    while (k + 2 < e.size() && t > e[k + 1]) ++k;
    const double period_s = e[k + 1] - e[k];
    out.angle_rad[i] = two_pi * (static_cast<double>(k) + (t - e[k]) / period_s);
  }
  return out;
}

}  // namespace jw::signal
