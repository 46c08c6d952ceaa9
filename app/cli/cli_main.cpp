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
        "       jointwear-cli COMMAND --help   (every option of COMMAND, with its default)\n\nCommands:\n";
  for (const auto& [name, c] : jw::cli::registry()) os << "  " << c.usage << "\n      " << c.summary << "\n";
  os << "\n" << jw::cli::exitCodesHelp();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace jw::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printHelp(std::cerr);
    return kExitUsage;
  }
  const std::string& first = args[0];
  if (first == "--help" || first == "-h" || first == "help") {
    if (first == "help" && args.size() > 1) {
      auto it = registry().find(args[1]);
      if (it != registry().end()) {
        std::cout << commandHelp(it->second);
        return kExitOk;
      }
    }
    printHelp(std::cout);
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "jointwear-cli " << jw::kVersion << "\n"
#ifdef JW_HAVE_MPI
              << "built with MPI (sweep --mpi)\n";
#else
              << "built without MPI (no sweep --mpi)\n";
#endif
    return kExitOk;
  }
  auto it = registry().find(first);
  if (it == registry().end()) {
    std::cerr << "jointwear-cli: unknown command or option '" << first << "' (see jointwear-cli --help)\n";
    return kExitUsage;
  }
  const CliCommand& command = it->second;
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    const Args parsed(command, rest);
    if (parsed.helpRequested()) {
      std::cout << commandHelp(command);
      return kExitOk;
    }
    return command.run(parsed);
  } catch (const UsageError& e) {
    std::cerr << "jointwear-cli " << first << ": " << e.what() << "\nUsage: jointwear-cli " << command.usage << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "jointwear-cli " << first << ": error: " << e.what() << "\n";
    return kExitError;
  }
}
