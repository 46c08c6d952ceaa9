// jointwear-cli explain: why the simulation does not match the rig: residual
// analysis, candidate effects fitted by re-simulation, selection by likelihood
// ratio and BIC, the error before and after. Prints a readable summary; writes
// the full report (--json) and/or stores it in a comparison of a project
// (--project P --comparison ID: statistics_json["loop_closure"]). Without
// STUDY/TRIAL arguments the comparison supplies them: the study and scheme of
// its simulation, the trials of its experiment.
#include <fstream>
#include <iostream>

#include <QByteArray>
#include <QFileInfo>
#include <QString>

#include "cli_command.h"
#include "core/analysis/explain.h"
#include "core/io/rig_recording.h"
#include "core/study/study.h"
#include "db/comparison_store.h"

namespace {

int run(const jw::cli::Args& args) {
  const bool quiet = args.has("quiet");
  const std::string channel = args.value("channel").value_or("accel_x_mps2");
  const auto projectPath = args.value("project");
  const qint64 comparisonId = args.idValue("comparison");
  const qint64 simulationId = args.idValue("simulation");
  if (projectPath.has_value() != (comparisonId > 0))
    throw jw::cli::UsageError("--project and --comparison go together");
  // Every argument is checked before the (long) analysis.
  jw::analysis::ExplainOptions opt;
  opt.threads = args.intValue("threads", opt.threads, 1, 256);
  opt.alpha = args.doubleValue("alpha", opt.alpha, 0.0, 0.5, true);
  opt.max_effects = args.intValue("max-effects", opt.max_effects, 1, 10);
  if (!args.positional().empty()) {
    if (args.positional().size() < 2) throw jw::cli::UsageError("expected STUDY.json and at least one TRIAL.csv");
  }
  int scheme = args.intValue("scheme", -1, -1);
  if (projectPath) {
    if (!QFileInfo::exists(QString::fromStdString(*projectPath)))
      throw std::runtime_error("no project file " + *projectPath);
    jw::cli::checkInputFile(*projectPath, "project file");
  }
  for (std::size_t i = 0; i < args.positional().size(); ++i)
    jw::cli::checkInputFile(args.positional()[i], i == 0 ? "study file" : "trial file");
  if (auto out = args.value("json")) jw::cli::checkOutputFile(*out);
  std::unique_ptr<jw::db::Project> project;
  if (projectPath) project = jw::db::Project::open(QString::fromStdString(*projectPath));

  nlohmann::json doc;
  std::vector<jw::analysis::MeasuredTrial> trials;
  nlohmann::json provenance = nlohmann::json::object();
  if (args.positional().empty()) {
    if (!project) throw jw::cli::UsageError("expected STUDY.json and at least one TRIAL.csv, or --project P --comparison ID");
    const auto in = jw::db::loopClosureInput(*project, comparisonId, simulationId, channel);
    doc = jw::study::parseStudyJson(in.study_json, "simulation " + std::to_string(in.simulation_id));
    if (!args.has("scheme")) scheme = in.scheme;
    trials = in.trials;
    provenance = {{"comparison_id", comparisonId},
                  {"experiment_id", in.experiment_id},
                  {"simulation_id", in.simulation_id},
                  {"scheme", in.scheme_key.toStdString()}};
    if (!quiet)
      std::cout << "comparison " << comparisonId << ": experiment " << in.experiment_id << " \""
                << in.experiment_name.toStdString() << "\" (" << trials.size() << " trials) against simulation "
                << in.simulation_id << " \"" << in.simulation_name.toStdString() << "\", scheme " << scheme << "\n";
  } else {
    const std::string studyPath = args.positional()[0];
    std::ifstream in(studyPath);
    if (!in) throw std::runtime_error("cannot open " + studyPath);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    doc = jw::study::parseStudyJson(text, studyPath);
    for (std::size_t i = 1; i < args.positional().size(); ++i) {
      const auto rec = jw::io::readRigCsv(args.positional()[i]);
      auto t = jw::analysis::trialsFromRecording(rec, channel);
      for (auto& x : t) {
        if (!quiet) std::cout << x.name << ": crank angle from " << x.angle_source << "\n";
        trials.push_back(std::move(x));
      }
    }
    provenance = {{"comparison_id", comparisonId}, {"study_file", studyPath}, {"scheme", std::to_string(scheme)}};
  }
  if (!quiet) opt.log = [](const std::string& s) { std::cout << s << "\n" << std::flush; };
  const auto rep = jw::analysis::explain(doc, scheme, trials, opt);
  std::cout << "\n" << rep.summary();
  nlohmann::json j = rep.toJson();
  if (auto out = args.value("json")) {
    std::ofstream os(*out);
    if (!os) throw std::runtime_error("cannot write " + *out);
    os << j.dump(2) << "\n";
    std::cout << "wrote " << *out << "\n";
  }
  if (project) {
    j["input"] = provenance;
    jw::db::storeLoopClosure(*project, comparisonId, QByteArray::fromStdString(j.dump()));
    std::cout << "stored in comparison " << comparisonId << " (statistics_json.loop_closure)\n";
  }
  return 0;
}

const jw::cli::CliRegistration reg(
    {"explain",
     "explain STUDY.json --scheme N TRIAL.csv [TRIAL.csv ...] | explain --project P.jwdb --comparison ID "
     "[--simulation SIM] [--json OUT.json] [--channel accel_x_mps2] [--threads N] [--alpha A] [--max-effects M] [--quiet]",
     "Explain the residual between rig trials and the simulation: find, fit and report the missing effects "
     "(stored in the comparison with --project/--comparison).",
     {{"STUDY.json", "The study file (not with --project)."},
      {"TRIAL.csv...", "One or more rig recordings (CSV or .mat)."}},
     {{"scheme", "N", "Scheme of the study the trials were run with (with STUDY.json)",
       "with --project: the simulation's scheme; else the study as written"},
      {"project", "P.jwdb", "Project holding the comparison (with --comparison)", ""},
      {"comparison", "ID", "Stored comparison supplying study, scheme and trials; the result is stored in it", ""},
      {"simulation", "SIM", "Which of the comparison's simulations",
       "the one of the experiment's scheme, else the last non-reference one"},
      {"json", "OUT.json", "Write the full report as JSON", ""},
      {"channel", "NAME", "Measured channel to explain", "accel_x_mps2"},
      {"threads", "N", "Parallel engine runs, 1-256", std::to_string(jw::analysis::ExplainOptions{}.threads)},
      {"alpha", "A", "Family-wise significance level of every decision, in (0, 0.5]",
       jw::cli::defaultText(jw::analysis::ExplainOptions{}.alpha)},
      {"max-effects", "M", "Crank-synchronous effects selected together, 1-10",
       std::to_string(jw::analysis::ExplainOptions{}.max_effects)},
      {"quiet", "", "No progress lines", ""}},
     run});

}  // namespace
