#include "core/wear/cycle_jump.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jw::wear {

namespace {
double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
}  // namespace

CycleJumpStats runCycleJump(std::vector<double>& depth, const CycleJumpSettings& s, const CycleRateFn& rate,
                            const JumpAcceptedFn& onAccepted) {
  if (s.total_cycles < 0) throw std::invalid_argument("cycle jump: negative number of cycles");
  if (!(s.tolerance > 0.0)) throw std::invalid_argument("cycle jump: the tolerance must be positive");
  CycleJumpStats st;
  if (s.total_cycles == 0) return st;
  const size_t n = depth.size();
  std::vector<double> r0(n), rh(n), hh(n), hf(n);
  auto simulate = [&](const std::vector<double>& h, std::vector<double>& r) {
    std::fill(r.begin(), r.end(), 0.0);
    rate(h, r);
    ++st.simulated_cycles;
  };
  long N = s.cycle_by_cycle ? 1 : std::max(1L, s.initial_jump);
  simulate(depth, r0);
  while (st.cycles < s.total_cycles) {
    N = std::min(N, s.total_cycles - st.cycles);
    if (s.max_jump > 0) N = std::min(N, s.max_jump);
    double err = 0.0;
    if (N == 1) {
      for (size_t i = 0; i < n; ++i) depth[i] += r0[i];
    } else {
      const long n1 = N / 2, n2 = N - n1;
      for (size_t i = 0; i < n; ++i) {
        hh[i] = depth[i] + n1 * r0[i];
        hf[i] = depth[i] + N * r0[i];
      }
      simulate(hh, rh);
      for (size_t i = 0; i < n; ++i) hh[i] += n2 * rh[i];  // the two-half result
      const double m2 = maxOf(hh), mf = maxOf(hf);
      err = m2 > 0.0 ? std::abs(m2 - mf) / m2 : 0.0;
      if (err > s.tolerance) {
        ++st.rejected;
        N = std::max(1L, static_cast<long>(N * std::clamp(0.9 * std::sqrt(s.tolerance / err), 0.2, 0.5)));
        continue;
      }
      depth.swap(hh);
    }
    st.cycles += N;
    ++st.jumps;
    st.largest_jump = std::max(st.largest_jump, N);
    if (onAccepted && !onAccepted(st.cycles, depth, N, err)) break;
    if (st.cycles >= s.total_cycles) break;
    simulate(depth, r0);
    if (!s.cycle_by_cycle) {
      const double grow = err > 0.0 ? std::clamp(0.9 * std::sqrt(s.tolerance / err), 1.0, s.max_growth) : s.max_growth;
      N = std::max(N + 1, static_cast<long>(std::floor(N * grow)));
    }
  }
  return st;
}

}  // namespace jw::wear
