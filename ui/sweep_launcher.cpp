#include "ui/sweep_launcher.h"

#include <QMenu>
#include <QMessageBox>
#include <QModelIndex>
#include <QPointer>
#include <QTabWidget>
#include <QTreeView>

#include <mutex>

#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_run.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/sweep_store.h"
#include "ui/log_panel.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/run_queue.h"
#include "ui/sweep_setup_dialog.h"
#include "ui/sweep_view.h"

namespace jw::ui {

using json = nlohmann::json;

namespace {

// The stored canonical definition back as a sweep document parseSweep reads (resume): the
// base study inline, no scheme (the base is already resolved), a range's count only when set.
json documentFromCanonical(json c) {
  c["study"] = c["base_study"];
  c.erase("base_study");
  c.erase("scheme");
  for (auto& p : c["parameters"])
    if (p.contains("range") && p["range"].value("count", 0) < 1) p["range"].erase("count");
  return c;
}

// One writer per sweep at a time (db/sweep_store.h): the workers take turns storing.
std::mutex& storeMutex() {
  static std::mutex m;
  return m;
}

// One sweep run as a run queue task (on a queue worker): the run is marked running when it
// starts; a cancel seen before it is stored hands it back as pending and stores nothing else.
TaskEnd runSweepTask(const QString& path, qint64 sweepId, const sweep::SweepTask& task, const QString& name,
                     JobShared& shared) {
  auto project = db::Project::open(path);
  {
    std::lock_guard lock(storeMutex());
    db::markRunIssued(*project, sweepId, task.run_index, QStringLiteral("workbench"));
  }
  try {
    const sweep::SweepOutcome o = sweep::executeSweepTask(
        task, [&shared] { return !shared.cancel.load(std::memory_order_relaxed); },
        [&shared](double f) { shared.permille = static_cast<int>(f * 1000.0); });
    std::lock_guard lock(storeMutex());
    // Also a cancel that came after the run was computed: Cancel All means nothing more is written.
    if (o.cancelled || shared.cancel) {
      db::markRunPending(*project, sweepId, task.run_index, true);  // resumable
      return {RunState::Cancelled, QObject::tr("cancelled, left to do")};
    }
    shared.simulationId = db::saveSweepOutcome(*project, sweepId, task, o, name);
    return {o.ok ? RunState::Done : RunState::Failed, QString::fromStdString(o.error)};
  } catch (...) {
    // Not left "running": a store that failed part-way leaves at most an unlinked
    // simulation, which Resume's db::recoverInterruptedRuns deletes.
    try {
      std::lock_guard lock(storeMutex());
      db::markRunPending(*project, sweepId, task.run_index);
    } catch (...) {
    }
    throw;
  }
}

}  // namespace

SweepLauncher::SweepLauncher(MainWindow* window) : QObject(window), w_(window) {}

bool SweepLauncher::inFlight(qint64 sweepId) const {
  for (const auto& [key, handle] : inflight_)
    if (key.first == sweepId) return true;
  return false;
}

void SweepLauncher::addMenuEntries(QMenu* sim) {
  QAction* a = sim->addAction(tr("New S&weep…"), this, [this] { newSweepDialog(); });
  a->setObjectName(QStringLiteral("newSweepAction"));
}

void SweepLauncher::addContextEntries(QMenu& menu, const QModelIndex& idx) {
  const int kind = idx.data(ProjectTreeModel::KindRole).toInt();
  const qint64 id = idx.data(ProjectTreeModel::IdRole).toLongLong();
  if (kind == ProjectTreeModel::StudyKind) {
    menu.addAction(tr("New sweep…"), this, [this, id] { newSweepDialog(id); });
  } else if (kind == ProjectTreeModel::SweepKind && w_->session()) {
    try {
      const db::SweepCounts c = db::sweepCounts(w_->session()->project(), id);
      if (c.done + c.failed < c.total) menu.addAction(tr("Resume sweep"), this, [this, id] { resume(id); });
    } catch (const std::exception&) {
    }
  }
}

void SweepLauncher::newSweepDialog(qint64 studyId) {
  if (!w_->session()) return;
  auto& project = w_->session()->project();
  try {
    if (studyId == 0) {
      const QModelIndex cur = w_->projectTree()->currentIndex();
      if (cur.data(ProjectTreeModel::KindRole).toInt() == ProjectTreeModel::StudyKind)
        studyId = cur.data(ProjectTreeModel::IdRole).toLongLong();
    }
    QString name;
    for (const auto& s : db::listItems(project, db::ItemKind::Study))
      if (studyId == 0 || s.id == studyId) {
        studyId = s.id;
        name = s.name;
        break;
      }
    if (studyId == 0) {
      w_->logPanel()->append(tr("New sweep: the project has no study"), LogPanel::Level::Error);
      return;
    }
    SweepSetupDialog dlg(json::parse(db::loadStudyJson(project, studyId).toStdString()), name, w_);
    if (dlg.exec() == QDialog::Accepted) start(dlg.acceptedDocument());
  } catch (const std::exception& e) {
    w_->logPanel()->append(QString::fromStdString(e.what()), LogPanel::Level::Error);
  }
}

qint64 SweepLauncher::start(const json& doc) {
  if (!w_->session()) return 0;
  try {
    const sweep::SweepDefinition def = sweep::parseSweep(doc.dump(), ".", "sweep");
    const auto runs = sweep::expandDesign(def);
    auto& project = w_->session()->project();
    const db::SweepOpenResult r = db::openSweep(project, def, runs);  // the same definition again: resumed
    w_->logPanel()->append(tr("Sweep %1 '%2': %3 runs, %4").arg(r.sweep_id).arg(QString::fromStdString(def.name))
                               .arg(runs.size()).arg(r.created ? tr("stored") : tr("already stored, resumed")));
    queueRuns(r.sweep_id, documentFromCanonical(sweep::canonicalDefinition(def)));
    w_->refreshTreeLater();
    w_->showSweep(r.sweep_id);
    return r.sweep_id;
  } catch (const std::exception& e) {
    w_->logPanel()->append(tr("Sweep refused: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
    return 0;
  }
}

int SweepLauncher::resume(qint64 sweepId) {
  if (!w_->session()) return 0;
  try {
    auto& project = w_->session()->project();
    // Runs a stopped session left "running" go back to pending, unless they run here now.
    if (!inFlight(sweepId)) db::recoverInterruptedRuns(project, sweepId);
    const int n = queueRuns(sweepId, documentFromCanonical(json::parse(db::loadSweepDefinitionJson(project, sweepId))));
    w_->logPanel()->append(tr("Sweep %1 resumed: %2 runs queued").arg(sweepId).arg(n));
    w_->showSweep(sweepId);
    return n;
  } catch (const std::exception& e) {
    w_->logPanel()->append(tr("Cannot resume sweep %1: %2").arg(sweepId).arg(QString::fromStdString(e.what())),
                           LogPanel::Level::Error);
    return 0;
  }
}

void SweepLauncher::cancel(qint64 sweepId) {
  RunQueue* queue = w_->runQueue();
  for (const auto& [key, handle] : inflight_)
    if (key.first == sweepId) queue->cancel(queue->rowOfHandle(handle));
}

int SweepLauncher::queueRuns(qint64 sweepId, const json& docJson) {
  const sweep::SweepDefinition def = sweep::parseSweep(docJson.dump(), ".", "sweep");
  const auto runs = sweep::expandDesign(def);
  auto& project = w_->session()->project();
  const QString path = w_->session()->path();
  RunQueue* queue = w_->runQueue();
  const QPointer<SweepLauncher> self(this);
  int queued = 0;
  for (int index : db::runsToDo(project, sweepId)) {
    if (index < 0 || index >= static_cast<int>(runs.size()) || inflight_.count({sweepId, index})) continue;
    sweep::SweepTask task;  // as the CLI's coordinator builds it
    task.run_index = index;
    task.study = sweep::runStudyJson(def, runs[static_cast<size_t>(index)]);
    task.outputs = def.outputs;
    task.run = def.run;
    const QString simulationName = QStringLiteral("%1 #%2").arg(QString::fromStdString(def.name)).arg(index);
    const QString jobName = tr("sweep %1 run %2/%3").arg(QString::fromStdString(def.name)).arg(index + 1).arg(runs.size());
    const int row = queue->enqueueTask(
        jobName,
        [sweepId, task, simulationName](const QString& projectPath, JobShared& shared) {
          return runSweepTask(projectPath, sweepId, task, simulationName, shared);
        },
        [self, sweepId, index, path, jobName](RunState state, const QString& message) {
          if (self) self->runEnded(sweepId, index, path, jobName, state, message);
        });
    inflight_[{sweepId, index}] = queue->job(row).handle;
    ++queued;
  }
  return queued;
}

void SweepLauncher::runEnded(qint64 sweepId, int index, const QString& path, const QString& jobName, RunState state,
                             const QString& message) {
  inflight_.erase({sweepId, index});
  if (!w_->session() || w_->session()->path() != path) return;  // another project is open now
  if (state == RunState::Done)
    w_->logPanel()->append(tr("Sweep run %1 done").arg(jobName));
  else if (state == RunState::Cancelled)
    w_->logPanel()->append(tr("Sweep run %1 cancelled: not stored, Resume sweep runs it").arg(jobName));
  else
    w_->logPanel()->append(tr("Sweep run %1 failed: %2").arg(jobName, message), LogPanel::Level::Error);
  // The Sweeps tab follows the sweep it shows (without taking the tab from another view).
  if (w_->centralTabs()->currentWidget() == w_->sweepView() && w_->sweepView()->table().sweep_id == sweepId)
    w_->showSweep(sweepId);
  w_->refreshTreeLater();
  emit runStored(sweepId, index, state == RunState::Done);
  if (!inFlight(sweepId)) emit sweepFinished(sweepId);
}

}  // namespace jw::ui
