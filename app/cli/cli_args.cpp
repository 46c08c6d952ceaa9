#include "cli_command.h"

#include <charconv>

namespace jw::cli {

std::map<std::string, CliCommand>& registry() {
  static std::map<std::string, CliCommand> commands;
  return commands;
}

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valueOptions,
           const std::set<std::string>& flagOptions) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::string inlineValue;
      bool hasInline = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        inlineValue = name.substr(eq + 1);
        name = name.substr(0, eq);
        hasInline = true;
      }
      if (valueOptions.count(name)) {
        if (hasInline) {
          options_.emplace(name, inlineValue);
        } else {
          if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value");
          options_.emplace(name, argv[++i]);
        }
      } else if (flagOptions.count(name) && !hasInline) {
        flags_.insert(name);
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
      throw UsageError("unknown option " + a);
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::has(const std::string& name) const { return flags_.count(name) || options_.count(name); }

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::string Args::require(const std::string& name) const {
  auto v = value(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

std::vector<std::string> Args::values(const std::string& name) const {
  std::vector<std::string> out;
  auto [b, e] = options_.equal_range(name);
  for (auto it = b; it != e; ++it) out.push_back(it->second);
  return out;
}

int Args::intValue(const std::string& name, int fallback) const {
  auto v = value(name);
  if (!v) return fallback;
  int out = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || p != v->data() + v->size())
    throw UsageError("option --" + name + " expects an integer, got '" + *v + "'");
  return out;
}

double Args::doubleValue(const std::string& name, double fallback) const {
  auto v = value(name);
  if (!v) return fallback;
  double out = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || p != v->data() + v->size())
    throw UsageError("option --" + name + " expects a number, got '" + *v + "'");
  return out;
}

}  // namespace jw::cli
