#include "ui/run_queue.h"

#include <sys/resource.h>
#include <unistd.h>

#include <QPromise>

#include <cmath>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include "db/default_project.h"
#include "db/project.h"
#include "db/simulation_store.h"

namespace jw::ui {

QString toString(RunState s) {
  switch (s) {
    case RunState::Queued: return QObject::tr("queued");
    case RunState::Running: return QObject::tr("running");
    case RunState::Done: return QObject::tr("done");
    case RunState::Failed: return QObject::tr("failed");
    case RunState::Cancelled: return QObject::tr("cancelled");
  }
  return {};
}

namespace {

RunState fromDb(db::SimulationStatus s) {
  switch (s) {
    case db::SimulationStatus::Done: return RunState::Done;
    case db::SimulationStatus::Cancelled: return RunState::Cancelled;
    case db::SimulationStatus::Queued: return RunState::Queued;
    case db::SimulationStatus::Running: return RunState::Running;
    case db::SimulationStatus::Failed: break;
  }
  return RunState::Failed;
}

// Workers yield to the GUI thread: a nicer thread (Linux nice applies per thread).
void niceThisThread() {
  static thread_local bool niced = false;
  if (!niced) {
    setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
    niced = true;
  }
}

void finishJob(JobShared& shared, RunState st, const QString& msg) {
  {
    std::lock_guard lock(shared.mutex);
    shared.message = msg;
  }
  shared.finalState = static_cast<int>(st);
}

// The worker: its own Project connection, the engine with a progress/cancel callback.
void runWorker(QPromise<void>& promise, QString path, qint64 simulationId, std::shared_ptr<JobShared> shared) {
  shared->started = true;
  niceThisThread();
  auto finish = [&](RunState st, const QString& msg) { finishJob(*shared, st, msg); };
  try {
    auto project = db::Project::open(path);
    if (shared->cancel || promise.isCanceled()) {
      db::setSimulationStatus(*project, simulationId, db::SimulationStatus::Cancelled,
                              QStringLiteral("cancelled before it started"));
      finish(RunState::Cancelled, QObject::tr("cancelled before it started"));
      return;
    }
    db::ExecuteCallbacks cb;
    cb.progress = [&](double f) {
      shared->permille = static_cast<int>(std::clamp(f, 0.0, 1.0) * 1000.0);
      return !shared->cancel.load(std::memory_order_relaxed) && !promise.isCanceled();
    };
    cb.sample = [&](const sim::RunResult& r) {
      if (r.crank_angle_deg.empty()) return;
      std::lock_guard lock(shared->live.mutex);
      auto& L = shared->live;
      L.angle_deg.push_back(r.crank_angle_deg.back());
      L.accel_mps2.push_back(r.slider_a_mps2.empty() ? 0.0 : r.slider_a_mps2.back());
      L.disp_m.push_back(r.slider_x_m.empty() ? 0.0 : r.slider_x_m.back());
      L.vel_mps.push_back(r.slider_v_mps.empty() ? 0.0 : r.slider_v_mps.back());
    };
    const db::ExecuteOutcome out = db::executeSimulation(*project, simulationId, cb);
    finish(fromDb(out.status), out.message);
  } catch (const std::exception& e) {
    finish(RunState::Failed, QString::fromStdString(e.what()));
  }
}

// A task job's worker: what the task returns is the job's end.
void runTaskWorker(QPromise<void>& promise, QString path, JobTask task, std::shared_ptr<JobShared> shared) {
  shared->started = true;
  niceThisThread();
  if (shared->cancel || promise.isCanceled()) {
    finishJob(*shared, RunState::Cancelled, QObject::tr("cancelled before it started"));
    return;
  }
  try {
    const TaskEnd end = task(path, *shared);
    finishJob(*shared, end.state, end.message);
  } catch (const std::exception& e) {
    finishJob(*shared, RunState::Failed, QString::fromStdString(e.what()));
  }
}

}  // namespace

RunQueue::RunQueue(QObject* parent) : QObject(parent) {
  pool_.setMaxThreadCount(std::max(1, QThread::idealThreadCount()));
  storePool_.setMaxThreadCount(1);  // inserts one after the other, never on the GUI thread
  auto* timer = new QTimer(this);
  timer->setInterval(250);  // 4 progress updates a second: each repaint costs GUI time
  connect(timer, &QTimer::timeout, this, &RunQueue::poll);
  timer->start();
}

RunQueue::~RunQueue() {
  cancelAll();
  storePool_.waitForDone();
  pool_.waitForDone();
}

void RunQueue::setProjectPath(const QString& path) {
  if (path == path_) return;
  cancelAll();
  storePool_.waitForDone();
  pool_.waitForDone();  // workers hold the old project's connections; they stop within a step
  poll();
  path_ = path;
  clearFinished();
}

int RunQueue::addJob(RunJob j) {
  j.handle = nextHandle_++;
  if (!j.shared) j.shared = std::make_shared<JobShared>();
  jobs_.push_back(std::move(j));
  return static_cast<int>(jobs_.size()) - 1;
}

int RunQueue::enqueue(qint64 simulationId, const QString& name, const QString& schemeKey) {
  RunJob j;
  j.simulationId = simulationId;
  j.name = name;
  j.schemeKey = schemeKey;
  j.shared = std::make_shared<JobShared>();
  j.shared->simulationId = simulationId;
  const int row = addJob(std::move(j));
  emit jobAdded(row);
  startRun(row);
  return row;
}

int RunQueue::enqueueTask(const QString& name, JobTask task, JobEnded ended) {
  RunJob j;
  j.name = name;
  j.task = std::move(task);
  j.ended = std::move(ended);
  const int row = addJob(std::move(j));
  emit jobAdded(row);
  startRun(row);
  return row;
}

int RunQueue::enqueueScheme(qint64 studyId, const QString& schemeKey, const QString& name, int cycles, double wearHours) {
  RunJob j;
  j.name = name;
  j.schemeKey = schemeKey;
  const int row = addJob(std::move(j));
  const int handle = jobs_.back().handle;
  auto* storeWatcher = new QFutureWatcher<QString>(this);
  connect(storeWatcher, &QFutureWatcherBase::finished, this, [this, storeWatcher, handle] {
    storeWatcher->deleteLater();
    const QString error = storeWatcher->result();
    const int row = rowOfHandle(handle);
    if (row < 0) return;
    RunJob& job = jobs_[static_cast<size_t>(row)];
    job.simulationId = job.shared->simulationId.load();
    if (!error.isEmpty() || job.simulationId == 0) {
      job.state = RunState::Failed;
      job.message = error;
      emit jobChanged(row);
      emit jobFinished(row, 0, job.state);
      return;
    }
    emit jobChanged(row);
    startRun(row);
  });
  auto shared = jobs_.back().shared;
  const QString path = path_;
  storeWatcher->setFuture(QtConcurrent::run(&storePool_, [path, studyId, schemeKey, cycles, wearHours, shared]() -> QString {
    try {
      auto project = db::Project::open(path);
      db::RunOverrides o;
      o.cycles = cycles;
      o.wear_hours = wearHours;
      shared->simulationId = db::queueScheme(*project, studyId, schemeKey, o);
      return {};
    } catch (const std::exception& e) {
      return QString::fromStdString(e.what());
    }
  }));
  emit jobAdded(row);
  return row;
}

void RunQueue::startRun(int row) {
  RunJob& job = jobs_[static_cast<size_t>(row)];
  job.watcher = new QFutureWatcher<void>(this);
  const int handle = job.handle;
  connect(job.watcher, &QFutureWatcherBase::finished, this, [this, handle] { onWatcherFinished(handle); });
  if (job.task)
    job.watcher->setFuture(QtConcurrent::run(&pool_, runTaskWorker, path_, job.task, job.shared));
  else
    job.watcher->setFuture(QtConcurrent::run(&pool_, runWorker, path_, job.simulationId, job.shared));
}

int RunQueue::rowOfHandle(int handle) const {
  for (size_t i = 0; i < jobs_.size(); ++i)
    if (jobs_[i].handle == handle) return static_cast<int>(i);
  return -1;
}

int RunQueue::rowOf(qint64 simulationId) const {
  for (size_t i = 0; i < jobs_.size(); ++i)
    if (jobs_[i].simulationId == simulationId) return static_cast<int>(i);
  return -1;
}

bool RunQueue::busy() const {
  for (const RunJob& j : jobs_)
    if (j.state == RunState::Queued || j.state == RunState::Running) return true;
  return false;
}

void RunQueue::cancel(int row) {
  if (row < 0 || row >= count()) return;
  RunJob& j = jobs_[static_cast<size_t>(row)];
  if (j.state != RunState::Queued && j.state != RunState::Running) return;
  j.shared->cancel = true;  // the engine sees it at its next step; a queued worker at its start
  j.message = tr("cancelling…");
  emit jobChanged(row);
}

void RunQueue::cancelAll() {
  for (int r = 0; r < count(); ++r) cancel(r);
}

void RunQueue::clearFinished() {
  std::vector<RunJob> keep;
  for (RunJob& j : jobs_) {
    if (j.state == RunState::Queued || j.state == RunState::Running) keep.push_back(std::move(j));
    else if (j.watcher) j.watcher->deleteLater();
  }
  jobs_ = std::move(keep);
}

RunQueue::NewSamples RunQueue::takeNewSamples(int row) {
  NewSamples out;
  if (row < 0 || row >= count()) return out;
  RunJob& j = jobs_[static_cast<size_t>(row)];
  LiveSamples& L = j.shared->live;
  // Never wait for the worker: it runs niced, and if it is preempted while it
  // holds the lock the GUI thread would wait for it to get a core again
  // (priority inversion). A busy lock means the samples come with the next poll.
  std::unique_lock lock(L.mutex, std::try_to_lock);
  if (!lock.owns_lock()) return out;
  const size_t n = L.angle_deg.size();
  if (n <= j.samplesTaken) return out;
  const auto b = static_cast<long>(j.samplesTaken);
  out.angle_deg.assign(L.angle_deg.begin() + b, L.angle_deg.end());
  out.accel_mps2.assign(L.accel_mps2.begin() + b, L.accel_mps2.end());
  out.disp_m.assign(L.disp_m.begin() + b, L.disp_m.end());
  out.vel_mps.assign(L.vel_mps.begin() + b, L.vel_mps.end());
  j.samplesTaken = n;
  return out;
}

void RunQueue::poll() {
  for (int r = 0; r < count(); ++r) {
    RunJob& j = jobs_[static_cast<size_t>(r)];
    if (j.state != RunState::Queued && j.state != RunState::Running) continue;
    bool changed = false;
    if (j.state == RunState::Queued && j.shared->started) {
      j.state = RunState::Running;
      j.clock.start();
      changed = true;
    }
    if (j.state == RunState::Running) {
      const double f = j.shared->permille.load() / 1000.0;
      const double shownLeft = j.remaining_s;
      j.elapsed_s = j.clock.elapsed() / 1000.0;
      // Repaint only for a visible change: 0.5 % of progress or a tenth of a second left.
      if (std::abs(f - j.fraction) >= 0.005) changed = true;
      j.fraction = f;
      j.remaining_s = f > 0.02 ? j.elapsed_s * (1.0 - f) / f : -1.0;
      if (std::abs(j.remaining_s - shownLeft) >= 0.1) changed = true;
    }
    if (changed) emit jobChanged(r);
  }
}

void RunQueue::onWatcherFinished(int handle) {
  const int row = rowOfHandle(handle);
  if (row < 0) return;
  RunJob& j = jobs_[static_cast<size_t>(row)];
  const int fs = j.shared->finalState.load();
  if (fs < 0 && j.task) {
    j.state = RunState::Cancelled;  // never ran: a task stores nothing before it starts
  } else if (fs < 0) {
    // The worker never ran (the pool dropped it): nothing was stored but "queued".
    try {
      auto project = db::Project::open(path_);
      db::setSimulationStatus(*project, j.simulationId, db::SimulationStatus::Cancelled,
                              QStringLiteral("cancelled before it started"));
    } catch (const std::exception&) {
    }
    j.state = RunState::Cancelled;
  } else {
    j.state = static_cast<RunState>(fs);
    std::lock_guard lock(j.shared->mutex);
    j.message = j.shared->message;
  }
  if (j.state == RunState::Done) {
    j.fraction = 1.0;
    j.remaining_s = 0.0;
  }
  if (j.clock.isValid()) j.elapsed_s = j.clock.elapsed() / 1000.0;
  if (j.task) {
    j.simulationId = j.shared->simulationId.load();
    // Copied first: `ended` may queue more jobs, which moves jobs_.
    const JobEnded ended = j.ended;
    const RunState state = j.state;
    const QString message = j.message;
    emit jobChanged(row);
    if (ended) ended(state, message);
    return;
  }
  emit jobChanged(row);
  emit jobFinished(row, j.simulationId, j.state);
}

}  // namespace jw::ui
