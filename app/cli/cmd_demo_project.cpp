// jointwear-cli demo-project PATH: writes the default project (the reference
// study with its schemes) headless, as the GUI does on first start.
#include <iostream>

#include <QString>

#include "cli_command.h"
#include "db/default_project.h"

namespace {

int run(const std::vector<std::string>& argv) {
  jw::cli::Args args(argv, {}, {});
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PATH");
  const QString path = QString::fromStdString(args.positional()[0]);
  const qint64 study = jw::db::createDefaultProject(path);
  std::cout << "wrote " << args.positional()[0] << " (study " << study << ", schemes 0-3)\n";
  return 0;
}

const jw::cli::CliRegistration reg({"demo-project", "demo-project PATH",
                                    "Write the default project (reference study and its schemes) to PATH.", run});

}  // namespace
