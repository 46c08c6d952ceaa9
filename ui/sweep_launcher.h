#pragma once
// Runs sweeps from the workbench: Simulation > New Sweep… and the tree's
// "New sweep…" (study) / "Resume sweep" (sweep) entries. A sweep is stored as
// the CLI stores it (db::openSweep: the sweep and its runs "pending"); each run
// is a sweep::SweepTask, a task job of the window's ui::RunQueue ("sweep <name>
// run k/N", with the queue's progress, Cancel and Cancel All), executed on a
// queue worker with its own project connection by sweep::executeSweepTask and
// stored by db::saveSweepOutcome, so its outputs are exactly the CLI's. A run
// cancelled before it is stored goes back to pending, so Resume does it again.
#include <QObject>
#include <QString>

#include <map>
#include <utility>

#include <nlohmann/json.hpp>

class QMenu;
class QModelIndex;

namespace jw::ui {

class MainWindow;
enum class RunState;  // ui/run_queue.h

class SweepLauncher : public QObject {
  Q_OBJECT
 public:
  explicit SweepLauncher(MainWindow* window);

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
  void cancel(qint64 sweepId);  // its runs on the run queue
  int runsInFlight() const { return static_cast<int>(inflight_.size()); }

 signals:
  void runStored(qint64 sweepId, int runIndex, bool ok);
  void sweepFinished(qint64 sweepId);  // no run of it left in flight

 private:
  int queueRuns(qint64 sweepId, const nlohmann::json& definitionDoc);
  // A run's job ended (GUI thread); path: the project it ran for.
  void runEnded(qint64 sweepId, int runIndex, const QString& path, const QString& jobName, RunState state, const QString& message);
  bool inFlight(qint64 sweepId) const;

  MainWindow* w_;
  std::map<std::pair<qint64, int>, int> inflight_;  // (sweep, run) -> its run queue job's handle
};

}  // namespace jw::ui
