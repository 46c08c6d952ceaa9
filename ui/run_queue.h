#pragma once
// The run queue: simulations run on worker threads (QtConcurrent::run with a QPromise
// on a QThreadPool of idealThreadCount threads). Each worker opens its own
// jw::db::Project on the project file and runs db::executeSimulation, which gives the
// engine a progress/cancel callback (the engine never sees Qt) and stores a finished
// run in one transaction, or marks it cancelled / failed with nothing else stored.
//
// The GUI thread never waits on a worker: it polls each job's shared state (fraction,
// state, new samples) from a timer, and learns of the end through QFutureWatcher.
//
// A task job (enqueueTask) runs a callable instead of a stored simulation, on the same
// pool with the same cancel and progress (a sweep run, ui/sweep_launcher).
#include <QElapsedTimer>
#include <QFuture>
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QThreadPool>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace jw::ui {

enum class RunState { Queued, Running, Done, Failed, Cancelled };
QString toString(RunState s);

// Samples a running job has produced so far, handed from the worker to the GUI.
struct LiveSamples {
  std::mutex mutex;
  std::vector<double> angle_deg, accel_mps2, disp_m, vel_mps;  // guarded by mutex
};

// What a worker and the GUI share about one job.
struct JobShared {
  std::atomic<bool> started{false};   // the worker has begun (set before anything else)
  std::atomic<bool> cancel{false};    // asked to stop
  std::atomic<int> permille{0};       // progress 0..1000
  std::atomic<int> finalState{-1};    // RunState as int once the worker is done
  std::atomic<qint64> simulationId{0};
  std::mutex mutex;
  QString message;                    // guarded by mutex
  LiveSamples live;
};

// How a task job ended: Done or Failed with what it stored, Cancelled with nothing stored.
struct TaskEnd {
  RunState state = RunState::Failed;
  QString message;
};
// Runs on a worker with the project file's path; polls shared.cancel, sets shared.permille
// (and shared.simulationId once it stored one). May throw: the job fails.
using JobTask = std::function<TaskEnd(const QString& projectPath, JobShared& shared)>;
// Told on the GUI thread how a task job ended (Cancelled too when it never ran).
using JobEnded = std::function<void(RunState state, const QString& message)>;

struct RunJob {
  int handle = 0;  // unique in the queue; rows move when finished jobs are cleared
  qint64 simulationId = 0;
  QString name;
  QString schemeKey;
  RunState state = RunState::Queued;
  double fraction = 0.0;
  double remaining_s = -1.0;  // estimated time left, -1 unknown
  double elapsed_s = 0.0;
  QString message;
  std::shared_ptr<JobShared> shared;
  QElapsedTimer clock;  // from the first progress report
  QFutureWatcher<void>* watcher = nullptr;
  size_t samplesTaken = 0;  // live samples the GUI has already taken
  JobTask task;    // set: a task job, not a stored simulation
  JobEnded ended;  // a task job's end, on the GUI thread
};

class RunQueue : public QObject {
  Q_OBJECT
 public:
  explicit RunQueue(QObject* parent = nullptr);
  ~RunQueue() override;  // cancels every job and waits for the workers

  void setProjectPath(const QString& path);  // cancels what runs for another project
  // Starts (or queues, when every thread is busy) stored simulation `simulationId`.
  int enqueue(qint64 simulationId, const QString& name, const QString& schemeKey);
  // Stores a "queued" simulation of a scheme off the GUI thread (db::queueScheme on a
  // one-thread store pool with its own connection), then runs it. Returns the row; the
  // job's simulationId is 0 until the row is stored.
  // wearHours > 0: the run also predicts the shell's wear over that many hours and stores its wear map.
  int enqueueScheme(qint64 studyId, const QString& schemeKey, const QString& name, int cycles = 0, double wearHours = 0.0);
  // Runs `task` as a job named `name` (queued when every thread is busy). Its end goes to
  // `ended`, not to jobFinished (no stored simulation of the queue's own to show).
  int enqueueTask(const QString& name, JobTask task, JobEnded ended = {});
  void cancel(int row);
  void cancelAll();
  // Drops finished jobs from the list.
  void clearFinished();

  int count() const { return static_cast<int>(jobs_.size()); }
  const RunJob& job(int row) const { return jobs_.at(static_cast<size_t>(row)); }
  int rowOf(qint64 simulationId) const;
  int rowOfHandle(int handle) const;  // -1 once cleared
  bool busy() const;
  int maxThreads() const { return pool_.maxThreadCount(); }

  // New samples of a job since the last call (GUI thread).
  struct NewSamples {
    std::vector<double> angle_deg, accel_mps2, disp_m, vel_mps;
  };
  NewSamples takeNewSamples(int row);

  // Refreshes states and progress from the workers; the timer calls it every 250 ms.
  void poll();

 signals:
  void jobAdded(int row);
  void jobChanged(int row);
  void jobFinished(int row, qint64 simulationId, jw::ui::RunState state);

 private:
  void onWatcherFinished(int handle);
  void startRun(int row);
  int addJob(RunJob j);  // gives it a handle; returns its row
  QThreadPool storePool_;

  QString path_;
  QThreadPool pool_;
  std::vector<RunJob> jobs_;
  int nextHandle_ = 0;
};

}  // namespace jw::ui
