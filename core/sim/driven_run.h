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
  // Warm start (driven runs): start from a stored steady state of a nearby run
  // (RunResult::steady_state) instead of the assembly pose and the settling
  // cycles. The state is projected onto this model's joints, then run for
  // warm_check_cycles cycles ending where the recorded cycles of a cold run begin
  // (time axes agree); it has settled when the state after the last check cycle
  // repeats the one before it within the tolerances below. If it does not (or the state does not
  // fit the model), the run falls back to a cold start and says why in
  // RunResult::warm_start_note.
  std::optional<SteadyState> warm_start;
  int warm_check_cycles = 1;  // run before recording, instead of the settling cycles; the last one is checked
  double warm_settle_position_m = 1e-6;    // of any joint point or centre of mass (periodicityError)
  double warm_settle_velocity_mps = 1e-3;
};

// How far state b is from repeating state a (driven runs, one cycle apart): the
// largest difference in position (m) and velocity (m/s) of any joint point or
// centre of mass.
struct PeriodicityError {
  double position_m = 0.0;
  double velocity_mps = 0.0;
};
PeriodicityError periodicityError(const mb::System& sys, const mb::State& a, const mb::State& b);

// The initial state: assembly pose, the clearance joints held ideal (ball
// centred in the socket) while the velocities are made consistent with the
// joints and the driver by a mass-weighted projection.
mb::State consistentInitialState(const study::Study& st, const mb::System& sys);

RunResult runStudy(const study::Study& st, const RunOptions& opt = {});

}  // namespace jw::sim
