// jointwear-cli stats PROJECT.jwdb --experiment ID [--experiment ID2 ...]:
// the paper's Table-7 statistics per experiment, and the percentage change
// from the first experiment to each further one.
#include <cmath>
#include <iostream>

#include <QFileInfo>

#include "cli_command.h"
#include "db/experiment_statistics.h"

#include <nlohmann/json.hpp>

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The table's columns, units in the names.
nlohmann::json statsJson(const jw::signal::CurveStatistics& s) {
  return {{"max_mps2", number(s.max_mps2)},
          {"min_mps2", number(s.min_mps2)},
          {"mean_abs_mps2", number(s.mean_abs_mps2)},
          {"rms_mps2", number(s.rms_mps2)},
          {"msd_from_ideal_m2ps4", number(s.msd_from_ideal_m2ps4)}};
}

nlohmann::json changeJson(const jw::signal::CurveStatistics& c) {
  return {{"max_percent", number(c.max_mps2)},
          {"min_percent", number(c.min_mps2)},
          {"mean_abs_percent", number(c.mean_abs_mps2)},
          {"rms_percent", number(c.rms_mps2)},
          {"msd_from_ideal_percent", number(c.msd_from_ideal_m2ps4)}};
}

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  const auto ids = args.idValues("experiment");
  if (ids.empty()) throw jw::cli::UsageError("give --experiment ID");
  const std::string channel = args.value("channel").value_or("accel_x_mps2");
  const int pointsPerRev = args.intValue("points-per-rev", 360, 8, 1 << 20);
  jw::signal::TrimOptions trim;
  trim.speed_tolerance = args.doubleValue("speed-tolerance", trim.speed_tolerance, 0.0, 1.0, true);
  const bool json = args.has("json");
  const QString path = QString::fromStdString(args.positional()[0]);
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + args.positional()[0]);
  jw::cli::checkInputFile(args.positional()[0], "project file");
  auto project = jw::db::Project::open(path);
  std::vector<jw::signal::StatisticsRow> rows;
  nlohmann::json experiments = nlohmann::json::array();
  for (const qint64 id : ids) {
    const auto curve = jw::db::experimentCurve(*project, id, channel, pointsPerRev, trim);
    nlohmann::json notes = nlohmann::json::array();
    for (const auto& n : curve.notes) {
      (json ? std::cerr : std::cout) << "experiment " << id << ", " << n.toStdString() << "\n";
      notes.push_back(n.toStdString());
    }
    rows.push_back({curve.scheme.toStdString(), "experiment " + std::to_string(id), curve.stats});
    nlohmann::json e{{"experiment_id", id}, {"scheme", curve.scheme.toStdString()},
                     {"steady_speed_radps", curve.steady_speed_radps}, {"notes", notes}};
    e.update(statsJson(curve.stats));
    experiments.push_back(std::move(e));
  }
  std::vector<std::pair<std::size_t, std::size_t>> changes;
  for (std::size_t i = 1; i < rows.size(); ++i) changes.emplace_back(0, i);
  if (json) {
    nlohmann::json ch = nlohmann::json::array();
    for (const auto& [from, to] : changes) {
      nlohmann::json c{{"from_experiment_id", ids[from]}, {"to_experiment_id", ids[to]},
                       {"from_scheme", rows[from].scheme}, {"to_scheme", rows[to].scheme}};
      c.update(changeJson(jw::signal::percentChange(rows[from].stats, rows[to].stats)));
      ch.push_back(std::move(c));
    }
    std::cout << nlohmann::json{{"project", args.positional()[0]}, {"channel", channel}, {"points_per_rev", pointsPerRev},
                                {"experiments", experiments}, {"changes", ch}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::cout << "\n" << jw::signal::formatStatisticsTable(rows, changes);
  return 0;
}

const jw::cli::CliRegistration reg(
    {"stats",
     "stats PROJECT.jwdb --experiment ID [--experiment ID...] [--channel NAME] [--points-per-rev P] "
     "[--speed-tolerance F] [--json]",
     "Print the Table-7 acceleration statistics of experiments and the change from the first to each further one.",
     {{"PROJECT.jwdb", "The project file (never created)."}},
     {{"experiment", "ID", "Experiment to include (repeat for more; the first is the base of the changes; required)", ""},
      {"channel", "NAME", "Measured channel", "accel_x_mps2"},
      {"points-per-rev", "P", "Crank-angle grid of the phase average, points per revolution", "360"},
      {"speed-tolerance", "F", "Steady-speed band half-width as a fraction of the steady speed, in (0, 1]",
       jw::cli::defaultText(jw::signal::TrimOptions{}.speed_tolerance)},
      {"json", "", "One JSON document: per experiment the statistics (units in the names) and the changes in percent", ""}},
     run});

}  // namespace
