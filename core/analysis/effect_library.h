#pragma once
// The library of candidate effects: each is a real model extension, expressed
// as a change of the study that the engine simulates (driver harmonics, guide
// friction, sensor resonance / tilt / offset, base motion, re-assembled
// geometry, body mass), with its parameters and bounds.
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jw::analysis {

struct EffectParam {
  std::string name, unit;
  double lower = 0, upper = 0;  // physical bounds
  double null_value = NAN;      // the value at which the effect vanishes (NaN: none, e.g. a resonance)
  double step = 0;              // finite-difference step and scale (physical units)
  bool log_scale = false;       // fitted in log(value)
};

struct EffectVariant {
  std::string id;       // one of candidateIds()
  std::string variant;  // e.g. "order 2", "rod_length", "slider"
  std::vector<EffectParam> params;
  std::vector<std::vector<double>> starts;  // screening start points when there is no null (physical)
  bool synchronous = true;  // crank-synchronous (fitted on the cycle average)
};

// Variants applicable to the resolved study (sensor present, RSSP geometry, ...).
std::vector<EffectVariant> effectLibrary(const nlohmann::json& study, double crank_hz, double sample_rate_hz);

// The study with the effect applied at physical parameter values.
nlohmann::json applyEffect(const nlohmann::json& study, const EffectVariant& v, const std::vector<double>& values);

// Reported parameters (physical, in the study's field names where possible).
nlohmann::json effectParametersJson(const EffectVariant& v, const std::vector<double>& values,
                                    const std::vector<double>& sigmas = {});

// Plausible variations of the uncertain parameters (one-sigma), for the model-form floor.
struct Perturbation {
  std::string description;
  nlohmann::json study;
  std::string same_as;  // "id/variant" of the effect that varies this very parameter (its fit absorbs it), or empty
};
std::vector<Perturbation> modelFormPerturbations(const nlohmann::json& study);

}  // namespace jw::analysis
