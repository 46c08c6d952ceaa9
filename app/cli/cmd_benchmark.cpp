// jointwear-cli benchmark iftomm: the IFToMM spatial rigid slider-crank, slider x every 0.01 s.
#include <fstream>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "cli_command.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"
#include "study_locator.h"

namespace jw::cli {
namespace {

int run(const Args& a) {
  if (a.positional().size() != 1 || a.positional()[0] != "iftomm") throw UsageError("expected the benchmark name: iftomm");
  const std::string out = a.require("out");
  const std::string studyPath = a.value("study").value_or(findBundledStudy("iftomm-spatial-slider-crank.json"));
  checkInputFile(studyPath, "study file");
  checkOutputFile(out);
  const study::Study st = study::loadStudyFile(studyPath, std::nullopt);
  const sim::RunResult r = sim::runStudy(st);
  std::ofstream f(out);
  if (!f) throw std::runtime_error(out + ": cannot write");
  f << "time_s,slider_x_m\n" << std::setprecision(15);
  for (size_t i = 0; i < r.time_s.size(); ++i) f << std::round(r.time_s[i] * 1e6) / 1e6 << ',' << r.slider_x_m[i] << '\n';
  if (!f.flush()) throw std::runtime_error(out + ": write failed");
  std::cout << st.name << ": " << r.time_s.size() << " samples, " << r.log << "\n";
  return 0;
}

const CliRegistration reg({"benchmark", "benchmark iftomm --out FILE.csv [--study STUDY.json]",
                           "Run the IFToMM spatial rigid slider-crank benchmark (0..5 s, free, gravity).",
                           {{"iftomm", "The benchmark's name (the only one)."}},
                           {{"out", "FILE.csv", "Output CSV: time_s,slider_x_m every 0.01 s (required)", ""},
                            {"study", "STUDY.json", "The benchmark's study", "the bundled iftomm-spatial-slider-crank.json"}},
                           run});

}  // namespace
}  // namespace jw::cli
