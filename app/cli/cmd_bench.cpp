// jointwear-cli bench: speed figures of the engine. One steady crank cycle of
// Scheme 2 (0.25 mm, Hertz + Flores + friction, 60 r/min) after the settling
// cycles, repeated; and the accuracy of the default tolerance against a run at
// 100 times tighter tolerance.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "cli_command.h"
#include "core/sim/driven_run.h"
#include "study_locator.h"

namespace jw::cli {
namespace {

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

int run(const Args& a) {
  if (!a.positional().empty()) throw UsageError("bench takes no positional argument");
  const int scheme = a.intValue("scheme", 2, 0);
  const int repeat = a.intValue("repeat", 5, 1, 100000);
  const std::string path = a.value("study").value_or(findBundledStudy("rssp-reference.json"));
  checkInputFile(path, "study file");
  study::Study st = study::loadStudyFile(path, scheme);
  std::vector<double> cycleWall;
  sim::RunResult last;
  for (int i = 0; i < repeat; ++i) {
    last = sim::runStudy(st);
    cycleWall.push_back(last.recorded_wall_time_s);
  }
  std::sort(cycleWall.begin(), cycleWall.end());
  const double rtol = st.run.integrator.relative_tolerance;
  const mb::IntegrationStats& rs = last.recorded_stats;
  std::cout << std::setprecision(4) << st.name << " / " << st.scheme_name << "\n"
            << "  one steady cycle, rtol " << rtol << ": median " << 1e3 * cycleWall[cycleWall.size() / 2]
            << " ms, min " << 1e3 * cycleWall.front() << " ms over " << repeat << " runs\n"
            << "  that cycle: " << rs.steps << " steps, " << rs.rejected_steps << " rejected, " << rs.rhs_evaluations
            << " evaluations, " << rs.contact_onsets << " contact onsets, " << rs.projections << " projections, "
            << last.time_s.size() << " output samples\n";
  if (a.has("no-reference")) return 0;  // for profilers: the timed runs only
  study::Study tight = st;
  tight.run.integrator.relative_tolerance = rtol / 100.0;
  const sim::RunResult ref = sim::runStudy(tight);
  const double rmsDefault = rms(last.slider_a_mps2), rmsTight = rms(ref.slider_a_mps2);
  std::cout << "  acceleration RMS " << rmsDefault << " m/s^2 vs " << rmsTight << " m/s^2 at rtol " << rtol / 100.0
            << ": " << 100.0 * std::abs(rmsDefault - rmsTight) / rmsTight << " % apart\n";
  return 0;
}

const CliRegistration reg({"bench", "bench [--study STUDY.json] [--scheme N] [--repeat R] [--no-reference]",
                           "Time one steady crank cycle and check the default tolerance against a 100x tighter one "
                           "(--no-reference: timing only, for profilers).",
                           {},
                           {{"study", "STUDY.json", "The study", "the bundled rssp-reference.json"},
                            {"scheme", "N", "Scheme of the study", "2"},
                            {"repeat", "R", "Timed runs, at least 1", "5"},
                            {"no-reference", "", "Skip the run at 100 times tighter tolerance (timing only)", ""}},
                           run});

}  // namespace
}  // namespace jw::cli
