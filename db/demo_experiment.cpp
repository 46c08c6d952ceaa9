#include "db/demo_experiment.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include <cmath>

#include "core/signal/accel_statistics.h"
#include "core/sim/result_channels.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/experiment_statistics.h"
#include "db/measured_import.h"
#include "db/project_items.h"

namespace jw::db {

using nlohmann::json;

std::vector<int> demoSchemes() { return {1, 2, 3}; }

json demoRigEffects() {
  return {{"driver",
           {{"type", "speed_harmonics_of_angle"},
            {"harmonics", json::array({{{"order", 2}, {"relative_amplitude", 0.06}, {"phase_deg", 40.0}}})}}}};
}

analysis::SyntheticRigOptions demoRigOptions(int scheme) {
  analysis::SyntheticRigOptions o;
  o.scheme = scheme;
  o.effects = demoRigEffects();
  o.trials = 3;
  o.cycles = 4;
  o.noise_mps2 = 0.05;
  o.seed = 100u + 10u * static_cast<unsigned>(scheme);
  o.angle_column = true;
  o.label = "synthetic";
  return o;
}

QString demoExperimentName(int scheme) { return QStringLiteral("Synthetic rig, scheme %1 (demo)").arg(scheme); }

namespace {

QString demoNotes(const analysis::SyntheticRigOptions& o) {
  return QStringLiteral(
             "SYNTHETIC demo data from the JointWear engine, not a rig measurement: scheme %1 simulated with an "
             "undeclared 2nd-order crank speed ripple (6 %, 40 deg) and white sensor noise %2 m/s^2, %3 trials "
             "(noise seeds from %4). Use it to try the comparison and Explain residual.")
      .arg(o.scheme)
      .arg(o.noise_mps2)
      .arg(o.trials)
      .arg(o.seed);
}

// The rig file with the demo's own notes line and a data_source line, so the
// experiment's notes and metadata say "synthetic" in plain words.
std::string labelled(const std::string& csv, const QString& notes) {
  std::string out;
  std::size_t pos = 0;
  bool replaced = false;
  while (pos < csv.size()) {
    std::size_t nl = csv.find('\n', pos);
    if (nl == std::string::npos) nl = csv.size();
    const std::string line = csv.substr(pos, nl - pos);
    if (!replaced && line.rfind("# notes:", 0) == 0) {
      out += "# notes: " + notes.toStdString() + "\n";
      out += "# data_source: synthetic (JointWear engine, core/analysis/synthetic_rig)\n";
      replaced = true;
    } else {
      out += line + "\n";
    }
    pos = nl + 1;
  }
  return out;
}

// The paper's measured wear (docs/model.md, "The paper's figures"), as a wear
// measurement that says where it comes from: uncoated (Scheme 2) 7.3e-3 mm in
// 0-90 and 6.8e-3 mm in 90-180 degrees (7.4e-3 mm at most), coated (Scheme 3)
// 5.0e-3 mm at most, quadrant not given. Empty for other schemes.
std::string paperMeasuredWear(int scheme) {
  const std::string head =
      "# scheme: " + std::to_string(scheme) +
      "\n# data_source: taken from the paper (published maximum depths measured on its rig after 7.5 h), not "
      "measured by this synthetic rig\n# instrument: 3D profilometer (the paper's)\n";
  if (scheme == 2)
    return head + "# paper_max_depth_mm: 0.0074\nregion_deg_from,region_deg_to,max_depth[mm]\n0,90,0.0073\n90,180,0.0068\n";
  if (scheme == 3) return head + "region_deg_from,region_deg_to,max_depth[mm]\n0,360,0.0050\n";
  return {};
}

void writeFile(const QString& path, const std::string& text) {
  QFile out(path);
  if (!out.open(QIODevice::WriteOnly) || out.write(text.data(), static_cast<qint64>(text.size())) !=
                                              static_cast<qint64>(text.size()))
    throw DbError(("cannot write the demo file " + path).toStdString());
}

}  // namespace

std::vector<qint64> addDemoExperiments(Project& project, qint64 study_id, const DemoLog& log) {
  const json doc = study::parseStudyJson(loadStudyJson(project, study_id).toStdString(), "stored study");
  std::vector<qint64> ids;
  QTemporaryDir dir;
  if (!dir.isValid()) throw DbError("cannot create a temporary folder for the demo trials");
  for (int scheme : demoSchemes()) {
    if (log && !log(QStringLiteral("Demo experiment: synthetic rig for scheme %1").arg(scheme))) break;
    const auto o = demoRigOptions(scheme);
    const QString notes = demoNotes(o);
    QStringList files;
    for (const auto& f : analysis::makeSyntheticRig(doc, o)) {
      const QString path = dir.filePath(QString::fromStdString(f.name));
      writeFile(path, labelled(f.csv, notes));
      files << path;
    }
    if (const std::string wear = paperMeasuredWear(scheme); !wear.empty()) {
      files << dir.filePath(QStringLiteral("paper-measured-wear-scheme%1.csv").arg(scheme));
      writeFile(files.back(), wear);
    }
    ImportOptions io;
    io.experiment_name = demoExperimentName(scheme);
    const ImportReport r = importMeasuredFiles(project, files, io);
    ids.insert(ids.end(), r.experiment_ids.begin(), r.experiment_ids.end());
  }
  return ids;
}

QByteArray comparisonStatisticsJson(Project& project, qint64 experiment_id, const std::vector<qint64>& simulation_ids) {
  // As the comparison view computes Table 7 (ui/comparison_data.cpp): the
  // experiment against the closed-form ideal curve, each simulation against the
  // scheme 0 run if there is one.
  std::vector<signal::StatisticsRow> rows;
  struct Sim {
    SimulationInfo info;
    sim::CrankCycle cycle;
  };
  std::vector<Sim> sims;
  for (qint64 id : simulation_ids) {
    Sim s{loadSimulation(project, id), {}};
    if (s.info.status != QLatin1String("done")) continue;
    s.cycle = sim::lastCrankCycle(loadSimulationChannels(project, id));
    sims.push_back(std::move(s));
  }
  const Sim* ideal = nullptr;
  for (const Sim& s : sims)
    if (s.info.scheme_key == QLatin1String("0")) ideal = &s;
  if (experiment_id > 0) {
    const ExperimentCurve ec = experimentCurve(project, experiment_id, "accel_x_mps2", 360);
    rows.push_back({ec.scheme.toStdString(), "experiment " + std::to_string(experiment_id), ec.stats});
  }
  const std::size_t firstSim = rows.size();
  for (const Sim& s : sims) {
    std::vector<double> idealHere;
    if (ideal) idealHere = sim::sampleAtAngles(ideal->cycle.angle_deg, ideal->cycle.accel_mps2, s.cycle.angle_deg);
    rows.push_back({s.info.scheme_key.toStdString(), "simulation " + std::to_string(s.info.id),
                    signal::computeCurveStatistics(s.cycle.accel_mps2, ideal ? &idealHere : nullptr)});
  }
  std::vector<std::pair<std::size_t, std::size_t>> changes;
  for (std::size_t i = firstSim; i + 1 < rows.size(); ++i)
    if (rows[i].scheme != "0" && rows[i].scheme != rows[i + 1].scheme) changes.push_back({i, i + 1});
  return comparisonStatisticsDocument(rows, rows.empty() ? std::string() : signal::formatStatisticsTable(rows, changes));
}

std::vector<qint64> addDemoComparisons(Project& project, const std::vector<qint64>& experiment_ids,
                                       const std::vector<qint64>& simulation_ids) {
  std::vector<qint64> out;
  auto doneOfScheme = [&](const QString& key) -> qint64 {
    qint64 found = 0;
    for (qint64 id : simulation_ids) {
      const SimulationInfo s = loadSimulation(project, id);
      if (s.scheme_key == key && s.status == QLatin1String("done")) found = id;  // the newest
    }
    return found;
  };
  const qint64 reference = doneOfScheme(QStringLiteral("0"));
  for (qint64 e : experiment_ids) {
    const ExperimentInfo info = loadExperiment(project, e);
    const qint64 sim = doneOfScheme(info.scheme);
    if (sim == 0) continue;  // the scheme's run failed or was cancelled: no half comparison
    std::vector<qint64> sims;
    if (reference && reference != sim) sims.push_back(reference);
    sims.push_back(sim);
    out.push_back(addComparison(project, info.name, e, sims, comparisonStatisticsJson(project, e, sims)));
  }
  return out;
}

DemoProject createDemoProject(const QString& path, const DemoLog& log) {
  DemoProject d;
  d.study_id = createDefaultProject(path);
  auto project = Project::open(path);
  if (log) log(QStringLiteral("Simulating schemes 0-3, with a %1 h wear prediction for schemes 2 and 3").arg(kDefaultWearHours));
  d.simulation_ids = simulateDefaultRuns(*project, d.study_id);
  d.experiment_ids = addDemoExperiments(*project, d.study_id, log);
  d.comparison_ids = addDemoComparisons(*project, d.experiment_ids, d.simulation_ids);
  return d;
}

}  // namespace jw::db
