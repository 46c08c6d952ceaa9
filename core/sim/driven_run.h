#pragma once
// Runs a study: the driven mechanism for settling cycles then recorded cycles
// (the rig), or a free run for a duration (the IFToMM benchmark).
#include <functional>
#include <optional>

#include "core/sim/run_result.h"
#include "core/study/study.h"

namespace jw::sim {

struct RunOptions {
  std::optional<int> cycles;           // overrides solver.cycles
  std::optional<int> settling_cycles;  // overrides solver.settling_cycles
  std::optional<double> duration_s;    // free runs
  std::optional<double> sample_rate_hz;
  // Progress in [0, 1]; return false to cancel (the run stops within one step).
  std::function<bool(double fraction)> progress;
  // Called on the run's thread after each recorded output sample with the result
  // so far (each vector one entry longer than at the previous call); for live
  // views. Keep it cheap: it runs inside the integration loop.
  std::function<void(const RunResult& partial)> sample;
  // Contact point on the ball at rho = factor * R1 along n (1: the ball surface).
  double contact_radius_factor = 1.0;
};

// The initial state: assembly pose, the clearance joints held ideal (ball
// centred in the socket) while the velocities are made consistent with the
// joints and the driver by a mass-weighted projection.
mb::State consistentInitialState(const study::Study& st, const mb::System& sys);

RunResult runStudy(const study::Study& st, const RunOptions& opt = {});

}  // namespace jw::sim
