#pragma once
// RunResult (the engine's per-run arrays) <-> results::SimulationResult (named,
// unit-tagged channels the database stores), and the crank-angle curves the
// views and reports draw from stored channels. No Qt; shared by the GUI, the
// CLI and sweeps.
//
// Channel names follow the rig CSV import (docs/measured-data.md), so a
// simulation and a trial are read the same way: time_s [s], crank_angle_rad
// [rad, wrapped to 0..2 pi], disp_x_m [m], vel_x_mps [m/s], accel_x_mps2
// [m/s^2] (x = the slider guide), then contact_force_N, penetration_m,
// friction_force_N, e_x_m/e_y_m/e_z_m (ball centre minus socket centre, world
// frame) and contact_state (0 free flight, 1 onset, 2 contact).
#include <string>
#include <vector>

#include "core/results/simulation_result.h"
#include "core/sim/run_result.h"

namespace jw::sim {

// Every output channel of `run`, sampled at `sample_rate_hz`, plus its wall time and log.
results::SimulationResult toSimulationResult(const RunResult& run, double sample_rate_hz);

// The named channel, or null.
const results::Channel* findChannel(const std::vector<results::Channel>& channels, const std::string& name);

// One crank revolution of a stored run, sample by sample, in increasing crank angle.
struct CrankCycle {
  std::vector<double> angle_deg;  // in [0, 360)
  std::vector<double> accel_mps2, disp_m, vel_mps;  // empty if the run has no such channel
};

// The last complete (or, failing that, the only) revolution of the stored
// channels; throws std::invalid_argument without crank_angle_rad or accel_x_mps2.
CrankCycle lastCrankCycle(const std::vector<results::Channel>& channels);

// values(angle) at each grid angle by linear interpolation, periodic over 360
// degrees; angle_deg must be increasing within [0, 360).
std::vector<double> sampleAtAngles(const std::vector<double>& angle_deg, const std::vector<double>& values,
                                   const std::vector<double>& grid_deg);

// k * 360 / n, k = 0..n-1.
std::vector<double> crankGrid_deg(int n);

}  // namespace jw::sim
