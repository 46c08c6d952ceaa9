#pragma once
// One run of a sweep, wherever it executes (a local thread or an MPI worker):
// the run's study document in, the outputs the sweep keeps out. Plain C++.
// Tasks and outcomes encode to bytes (CBOR) so an MPI worker can receive the
// task and send the outcome back to rank 0, the only database writer.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/results/simulation_result.h"
#include "core/study/study.h"
#include "core/sweep/sweep_plan.h"

namespace jw::sweep {

struct SweepTask {
  int run_index = 0;
  int attempt = 1;
  nlohmann::json study;  // the run's study (sweep::runStudyJson)
  SweepOutputs outputs;
  SweepRunSettings run;
};

struct SweepOutcome {
  int run_index = 0;
  bool ok = false;
  bool cancelled = false;   // stopped by the cancel callback: the run goes back to pending
  std::string error;        // !ok: why (a StudyError names the field)
  nlohmann::json outputs = nlohmann::json::object();  // name -> number (see outputNames)
  results::SimulationResult result;  // channels only if outputs.series; wear map if outputs.wear
  std::string worker;  // "thread 3", "rank 2"
};

// Runs the task; never throws (a failure is an outcome with ok = false).
// keepGoing is polled during the run; returning false cancels it. progress, if
// set, gets the fraction of the whole task done (the simulation, then the wear
// prediction), from the thread that runs it.
SweepOutcome executeSweepTask(const SweepTask& task, const std::function<bool()>& keepGoing = {},
                              const std::function<void(double fraction)>& progress = {});

// The ideal-joint slider acceleration of a run (the closed form with the run's
// resolved study's geometry, core/study/rssp_geometry.h, at its driver's
// mean speed) at the given crank angles: the reference of
// accel_msd_ideal_m2ps4. Empty when the study has no driver or is not an
// RSSP the closed form describes.
std::vector<double> idealSliderAcceleration_mps2(const study::Study& study, const std::vector<double>& angle_deg);

// Output columns in their table order (statistics, contact summary, wear, timing).
const std::vector<std::string>& outputNames();

std::vector<std::uint8_t> encodeTask(const SweepTask& t);
SweepTask decodeTask(const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> encodeOutcome(const SweepOutcome& o);
SweepOutcome decodeOutcome(const std::vector<std::uint8_t>& bytes);

}  // namespace jw::sweep
