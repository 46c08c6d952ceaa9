// jointwear-cli: the headless front end. Dispatches to the sub-commands that
// register themselves in cmd_*.cpp.
#include <exception>
#include <iostream>

#include "cli_command.h"
#include "jw/version.h"

namespace {

void printHelp(std::ostream& os) {
  os << "jointwear-cli " << jw::kVersion
     << " - clearance spherical joint dynamics and wear, headless\n\n"
        "Usage: jointwear-cli COMMAND [ARGS...]\n"
        "       jointwear-cli --help | --version\n"
        "       jointwear-cli COMMAND --help\n\nCommands:\n";
  for (const auto& [name, c] : jw::cli::registry()) os << "  " << c.usage << "\n      " << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printHelp(std::cerr);
    return 2;
  }
  const std::string& first = args[0];
  if (first == "--help" || first == "-h" || first == "help") {
    printHelp(std::cout);
    return 0;
  }
  if (first == "--version") {
    std::cout << "jointwear-cli " << jw::kVersion << "\n";
    return 0;
  }
  auto it = jw::cli::registry().find(first);
  if (it == jw::cli::registry().end()) {
    std::cerr << "jointwear-cli: unknown command or option '" << first << "' (see jointwear-cli --help)\n";
    return 2;
  }
  std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const auto& a : rest)
    if (a == "--help" || a == "-h") {
      std::cout << "Usage: jointwear-cli " << it->second.usage << "\n" << it->second.summary << "\n";
      return 0;
    }
  try {
    return it->second.run(rest);
  } catch (const jw::cli::UsageError& e) {
    std::cerr << "jointwear-cli " << first << ": " << e.what() << "\nUsage: jointwear-cli " << it->second.usage
              << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jointwear-cli " << first << ": error: " << e.what() << "\n";
    return 1;
  }
}
