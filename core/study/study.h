#pragma once
// The study file: a JSON document that describes a complete study (bodies,
// joints, clearance joint, materials, contact and friction model, driver,
// solver settings, outputs) and its schemes. A scheme is an RFC 7386 JSON merge
// patch over the base study ("schemes": {"2": {"name": ..., "patch": {...}}}),
// so a variant states only what differs. Reading validates every field and
// names the offending one ("joints.C.radial_clearance_m: must be positive").
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/multibody/integrator.h"
#include "core/multibody/model.h"

namespace jw::study {

struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OutputSettings {
  int slider_body = -1;
  math::Vec3 slider_axis_W = math::Vec3::UnitX();
  int crank_body = -1;
  double sample_rate_hz = 5000.0;
};

struct RunSettings {
  mb::IntegratorSettings integrator;
  bool length_scale_given = false;
  int settling_cycles = 3;
  int cycles = 1;
  double duration_s = 0.0;  // free runs (no driver): simulated time
};

struct SchemeInfo {
  int id = 0;
  std::string name;
  std::string description;
};

struct Study {
  std::string name;
  int scheme = -1;  // -1: the base study without a scheme patch
  std::string scheme_name;
  nlohmann::json resolved;  // the base with the scheme patch applied: exactly what was run
  mb::Model model;
  OutputSettings outputs;
  RunSettings run;
};

// Parses JSON text; a syntax error names line and column.
nlohmann::json parseStudyJson(const std::string& text, const std::string& sourceName = "study");
std::vector<SchemeInfo> listSchemes(const nlohmann::json& doc);
// Applies scheme `scheme` (if given) and builds the validated model.
Study buildStudy(const nlohmann::json& doc, std::optional<int> scheme);
Study loadStudyFile(const std::string& path, std::optional<int> scheme);

}  // namespace jw::study
