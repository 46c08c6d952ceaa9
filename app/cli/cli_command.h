#pragma once
// The jointwear-cli sub-command registry. Each sub-command lives in its own
// cmd_*.cpp file and registers itself with a static CliRegistration that
// declares its options and positional arguments; the shared code (cli_args.cpp)
// parses the command line with QCommandLineParser, rejects unknown options and
// prints the per-command help from these declarations.
#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

class QCommandLineParser;

namespace jw::cli {

// Exit codes of jointwear-cli (shown in --help and in README's CLI section).
inline constexpr int kExitOk = 0;           // success
inline constexpr int kExitError = 1;        // runtime error: a file, the project or a computation failed
inline constexpr int kExitUsage = 2;        // usage error: unknown command or option, bad or missing value
inline constexpr int kExitRunsFailed = 3;   // sweep: finished, but some runs failed (stored with their error)
inline constexpr int kExitInterrupted = 130;  // sweep: stopped by Ctrl-C / SIGTERM; run the same command again to resume
// The exit-code table as printed by --help.
std::string exitCodesHelp();

// Thrown for a bad command line: printed with the usage, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One option of a command: "--name VALUE" (valueName set) or a "--name" switch.
struct CliOption {
  std::string name;          // without the dashes
  std::string valueName;     // e.g. "K"; empty: a switch
  std::string description;   // one sentence
  std::string defaultValue;  // shown as "(default: ...)"; empty: none shown
};

// A positional argument (for the help only: the command checks the count).
struct CliPositional {
  std::string name;  // "STUDY.json", "TRIAL.csv..."
  std::string description;
};

class Args;

struct CliCommand {
  std::string name;
  std::string usage;    // one line: "simulate STUDY.json --scheme N --cycles K --out FILE.csv"
  std::string summary;  // one sentence
  std::vector<CliPositional> positionals;
  std::vector<CliOption> options;  // --help / -h is added by the shared code
  std::function<int(const Args& args)> run;
};

// Parsed arguments of one sub-command (QCommandLineParser underneath). Anything not
// declared is a UsageError naming it. The typed accessors throw a UsageError naming
// the option for a value that is not a number or out of range.
class Args {
 public:
  Args(const CliCommand& command, const std::vector<std::string>& argv);
  ~Args();
  Args(const Args&) = delete;
  Args& operator=(const Args&) = delete;

  bool helpRequested() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;  // the last one if repeated
  std::string require(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;  // repeated options

  // Integers: fallback when absent; [min, max] checked when present.
  int intValue(const std::string& name, int fallback, int min = std::numeric_limits<int>::min(),
               int max = std::numeric_limits<int>::max()) const;
  std::optional<int> optionalInt(const std::string& name, int min = std::numeric_limits<int>::min(),
                                 int max = std::numeric_limits<int>::max()) const;
  // Doubles: finite, and >= min (> min if minExclusive), <= max.
  double doubleValue(const std::string& name, double fallback, double min = -std::numeric_limits<double>::infinity(),
                     double max = std::numeric_limits<double>::infinity(), bool minExclusive = false) const;
  double positiveDouble(const std::string& name, double fallback) const {
    return doubleValue(name, fallback, 0.0, std::numeric_limits<double>::infinity(), true);
  }
  // A database id (a positive integer): "--experiment expects an integer id, got 'abc'". 0 when absent.
  long long idValue(const std::string& name) const;
  std::vector<long long> idValues(const std::string& name) const;

  // The same checks on a given text (for values taken apart by the command).
  static long long parseId(const std::string& option, const std::string& text);
  static int parseInt(const std::string& option, const std::string& text, int min, int max);
  static double parseDouble(const std::string& option, const std::string& text, double min, double max,
                            bool minExclusive);

 private:
  const CliCommand& command_;
  std::unique_ptr<QCommandLineParser> parser_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

std::map<std::string, CliCommand>& registry();

struct CliRegistration {
  explicit CliRegistration(CliCommand c) { registry().emplace(c.name, std::move(c)); }
};

// The text of `jointwear-cli COMMAND --help`.
std::string commandHelp(const CliCommand& c);
// Formats a default value for the help: 1e-06, 0.01, 7.5 (shortest round trip).
std::string defaultText(double v);

// --- checks before any long work (they throw std::runtime_error: exit code 1) ---
// A file that must exist and be readable ("what" names it in the message, e.g. "study file").
void checkInputFile(const std::string& path, const std::string& what = "input file");
// An output file to be written: its folder must exist and be writable; an existing file must be
// writable and not a folder. Creates nothing that stays (a probe file next to it is removed again).
void checkOutputFile(const std::string& path);
// An output folder: created if missing (with its parents), must be writable.
void checkOutputDir(const std::string& path);

// --- progress on stderr ---
// On a terminal: one line rewritten in place (\r), at most 10 times a second. Otherwise
// (a log file, a pipe) plain lines, none in the first second, then one per 10 % done (at most
// one a second) or every 5 s, with percent done and time left: "simulate: 40 % done, 12 s left".
class Progress {
 public:
  Progress(std::string label, bool quiet);
  static bool stderrIsTerminal();
  void update(double fraction, const std::string& status = {});
  void done();  // ends the terminal line
  double elapsedSeconds() const;

 private:
  std::string label_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_{};
  int lastDecile_ = -1;
  std::size_t lastLen_ = 0;
  bool printed_ = false;
};

}  // namespace jw::cli
