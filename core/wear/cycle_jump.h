#pragma once
// Cycle jump for wear over many load cycles: simulate one cycle on the current
// shell, extrapolate its wear increment over N cycles, update the shell, repeat
// (the "cycle jump" of fatigue and wear analysis; as used for joint wear by
// S. Mukras, N. H. Kim, W. G. Sawyer et al., Wear 266 (2009), with a fixed
// jump). Here N is adaptive, by step doubling: one jump of N cycles is compared
// with two jumps of N/2 (the second from a cycle simulated on the half-worn
// shell); the jump is accepted when the maximum depths differ by at most
// tolerance (relative), the more accurate two-half result is kept, and the next
// N follows the error (Euler: error ~ N^2, so N * 0.9 sqrt(tol / err), at most
// max_growth times larger). A rejected jump is retried with a smaller N; N = 1
// is plain cycle-by-cycle integration.
#include <functional>
#include <vector>

namespace jw::wear {

struct CycleJumpSettings {
  long total_cycles = 0;
  double tolerance = 0.01;  // relative change of the maximum depth
  long initial_jump = 2;
  long max_jump = 0;        // 0: no limit
  double max_growth = 4.0;
  bool cycle_by_cycle = false;  // N = 1 throughout (the reference)
};

struct CycleJumpStats {
  long cycles = 0;             // crank cycles predicted
  int jumps = 0;               // accepted shell updates
  int rejected = 0;            // jumps retried with a smaller N
  int simulated_cycles = 0;    // cycles actually integrated (calls of the rate function)
  long largest_jump = 0;
};

// rate(depth, increment): simulate one cycle on the shell of node depths `depth`
// and return its per-node wear increment. onAccepted(cycles, depth, jump, error)
// after every accepted jump; return false to stop (cancel).
using CycleRateFn = std::function<void(const std::vector<double>& depth_m, std::vector<double>& increment_m)>;
using JumpAcceptedFn = std::function<bool(long cycles, const std::vector<double>& depth_m, long jump, double error)>;

CycleJumpStats runCycleJump(std::vector<double>& depth_m, const CycleJumpSettings& settings, const CycleRateFn& rate,
                            const JumpAcceptedFn& onAccepted = {});

}  // namespace jw::wear
