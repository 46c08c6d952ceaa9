// jointwear-cli clean-project PROJECT.jwdb: the command-line "Remove Them and
// Open". A project refused for database objects JointWear did not make (a
// trigger, a view, an extra table, index or column) is copied to
// PROJECT.jwdb.before-cleanup.bak, then those objects are dropped in one
// transaction (db::Project::removeUnknownObjects). Without --yes it only lists them.
#include <iostream>

#include <QFileInfo>
#include <QString>

#include "cli_command.h"
#include "db/project.h"

namespace {

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  const std::string& file = args.positional()[0];
  jw::cli::checkInputFile(file, "project file");
  const QString path = QString::fromStdString(file);
  try {
    jw::db::Project::open(path);
    std::cout << file << ": its schema is JointWear's; nothing to clean\n";
    return jw::cli::kExitOk;
  } catch (const jw::db::ForeignSchemaError& e) {
    std::cout << e.what() << "\n";
    if (!args.has("yes")) {
      std::cout << "Run again with --yes to copy the file to " << file
                << ".before-cleanup.bak and remove them.\n";
      return jw::cli::kExitError;
    }
  }
  const QString backup = jw::db::Project::removeUnknownObjects(path);
  jw::db::Project::open(path);  // proves the cleaned file opens
  std::cout << "Removed them; the file as it was is " << backup.toStdString() << "\n";
  return jw::cli::kExitOk;
}

const jw::cli::CliRegistration reg(
    {"clean-project", "clean-project PROJECT.jwdb [--yes]",
     "List the database objects of a project that JointWear did not make; with --yes, back the file up and "
     "remove them.",
     {{"PROJECT.jwdb", "The project file."}},
     {{"yes", "", "Remove the objects found (after copying the file to PROJECT.jwdb.before-cleanup.bak)", ""}},
     run});

}  // namespace
