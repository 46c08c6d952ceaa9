// jointwear-cli demo-project PATH: writes the complete default project
// headless: the reference study with its schemes, every scheme simulated, the
// synthetic demo experiments (schemes 1-3, three trials each, labelled
// synthetic) and one stored comparison per demo experiment.
#include <iostream>

#include <QString>

#include "cli_command.h"
#include "db/demo_experiment.h"

namespace {

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PATH");
  jw::cli::checkOutputFile(args.positional()[0]);
  const QString path = QString::fromStdString(args.positional()[0]);
  const bool quiet = args.has("quiet");
  const auto d = jw::db::createDemoProject(path, [quiet](const QString& line) {
    if (!quiet) std::cout << line.toStdString() << "\n" << std::flush;
    return true;
  });
  std::cout << "wrote " << args.positional()[0] << " (study " << d.study_id << ", " << d.simulation_ids.size()
            << " simulations, " << d.experiment_ids.size() << " synthetic demo experiments, comparisons";
  for (qint64 c : d.comparison_ids) std::cout << " " << c;
  std::cout << ")\n";
  return 0;
}

const jw::cli::CliRegistration reg(
    {"demo-project", "demo-project PATH [--quiet]",
     "Write the default project to PATH: reference study, schemes 0-3 simulated, synthetic demo experiments "
     "(schemes 1-3) and their comparisons.",
     {{"PATH", "The project file to write."}},
     {{"quiet", "", "No progress lines", ""}},
     run});

}  // namespace
