// jointwear-cli sweep SWEEP.json --project PROJECT.jwdb [--jobs N] [--mpi]:
// runs a design study (core/sweep) on a local thread pool or under MPI and
// stores every run in the project; running it again resumes.
// jointwear-cli sweep-table PROJECT.jwdb [--sweep ID] [--out FILE] [--json]: lists
// the project's sweeps, or writes one sweep's results table as CSV or JSON.
#include <QFileInfo>

#include <cmath>
#include <fstream>
#include <iostream>

#include "cli_command.h"
#include "db/sweep_store.h"
#include "sweep_runner.h"

#include <nlohmann/json.hpp>

namespace jw::cli {
namespace {

// A project that may be created: an existing one must be readable and writable, a new one's folder writable.
void checkProjectForWriting(const std::string& path) {
  if (QFileInfo::exists(QString::fromStdString(path))) checkInputFile(path, "project file");
  checkOutputFile(path);
}

int runSweep(const Args& a) {
  if (a.positional().size() != 1) throw UsageError("expected one SWEEP.json");
  sweeprun::SweepCommandOptions o;
  o.sweep_file = a.positional()[0];
  o.project = a.require("project");
  o.mpi = a.has("mpi");
  o.jobs = a.intValue("jobs", o.mpi ? 1 : 0, o.mpi ? 0 : 1, 4096);
  o.retry_failed = a.has("retry-failed");
  o.quiet = a.has("quiet");
  o.csv = a.value("csv").value_or("");
  o.heartbeat_s = a.positiveDouble("heartbeat", o.heartbeat_s);
  o.worker_timeout_s = a.positiveDouble("worker-timeout", o.worker_timeout_s);
  if (!(o.worker_timeout_s > o.heartbeat_s))
    throw UsageError("--worker-timeout must be longer than --heartbeat (both in seconds)");
#ifndef JW_HAVE_MPI
  if (o.mpi)
    throw std::runtime_error(
        "this jointwear-cli was built without MPI (configure with -DJW_WITH_MPI=ON and libopenmpi-dev installed)");
#endif
  checkInputFile(o.sweep_file, "sweep file");
  checkProjectForWriting(o.project);
  if (!o.csv.empty()) checkOutputFile(o.csv);
#ifdef JW_HAVE_MPI
  if (o.mpi) return sweeprun::runMpi(o);
#endif
  return sweeprun::runLocal(o);
}

nlohmann::json countsJson(const db::SweepCounts& c) {
  return {{"total", c.total}, {"done", c.done}, {"failed", c.failed}, {"pending", c.pending}, {"running", c.running}};
}

// The results table as JSON: the CSV's columns (units in the parameter and output names, as in the CSV).
nlohmann::json tableJson(const sweep::SweepTable& t) {
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t i = 0; i < t.parameter_names.size(); ++i)
    params.push_back({{"name", t.parameter_names[i]},
                      {"pointer", i < t.parameter_pointers.size() ? t.parameter_pointers[i] : std::string()}});
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : t.rows) {
    nlohmann::json p = nlohmann::json::object(), out = nlohmann::json::object();
    for (std::size_t i = 0; i < t.parameter_names.size() && i < r.parameters.size(); ++i) p[t.parameter_names[i]] = r.parameters[i];
    for (std::size_t i = 0; i < t.output_names.size() && i < r.outputs.size(); ++i)
      out[t.output_names[i]] = std::isfinite(r.outputs[i]) ? nlohmann::json(r.outputs[i]) : nlohmann::json(nullptr);
    nlohmann::json row{{"run_index", r.run_index}, {"simulation_id", r.simulation_id}, {"status", r.status},
                       {"parameters", p}, {"outputs", out}, {"attempts", r.attempts}};
    if (!r.error.empty()) row["error"] = r.error;
    rows.push_back(std::move(row));
  }
  return {{"sweep_id", t.sweep_id}, {"name", t.name}, {"parameters", params}, {"outputs", t.output_names}, {"rows", rows}};
}

int runTable(const Args& a) {
  if (a.positional().size() != 1) throw UsageError("expected one PROJECT.jwdb");
  const bool json = a.has("json");
  const qint64 wanted = a.idValue("sweep");
  const auto out = a.value("out");
  const QString path = QString::fromStdString(a.positional()[0]);
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + a.positional()[0]);
  checkInputFile(a.positional()[0], "project file");
  if (out) checkOutputFile(*out);
  auto project = db::Project::open(path);
  const auto sweeps = db::listSweeps(*project);
  if (!wanted) {
    if (json && !out) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& s : sweeps)
        list.push_back({{"id", s.id}, {"name", s.name.toStdString()}, {"design", s.design.toStdString()},
                        {"study_id", s.study_id}, {"created_at", s.created_at.toStdString()}, {"runs", countsJson(s.counts)}});
      std::cout << nlohmann::json{{"project", a.positional()[0]}, {"sweeps", list}}.dump(2) << "\n";
      return 0;
    }
    std::ostream& os = json ? std::cerr : std::cout;  // stdout stays one JSON document
    if (sweeps.empty()) os << "no sweeps in " << a.positional()[0] << "\n";
    for (const auto& s : sweeps)
      os << s.id << "  " << s.name.toStdString() << "  (" << s.design.toStdString() << ", " << s.counts.total
         << " runs: " << s.counts.done << " done, " << s.counts.failed << " failed, " << s.counts.pending
         << " pending, " << s.counts.running << " running)\n";
    if (!out) return 0;
    if (sweeps.empty()) throw std::runtime_error("the project has no sweep to export");
  }
  const qint64 id = wanted ? wanted : sweeps.back().id;
  const sweep::SweepTable table = db::loadSweepTable(*project, id);
  const std::string text = json ? tableJson(table).dump(2) + "\n" : table.toCsv();
  if (out) {
    std::ofstream f(*out);
    f << text;
    if (!f) throw std::runtime_error(*out + ": cannot write");
  } else {
    std::cout << text;
  }
  return 0;
}

const CliRegistration reg(
    {"sweep",
     "sweep SWEEP.json --project PROJECT.jwdb [--jobs N] [--mpi] [--retry-failed] [--csv FILE.csv] "
     "[--heartbeat S] [--worker-timeout S] [--quiet]",
     "Run a design study (full factorial or Latin hypercube) on all cores or under mpirun; store every run in "
     "the project; run again to resume.",
     {{"SWEEP.json", "The sweep file (resources/sweeps/)."}},
     {{"project", "PROJECT.jwdb", "Project the runs are stored in (created if missing; required)", ""},
      {"jobs", "N", "Local threads (under --mpi: rank 0's threads, 0 = it only coordinates)",
       "all cores; under --mpi 1"},
      {"mpi", "", "Run under mpirun: rank 0 coordinates and stores, the other ranks compute", ""},
      {"retry-failed", "", "Run the failed runs of an earlier session again", ""},
      {"csv", "FILE.csv", "Write the results table at the end", ""},
      {"heartbeat", "S", "Under --mpi: a worker's heartbeat period, s", defaultText(sweeprun::SweepCommandOptions{}.heartbeat_s)},
      {"worker-timeout", "S", "Under --mpi: a worker silent this long is presumed lost, its runs handed out again, s",
       defaultText(sweeprun::SweepCommandOptions{}.worker_timeout_s)},
      {"quiet", "", "No progress on stderr", ""}},
     runSweep});
const CliRegistration regTable(
    {"sweep-table", "sweep-table PROJECT.jwdb [--sweep ID] [--out FILE] [--json]",
     "List the project's sweeps, or write a sweep's results table (one row per run) as CSV or JSON.",
     {{"PROJECT.jwdb", "The project file."}},
     {{"sweep", "ID", "The sweep whose table is written", "the list of sweeps; with --out the last sweep"},
      {"out", "FILE", "Write the table to FILE instead of stdout", ""},
      {"json", "", "JSON instead of text / CSV: the list of sweeps, or the table (one document on stdout)", ""}},
     runTable});

}  // namespace
}  // namespace jw::cli
