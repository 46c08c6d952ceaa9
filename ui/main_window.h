#pragma once
// The workbench window: project tree (left dock), the comparison view and the 3D
// wear-map view side by side (centre), runs, log and progress (bottom docks),
// File/Edit/Simulation/View/Help menus and a status bar. New, import, export,
// rename and delete of project items are in ui/item_actions.
#include <QMainWindow>
#include <QThreadPool>

#include <map>
#include <atomic>
#include <memory>
#include <set>

#include "ui/comparison_data.h"
#include "ui/run_queue.h"

class QLabel;
class QDockWidget;
class QMenu;
class QSplitter;
class QTabWidget;
class QStandardItem;
class QTreeView;

namespace jw::db {
struct ImportReport;
}

namespace jw::ui {

class AccelerationChart;
class ComparisonView;
class ExperimentForm;
class ItemActions;
class LogPanel;
class MechanismView;
class ProjectSession;
struct ProjectOutline;
class ProjectTreeModel;
class RunPanel;
class StudyForm;
class SweepView;
class VtkView;
class WearPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens (or, with createIfMissing, creates) a project and shows it. On failure the
  // current project stays open, the log says why, and `error` is set. No dialogs.
  // A newly created project runs its schemes once when autoRunNewProjects() is set,
  // then gets the synthetic demo experiments and their comparisons (db/demo_experiment,
  // on a worker) and opens the Scheme 2 one: demoReady() when done.
  // `foreignSchema` is set when the file was refused for database objects JointWear did
  // not make (a trigger, a view, ...): offerSchemaCleanup() then asks the user.
  bool openProject(const QString& path, bool createIfMissing, QString* error = nullptr,
                   bool* foreignSchema = nullptr);
  // Open with dialogs: a refusal is shown; a foreign schema offers "Remove Them and Open".
  bool openProjectAsking(const QString& path, bool createIfMissing);
  // Shows `why` (the list of unknown objects) and, if the user agrees, writes a backup,
  // removes them and opens the file.
  bool offerSchemaCleanup(const QString& path, const QString& why);
  // The window's geometry and dock layout, kept in QSettings across sessions.
  void restoreWindowLayout();
  // Save As without dialogs: copies the project to `destination`, then opens the copy.
  bool saveProjectAs(const QString& destination, QString* error = nullptr);

  void setAutoRunNewProjects(bool on) { autoRun_ = on; }
  bool autoRunNewProjects() const { return autoRun_; }

  // Queues scheme `schemeKey` of stored study `studyId` on the run queue (stored and run
  // off the GUI thread); returns the run queue row, -1 and a log line on failure.
  // `cycles` > 0 overrides the study's recorded cycles.
  int runScheme(qint64 studyId, const QString& schemeKey, int cycles = 0);
  // Queues the scheme with a wear prediction over `hours` (the wear map is stored with the run).
  int predictWear(qint64 studyId, const QString& schemeKey, double hours = 7.5);
  std::vector<int> runAllSchemes(qint64 studyId = 0, int cycles = 0);  // 0: the first study

  // What the comparison view shows; refreshComparison() re-reads it from the project.
  const ComparisonSelection& selection() const { return selection_; }
  void setSelection(const ComparisonSelection& s);
  void refreshComparison();  // asynchronous: comparisonShown() when drawn
  // Waits (processing events) until the requested comparison is drawn; for tests and scripts.
  bool waitForComparison(int timeout_ms = 10000);
  int comparisonsShown() const { return comparisonsShown_; }
  qint64 saveComparison(const QString& name);
  bool openComparison(qint64 comparisonId);
  // The stored comparison last opened or saved (0: none); File > Export report exports it.
  qint64 currentComparisonId() const { return currentComparisonId_; }
  // Creates an empty experiment (today's date) and opens it in the Experiment form; 0 on failure.
  qint64 newExperiment(const QString& name = {});
  ExperimentForm* experimentForm() const { return experimentForm_; }
  // Exports a stored comparison as a report (no dialogs; PDF/HTML/CSV as the options say).
  // False and `error` on failure; nothing partial is left behind (see jw::report).
  bool exportReport(qint64 comparisonId, const QString& pdfPath, const QString& htmlPath = {},
                    QString* error = nullptr);
  // Imports measured files into the project (no dialog); false and `error` on a parse error.
  bool importFiles(const QStringList& files, QString* error = nullptr);

  const ProjectSession* session() const { return session_.get(); }
  AccelerationChart* accelerationChart() const;
  ComparisonView* comparisonView() const { return comparison_; }
  VtkView* shellView() const { return shellView_; }
  WearPanel* wearPanel() const { return wearPanel_; }
  MechanismView* mechanismView() const { return mechanismView_; }
  QTreeView* projectTree() const { return tree_; }
  LogPanel* logPanel() const { return log_; }
  RunQueue* runQueue() const { return queue_; }
  RunPanel* runPanel() const { return runPanel_; }
  StudyForm* studyForm() const { return studyForm_; }
  QSplitter* centralSplitter() const { return splitter_; }
  // The centre: the comparison (splitter with the 3D view) and the sweep view on tabs.
  QTabWidget* centralTabs() const { return centralTabs_; }
  SweepView* sweepView() const { return sweepView_; }
  // File > New Study / Import Study / Export Study, Rename, Delete and the undo of deletions.
  ItemActions* itemActions() const { return itemActions_; }
  // Shows stored sweep `sweepId` in the sweep view; read off the GUI thread, sweepShown() when drawn.
  void showSweep(qint64 sweepId);
  // Stores scheme `schemeKey` of study `studyId`, resolved (base + patch, no schemes), as a
  // new study and opens it in the study form; the variant is then edited there and stored.
  // Returns the new study id, 0 and a log line on failure.
  qint64 duplicateSchemeAsStudy(qint64 studyId, const QString& schemeKey);
  // Re-reads the project tree now (after an edit made here, which the tree shows at once).
  void refreshTree();
  // Refreshes the tree, selects stored study `studyId` in it and opens it in the Study
  // dock (a new, imported or duplicated study). Throws db::DbError if it is not stored.
  void openStoredStudy(qint64 studyId);
  // Re-reads the project tree on a worker and shows it when read (after a run: the GUI
  // thread never waits on the database while runs store their results).
  void refreshTreeLater();

 public slots:
  void newProjectDialog();
  void openProjectDialog();
  void saveAsDialog();
  void importDialog(const QStringList& files = {});
  void showImported(const jw::db::ImportReport& report);
  void exportReportDialog(qint64 comparisonId = 0);  // 0: the current comparison
  void about();

 signals:
  void comparisonShown();
  void sweepShown(qint64 sweepId);
  // First start: the demo experiments and comparisons are stored (ok) or could not be.
  void demoReady(bool ok);

 protected:
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;
  void closeEvent(QCloseEvent* e) override;

 private:
  friend class ItemActions;  // the item actions are the window's, kept in their own file
  void buildMenus();
  // Makes the tree's item of `treeKind` (ProjectTreeModel::Kind) and `id` current; false if not shown.
  bool selectTreeItem(int treeKind, qint64 id);
  int enqueue(qint64 studyId, const QString& schemeKey, int cycles, double wearHours);  // runScheme, predictWear
  void rebuildRecentMenu();
  void showProject();
  void treeContextMenu(const QPoint& pos);
  void onTreeItemChanged(QStandardItem* item);
  void pollLive();
  void onRunFinished(int row, qint64 simulationId, RunState state);
  void applyOutline(const ProjectOutline& outline);
  void saveViewSettings() const;
  void restoreViewSettings();
  qint64 firstStudyId() const;
  QString dialogFolder() const;

  std::unique_ptr<ProjectSession> session_;
  ProjectTreeModel* treeModel_ = nullptr;
  QTreeView* tree_ = nullptr;
  QSplitter* splitter_ = nullptr;
  QTabWidget* centralTabs_ = nullptr;
  SweepView* sweepView_ = nullptr;
  int sweepTicket_ = 0;
  ComparisonView* comparison_ = nullptr;
  VtkView* shellView_ = nullptr;  // inside wearPanel_
  WearPanel* wearPanel_ = nullptr;
  MechanismView* mechanismView_ = nullptr;  // a tab beside the wear map
  LogPanel* log_ = nullptr;
  RunQueue* queue_ = nullptr;
  RunPanel* runPanel_ = nullptr;
  StudyForm* studyForm_ = nullptr;
  ExperimentForm* experimentForm_ = nullptr;
  QDockWidget* experimentDock_ = nullptr;
  ItemActions* itemActions_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QLabel* projectLabel_ = nullptr;
  ComparisonSelection selection_;
  bool autoRun_ = true;
  bool fillingTree_ = false;
  int treeTicket_ = 0;  // the newest tree read wins
  // Off-GUI-thread reads after runs (tree outline, which shown runs a finished one replaces).
  QThreadPool readPool_;
  // Study and scheme of simulations ("<study>|<scheme>", "" once found missing), as read by workers.
  std::map<qint64, QString> simulationSchemes_;
  QThreadPool comparisonPool_;
  int comparisonTicket_ = 0;
  int comparisonsShown_ = 0;
  qint64 currentComparisonId_ = 0;
  int comparisonPending_ = 0;  // what the 3D view shows, to skip redrawing the same
  // First start: run-queue rows of the new project's scheme runs; the demo follows them.
  std::set<int> demoRows_;
  std::shared_ptr<std::atomic<bool>> demoCancel_;
  void addDemoExperiments();
};

}  // namespace jw::ui
