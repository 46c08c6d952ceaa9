#include "core/sweep/sweep_table.h"

#include <cstdio>

namespace jw::sweep {

int SweepTable::parameterColumn(const std::string& n) const {
  for (std::size_t i = 0; i < parameter_names.size(); ++i)
    if (parameter_names[i] == n) return static_cast<int>(i);
  return -1;
}

int SweepTable::outputColumn(const std::string& n) const {
  for (std::size_t i = 0; i < output_names.size(); ++i)
    if (output_names[i] == n) return static_cast<int>(i);
  return -1;
}

bool SweepTable::parameterIsNumeric(int c) const {
  if (c < 0) return false;
  for (const auto& r : rows)
    if (static_cast<std::size_t>(c) >= r.parameters.size() || !r.parameters[c].is_number()) return false;
  return true;
}

namespace {
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}
std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

std::string SweepTable::toCsv() const {
  std::string out = "run_index,simulation_id,status";
  for (const auto& p : parameter_names) out += "," + quote(p);
  for (const auto& o : output_names) out += "," + quote(o);
  out += ",attempts,error\n";
  for (const auto& r : rows) {
    out += std::to_string(r.run_index) + "," + (r.simulation_id ? std::to_string(r.simulation_id) : "") + "," + r.status;
    for (const auto& v : r.parameters) out += "," + (v.is_number() ? num(v.get<double>()) : quote(text(v)));
    for (double v : r.outputs) out += "," + num(v);
    out += "," + std::to_string(r.attempts) + "," + quote(r.error) + "\n";
  }
  return out;
}

}  // namespace jw::sweep
