// jointwear-cli run-default: the headless main job. Simulates the default
// study's schemes (ideal, 0.01 mm, 0.25 mm, 0.25 mm + coating) over one steady
// cycle and prints the acceleration statistics (the paper's Table 7) and the
// contact summary of each.
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "cli_command.h"
#include "core/signal/accel_statistics.h"
#include "core/sim/driven_run.h"
#include "study_locator.h"

namespace jw::cli {
namespace {

int run(const Args& a) {
  if (!a.positional().empty()) throw UsageError("run-default takes no positional argument");
  const std::string path = a.value("study").value_or(findBundledStudy("rssp-reference.json"));
  checkInputFile(path, "study file");
  const nlohmann::json doc = study::parseStudyJson([&] {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }(), path);
  std::vector<signal::StatisticsRow> rows;
  std::vector<double> ideal;
  std::cout << "JointWear default study: " << doc.value("name", "") << " (" << path << ")\n";
  for (const auto& sc : study::listSchemes(doc)) {
    const study::Study st = study::buildStudy(doc, sc.id);
    const sim::RunResult r = sim::runStudy(st);
    if (ideal.empty()) ideal = r.slider_a_mps2;  // scheme 0 comes first: the ideal-joint curve
    const auto fmax = r.contact_force_N.empty() ? 0.0 : *std::max_element(r.contact_force_N.begin(), r.contact_force_N.end());
    const auto fmin = r.contact_force_N.empty() ? 0.0 : *std::min_element(r.contact_force_N.begin(), r.contact_force_N.end());
    std::cout << "  " << std::left << std::setw(46) << sc.name << " wall " << std::fixed << std::setprecision(3)
              << r.wall_time_s << " s, steps " << r.stats.steps << ", contact force " << std::setprecision(2) << fmin
              << " .. " << fmax << " N, free flights " << r.free_flights.size() << ", energy residual "
              << std::scientific << std::setprecision(1) << r.energy.relativeResidual() << std::defaultfloat << "\n";
    rows.push_back({std::to_string(sc.id), "simulation",
                    signal::computeCurveStatistics(r.slider_a_mps2, ideal.size() == r.slider_a_mps2.size() ? &ideal : nullptr)});
  }
  std::vector<std::pair<size_t, size_t>> changes;
  for (size_t i = 0; i + 1 < rows.size(); ++i)
    if (rows[i].scheme == "2" && rows[i + 1].scheme == "3") changes.push_back({i, i + 1});
  std::cout << "\nSlider acceleration over one steady crank cycle (60 r/min), m/s^2; msd from the ideal-joint curve in m^2/s^4:\n"
            << signal::formatStatisticsTable(rows, changes);
  return 0;
}

const CliRegistration reg({"run-default", "run-default [--study STUDY.json]",
                           "Simulate every scheme of the default study and print the acceleration statistics.",
                           {},
                           {{"study", "STUDY.json", "The study", "the bundled rssp-reference.json"}},
                           run});

}  // namespace
}  // namespace jw::cli
