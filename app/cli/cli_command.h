#pragma once
// The jointwear-cli sub-command registry. Each sub-command lives in its own
// cmd_*.cpp file and registers itself with a static CliRegistration.
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace jw::cli {

// Thrown for a bad command line: printed with the usage, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parsed arguments of one sub-command: positionals plus "--name value" options
// and "--flag" switches. Anything not declared is a UsageError.
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valueOptions,
       const std::set<std::string>& flagOptions);
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::string require(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;  // repeated options
  int intValue(const std::string& name, int fallback) const;
  double doubleValue(const std::string& name, double fallback) const;

 private:
  std::vector<std::string> positional_;
  std::multimap<std::string, std::string> options_;
  std::set<std::string> flags_;
};

struct CliCommand {
  std::string name;
  std::string usage;    // one line: "simulate STUDY.json --scheme N --cycles K --out FILE.csv"
  std::string summary;  // one sentence
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, CliCommand>& registry();

struct CliRegistration {
  explicit CliRegistration(CliCommand c) { registry().emplace(c.name, std::move(c)); }
};

}  // namespace jw::cli
