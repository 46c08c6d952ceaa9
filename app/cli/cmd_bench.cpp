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
  const double fs = a.doubleValue("sample-rate", st.outputs.sample_rate_hz, 0.0, 1e7, true);
  auto timed = [&](sim::RunOptions opt, std::vector<double>& wall, std::vector<double>* total = nullptr) {
    sim::RunResult r;
    for (int i = 0; i < repeat; ++i) {
      r = sim::runStudy(st, opt);
      wall.push_back(r.recorded_wall_time_s);
      if (total) total->push_back(r.wall_time_s);
    }
    std::sort(wall.begin(), wall.end());
    if (total) std::sort(total->begin(), total->end());
    return r;
  };
  auto med = [](const std::vector<double>& v) { return 1e3 * v[v.size() / 2]; };
  sim::RunOptions withSamples;
  withSamples.sample_rate_hz = fs;
  std::vector<double> cycleWall, coldTotal;
  const sim::RunResult last = timed(withSamples, cycleWall, &coldTotal);
  // The same cycle with 10 output samples: the difference is what the samples cost.
  sim::RunOptions fewSamples;
  fewSamples.sample_rate_hz = 10.0;
  std::vector<double> bareWall;
  timed(fewSamples, bareWall);
  // A warm start from the run's own steady state: one check cycle instead of the settling cycles.
  sim::RunOptions warm = withSamples;
  warm.warm_start = last.steady_state;
  std::vector<double> warmCycle, warmTotal;
  const sim::RunResult warmRun = timed(warm, warmCycle, &warmTotal);
  const double rtol = st.run.integrator.relative_tolerance;
  const mb::IntegrationStats& rs = last.recorded_stats;
  std::cout << std::setprecision(4) << st.name << " / " << st.scheme_name << "\n"
            << "  one steady cycle, rtol " << rtol << ", " << last.time_s.size() << " output samples: median "
            << med(cycleWall) << " ms, min " << 1e3 * cycleWall.front() << " ms over " << repeat << " runs\n"
            << "  that cycle: " << rs.steps << " steps, " << rs.rejected_steps << " rejected, " << rs.rhs_evaluations
            << " evaluations (" << 1e6 * cycleWall[cycleWall.size() / 2] / static_cast<double>(rs.rhs_evaluations)
            << " us each, samples included), " << rs.contact_onsets << " contact onsets, " << rs.projections
            << " projections\n"
            << "  the same cycle with 10 output samples: median " << med(bareWall) << " ms, min "
            << 1e3 * bareWall.front() << " ms (" << 1e6 * bareWall[bareWall.size() / 2] / static_cast<double>(rs.rhs_evaluations)
            << " us per evaluation); the " << last.time_s.size() << " samples cost "
            << med(cycleWall) - med(bareWall) << " ms\n"
            << "  whole run (" << st.run.settling_cycles << " settling + " << st.run.cycles << " cycles): cold median "
            << med(coldTotal) << " ms; warm-started from its steady state (" << (warmRun.warm_started ? "settled" : "fell back")
            << "): median " << med(warmTotal) << " ms\n";
  if (a.has("no-reference")) return 0;  // for profilers: the timed runs only
  study::Study tight = st;
  tight.run.integrator.relative_tolerance = rtol / 100.0;
  const sim::RunResult ref = sim::runStudy(tight);
  const double rmsDefault = rms(last.slider_a_mps2), rmsTight = rms(ref.slider_a_mps2);
  std::cout << "  acceleration RMS " << rmsDefault << " m/s^2 vs " << rmsTight << " m/s^2 at rtol " << rtol / 100.0
            << ": " << 100.0 * std::abs(rmsDefault - rmsTight) / rmsTight << " % apart\n";
  return 0;
}

const CliRegistration reg({"bench", "bench [--study STUDY.json] [--scheme N] [--repeat R] [--sample-rate HZ] [--no-reference]",
                           "Time one steady crank cycle and check the default tolerance against a 100x tighter one "
                           "(--no-reference: timing only, for profilers).",
                           {},
                           {{"study", "STUDY.json", "The study", "the bundled rssp-reference.json"},
                            {"scheme", "N", "Scheme of the study", "2"},
                            {"repeat", "R", "Timed runs, at least 1", "5"},
                            {"sample-rate", "HZ", "Output sample rate of the timed cycle", "the study's (5000 Hz)"},
                            {"no-reference", "", "Skip the run at 100 times tighter tolerance (timing only)", ""}},
                           run});

}  // namespace
}  // namespace jw::cli
