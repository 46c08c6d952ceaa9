#include "core/rssp/stored_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace jw::rssp {

namespace {

const results::Channel* find(const std::vector<results::Channel>& cs, const char* name) {
  for (const auto& c : cs)
    if (c.name == name) return &c;
  return nullptr;
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

std::optional<StoredMotion> lastRevolution(const std::vector<results::Channel>& cs) {
  const results::Channel* a = find(cs, "crank_angle_rad");
  const results::Channel* x = find(cs, "disp_x_m");
  if (!a || !x || a->values.size() != x->values.size() || a->values.size() < 2) return std::nullopt;
  const auto& v = a->values;
  // Revolution boundaries: where the wrapped angle falls back by more than half a turn.
  std::vector<std::size_t> wraps;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] < v[i - 1] - std::numbers::pi) wraps.push_back(i);
  std::size_t from = 0, to = v.size();
  if (wraps.size() >= 2) {
    from = wraps[wraps.size() - 2];
    to = wraps.back();
  } else if (wraps.size() == 1) {  // the longer part
    if (wraps[0] >= v.size() - wraps[0]) to = wraps[0];
    else from = wraps[0];
  }
  const results::Channel* e[3] = {find(cs, "e_x_m"), find(cs, "e_y_m"), find(cs, "e_z_m")};
  const bool gap = e[0] && e[1] && e[2] && e[0]->values.size() == v.size() && e[1]->values.size() == v.size() &&
                   e[2]->values.size() == v.size();
  StoredMotion m;
  for (std::size_t i = from; i < to; ++i) {
    m.angle_rad.push_back(v[i]);
    m.slider_x_m.push_back(x->values[i]);
    if (gap) {
      m.e_x_m.push_back(e[0]->values[i]);
      m.e_y_m.push_back(e[1]->values[i]);
      m.e_z_m.push_back(e[2]->values[i]);
    }
  }
  return m;
}

RunSample sampleAtAngle(const StoredMotion& m, double angle_rad) {
  const std::size_t n = m.angle_rad.size();
  RunSample s;
  if (n == 0) return s;
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  const auto at = [&](std::size_t i, std::size_t j, double w) {
    s.slider_x_m = (1.0 - w) * m.slider_x_m[i] + w * m.slider_x_m[j];
    if (!m.e_x_m.empty())
      s.e_m = math::Vec3((1.0 - w) * m.e_x_m[i] + w * m.e_x_m[j], (1.0 - w) * m.e_y_m[i] + w * m.e_y_m[j],
                         (1.0 - w) * m.e_z_m[i] + w * m.e_z_m[j]);
    return s;
  };
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(m.angle_rad.begin(), m.angle_rad.end(), a) -
                                                 m.angle_rad.begin());
  if (k > 0 && k < n) {
    const double a0 = m.angle_rad[k - 1], a1 = m.angle_rad[k];
    return at(k - 1, k, a1 > a0 ? (a - a0) / (a1 - a0) : 0.0);
  }
  // Across the wrap: from the last sample to the first one a turn later.
  const double last = m.angle_rad[n - 1], first = m.angle_rad[0] + kTwoPi;
  const double span = first - last;
  if (span > 10.0 * std::numbers::pi / 180.0) return at(k == 0 ? 0 : n - 1, k == 0 ? 0 : n - 1, 0.0);
  const double aa = k == 0 ? a + kTwoPi : a;
  return at(n - 1, 0, span > 0.0 ? std::clamp((aa - last) / span, 0.0, 1.0) : 0.0);
}

}  // namespace jw::rssp
