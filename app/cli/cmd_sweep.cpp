// jointwear-cli sweep SWEEP.json --project PROJECT.jwdb [--jobs N] [--mpi]:
// runs a design study (core/sweep) on a local thread pool or under MPI and
// stores every run in the project; running it again resumes.
// jointwear-cli sweep-table PROJECT.jwdb [--sweep ID] [--out FILE.csv]: lists
// the project's sweeps, or writes one sweep's results table as CSV.
#include <QFileInfo>

#include <fstream>
#include <iostream>

#include "cli_command.h"
#include "db/sweep_store.h"
#include "sweep_runner.h"

namespace jw::cli {
namespace {

int runSweep(const std::vector<std::string>& argv) {
  Args a(argv, {"project", "jobs", "csv", "heartbeat", "worker-timeout"}, {"mpi", "retry-failed", "quiet"});
  if (a.positional().size() != 1) throw UsageError("expected one SWEEP.json");
  sweeprun::SweepCommandOptions o;
  o.sweep_file = a.positional()[0];
  o.project = a.require("project");
  o.mpi = a.has("mpi");
  o.jobs = a.intValue("jobs", o.mpi ? 1 : 0);
  if (o.jobs < 0 || (!o.mpi && a.value("jobs") && o.jobs < 1))
    throw UsageError("--jobs must be at least 1 (under --mpi: 0 lets rank 0 only coordinate)");
  o.retry_failed = a.has("retry-failed");
  o.quiet = a.has("quiet");
  o.csv = a.value("csv").value_or("");
  o.heartbeat_s = a.doubleValue("heartbeat", 1.0);
  o.worker_timeout_s = a.doubleValue("worker-timeout", 30.0);
  if (!(o.heartbeat_s > 0) || !(o.worker_timeout_s > o.heartbeat_s))
    throw UsageError("--worker-timeout must be longer than --heartbeat (both in seconds)");
  return o.mpi ? sweeprun::runMpi(o) : sweeprun::runLocal(o);
}

int runTable(const std::vector<std::string>& argv) {
  Args a(argv, {"sweep", "out"}, {});
  if (a.positional().size() != 1) throw UsageError("expected one PROJECT.jwdb");
  const QString path = QString::fromStdString(a.positional()[0]);
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + a.positional()[0]);
  auto project = db::Project::open(path);
  const auto sweeps = db::listSweeps(*project);
  if (!a.value("sweep")) {
    if (sweeps.empty()) std::cout << "no sweeps in " << a.positional()[0] << "\n";
    for (const auto& s : sweeps)
      std::cout << s.id << "  " << s.name.toStdString() << "  (" << s.design.toStdString() << ", " << s.counts.total
                << " runs: " << s.counts.done << " done, " << s.counts.failed << " failed, " << s.counts.pending
                << " pending, " << s.counts.running << " running)\n";
    if (!a.value("out")) return 0;
    if (sweeps.empty()) throw std::runtime_error("the project has no sweep to export");
  }
  qint64 id = a.value("sweep") ? std::stoll(*a.value("sweep")) : sweeps.back().id;
  const std::string csv = db::loadSweepTable(*project, id).toCsv();
  if (const auto out = a.value("out")) {
    std::ofstream f(*out);
    f << csv;
    if (!f) throw std::runtime_error(*out + ": cannot write");
  } else {
    std::cout << csv;
  }
  return 0;
}

const CliRegistration reg({"sweep",
                           "sweep SWEEP.json --project PROJECT.jwdb [--jobs N] [--mpi] [--retry-failed] [--csv FILE.csv] "
                           "[--worker-timeout S] [--quiet]",
                           "Run a design study (full factorial or Latin hypercube) on all cores or under mpirun; store every run in "
                           "the project; run again to resume.",
                           runSweep});
const CliRegistration regTable({"sweep-table", "sweep-table PROJECT.jwdb [--sweep ID] [--out FILE.csv]",
                                "List the project's sweeps, or write a sweep's results table (one row per run) as CSV.",
                                runTable});

}  // namespace
}  // namespace jw::cli
