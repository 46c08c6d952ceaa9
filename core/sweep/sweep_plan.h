#pragma once
// A design study over the study file: a sweep file (JSON, "jointwear-sweep")
// names a base study (a path or inline), optionally a scheme and a merge patch
// over it, the parameters to vary (JSON pointers into the scheme-resolved
// study, each with a list of values or a numeric range), the design (full
// factorial, or a Latin hypercube with a seed) and which outputs to keep.
// Plain C++, no Qt. Every parse error names the offending field
// ("parameters[1].range.to: must be greater than from").
//
// A run's study is: base study -> scheme patch -> base_patch -> each varied
// pointer set to its value; it is validated by study::buildStudy when the run
// starts, so a bad combination fails that run only.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jw::sweep {

struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepParameter {
  std::string name;     // column name in the results table (default: the pointer)
  std::string pointer;  // RFC 6901, e.g. "/joints/C/radial_clearance_m"
  enum class Kind { Values, Range } kind = Kind::Values;
  std::vector<nlohmann::json> values;  // Kind::Values: any JSON (numbers, strings, objects, null)
  double from = 0.0, to = 0.0;         // Kind::Range
  int count = 0;                       // Kind::Range, full factorial: number of points, ends included
  bool log_scale = false;              // Kind::Range: geometric spacing / log-uniform sampling
  bool integer = false;                // Kind::Range: values rounded to integers
};

struct SweepDesign {
  enum class Type { FullFactorial, LatinHypercube } type = Type::FullFactorial;
  int samples = 0;         // Latin hypercube: number of runs
  std::uint64_t seed = 1;  // Latin hypercube
};

struct WearSummarySettings {
  double hours = 7.5;
  std::optional<long> cycles;
  std::optional<double> jump_tolerance;
  std::optional<int> mesh_nodes;
  std::optional<double> sample_rate_hz;
  int map_rows = 31, map_columns = 60;  // the wear map stored with the simulation
};

struct SweepOutputs {
  bool statistics = true;  // Table-7 acceleration statistics + contact summary of the last cycle
  bool series = true;      // the full sampled channels (needed to open the run's curves in the workbench)
  std::optional<WearSummarySettings> wear;  // wear prediction summary (core/wear) per run
};

struct SweepRunSettings {
  std::optional<int> cycles;
  std::optional<int> settling_cycles;
  std::optional<double> sample_rate_hz;
};

struct SweepDefinition {
  std::string name;
  std::string description;
  nlohmann::json study_doc;  // the base study file as given (with its schemes)
  std::optional<int> scheme;
  nlohmann::json base_patch = nlohmann::json::object();
  nlohmann::json base;  // study_doc with the scheme patch and base_patch applied, "schemes" removed
  std::vector<SweepParameter> parameters;
  SweepDesign design;
  SweepOutputs outputs;
  SweepRunSettings run;
};

// One run of the design: the value of each parameter, in parameter order.
struct SweepRunSpec {
  int index = 0;
  std::vector<nlohmann::json> values;
};

// text: the sweep file; base_dir: where a relative "study" path is resolved.
SweepDefinition parseSweep(const std::string& text, const std::string& base_dir, const std::string& source = "sweep");
SweepDefinition loadSweepFile(const std::string& path);

// Every run of the design, index 0..N-1. Full factorial: the first parameter
// varies slowest. Latin hypercube: for every parameter, each of the N equal
// strata of [0, 1) holds exactly one run's sample (u mapped to the range, or to
// value index floor(u * size) for a list). Deterministic for a seed on every
// platform (mt19937_64 and our own shuffle, not std::shuffle/distributions).
std::vector<SweepRunSpec> expandDesign(const SweepDefinition& def);
// The unit-cube samples behind a Latin hypercube: u[run][parameter] in [0, 1).
std::vector<std::vector<double>> latinHypercube(int samples, int dimensions, std::uint64_t seed);

// The run's study document (validated later by buildStudy).
nlohmann::json runStudyJson(const SweepDefinition& def, const SweepRunSpec& run);
// {"parameter name": value, ...}
nlohmann::json runParametersJson(const SweepDefinition& def, const SweepRunSpec& run);

// Everything that determines the runs and their outputs, canonical (sorted
// keys): stored with the sweep, and hashed to recognise the same sweep on resume.
nlohmann::json canonicalDefinition(const SweepDefinition& def);
std::string definitionHash(const SweepDefinition& def);  // 16 hex digits, FNV-1a 64 of the canonical dump

nlohmann::json outputsToJson(const SweepOutputs& o);
SweepOutputs outputsFromJson(const nlohmann::json& j);
nlohmann::json runSettingsToJson(const SweepRunSettings& r);
SweepRunSettings runSettingsFromJson(const nlohmann::json& j);

}  // namespace jw::sweep
