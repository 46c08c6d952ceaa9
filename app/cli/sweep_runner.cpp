// The sweep command's local thread pool and coordinator (see sweep_runner.h).
#include "sweep_runner.h"

#include <QFileInfo>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "db/sweep_store.h"

namespace jw::cli::sweeprun {

std::atomic<bool>& stopRequested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void onStopSignal(int sig) {
  stopRequested().store(true);
  std::signal(sig, SIG_DFL);  // a second Ctrl-C ends the program at once
}
}  // namespace

void installStopHandlers() {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

// --- LocalPool ---------------------------------------------------------------

LocalPool::LocalPool(int threads) {
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this, i] { loop(i); });
}

LocalPool::~LocalPool() {
  {
    std::lock_guard<std::mutex> l(m_);
    quit_ = true;
  }
  cv_task_.notify_all();
  for (auto& t : workers_) t.join();
}

int LocalPool::busy() const {
  std::lock_guard<std::mutex> l(m_);
  return outstanding_;
}

void LocalPool::submit(sweep::SweepTask task) {
  {
    std::lock_guard<std::mutex> l(m_);
    tasks_.push_back(std::move(task));
    ++outstanding_;
  }
  cv_task_.notify_one();
}

std::vector<sweep::SweepOutcome> LocalPool::take(std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> l(m_);
  cv_done_.wait_for(l, wait, [&] { return !done_.empty(); });
  std::vector<sweep::SweepOutcome> out;
  out.swap(done_);
  outstanding_ -= static_cast<int>(out.size());
  return out;
}

void LocalPool::loop(int id) {
  for (;;) {
    sweep::SweepTask t;
    {
      std::unique_lock<std::mutex> l(m_);
      cv_task_.wait(l, [&] { return quit_ || !tasks_.empty(); });
      if (quit_) return;
      t = std::move(tasks_.front());
      tasks_.pop_front();
    }
    sweep::SweepOutcome o = sweep::executeSweepTask(t, [] { return !stopRequested().load(); });
    o.worker = "thread " + std::to_string(id);
    {
      std::lock_guard<std::mutex> l(m_);
      done_.push_back(std::move(o));
    }
    cv_done_.notify_all();
  }
}

// --- Coordinator -------------------------------------------------------------

Coordinator::Coordinator(db::Project& project, const sweep::SweepDefinition& def, std::vector<sweep::SweepRunSpec> runs,
                         qint64 sweep_id, bool retry_failed)
    : project_(project), def_(def), runs_(std::move(runs)), sweep_id_(sweep_id) {
  for (int i : db::runsToDo(project_, sweep_id_, retry_failed)) todo_.push_back(i);
  const auto c = db::sweepCounts(project_, sweep_id_);
  done_ = c.done;
  failed_ = retry_failed ? 0 : c.failed;
  tty_ = isatty(STDERR_FILENO) != 0;
  if (const char* s = std::getenv("JW_SWEEP_TEST_STOP_AFTER")) stop_after_ = std::atoi(s);  // tests: a Ctrl-C after K stored runs
}

sweep::SweepTask Coordinator::issue(const std::string& worker) {
  const int idx = todo_.front();
  todo_.pop_front();
  sweep::SweepTask t;
  t.run_index = idx;
  t.attempt = ++attempt_[idx];
  t.study = sweep::runStudyJson(def_, runs_.at(static_cast<std::size_t>(idx)));
  t.outputs = def_.outputs;
  t.run = def_.run;
  db::markRunIssued(project_, sweep_id_, idx, QString::fromStdString(worker));
  inflight_[idx] = worker;
  tasks_[idx] = t;
  return t;
}

bool Coordinator::complete(const sweep::SweepOutcome& o, const std::string& worker) {
  const auto it = inflight_.find(o.run_index);
  const bool mine = it != inflight_.end() && it->second == worker;
  if (o.cancelled) {
    if (mine) {
      db::markRunPending(project_, sweep_id_, o.run_index, true);
      inflight_.erase(it);
      --attempt_[o.run_index];
      todo_.push_front(o.run_index);
    }
    return false;
  }
  auto t = tasks_.find(o.run_index);
  if (t == tasks_.end()) return false;
  sweep::SweepOutcome stored = o;
  if (stored.worker.empty()) stored.worker = worker;
  const QString name = QStringLiteral("%1 #%2").arg(QString::fromStdString(def_.name)).arg(o.run_index);
  const qint64 sim = db::saveSweepOutcome(project_, sweep_id_, t->second, stored, name);
  if (sim == 0) return false;  // already stored: a late duplicate
  if (it != inflight_.end()) inflight_.erase(it);
  // A run handed out again after its worker was presumed lost, and now finished by the first one:
  // the second copy's result will be dropped as a duplicate.
  for (auto q = todo_.begin(); q != todo_.end(); ++q)
    if (*q == o.run_index) {
      todo_.erase(q);
      break;
    }
  ++stored_;
  if (o.ok) {
    ++done_;
  } else {
    ++failed_;
    std::cerr << (tty_ ? "\r" : "") << "run " << o.run_index << " failed (" << worker << "): " << o.error << "\n";
  }
  if (stop_after_ >= 0 && stored_ >= stop_after_) stopRequested().store(true);
  progress();
  return true;
}

std::vector<int> Coordinator::runsOf(const std::string& worker) const {
  std::vector<int> out;
  for (const auto& [idx, w] : inflight_)
    if (w == worker) out.push_back(idx);
  return out;
}

std::vector<int> Coordinator::lose(const std::string& worker) {
  std::vector<int> lost = runsOf(worker);
  for (int idx : lost) {
    inflight_.erase(idx);
    db::markRunPending(project_, sweep_id_, idx);
    todo_.push_front(idx);
  }
  return lost;
}

void Coordinator::progress(bool force) {
  const auto now = std::chrono::steady_clock::now();
  // A terminal gets a live line (at most 5 per second); a log a line per change of the counts (or every 10 s).
  const int state = done_ * 100003 + failed_;
  if (!force && tty_ && now - last_print_ < std::chrono::milliseconds(200)) return;
  if (!force && !tty_ && state == last_state_ && now - last_print_ < std::chrono::seconds(10)) return;
  last_print_ = now;
  last_state_ = state;
  const double el = std::chrono::duration<double>(now - start_).count();
  std::ostringstream s;
  s << "sweep " << def_.name << ": " << done_ << "/" << total() << " done, " << failed_ << " failed, " << inflight_.size()
    << " running, " << std::fixed << std::setprecision(1) << el << " s";
  if (stored_ > 0 && left() > 0) s << ", ~" << std::setprecision(0) << el / stored_ * left() << " s left";
  std::string line = s.str();
  if (tty_) {
    const std::size_t len = line.size();
    if (len < last_len_) line += std::string(last_len_ - len, ' ');
    last_len_ = len;
    std::cerr << "\r" << line << std::flush;
  } else {
    std::cerr << line << "\n";
  }
}

void Coordinator::finish() {
  progress(true);
  if (tty_) std::cerr << "\n";
}

// --- the command -------------------------------------------------------------

PreparedSweep prepareSweep(const SweepCommandOptions& o) {
  PreparedSweep ps;
  ps.def = sweep::loadSweepFile(o.sweep_file);
  ps.runs = sweep::expandDesign(ps.def);
  ps.project = db::Project::open(QString::fromStdString(o.project));
  const auto opened = db::openSweep(*ps.project, ps.def, ps.runs);
  ps.sweep_id = opened.sweep_id;
  const int handedBack = db::recoverInterruptedRuns(*ps.project, ps.sweep_id);
  const auto c = db::sweepCounts(*ps.project, ps.sweep_id);
  if (!o.quiet) {
    std::cerr << "sweep " << ps.def.name << " (id " << ps.sweep_id << ", " << ps.runs.size() << " runs, "
              << (ps.def.design.type == sweep::SweepDesign::Type::FullFactorial ? "full factorial" : "Latin hypercube") << ")";
    if (!opened.created)
      std::cerr << ": resuming, " << c.done << " done, " << c.failed << " failed" << (o.retry_failed ? " (retried)" : "")
                << ", " << handedBack << " interrupted run(s) handed back";
    std::cerr << "\n";
  }
  return ps;
}

int finishSweep(PreparedSweep& ps, Coordinator& c, const SweepCommandOptions& o) {
  c.finish();
  if (!o.csv.empty()) {
    const std::string csv = db::loadSweepTable(*ps.project, ps.sweep_id).toCsv();
    std::ofstream out(o.csv);
    out << csv;
    if (!out) throw std::runtime_error(o.csv + ": cannot write the results table");
  }
  const bool stopped = stopRequested().load() && c.left() > 0;
  std::cout << "sweep " << ps.def.name << " (id " << ps.sweep_id << "): " << c.doneTotal() << "/" << c.total() << " done, "
            << c.failedTotal() << " failed, " << c.storedThisSession() << " stored by this run, " << std::fixed
            << std::setprecision(2) << c.elapsedSeconds() << " s" << (stopped ? "; stopped: run the same command again to resume" : "") << "\n";
  if (stopped) return 130;
  return c.failedTotal() > 0 ? 3 : 0;
}

int runLocal(const SweepCommandOptions& o) {
  installStopHandlers();
  PreparedSweep ps = prepareSweep(o);
  Coordinator c(*ps.project, ps.def, ps.runs, ps.sweep_id, o.retry_failed);
  int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  LocalPool pool(jobs);
  c.progress(true);
  while (!c.allFinished()) {
    // One run per thread queued beyond the running ones: a thread starts its next run while the main thread stores the last.
    while (!stopRequested().load() && c.hasWork() && pool.busy() < 2 * pool.threads()) pool.submit(c.issue("local"));
    if (c.inflight() == 0) break;  // stopped with nothing running
    for (const auto& out : pool.take(std::chrono::milliseconds(200))) c.complete(out, "local");
    c.progress();
  }
  return finishSweep(ps, c, o);
}

}  // namespace jw::cli::sweeprun
