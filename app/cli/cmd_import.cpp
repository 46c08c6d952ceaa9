// jointwear-cli import PROJECT.jwdb FILE...: imports rig CSV, .mat and wear
// files into the project (created if missing). All or nothing.
#include <iostream>

#include <QFileInfo>
#include <QStringList>

#include "cli_command.h"
#include "db/measured_import.h"

namespace {

int run(const jw::cli::Args& args) {
  if (args.positional().size() < 2) throw jw::cli::UsageError("expected PROJECT.jwdb and at least one FILE");
  jw::db::ImportOptions options;
  options.experiment_name = QString::fromStdString(args.value("name").value_or(""));
  if (args.value("max-mb")) options.read.max_file_bytes = static_cast<std::uint64_t>(args.positiveDouble("max-mb", 4096) * 1e6);
  const std::string projectPath = args.positional()[0];
  if (QFileInfo::exists(QString::fromStdString(projectPath))) jw::cli::checkInputFile(projectPath, "project file");
  jw::cli::checkOutputFile(projectPath);
  QStringList files;
  for (std::size_t i = 1; i < args.positional().size(); ++i) {
    jw::cli::checkInputFile(args.positional()[i], "file");
    files << QString::fromStdString(args.positional()[i]);
  }
  auto project = jw::db::Project::open(QString::fromStdString(projectPath));
  const auto report = jw::db::importMeasuredFiles(*project, files, options);
  for (const auto& n : report.notes) std::cout << n.toStdString() << "\n";
  std::cout << "imported " << report.trials << " trials and " << report.wear_measurements
            << " wear measurements into experiment";
  for (qint64 id : report.experiment_ids) std::cout << " " << id;
  std::cout << "\n";
  return 0;
}

const jw::cli::CliRegistration reg(
    {"import", "import PROJECT.jwdb FILE... [--name NAME] [--max-mb MB]",
     "Import rig CSV, MATLAB .mat and wear files (project created if missing; a bad file stores nothing).",
     {{"PROJECT.jwdb", "The project file (created if missing)."}, {"FILE...", "Rig CSV, .mat or wear-measurement files."}},
     {{"name", "NAME", "Name of the new experiment", "\"<rig> scheme <scheme>\" or the first file's name"},
      {"max-mb", "MB", "Files larger than this are refused (memory limit), MB",
       jw::cli::defaultText(static_cast<double>(jw::io::ReadOptions{}.max_file_bytes) / 1e6)}},
     run});

}  // namespace
