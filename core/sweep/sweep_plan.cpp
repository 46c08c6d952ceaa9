#include "core/sweep/sweep_plan.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/study/study.h"

namespace jw::sweep {

using json = nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& msg) { throw SweepError(field + ": " + msg); }

double number(const json& o, const std::string& key, const std::string& field) {
  if (!o.contains(key)) fail(field + "." + key, "is missing");
  if (!o[key].is_number() || !std::isfinite(o[key].get<double>())) fail(field + "." + key, "must be a finite number");
  return o[key].get<double>();
}

std::optional<int> optInt(const json& o, const std::string& key, const std::string& field, int min) {
  if (!o.contains(key) || o[key].is_null()) return std::nullopt;
  if (!o[key].is_number_integer() || o[key].get<long long>() < min)
    fail(field + "." + key, "must be an integer >= " + std::to_string(min));
  return o[key].get<int>();
}

void allowOnly(const json& o, const std::string& field, std::initializer_list<const char*> keys) {
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool ok = false;
    for (const char* k : keys) ok = ok || it.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      fail((field.empty() ? "" : field + ".") + it.key(), "unknown field (allowed: " + list + ")");
    }
  }
}

json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return study::parseStudyJson(ss.str(), path);
}

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

json rangeValue(const SweepParameter& p, double u) {
  double v = p.log_scale ? std::exp(std::log(p.from) + u * (std::log(p.to) - std::log(p.from))) : p.from + u * (p.to - p.from);
  if (p.integer) return json(static_cast<long long>(std::llround(v)));
  return json(v);
}

}  // namespace

SweepOutputs outputsFromJson(const json& j) {
  SweepOutputs o;
  if (j.is_null()) return o;
  if (!j.is_object()) fail("outputs", "must be an object");
  allowOnly(j, "outputs", {"statistics", "series", "wear_summary"});
  if (j.contains("statistics")) {
    if (!j["statistics"].is_boolean()) fail("outputs.statistics", "must be true or false");
    o.statistics = j["statistics"].get<bool>();
  }
  if (j.contains("series")) {
    if (!j["series"].is_boolean()) fail("outputs.series", "must be true or false");
    o.series = j["series"].get<bool>();
  }
  if (j.contains("wear_summary") && !j["wear_summary"].is_null() && j["wear_summary"] != json(false)) {
    const json& w = j["wear_summary"];
    WearSummarySettings s;
    if (w.is_object()) {
      allowOnly(w, "outputs.wear_summary", {"hours", "cycles", "jump_tolerance", "mesh_nodes", "sample_rate_hz", "map_rows", "map_columns"});
      if (w.contains("hours")) {
        s.hours = number(w, "hours", "outputs.wear_summary");
        if (!(s.hours > 0)) fail("outputs.wear_summary.hours", "must be positive");
      }
      if (auto c = optInt(w, "cycles", "outputs.wear_summary", 1)) s.cycles = *c;
      if (w.contains("jump_tolerance")) s.jump_tolerance = number(w, "jump_tolerance", "outputs.wear_summary");
      s.mesh_nodes = optInt(w, "mesh_nodes", "outputs.wear_summary", 6);
      if (w.contains("sample_rate_hz")) s.sample_rate_hz = number(w, "sample_rate_hz", "outputs.wear_summary");
      if (auto r = optInt(w, "map_rows", "outputs.wear_summary", 2)) s.map_rows = *r;
      if (auto c = optInt(w, "map_columns", "outputs.wear_summary", 2)) s.map_columns = *c;
    } else if (w != json(true)) {
      fail("outputs.wear_summary", "must be true, false or an object {hours, cycles, jump_tolerance, mesh_nodes, ...}");
    }
    o.wear = s;
  }
  return o;
}

json outputsToJson(const SweepOutputs& o) {
  json j{{"statistics", o.statistics}, {"series", o.series}};
  if (o.wear) {
    json w{{"hours", o.wear->hours}, {"map_rows", o.wear->map_rows}, {"map_columns", o.wear->map_columns}};
    if (o.wear->cycles) w["cycles"] = *o.wear->cycles;
    if (o.wear->jump_tolerance) w["jump_tolerance"] = *o.wear->jump_tolerance;
    if (o.wear->mesh_nodes) w["mesh_nodes"] = *o.wear->mesh_nodes;
    if (o.wear->sample_rate_hz) w["sample_rate_hz"] = *o.wear->sample_rate_hz;
    j["wear_summary"] = w;
  } else {
    j["wear_summary"] = false;
  }
  return j;
}

SweepRunSettings runSettingsFromJson(const json& j) {
  SweepRunSettings r;
  if (j.is_null()) return r;
  if (!j.is_object()) fail("run", "must be an object");
  allowOnly(j, "run", {"cycles", "settling_cycles", "sample_rate_hz"});
  r.cycles = optInt(j, "cycles", "run", 1);
  r.settling_cycles = optInt(j, "settling_cycles", "run", 0);
  if (j.contains("sample_rate_hz")) {
    r.sample_rate_hz = number(j, "sample_rate_hz", "run");
    if (!(*r.sample_rate_hz > 0)) fail("run.sample_rate_hz", "must be positive");
  }
  return r;
}

json runSettingsToJson(const SweepRunSettings& r) {
  json j = json::object();
  if (r.cycles) j["cycles"] = *r.cycles;
  if (r.settling_cycles) j["settling_cycles"] = *r.settling_cycles;
  if (r.sample_rate_hz) j["sample_rate_hz"] = *r.sample_rate_hz;
  return j;
}

SweepDefinition parseSweep(const std::string& text, const std::string& base_dir, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SweepError(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_object()) fail(source, "a sweep file is a JSON object");
  allowOnly(doc, "", {"format", "format_version", "name", "description", "study", "scheme", "base_patch", "parameters",
                      "design", "outputs", "run"});
  if (doc.value("format", "jointwear-sweep") != "jointwear-sweep") fail("format", "must be \"jointwear-sweep\"");
  if (doc.value("format_version", 1) > 1) fail("format_version", "written by a newer JointWear (this one reads 1)");
  SweepDefinition d;
  d.name = doc.value("name", "sweep");
  d.description = doc.value("description", "");
  if (!doc.contains("study")) fail("study", "is missing (a path to a study file, or the study itself)");
  if (doc["study"].is_string()) {
    std::filesystem::path p(doc["study"].get<std::string>());
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    try {
      d.study_doc = readJsonFile(p.string());
    } catch (const std::exception& e) {
      fail("study", e.what());
    }
  } else if (doc["study"].is_object()) {
    d.study_doc = doc["study"];
  } else {
    fail("study", "must be a path or a study object");
  }
  if (doc.contains("scheme") && !doc["scheme"].is_null()) {
    if (!doc["scheme"].is_number_integer()) fail("scheme", "must be an integer scheme key");
    d.scheme = doc["scheme"].get<int>();
  }
  if (doc.contains("base_patch")) {
    if (!doc["base_patch"].is_object()) fail("base_patch", "must be an object (an RFC 7386 merge patch)");
    d.base_patch = doc["base_patch"];
  }
  d.base = d.study_doc;
  if (d.scheme) {
    const std::string key = std::to_string(*d.scheme);
    if (!d.study_doc.contains("schemes") || !d.study_doc["schemes"].contains(key)) fail("scheme", "the study has no scheme " + key);
    const json& sc = d.study_doc["schemes"][key];
    if (sc.contains("patch")) d.base.merge_patch(sc["patch"]);
  }
  d.base.erase("schemes");
  d.base.merge_patch(d.base_patch);
  try {  // the base itself must be a valid study: a typo in the file is reported before any run
    study::buildStudy(d.base, std::nullopt);
  } catch (const study::StudyError& e) {
    fail("study", std::string("the base study is invalid: ") + e.what());
  }

  if (!doc.contains("parameters") || !doc["parameters"].is_array() || doc["parameters"].empty())
    fail("parameters", "must be a non-empty list");
  for (std::size_t i = 0; i < doc["parameters"].size(); ++i) {
    const std::string f = "parameters[" + std::to_string(i) + "]";
    const json& pj = doc["parameters"][i];
    if (!pj.is_object()) fail(f, "must be an object {pointer, values | range}");
    allowOnly(pj, f, {"name", "pointer", "values", "range"});
    SweepParameter p;
    if (!pj.contains("pointer") || !pj["pointer"].is_string()) fail(f + ".pointer", "must be a JSON pointer string");
    p.pointer = pj["pointer"].get<std::string>();
    try {
      const json::json_pointer ptr(p.pointer);
      if (ptr.empty()) fail(f + ".pointer", "must address a field, not the whole study");
      if (!d.base.contains(ptr.parent_pointer()))
        fail(f + ".pointer", "'" + ptr.parent_pointer().to_string() + "' does not exist in the study");
    } catch (const json::exception& e) {
      fail(f + ".pointer", std::string("not a JSON pointer (") + e.what() + ")");
    }
    p.name = pj.value("name", p.pointer);
    if (p.name.empty()) fail(f + ".name", "must not be empty");
    for (const auto& q : d.parameters)
      if (q.name == p.name) fail(f + ".name", "'" + p.name + "' is used twice");
    const bool hasValues = pj.contains("values"), hasRange = pj.contains("range");
    if (hasValues == hasRange) fail(f, "give exactly one of values or range");
    if (hasValues) {
      if (!pj["values"].is_array() || pj["values"].empty()) fail(f + ".values", "must be a non-empty list");
      p.kind = SweepParameter::Kind::Values;
      for (const auto& v : pj["values"]) p.values.push_back(v);
    } else {
      const json& r = pj["range"];
      const std::string rf = f + ".range";
      if (!r.is_object()) fail(rf, "must be an object {from, to, count, scale, integer}");
      allowOnly(r, rf, {"from", "to", "count", "scale", "integer"});
      p.kind = SweepParameter::Kind::Range;
      p.from = number(r, "from", rf);
      p.to = number(r, "to", rf);
      if (!(p.to > p.from)) fail(rf + ".to", "must be greater than from");
      p.count = optInt(r, "count", rf, 1).value_or(0);
      const std::string scale = r.value("scale", "linear");
      if (scale != "linear" && scale != "log") fail(rf + ".scale", "must be \"linear\" or \"log\"");
      p.log_scale = scale == "log";
      if (p.log_scale && !(p.from > 0)) fail(rf + ".from", "must be positive on a log scale");
      if (r.contains("integer")) {
        if (!r["integer"].is_boolean()) fail(rf + ".integer", "must be true or false");
        p.integer = r["integer"].get<bool>();
      }
    }
    d.parameters.push_back(std::move(p));
  }

  const json design = doc.value("design", json{{"type", "full_factorial"}});
  if (!design.is_object()) fail("design", "must be an object {type, samples, seed}");
  allowOnly(design, "design", {"type", "samples", "seed"});
  const std::string type = design.value("type", "full_factorial");
  if (type == "full_factorial") {
    d.design.type = SweepDesign::Type::FullFactorial;
    for (std::size_t i = 0; i < d.parameters.size(); ++i)
      if (d.parameters[i].kind == SweepParameter::Kind::Range && d.parameters[i].count < 1)
        fail("parameters[" + std::to_string(i) + "].range.count", "a full factorial needs the number of points");
    long long n = 1;
    for (const auto& p : d.parameters) {
      n *= p.kind == SweepParameter::Kind::Values ? static_cast<long long>(p.values.size()) : p.count;
      if (n > 1000000) fail("parameters", "the full factorial has more than 10^6 runs");
    }
  } else if (type == "latin_hypercube") {
    d.design.type = SweepDesign::Type::LatinHypercube;
    const auto n = optInt(design, "samples", "design", 1);
    if (!n) fail("design.samples", "a Latin hypercube needs the number of samples");
    d.design.samples = *n;
    if (design.contains("seed")) {
      if (!design["seed"].is_number_unsigned() && !design["seed"].is_number_integer()) fail("design.seed", "must be an integer");
      d.design.seed = design["seed"].get<std::uint64_t>();
    }
  } else {
    fail("design.type", "must be \"full_factorial\" or \"latin_hypercube\"");
  }
  d.outputs = outputsFromJson(doc.value("outputs", json()));
  d.run = runSettingsFromJson(doc.value("run", json()));
  return d;
}

SweepDefinition loadSweepFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path + ": cannot open the sweep file");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto dir = std::filesystem::absolute(path).parent_path().string();
  try {
    return parseSweep(ss.str(), dir, path);
  } catch (const SweepError& e) {
    throw SweepError(path + ": " + e.what());
  }
}

std::vector<std::vector<double>> latinHypercube(int n, int dims, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::vector<double>> u(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(dims)));
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int j = 0; j < dims; ++j) {
    for (int i = 0; i < n; ++i) perm[i] = i;
    for (int i = n - 1; i > 0; --i) {  // Fisher-Yates with our own index draw (std::shuffle is not portable)
      const auto k = static_cast<int>(g() % static_cast<std::uint64_t>(i + 1));
      std::swap(perm[i], perm[k]);
    }
    for (int i = 0; i < n; ++i) u[i][j] = (perm[i] + uniform01(g)) / n;
  }
  return u;
}

std::vector<SweepRunSpec> expandDesign(const SweepDefinition& d) {
  std::vector<SweepRunSpec> runs;
  const std::size_t P = d.parameters.size();
  if (d.design.type == SweepDesign::Type::FullFactorial) {
    std::vector<std::vector<json>> levels(P);
    for (std::size_t j = 0; j < P; ++j) {
      const auto& p = d.parameters[j];
      if (p.kind == SweepParameter::Kind::Values) {
        levels[j] = p.values;
      } else {
        for (int k = 0; k < p.count; ++k) levels[j].push_back(rangeValue(p, p.count == 1 ? 0.0 : static_cast<double>(k) / (p.count - 1)));
      }
    }
    std::vector<std::size_t> idx(P, 0);
    for (int r = 0;; ++r) {
      SweepRunSpec s;
      s.index = r;
      for (std::size_t j = 0; j < P; ++j) s.values.push_back(levels[j][idx[j]]);
      runs.push_back(std::move(s));
      std::size_t j = P;  // odometer: the last parameter varies fastest
      while (j > 0) {
        --j;
        if (++idx[j] < levels[j].size()) break;
        idx[j] = 0;
        if (j == 0) return runs;
      }
      if (P == 0) return runs;
    }
  }
  const auto u = latinHypercube(d.design.samples, static_cast<int>(P), d.design.seed);
  for (int r = 0; r < d.design.samples; ++r) {
    SweepRunSpec s;
    s.index = r;
    for (std::size_t j = 0; j < P; ++j) {
      const auto& p = d.parameters[j];
      if (p.kind == SweepParameter::Kind::Values) {
        auto k = static_cast<std::size_t>(u[r][j] * static_cast<double>(p.values.size()));
        if (k >= p.values.size()) k = p.values.size() - 1;
        s.values.push_back(p.values[k]);
      } else {
        s.values.push_back(rangeValue(p, u[r][j]));
      }
    }
    runs.push_back(std::move(s));
  }
  return runs;
}

json runStudyJson(const SweepDefinition& d, const SweepRunSpec& run) {
  json st = d.base;
  for (std::size_t j = 0; j < d.parameters.size() && j < run.values.size(); ++j) {
    const json::json_pointer ptr(d.parameters[j].pointer);
    json& parent = st[ptr.parent_pointer()];
    if (parent.is_null()) parent = json::object();  // e.g. /joints/C/coating/thickness_m with "coating": null
    st[ptr] = run.values[j];
  }
  return st;
}

json runParametersJson(const SweepDefinition& d, const SweepRunSpec& run) {
  json p = json::object();
  for (std::size_t j = 0; j < d.parameters.size() && j < run.values.size(); ++j) p[d.parameters[j].name] = run.values[j];
  return p;
}

json canonicalDefinition(const SweepDefinition& d) {
  json params = json::array();
  for (const auto& p : d.parameters) {
    json pj{{"name", p.name}, {"pointer", p.pointer}};
    if (p.kind == SweepParameter::Kind::Values) {
      pj["values"] = p.values;
    } else {
      pj["range"] = {{"from", p.from}, {"to", p.to}, {"count", p.count}, {"scale", p.log_scale ? "log" : "linear"},
                     {"integer", p.integer}};
    }
    params.push_back(pj);
  }
  json design = d.design.type == SweepDesign::Type::FullFactorial
                    ? json{{"type", "full_factorial"}}
                    : json{{"type", "latin_hypercube"}, {"samples", d.design.samples}, {"seed", d.design.seed}};
  return json{{"format", "jointwear-sweep"}, {"format_version", 1}, {"name", d.name}, {"description", d.description},
              {"base_study", d.base}, {"scheme", d.scheme ? json(*d.scheme) : json()}, {"parameters", params},
              {"design", design}, {"outputs", outputsToJson(d.outputs)}, {"run", runSettingsToJson(d.run)}};
}

std::string definitionHash(const SweepDefinition& d) {
  const std::string s = canonicalDefinition(d).dump();
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace jw::sweep
