// The shared command-line machinery of jointwear-cli: the registry, option
// parsing (QCommandLineParser, built from each command's declarations), typed
// accessors, the help texts, the argument checks run before any long work and
// the progress line.
#include "cli_command.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QStringList>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace jw::cli {

std::map<std::string, CliCommand>& registry() {
  static std::map<std::string, CliCommand> commands;
  return commands;
}

std::string exitCodesHelp() {
  std::ostringstream s;
  s << "Exit codes:\n"
    << "  " << kExitOk << "    success\n"
    << "  " << kExitError << "    runtime error: a file, the project or a computation failed\n"
    << "  " << kExitUsage << "    usage error: unknown command or option, missing or bad value\n"
    << "  " << kExitRunsFailed << "    sweep: finished, but some runs failed (stored with their error)\n"
    << "  " << kExitInterrupted << "  sweep: stopped by Ctrl-C or SIGTERM (run the same command again to resume)\n";
  return s.str();
}

std::string defaultText(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::to_string(v);
}

// --- Args --------------------------------------------------------------------

namespace {
const char* kHelpNames[] = {"h", "help"};

std::string dashed(const std::string& name) { return (name.size() == 1 ? "-" : "--") + name; }
}  // namespace

Args::Args(const CliCommand& command, const std::vector<std::string>& argv)
    : command_(command), parser_(std::make_unique<QCommandLineParser>()) {
  QCommandLineParser& p = *parser_;
  // "-quiet" is read as --quiet, not as -q -u -i -e -t; every option is a long one.
  p.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
  p.addOption(QCommandLineOption(QStringList{kHelpNames[0], kHelpNames[1]}, "Show this help."));
  for (const CliOption& o : command.options) {
    QCommandLineOption q(QString::fromStdString(o.name), QString::fromStdString(o.description),
                         QString::fromStdString(o.valueName));
    p.addOption(q);
  }
  QStringList list{QString::fromStdString("jointwear-cli " + command.name)};
  for (const auto& a : argv) list << QString::fromStdString(a);
  const bool ok = p.parse(list);
  // --help wins over any other problem of the command line but an unknown option.
  help_ = std::find(argv.begin(), argv.end(), "--help") != argv.end() ||
          std::find(argv.begin(), argv.end(), "-h") != argv.end();
  if (!ok) {
    const QStringList unknown = p.unknownOptionNames();
    if (!unknown.isEmpty()) {
      std::string names;
      for (const QString& n : unknown) names += (names.empty() ? "" : ", ") + dashed(n.toStdString());
      throw UsageError("unknown option " + names + " (see jointwear-cli " + command.name + " --help)");
    }
    if (help_) return;
    throw UsageError(p.errorText().toStdString());
  }
  if (help_) return;
  for (const QString& s : p.positionalArguments()) positional_.push_back(s.toStdString());
}

Args::~Args() = default;

bool Args::has(const std::string& name) const { return parser_->isSet(QString::fromStdString(name)); }

std::optional<std::string> Args::value(const std::string& name) const {
  if (!has(name)) return std::nullopt;
  return parser_->value(QString::fromStdString(name)).toStdString();
}

std::string Args::require(const std::string& name) const {
  auto v = value(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

std::vector<std::string> Args::values(const std::string& name) const {
  std::vector<std::string> out;
  for (const QString& v : parser_->values(QString::fromStdString(name))) out.push_back(v.toStdString());
  return out;
}

int Args::parseInt(const std::string& option, const std::string& text, int min, int max) {
  long long out = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && p == text.data() + text.size() && (out < min || out > max))) {
    std::string range;
    if (min != std::numeric_limits<int>::min() && max != std::numeric_limits<int>::max())
      range = " from " + std::to_string(min) + " to " + std::to_string(max);
    else if (min != std::numeric_limits<int>::min())
      range = " of at least " + std::to_string(min);
    else if (max != std::numeric_limits<int>::max())
      range = " of at most " + std::to_string(max);
    throw UsageError(option + " expects an integer" + range + ", got '" + text + "'");
  }
  if (ec != std::errc() || p != text.data() + text.size() || text.empty())
    throw UsageError(option + " expects an integer, got '" + text + "'");
  return static_cast<int>(out);
}

double Args::parseDouble(const std::string& option, const std::string& text, double min, double max,
                         bool minExclusive) {
  double out = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || p != text.data() + text.size() || text.empty() || !std::isfinite(out))
    throw UsageError(option + " expects a number, got '" + text + "'");
  const bool low = minExclusive ? !(out > min) : !(out >= min);
  if (low || out > max) {
    std::string range;
    if (std::isfinite(min) && std::isfinite(max))
      range = std::string(" from ") + (minExclusive ? "above " : "") + defaultText(min) + " to " + defaultText(max);
    else if (std::isfinite(min))
      range = minExclusive ? (min == 0.0 ? std::string(" > 0") : " > " + defaultText(min)) : " >= " + defaultText(min);
    else
      range = " <= " + defaultText(max);
    throw UsageError(option + " expects a number" + range + ", got '" + text + "'");
  }
  return out;
}

long long Args::parseId(const std::string& option, const std::string& text) {
  long long out = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || p != text.data() + text.size() || text.empty() || out < 1)
    throw UsageError(option + " expects an integer id, got '" + text + "'");
  return out;
}

int Args::intValue(const std::string& name, int fallback, int min, int max) const {
  auto v = value(name);
  return v ? parseInt("--" + name, *v, min, max) : fallback;
}

std::optional<int> Args::optionalInt(const std::string& name, int min, int max) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  return parseInt("--" + name, *v, min, max);
}

double Args::doubleValue(const std::string& name, double fallback, double min, double max, bool minExclusive) const {
  auto v = value(name);
  return v ? parseDouble("--" + name, *v, min, max, minExclusive) : fallback;
}

long long Args::idValue(const std::string& name) const {
  auto v = value(name);
  return v ? parseId("--" + name, *v) : 0;
}

std::vector<long long> Args::idValues(const std::string& name) const {
  std::vector<long long> out;
  for (const auto& v : values(name)) out.push_back(parseId("--" + name, v));
  return out;
}

// --- help --------------------------------------------------------------------

namespace {
void table(std::ostringstream& s, const std::vector<std::pair<std::string, std::string>>& rows) {
  std::size_t width = 0;
  for (const auto& [k, _] : rows) width = std::max(width, k.size());
  width = std::min<std::size_t>(width, 28);
  for (const auto& [k, d] : rows) {
    if (k.size() > width)
      s << "  " << k << "\n  " << std::string(width, ' ') << "  " << d << "\n";
    else
      s << "  " << std::left << std::setw(static_cast<int>(width)) << k << "  " << d << "\n";
  }
}
}  // namespace

std::string commandHelp(const CliCommand& c) {
  std::ostringstream s;
  s << "Usage: jointwear-cli " << c.usage << "\n" << c.summary << "\n";
  if (!c.positionals.empty()) {
    s << "\nArguments:\n";
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& p : c.positionals) rows.emplace_back(p.name, p.description);
    table(s, rows);
  }
  s << "\nOptions:\n";
  std::vector<std::pair<std::string, std::string>> rows;
  for (const auto& o : c.options) {
    std::string key = "--" + o.name + (o.valueName.empty() ? "" : " <" + o.valueName + ">");
    std::string d = o.description;
    if (!o.defaultValue.empty()) d += " (default: " + o.defaultValue + ")";
    rows.emplace_back(key, d);
  }
  rows.emplace_back("-h, --help", "Show this help.");
  table(s, rows);
  s << "\n" << exitCodesHelp();
  return s.str();
}

// --- checks ------------------------------------------------------------------

namespace fs = std::filesystem;

void checkInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (path.empty()) throw std::runtime_error("no " + what + " given");
  if (!fs::exists(path, ec)) throw std::runtime_error("cannot read the " + what + " " + path + ": no such file");
  if (fs::is_directory(path, ec)) throw std::runtime_error("cannot read the " + what + " " + path + ": it is a folder");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot read the " + what + " " + path + ": " + std::strerror(errno));
  std::fclose(f);
}

void checkOutputFile(const std::string& path) {
  if (path.empty()) throw std::runtime_error("Cannot write an output file with an empty name");
  std::error_code ec;
  const fs::path p(path);
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  if (fs::is_directory(p, ec)) throw std::runtime_error("Cannot write " + path + ": it is a folder");
  if (!fs::exists(dir, ec))
    throw std::runtime_error("Cannot write " + path + ": the folder " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("Cannot write " + path + ": " + dir.string() + " is not a folder");
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error("Cannot write " + path + ": the folder " + dir.string() + " is not writable");
  if (fs::exists(p, ec)) {
    if (access(path.c_str(), W_OK) != 0) throw std::runtime_error("Cannot write " + path + ": " + std::strerror(errno));
    return;
  }
  // A probe file next to it (never the file itself: another process, e.g. an MPI rank, may be creating it).
  const std::string probe = (dir / ("." + p.filename().string() + ".jw-probe-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno != EEXIST) throw std::runtime_error("Cannot write " + path + ": " + std::strerror(errno));
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

void checkOutputDir(const std::string& path) {
  if (path.empty()) throw std::runtime_error("Cannot write to a folder with an empty name");
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw std::runtime_error("Cannot write to the folder " + path + ": it is a file");
  fs::create_directories(path, ec);
  if (ec) throw std::runtime_error("Cannot create the folder " + path + ": " + ec.message());
  if (access(path.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error("Cannot write to the folder " + path + ": " + std::strerror(errno));
}

// --- progress ----------------------------------------------------------------

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(stderrIsTerminal()), start_(std::chrono::steady_clock::now()) {}

bool Progress::stderrIsTerminal() { return isatty(fileno(stderr)) != 0; }

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double fraction, const std::string& status) {
  if (quiet_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const auto now = std::chrono::steady_clock::now();
  const double el = std::chrono::duration<double>(now - start_).count();
  const int pct = static_cast<int>(100.0 * fraction);
  std::ostringstream s;
  if (tty_) {
    if (printed_ && now - last_ < std::chrono::milliseconds(100) && fraction < 1.0) return;
    s << label_ << ": " << pct << " %";
    if (!status.empty()) s << ", " << status;
    s << ", " << std::fixed << std::setprecision(1) << el << " s";
    std::string line = s.str();
    const std::size_t len = line.size();
    if (len < lastLen_) line += std::string(lastLen_ - len, ' ');
    lastLen_ = len;
    std::cerr << "\r" << line << std::flush;
  } else {
    // Nothing in the first second (a quick run stays silent), then a line per 10 % (at most one a
    // second) or every 5 s.
    const int decile = pct / 10;
    const auto since = now - (printed_ ? last_ : start_);
    if (since < std::chrono::seconds(1) || (decile == lastDecile_ && since < std::chrono::seconds(5))) return;
    lastDecile_ = decile;
    s << label_ << ": " << pct << " % done";
    if (fraction > 0.0 && fraction < 1.0) s << ", " << static_cast<long>(std::lround(el * (1.0 - fraction) / fraction)) << " s left";
    if (!status.empty()) s << " (" << status << ")";
    std::cerr << s.str() << "\n" << std::flush;
  }
  last_ = now;
  printed_ = true;
}

void Progress::done() {
  if (quiet_ || !printed_) return;
  if (tty_) {
    std::cerr << "\n" << std::flush;
  } else {
    std::cerr << label_ << ": done in " << std::fixed << std::setprecision(1) << elapsedSeconds() << " s\n"
              << std::defaultfloat << std::flush;
  }
  printed_ = false;
}

}  // namespace jw::cli
