#pragma once
// A synthetic test rig: the engine with effects switched on (a merge patch on
// the study), sensor noise, trials with different noise seeds, written as rig
// CSV text (with or without a crank-angle column). For tests of the
// measured-data analysis and for the default project's demo experiment. The
// files say they are synthetic in their metadata: no one should mistake them
// for rig measurements.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jw::analysis {

struct SyntheticRigOptions {
  int scheme = 0;
  nlohmann::json effects = nlohmann::json::object();  // RFC 7386 merge patch on the scheme-resolved study
  int trials = 3;
  int cycles = 4;
  double noise_mps2 = 0.05;        // white Gaussian sensor noise (standard deviation)
  unsigned seed = 1;               // trial k uses seed + k
  bool angle_column = true;
  bool random_base_phase = true;   // a base_motion gets a random phase per trial (it is not locked to the crank)
  // An extra signal component added to the accelerometer (trial index, time from the start of the file).
  std::function<double(int trial, double t)> extra;
  std::string label = "synthetic";
  // Departures from the tidy layout, as other rigs write files:
  double sample_rate_hz = 0.0;     // > 0: the engine's output rate for the trials (default: the study's)
  double start_angle_deg = 0.0;    // the file starts at the first sample at or after this crank angle (of the first recorded revolution)
  double time_offset_s = 0.0;      // added to the time column (the acquisition clock did not start at 0)
  bool pulse_column = false;       // without an angle column: a once-per-revolution tach pulse (5 V for 10 deg after crank angle 0)
};

struct SyntheticTrialFile {
  std::string name;  // suggested file name, "synthetic_scheme2_trial1.csv"
  std::string csv;
};

std::vector<SyntheticTrialFile> makeSyntheticRig(const nlohmann::json& studyDoc, const SyntheticRigOptions& options);

}  // namespace jw::analysis
