#pragma once
// Runs sweeps from the workbench: Simulation > New Sweep… and the tree's
// "New sweep…" (study) / "Resume sweep" (sweep) entries. A sweep is stored as
// the CLI stores it (db::openSweep: the sweep and its runs "pending"); each run
// is a sweep::SweepTask executed on a worker thread with its own project
// connection by sweep::executeSweepTask and stored by db::saveSweepOutcome, so
// its outputs are exactly the CLI's. Not on ui::RunQueue: the queue runs stored
// simulations only (db::executeSimulation), which computes no sweep outputs and
// cannot link the run to its sweep_runs row (see the report of issue 18.6).
#include <QObject>
#include <QThreadPool>

#include <atomic>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

class QMenu;
class QModelIndex;

namespace jw::ui {

class MainWindow;

class SweepLauncher : public QObject {
  Q_OBJECT
 public:
  explicit SweepLauncher(MainWindow* window);
  ~SweepLauncher() override;  // cancels the runs and waits for the workers

  // "New S&weep…" on the Simulation menu.
  void addMenuEntries(QMenu* simulationMenu);
  // "New sweep…" on a study, "Resume sweep" on a sweep with runs not done.
  void addContextEntries(QMenu& menu, const QModelIndex& index);

  void newSweepDialog(qint64 studyId = 0);  // 0: the study selected in the tree, else the first
  // Stores the sweep document (the CLI's format) and queues its runs not done. Returns the
  // sweep id, 0 and a log line if the document is refused.
  qint64 start(const nlohmann::json& sweepDocument);
  // Queues the runs of stored sweep `sweepId` that are not done (none twice). Returns how many.
  int resume(qint64 sweepId);
  void cancel(qint64 sweepId);
  int runsInFlight() const { return static_cast<int>(inflight_.size()); }

 signals:
  void runStored(qint64 sweepId, int runIndex, bool ok);
  void sweepFinished(qint64 sweepId);  // no run of it left in flight

 private:
  int queueRuns(qint64 sweepId, const nlohmann::json& definitionDoc);

  MainWindow* w_;
  QThreadPool pool_;
  std::set<std::pair<qint64, int>> inflight_;                   // (sweep, run) on a worker
  std::map<qint64, std::shared_ptr<std::atomic<bool>>> cancel_;  // per sweep
};

}  // namespace jw::ui
