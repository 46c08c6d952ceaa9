// jointwear-cli explain STUDY.json --scheme N TRIAL.csv [TRIAL.csv ...] --json OUT.json:
// why the simulation does not match the rig: residual analysis, candidate
// effects fitted by re-simulation, selection by likelihood ratio and BIC, the
// error before and after. Prints a readable summary; writes the full report.
#include <fstream>
#include <iostream>

#include "cli_command.h"
#include "core/analysis/explain.h"
#include "core/io/rig_recording.h"
#include "core/study/study.h"

namespace {

int run(const std::vector<std::string>& argv) {
  jw::cli::Args args(argv, {"scheme", "json", "channel", "threads", "alpha", "max-effects"}, {"quiet"});
  if (args.positional().size() < 2) throw jw::cli::UsageError("expected STUDY.json and at least one TRIAL.csv");
  const std::string studyPath = args.positional()[0];
  std::ifstream in(studyPath);
  if (!in) throw std::runtime_error("cannot open " + studyPath);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto doc = jw::study::parseStudyJson(text, studyPath);
  const int scheme = args.intValue("scheme", -1);
  std::vector<jw::analysis::MeasuredTrial> trials;
  for (std::size_t i = 1; i < args.positional().size(); ++i) {
    const auto rec = jw::io::readRigCsv(args.positional()[i]);
    auto t = jw::analysis::trialsFromRecording(rec, args.value("channel").value_or("accel_x_mps2"));
    for (auto& x : t) {
      if (!args.has("quiet")) std::cout << x.name << ": crank angle from " << x.angle_source << "\n";
      trials.push_back(std::move(x));
    }
  }
  jw::analysis::ExplainOptions opt;
  opt.threads = args.intValue("threads", 2);
  opt.alpha = args.doubleValue("alpha", opt.alpha);
  opt.max_effects = args.intValue("max-effects", opt.max_effects);
  if (!args.has("quiet")) opt.log = [](const std::string& s) { std::cout << s << "\n" << std::flush; };
  const auto rep = jw::analysis::explain(doc, scheme, trials, opt);
  std::cout << "\n" << rep.summary();
  if (auto out = args.value("json")) {
    std::ofstream os(*out);
    if (!os) throw std::runtime_error("cannot write " + *out);
    os << rep.toJson().dump(2) << "\n";
    std::cout << "wrote " << *out << "\n";
  }
  return 0;
}

const jw::cli::CliRegistration reg(
    {"explain", "explain STUDY.json --scheme N TRIAL.csv [TRIAL.csv ...] [--json OUT.json] [--channel accel_x_mps2]",
     "Explain the residual between rig trials and the simulation: find, fit and report the missing effects.", run});

}  // namespace
