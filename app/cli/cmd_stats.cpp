// jointwear-cli stats PROJECT.jwdb --experiment ID [--experiment ID2 ...]:
// the paper's Table-7 statistics per experiment, and the percentage change
// from the first experiment to each further one.
#include <iostream>

#include <QFileInfo>

#include "cli_command.h"
#include "db/experiment_statistics.h"

namespace {

int run(const std::vector<std::string>& argv) {
  jw::cli::Args args(argv, {"experiment", "channel", "points-per-rev", "speed-tolerance"}, {});
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  const auto ids = args.values("experiment");
  if (ids.empty()) throw jw::cli::UsageError("give --experiment ID");
  const QString path = QString::fromStdString(args.positional()[0]);
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + args.positional()[0]);
  auto project = jw::db::Project::open(path);
  jw::signal::TrimOptions trim;
  trim.speed_tolerance = args.doubleValue("speed-tolerance", trim.speed_tolerance);
  std::vector<jw::signal::StatisticsRow> rows;
  for (const auto& id : ids) {
    const auto curve = jw::db::experimentCurve(*project, std::stoll(id), args.value("channel").value_or("accel_x_mps2"),
                                               args.intValue("points-per-rev", 360), trim);
    for (const auto& n : curve.notes) std::cout << "experiment " << id << ", " << n.toStdString() << "\n";
    rows.push_back({curve.scheme.toStdString(), "experiment " + id, curve.stats});
  }
  std::vector<std::pair<std::size_t, std::size_t>> changes;
  for (std::size_t i = 1; i < rows.size(); ++i) changes.emplace_back(0, i);
  std::cout << "\n" << jw::signal::formatStatisticsTable(rows, changes);
  return 0;
}

const jw::cli::CliRegistration reg({"stats", "stats PROJECT.jwdb --experiment ID [--experiment ID...] [--channel NAME]",
                                    "Print the Table-7 acceleration statistics of experiments.", run});

}  // namespace
