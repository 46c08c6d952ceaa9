#pragma once
// What one engine run produces: sampled output channels, solver statistics,
// contact events and the energy balance. Plain data; the database stores it.
#include <string>
#include <vector>

#include "core/multibody/integrator.h"

namespace jw::sim {

struct EnergyBalance {
  double kinetic_start_J = 0.0, kinetic_end_J = 0.0;
  double potential_start_J = 0.0, potential_end_J = 0.0;
  double work_driver_J = 0.0, work_elastic_J = 0.0, work_damping_J = 0.0, work_friction_J = 0.0,
         work_applied_J = 0.0;
  double residual_J = 0.0;  // (T + V)_end - (T + V)_start - sum of works: zero for an exact integration
  double scale_J = 0.0;     // the largest energy term, for a relative figure
  double relativeResidual() const { return scale_J > 0 ? residual_J / scale_J : 0.0; }
};

struct ContactInterval {
  double start_s = 0.0, end_s = 0.0;  // a free-flight interval: contact lost at start, regained at end
  double impact_velocity_mps = 0.0;   // d(delta)/dt at the re-contact
};

// A stored steady state of a driven run, for warm starts (RunOptions::warm_start):
// the integrator state where the recorded cycles began, with what the state
// vector does not hold (the time, each clearance joint's impact velocity).
struct SteadyState {
  std::vector<double> y;                    // mb::System's state layout for the run's model
  double time_s = 0.0;
  double crank_angle_rad = 0.0;             // the driver phase in y (unwrapped)
  std::vector<double> impact_velocity_mps;  // per clearance joint
};

struct RunResult {
  // One entry per output sample.
  std::vector<double> time_s, crank_angle_deg, slider_x_m, slider_v_mps, slider_a_mps2;
  std::vector<double> contact_force_N, penetration_m, friction_force_N;
  std::vector<double> e_x_m, e_y_m, e_z_m;  // ball centre minus socket centre, world frame
  std::vector<int> contact_state;            // 0 free flight, 1 onset within the sample interval, 2 contact
  std::vector<double> sensor_a_mps2;         // the accelerometer's signal, when the study defines a sensor
  std::vector<double> guide_friction_N;      // friction force in the first prismatic guide with friction

  mb::IntegrationStats stats;
  mb::IntegrationStats recorded_stats;  // the recorded cycles alone (counts only; drift and step extremes as in stats)
  std::vector<mb::ContactEvent> events;
  std::vector<ContactInterval> free_flights;
  EnergyBalance energy;
  double wall_time_s = 0.0;
  double recorded_wall_time_s = 0.0;  // the recorded cycles alone, after settling
  double max_position_drift = 0.0;
  bool cancelled = false;
  std::string log;
  // Warm starts: the state at the start of the recorded cycles (driven runs), to
  // start a nearby run from; whether this run started warm (false also after a
  // fallback to a cold start) and why it fell back.
  SteadyState steady_state;
  bool warm_started = false;
  std::string warm_start_note;
};

}  // namespace jw::sim
