// jointwear-cli import PROJECT.jwdb FILE...: imports rig CSV, .mat and wear
// files into the project (created if missing). All or nothing.
#include <iostream>

#include <QStringList>

#include "cli_command.h"
#include "db/measured_import.h"

namespace {

int run(const std::vector<std::string>& argv) {
  jw::cli::Args args(argv, {"name", "max-mb"}, {});
  if (args.positional().size() < 2) throw jw::cli::UsageError("expected PROJECT.jwdb and at least one FILE");
  jw::db::ImportOptions options;
  options.experiment_name = QString::fromStdString(args.value("name").value_or(""));
  if (args.value("max-mb")) options.read.max_file_bytes = static_cast<std::uint64_t>(args.doubleValue("max-mb", 4096) * 1e6);
  QStringList files;
  for (std::size_t i = 1; i < args.positional().size(); ++i) files << QString::fromStdString(args.positional()[i]);
  auto project = jw::db::Project::open(QString::fromStdString(args.positional()[0]));
  const auto report = jw::db::importMeasuredFiles(*project, files, options);
  for (const auto& n : report.notes) std::cout << n.toStdString() << "\n";
  std::cout << "imported " << report.trials << " trials and " << report.wear_measurements
            << " wear measurements into experiment";
  for (qint64 id : report.experiment_ids) std::cout << " " << id;
  std::cout << "\n";
  return 0;
}

const jw::cli::CliRegistration reg({"import", "import PROJECT.jwdb FILE... [--name NAME] [--max-mb MB]",
                                    "Import rig CSV, MATLAB .mat and wear files (project created if missing).", run});

}  // namespace
