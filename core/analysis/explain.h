#pragma once
// Closing the loop with measured data: why does the simulation not match the
// rig? The analysis takes the study, a scheme and rig trials, and
//  1. aligns every trial on the crank angle (column, pulse, or the nominal
//     speed with the phase found by correlation with the simulation), forms the
//     cycle average of each trial and the grand average over trials;
//  2. estimates the noise floor from the trial-to-trial spread (pooled over
//     bands of crank harmonics) and the model-form floor from re-simulations
//     with plausible variations of the uncertain parameters (clearance, contact
//     friction, restitution, masses, drawing tolerances, solver tolerance);
//  3. analyses the residual (measured - simulated): mean offset, spectrum split
//     into crank-harmonic and non-harmonic content, correlation with the slider
//     velocity, its sign, the simulated acceleration and the contact force,
//     ringing, and tones in the non-synchronous part;
//  4. fits each candidate effect of the library (a real model extension that the
//     engine simulates: a merge patch on the study) by weighted least squares
//     (Ceres, re-simulating with the engine), the weights being the inverse of
//     noise + model-form variance per crank-harmonic band, and selects with a
//     likelihood-ratio test (Bonferroni over the candidates) and BIC, at most
//     two effects together, plus base vibration from significant non-harmonic
//     tones;
//     the parameters' uncertainty includes the plausible variations'
//     propagated through the fit; a fit whose model reproduces the trials
//     sample by sample is refined on every harmonic, phase included (phase lock);
//  5. reports the error before and after, the chosen effects with parameters and
//     uncertainty, the evidence, the runner-up candidates, and what no candidate
//     explains; and the curves behind those numbers (measured mean, nominal and
//     refitted model over the crank cycle, the residual's spectrum before and after).
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/rig_recording.h"

namespace jw::analysis {

struct MeasuredTrial {
  std::string name;
  std::vector<double> time_s, angle_rad, accel_mps2;  // angle unwrapped
  bool angle_measured = true;  // false: nominal speed, phase unknown
  bool phase_known = true;     // false: angle known up to a constant (tach pulse at an unknown crank position)
  std::string angle_source;
};

// The acceleration channel (default accel_x_mps2) of every trial of a recording.
std::vector<MeasuredTrial> trialsFromRecording(const io::RigRecording& rec, const std::string& channel = "accel_x_mps2");

struct ExplainOptions {
  int threads = 2;          // parallel engine runs
  int max_effects = 2;      // crank-synchronous effects selected together (base vibration comes on top)
  double alpha = 0.01;      // family-wise significance level of every decision
  int refine_top = 3;       // candidates refined by the nonlinear fit after the linearised screening
  int max_iterations = 8;   // Levenberg-Marquardt iterations per fit
  int lock_iterations = 6;  // of the phase-locked refit of the chosen effects (0: none)
  std::function<void(const std::string&)> log;  // progress lines
  std::function<bool()> cancelled;  // true: stop between engine runs (explain throws ExplainCancelled)
};

struct FittedParameter {
  std::string name, unit;
  double value = 0.0, sigma = 0.0;
};

struct FittedEffect {
  std::string id, variant;
  std::vector<FittedParameter> parameters;
  double explained_fraction = 0.0;  // of the residual mean square (raw time series) above the noise floor
  double delta_chi2 = 0.0, delta_bic = 0.0, p_value = 1.0;
  std::string evidence;
  nlohmann::json patch;  // the merge patch on the study
};

struct Unexplained {
  std::string description;
  double frequency_hz = 0.0, amplitude_mps2 = 0.0;
};

struct CandidateScore {
  std::string id, variant;
  double score = 0.0;  // delta BIC against the model without it (positive: supported)
  double delta_chi2 = 0.0, p_value = 1.0;
  bool significant = false;
  nlohmann::json parameters;
};

// The analysis as pictures (what the workbench's Loop closure tab and the report draw),
// computed from what the analysis already holds: no engine run of its own.
struct MarkedLine {
  double frequency_hz = 0.0;
  std::string label;
  bool found = false;  // found: explained by a claimed effect; false: left unexplained
};
struct LoopClosureCurves {
  // One crank cycle: points of the analysis' own crank-angle grid (every N/M-th,
  // no interpolation, so an RMS over them estimates the grid's RMS without bias).
  std::vector<double> angle_deg;
  std::vector<double> measured_mean_mps2, measured_spread_mps2;  // grand mean over trials; trial-to-trial standard deviation
  // The model before the fit and with the claimed effects (= nominal when none), as the
  // analysis predicts the samples (the prediction whose residual gives rms_before/after).
  std::vector<double> nominal_mps2, refitted_mps2;
  // Amplitude spectrum of the residual (measured - model) of all samples (Hann window,
  // power-averaged over trials; a sinusoid of amplitude A reads A), peak-held on a
  // logarithmic frequency grid. "after" is the residual whose RMS is rms_after_mps2.
  std::vector<double> frequency_hz, spectrum_before_mps2, spectrum_after_mps2;
  std::vector<MarkedLine> lines;  // claimed effects' lines (found) and the unexplained ones
  bool empty() const { return angle_deg.empty(); }
  nlohmann::json toJson() const;  // numbers rounded to 6 significant digits (a picture, not a result)
  static LoopClosureCurves fromJson(const nlohmann::json& j);  // tolerant: missing keys give empty vectors
};

struct ExplainReport {
  double rms_before_mps2 = 0, rms_after_mps2 = 0, noise_floor_mps2 = 0;
  double cycle_rms_before_mps2 = 0, cycle_rms_after_mps2 = 0, cycle_noise_floor_mps2 = 0, model_form_floor_mps2 = 0;
  // RMS difference between one simulated revolution and the next (clearance impacts), cycle-averaged metric
  double cycle_variability_mps2 = 0;
  double chi2_before = 0, chi2_after = 0;
  int dof = 0;
  std::vector<FittedEffect> effects;
  std::vector<Unexplained> unexplained;
  std::vector<CandidateScore> candidates;
  nlohmann::json features;  // the residual analysis (evidence)
  nlohmann::json final_patch = nlohmann::json::object();  // all chosen effects merged
  int simulations = 0;
  double wall_time_s = 0.0;
  std::vector<std::string> notes;
  LoopClosureCurves curves;  // written by toJson under "curves"
  nlohmann::json toJson() const;
  std::string summary() const;
};

struct ExplainCancelled : std::runtime_error {
  ExplainCancelled() : std::runtime_error("explain: cancelled") {}
};

ExplainReport explain(const nlohmann::json& studyDoc, int scheme, const std::vector<MeasuredTrial>& trials,
                      const ExplainOptions& options = {});

// The candidate library (ids): drive_speed_ripple, guide_friction, sensor_resonance,
// base_vibration, sensor_misalignment, geometry_error, mass_error.
std::vector<std::string> candidateIds();

}  // namespace jw::analysis
