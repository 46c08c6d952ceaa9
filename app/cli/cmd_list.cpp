// jointwear-cli list PROJECT.jwdb --studies|--experiments|--simulations|--comparisons|--reports [--json]
// One line per item: id, tab, name, tab, detail; or one JSON document.
#include <iostream>

#include <QFileInfo>
#include <QString>

#include "cli_command.h"
#include "db/project_items.h"

#include <nlohmann/json.hpp>

namespace {

const std::pair<const char*, jw::db::ItemKind> kKinds[] = {{"studies", jw::db::ItemKind::Study},
                                                         {"experiments", jw::db::ItemKind::Experiment},
                                                         {"simulations", jw::db::ItemKind::Simulation},
                                                         {"comparisons", jw::db::ItemKind::Comparison},
                                                         {"reports", jw::db::ItemKind::Report}};

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  std::vector<std::pair<std::string, jw::db::ItemKind>> kinds;
  for (const auto& [name, kind] : kKinds)
    if (args.has(name)) kinds.emplace_back(name, kind);
  if (kinds.size() != 1)
    throw jw::cli::UsageError("give exactly one of --studies, --experiments, --simulations, --comparisons, --reports");
  const QString path = QString::fromStdString(args.positional()[0]);
  // Listing must not create a project by accident.
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + args.positional()[0]);
  jw::cli::checkInputFile(args.positional()[0], "project file");
  auto project = jw::db::Project::open(path);
  const auto items = jw::db::listItems(*project, kinds[0].second);
  if (args.has("json")) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& item : items)
      list.push_back({{"id", item.id}, {"kind", jw::db::toString(item.kind).toStdString()},
                      {"name", item.name.toStdString()}, {"detail", item.detail.toStdString()}});
    std::cout << nlohmann::json{{"project", args.positional()[0]}, {"kind", kinds[0].first}, {"items", list}}.dump(2)
              << "\n";
    return 0;
  }
  for (const auto& item : items)
    std::cout << item.id << "\t" << item.name.toStdString() << "\t" << item.detail.toStdString() << "\n";
  return 0;
}

const jw::cli::CliRegistration reg(
    {"list", "list PROJECT.jwdb --studies|--experiments|--simulations|--comparisons|--reports [--json]",
     "Print one line per item of the project, its id first (tab-separated: id, name, detail).",
     {{"PROJECT.jwdb", "The project file (never created)."}},
     {{"studies", "", "List the studies", ""},
      {"experiments", "", "List the experiments", ""},
      {"simulations", "", "List the simulations", ""},
      {"comparisons", "", "List the comparisons", ""},
      {"reports", "", "List the stored reports", ""},
      {"json", "", "One JSON document: {project, kind, items: [{id, kind, name, detail}]}", ""}},
     run});

}  // namespace
