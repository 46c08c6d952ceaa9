#pragma once
// The sweep command's machinery: a local thread pool that executes runs, and
// the coordinator (main thread / MPI rank 0) that hands runs out, is the only
// writer of the project database, prints the progress line and stops cleanly.
#include <QString>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_run.h"
#include "db/project.h"

namespace jw::cli::sweeprun {

// Set by SIGINT/SIGTERM (a second Ctrl-C kills at once); polled by every run.
std::atomic<bool>& stopRequested();
void installStopHandlers();

// N threads, each executing one task at a time.
class LocalPool {
 public:
  explicit LocalPool(int threads);
  ~LocalPool();
  int threads() const { return static_cast<int>(workers_.size()); }
  int busy() const;  // tasks submitted and not yet taken back
  bool hasFreeSlot() const { return busy() < threads(); }
  void submit(sweep::SweepTask task);
  // Finished outcomes (waits up to `wait` for the first one).
  std::vector<sweep::SweepOutcome> take(std::chrono::milliseconds wait);

 private:
  void loop(int id);
  mutable std::mutex m_;
  std::condition_variable cv_task_, cv_done_;
  std::deque<sweep::SweepTask> tasks_;
  std::vector<sweep::SweepOutcome> done_;
  int outstanding_ = 0;
  bool quit_ = false;
  std::vector<std::thread> workers_;
};

// Rank 0 / the main thread: which runs are left, who has which, what is stored.
class Coordinator {
 public:
  Coordinator(db::Project& project, const sweep::SweepDefinition& def, std::vector<sweep::SweepRunSpec> runs,
              qint64 sweep_id, bool retry_failed);
  bool hasWork() const { return !todo_.empty(); }
  bool allFinished() const { return todo_.empty() && inflight_.empty(); }
  int inflight() const { return static_cast<int>(inflight_.size()); }
  // Takes the next run and records it as handed to `worker`.
  sweep::SweepTask issue(const std::string& worker);
  // Stores an outcome (or hands a cancelled run back). Returns false for an outcome of a run
  // that is not in flight with that worker any more and was already stored (dropped).
  bool complete(const sweep::SweepOutcome& outcome, const std::string& worker);
  // The worker is gone: its runs go back to the front of the queue. Returns them.
  std::vector<int> lose(const std::string& worker);
  std::vector<int> runsOf(const std::string& worker) const;
  void progress(bool force = false);
  void finish();  // the last progress line and the summary
  int storedThisSession() const { return stored_; }
  double elapsedSeconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  int doneTotal() const { return done_; }
  int failedTotal() const { return failed_; }
  int total() const { return static_cast<int>(runs_.size()); }
  int left() const { return total() - done_ - failed_; }

 private:
  db::Project& project_;
  const sweep::SweepDefinition& def_;
  std::vector<sweep::SweepRunSpec> runs_;
  qint64 sweep_id_;
  std::deque<int> todo_;
  std::map<int, std::string> inflight_;  // run -> worker
  std::map<int, int> attempt_;
  std::map<int, sweep::SweepTask> tasks_;
  int done_ = 0, failed_ = 0, stored_ = 0, stop_after_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_print_{};
  bool tty_ = false;
  std::size_t last_len_ = 0;
  int last_state_ = -1;
};

struct SweepCommandOptions {
  std::string sweep_file, project;
  int jobs = 0;  // 0: all cores (local); under MPI: rank 0's local threads (default 1)
  bool mpi = false, retry_failed = false, quiet = false;
  std::string csv;  // write the results table here at the end
  double heartbeat_s = 1.0, worker_timeout_s = 30.0;
};

// Opens the project and the sweep, prints what is already done; returns the coordinator's inputs.
struct PreparedSweep {
  std::unique_ptr<db::Project> project;
  sweep::SweepDefinition def;
  std::vector<sweep::SweepRunSpec> runs;
  qint64 sweep_id = 0;
};
PreparedSweep prepareSweep(const SweepCommandOptions& o);
int finishSweep(PreparedSweep& ps, Coordinator& c, const SweepCommandOptions& o);  // CSV, exit code

int runLocal(const SweepCommandOptions& o);
int runMpi(const SweepCommandOptions& o);  // sweep_mpi.cpp, built only with JW_HAVE_MPI

}  // namespace jw::cli::sweeprun
