#pragma once
// The results table of a sweep: one row per run with its varied parameters
// and its outputs. Filled by db::loadSweepTable; drawn by the workbench
// (any output against any varied parameter) and exported as CSV. Plain C++.
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jw::sweep {

struct SweepTable {
  long long sweep_id = 0;
  std::string name;
  std::vector<std::string> parameter_names;  // the varied parameters, in the sweep file's order
  std::vector<std::string> parameter_pointers;
  std::vector<std::string> output_names;     // outputs present in at least one run (outputNames() order)
  struct Row {
    int run_index = 0;
    long long simulation_id = 0;  // 0: not run yet; open it in the workbench by this id
    std::string status;           // "pending", "running", "done", "failed"
    std::string error;
    int attempts = 0;
    std::vector<nlohmann::json> parameters;  // one per parameter_names: a number, a string or any JSON value
    std::vector<double> outputs;             // one per output_names; NaN where the run has no such output
  };
  std::vector<Row> rows;

  // Column lookups: -1 if absent.
  int parameterColumn(const std::string& name) const;
  int outputColumn(const std::string& name) const;
  // Whether every row's value of the parameter is a number (a numeric axis) or not (categories).
  bool parameterIsNumeric(int column) const;
  // A parameter's value as a number (NaN if it is not one) and as text (strings unquoted).
  static double number(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }
  static std::string text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

  // run_index,simulation_id,status,<parameters...>,<outputs...>,attempts,error (RFC 4180 quoting; numbers %.10g).
  std::string toCsv() const;
};

}  // namespace jw::sweep
