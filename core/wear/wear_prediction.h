#pragma once
// The wear loop of the paper's Figure 5 (dynamics -> contact pressure -> wear
// depth -> geometry update -> dynamics) over many crank cycles of a driven study:
// the shell mesh's depths enter the dynamics through System::setShellClearance
// (the worn clearance in direction n: the penetration of every contact model)
// and, for foundation models, System::setShellElasticForce (the pressure
// integral over the worn mesh); one cycle is integrated with the contact
// sampled at sample_rate_hz for the local Archard wear; the cycle jump
// (core/wear/cycle_jump.h) extrapolates it over the predicted hours.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/results/simulation_result.h"
#include "core/study/study.h"
#include "core/wear/cycle_jump.h"
#include "core/wear/shell_mesh.h"

namespace jw::wear {

struct WearOptions {
  double hours = 7.5;                   // predicted running time at the driver's speed
  std::optional<long> cycles;           // overrides hours
  std::optional<double> jump_tolerance;  // overrides joints.C.wear.jump_tolerance
  std::optional<int> mesh_nodes;         // overrides joints.C.wear.mesh_nodes
  std::optional<int> settling_cycles;    // before the first wear cycle; default: the study's solver.settling_cycles
  double sample_rate_hz = 10000.0;      // contact sampling for the wear integral
  int resettle_cycles = 1;              // integrated after every shell update before the wear cycle
  double wear_coefficient_scale = 1.0;  // multiplies the study's coefficient (verification runs)
  std::optional<double> wear_coefficient_m2_per_N;  // replaces it (calibration)
  bool cycle_by_cycle = false;          // the reference: a shell update after every cycle, no jump
  long initial_jump = 2;
  int clearance_joint = 0;
  // Progress: fraction of the predicted cycles done and a status line; return false to cancel.
  std::function<bool(double fraction, const std::string& status)> progress;
};

struct WearHistoryPoint {
  long cycle = 0;
  double max_depth_m = 0.0;
  double worn_volume_m3 = 0.0;
  double clearance_growth_m = 0.0;  // worn clearance at the contact point, averaged over the last simulated cycle
  long jump = 0;
  double jump_error = 0.0;
};

struct WearResult {
  ShellMesh mesh{1.0, 1};  // the worn shell: node positions (socket frame) and depths
  long cycles = 0;
  int cycle_jumps = 0, rejected_jumps = 0, simulated_cycles = 0;
  long largest_jump = 0;
  double max_depth_m = 0.0, worn_volume_m3 = 0.0;
  std::array<double, 4> quadrant_max_depth_m{0, 0, 0, 0};
  std::vector<WearHistoryPoint> history;
  double wear_coefficient_m2_per_N = 0.0;
  double jump_tolerance = 0.0;
  double sliding_distance_per_cycle_m = 0.0;  // contact-point slip over the first wear cycle
  double normal_force_mean_N = 0.0;           // over the first wear cycle
  double sliding_work_per_cycle_J = 0.0;      // integral of F_n |v_t| dt at the contact point, first wear cycle
  double hours = 0.0;
  double wall_time_s = 0.0;
  bool cancelled = false;
  std::string log;
};

WearResult predictWear(const study::Study& st, const WearOptions& opt = {});

// The depth map resampled on a latitude-longitude grid about the socket's z axis
// (rows: polar angle over [0, pi], columns: azimuth over [0, 2 pi)), as the database stores it.
results::WearMap toWearMap(const ShellMesh& mesh, int rows, int columns);

}  // namespace jw::wear
