// jointwear-cli list PROJECT.jwdb --studies|--experiments|--simulations|--comparisons
// One line per item: id, tab, name, tab, detail.
#include <iostream>

#include <QFileInfo>
#include <QString>

#include "cli_command.h"
#include "db/project_items.h"

namespace {

int run(const std::vector<std::string>& argv) {
  jw::cli::Args args(argv, {}, {"studies", "experiments", "simulations", "comparisons", "reports"});
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  std::vector<jw::db::ItemKind> kinds;
  if (args.has("studies")) kinds.push_back(jw::db::ItemKind::Study);
  if (args.has("experiments")) kinds.push_back(jw::db::ItemKind::Experiment);
  if (args.has("simulations")) kinds.push_back(jw::db::ItemKind::Simulation);
  if (args.has("comparisons")) kinds.push_back(jw::db::ItemKind::Comparison);
  if (args.has("reports")) kinds.push_back(jw::db::ItemKind::Report);
  if (kinds.size() != 1)
    throw jw::cli::UsageError("give exactly one of --studies, --experiments, --simulations, --comparisons, --reports");
  const QString path = QString::fromStdString(args.positional()[0]);
  // Listing must not create a project by accident.
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + args.positional()[0]);
  auto project = jw::db::Project::open(path);
  for (const auto& item : jw::db::listItems(*project, kinds[0]))
    std::cout << item.id << "\t" << item.name.toStdString() << "\t" << item.detail.toStdString() << "\n";
  return 0;
}

const jw::cli::CliRegistration reg({"list", "list PROJECT.jwdb --studies|--experiments|--simulations|--comparisons",
                                    "Print one line per item of the project, its id first.", run});

}  // namespace
