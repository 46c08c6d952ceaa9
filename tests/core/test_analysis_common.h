#pragma once
// Shared by the test_analysis_*.cpp files: the synthetic rig (the engine with
// effects switched on, sensor noise, trials with different seeds) written as
// rig CSV files, read back through the importer and explained with the effects
// undeclared.
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <iostream>

#include "core/analysis/explain.h"
#include "core/analysis/synthetic_rig.h"
#include "core/io/rig_recording.h"
#include "core/study/study.h"

namespace jwtest {

inline nlohmann::json referenceStudy() {
  std::ifstream in(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return jw::study::parseStudyJson(text, "rssp-reference.json");
}

struct CaseResult {
  jw::analysis::ExplainReport report;
  nlohmann::json json;
};

// The synthetic rig with options o (scheme, effects, trials, ...), explained.
inline CaseResult runRig(const std::string& label, const jw::analysis::SyntheticRigOptions& o) {
  const auto doc = referenceStudy();
  const int scheme = o.scheme;
  const nlohmann::json& effects = o.effects;
  const auto files = jw::analysis::makeSyntheticRig(doc, o);
  QTemporaryDir dir;
  std::vector<jw::analysis::MeasuredTrial> trials;
  for (const auto& f : files) {
    const std::string path = dir.path().toStdString() + "/" + f.name;
    std::ofstream(path) << f.csv;
    if (const char* keep = std::getenv("JW_KEEP_CSV")) std::ofstream(std::string(keep) + "/" + f.name) << f.csv;
    auto rec = jw::io::readRigCsv(path);
    for (auto& t : jw::analysis::trialsFromRecording(rec)) trials.push_back(std::move(t));
  }
  jw::analysis::ExplainOptions opt;
  if (std::getenv("JW_EXPLAIN_LOG")) opt.log = [](const std::string& s) { std::cout << s << "\n"; };
  const auto rep = jw::analysis::explain(doc, scheme, trials, opt);
  CaseResult r{rep, rep.toJson()};
  std::cout << "=== " << label << " (scheme " << scheme << ", truth " << effects.dump() << ")\n" << rep.summary();
  for (const auto& u : rep.unexplained) std::cout << "  unexplained: " << u.description << "\n";
  std::cout << "  rms_after / noise floor = " << rep.rms_after_mps2 / rep.noise_floor_mps2 << "\n" << std::flush;
  return r;
}

inline CaseResult runCase(const std::string& label, int scheme, const nlohmann::json& effects, bool angleColumn = true,
                          std::function<double(int, double)> extra = {}, double noise = 0.05, unsigned seed = 11) {
  jw::analysis::SyntheticRigOptions o;
  o.scheme = scheme;
  o.effects = effects;
  o.trials = 3;
  o.cycles = 4;
  o.noise_mps2 = noise;
  o.seed = seed;
  o.angle_column = angleColumn;
  o.extra = std::move(extra);
  return runRig(label, o);
}

inline const jw::analysis::FittedEffect* findEffect(const jw::analysis::ExplainReport& r, const std::string& id) {
  for (const auto& e : r.effects)
    if (e.id == id) return &e;
  return nullptr;
}

inline double param(const jw::analysis::FittedEffect& e, const std::string& name) {
  return e.patch.at(name).get<double>();
}

inline bool hasNote(const jw::analysis::ExplainReport& r, const std::string& text) {
  for (const auto& n : r.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace jwtest

// A QTest main whose per-function watchdog allows a slow engine case (Qt 6
// aborts a test function after 300 s by default; Scheme 2 runs with clearance
// impacts are slow on a loaded machine).
#define JW_ANALYSIS_TEST_MAIN(TestClass)                                  \
  int main(int argc, char** argv) {                                       \
    if (!qEnvironmentVariableIsSet("QTEST_FUNCTION_TIMEOUT"))             \
      qputenv("QTEST_FUNCTION_TIMEOUT", "900000");                        \
    QCoreApplication app(argc, argv);                                     \
    TestClass tc;                                                         \
    QTEST_SET_MAIN_SOURCE_PATH                                            \
    return QTest::qExec(&tc, argc, argv);                                 \
  }
