#pragma once
// Time integration of a System with Boost.Odeint's Dormand-Prince 5(4) stepper
// under odeint's step-size controller, with
//  - a weighted error norm: positions get an absolute tolerance rtol * length
//    scale (a relative one would depend on where the world origin is, and the
//    contact penetrations of 1e-7 m are differences of coordinates of 0.1 m),
//    velocities a mixed one;
//  - dense output (the stepper's own continuous extension) for output samples
//    and for event location;
//  - contact onset and separation located by a TOMS 748 root finder on the
//    penetration of every clearance joint, the step cut there and restarted;
//  - coordinate projection when the constraint drift exceeds a tolerance.
#include <functional>
#include <string>
#include <vector>

#include "core/multibody/system.h"

namespace jw::mb {

struct IntegratorSettings {
  double relative_tolerance = 1e-6;
  double length_scale_m = 1e-4;        // absolute position tolerance = rtol * this
  double velocity_scale_mps = 1e-1;    // absolute velocity tolerance = rtol * this
  double max_step_s = 1e-3;
  double initial_step_s = 1e-6;
  double projection_tolerance = 1e-10;  // project when any position constraint error exceeds this (m or rad)
  double event_time_tolerance_s = 1e-12;
  // Divergence guards: a step below min_step_s (the contact is too stiff for an
  // explicit method at this tolerance), a penetration beyond this fraction of
  // the ball radius (outside any contact model's validity), or an energy
  // balance off by more than this fraction of the largest energy term.
  double min_step_s = 1e-10;
  double max_penetration_fraction = 0.1;
  double max_energy_error_fraction = 0.5;
  // Chatter beyond resolution: more contact events per simulated second than this.
  double max_event_rate_per_s = 1e5;
  long max_steps = 100'000'000;
};

struct ContactEvent {
  double time_s = 0.0;
  int joint = 0;
  bool onset = true;               // false: separation
  double normal_velocity_mps = 0.0;  // d(delta)/dt at the event
};

struct IntegrationStats {
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  long contact_onsets = 0;
  long contact_separations = 0;
  long projections = 0;
  double max_position_drift = 0.0;  // largest constraint error seen before a projection (m or rad)
  double max_velocity_drift = 0.0;
  double min_step_s = 0.0, max_step_s = 0.0;
};

class Integrator {
 public:
  // Called at every requested sample time with the dense-output state.
  using SampleFn = std::function<void(double t, const State& y)>;
  // Called now and then with the current time; return false to stop (cancel).
  using ProgressFn = std::function<bool(double t)>;

  Integrator(const System& system, const IntegratorSettings& settings);

  // Integrates y from t to tEnd. sampleTimes must be sorted; those in (t, tEnd]
  // are reported through onSample. Returns false when cancelled.
  bool integrate(State& y, double& t, double tEnd, const std::vector<double>& sampleTimes, const SampleFn& onSample,
                 const ProgressFn& onProgress = {});

  const IntegrationStats& stats() const { return stats_; }
  const std::vector<ContactEvent>& events() const { return events_; }
  // Sets each clearance joint's contact state from y (call before the first integrate).
  void initialiseContactStates(const State& y);

 private:
  const System& sys_;
  IntegratorSettings set_;
  std::vector<double> atol_, rtolWeight_;
  std::vector<bool> inContact_;
  IntegrationStats stats_;
  std::vector<ContactEvent> events_;
  double dt_;
  double energyStart_ = 0.0, kineticStart_ = 0.0, potentialStart_ = 0.0, timeStart_ = 0.0;
  bool energyStartSet_ = false;
  void checkDivergence(const State& y, double t) const;
};

}  // namespace jw::mb
