#include "ui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDate>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QInputDialog>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMimeData>
#include <QSettings>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTimer>
#include <QFutureWatcher>
#include <QtConcurrent/QtConcurrentRun>
#include <QElapsedTimer>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QProgressDialog>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QTreeView>

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

#include <condition_variable>
#include <map>
#include <mutex>
#include <numbers>

#include <vtkPolyData.h>
#include <vtkVersion.h>

#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/demo_experiment.h"
#include "db/experiment_store.h"
#include "db/measured_import.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "db/sweep_store.h"
#include "jw/version.h"
#include "ui/acceleration_chart.h"
#include "ui/analysis_panel.h"
#include "ui/comparison_defaults.h"
#include "ui/comparison_view.h"
#include "ui/experiment_form.h"
#include "ui/import_dialog.h"
#include "ui/item_actions.h"
#include "ui/run_panel.h"
#include "ui/study_form.h"
#include "ui/sweep_launcher.h"
#include "ui/sweep_view.h"
#include "ui/log_panel.h"
#include "ui/mechanism_view.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/recent_projects.h"
#include "ui/reference_curves.h"
#include "ui/report/report.h"
#include "ui/vtk_view.h"
#include "ui/wear_panel.h"

namespace jw::ui {

namespace {
// With JW_TRACE_SLOW_EVENTS set, names a GUI-thread step longer than its value in ms (15
// if not a number), with the thread's CPU time in it (less than the step's time: the
// thread waited for a core).
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}
struct GuiStepTimer {
  const char* what;
  QElapsedTimer t;
  double cpu0;
  explicit GuiStepTimer(const char* w) : what(w), cpu0(threadCpuMs()) { t.start(); }
  ~GuiStepTimer() {
    static const int threshold = [] {
      if (!qEnvironmentVariableIsSet("JW_TRACE_SLOW_EVENTS")) return -1;
      bool ok = false;
      const int v = qEnvironmentVariableIntValue("JW_TRACE_SLOW_EVENTS", &ok);
      return ok && v > 0 ? v : 15;
    }();
    if (threshold >= 0 && t.elapsed() > threshold)
      qInfo("gui step %s: %lld ms (cpu %.0f ms)", what, static_cast<long long>(t.elapsed()), threadCpuMs() - cpu0);
  }
};
const QString kProjectFilter = QObject::tr("JointWear projects (*.jwdb);;All files (*)");
void flushViewSettings();  // below, with the view settings

// Called first by the window's background reads (comparison, tree, sweep): their thread
// yields to the GUI thread, 5 steps nicer than it was (Linux nice applies per thread).
void yieldToGuiThread() {
  static thread_local bool done = false;
  if (done) return;
  done = true;
  const auto tid = static_cast<id_t>(::gettid());
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, tid);
  if (errno == 0) setpriority(PRIO_PROCESS, tid, std::min(19, now + 5));
}
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("JointWear"));
  setObjectName(QStringLiteral("MainWindow"));
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);
  setAcceptDrops(true);

  comparison_ = new ComparisonView;
  comparison_->setObjectName(QStringLiteral("comparisonView"));
  wearPanel_ = new WearPanel;
  wearPanel_->setObjectName(QStringLiteral("wearPanel"));
  shellView_ = wearPanel_->view();
  splitter_ = new QSplitter(Qt::Horizontal);
  splitter_->setObjectName(QStringLiteral("centralSplitter"));
  splitter_->setChildrenCollapsible(false);
  splitter_->addWidget(comparison_);
  // The wear map and the mechanism share the chart's right-hand side as tabs: each needs the height.
  mechanismView_ = new MechanismView;
  mechanismView_->setObjectName(QStringLiteral("mechanismView"));
  auto* sideTabs = new QTabWidget;
  sideTabs->setObjectName(QStringLiteral("wearMechanismTabs"));
  sideTabs->setDocumentMode(true);
  sideTabs->addTab(wearPanel_, tr("Wear map"));
  sideTabs->addTab(mechanismView_, tr("Mechanism"));
  splitter_->addWidget(sideTabs);
  splitter_->setStretchFactor(0, 3);
  splitter_->setStretchFactor(1, 2);
  sweepView_ = new SweepView;
  sweepView_->setObjectName(QStringLiteral("sweepView"));
  centralTabs_ = new QTabWidget;
  centralTabs_->setObjectName(QStringLiteral("centralTabs"));
  centralTabs_->setDocumentMode(true);
  centralTabs_->addTab(splitter_, tr("Comparison"));
  centralTabs_->addTab(sweepView_, tr("Sweep"));
  setCentralWidget(centralTabs_);
  // A sweep's run opens like any simulation: shown alone in the comparison.
  connect(sweepView_, &SweepView::openSimulationRequested, this, [this](qint64 simulationId) {
    ComparisonSelection s = selection_;
    s.simulationIds = {simulationId};
    setSelection(s);
    centralTabs_->setCurrentWidget(splitter_);
    log_->append(tr("Opened simulation %1 of the sweep").arg(simulationId));
  });

  treeModel_ = new ProjectTreeModel(this);
  tree_ = new QTreeView;
  tree_->setObjectName(QStringLiteral("projectTree"));
  tree_->setModel(treeModel_);
  tree_->setHeaderHidden(false);
  tree_->header()->setStretchLastSection(true);
  tree_->setUniformRowHeights(true);
  tree_->setAnimated(true);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(tree_, &QWidget::customContextMenuRequested, this, &MainWindow::treeContextMenu);
  connect(treeModel_, &QStandardItemModel::itemChanged, this, &MainWindow::onTreeItemChanged);
  auto* treeDock = new QDockWidget(tr("Project"), this);
  treeDock->setObjectName(QStringLiteral("projectDock"));
  treeDock->setWidget(tree_);
  treeDock->setAllowedAreas(Qt::LeftDockWidgetArea | Qt::RightDockWidgetArea);
  addDockWidget(Qt::LeftDockWidgetArea, treeDock);

  studyForm_ = new StudyForm;
  studyForm_->setObjectName(QStringLiteral("studyForm"));
  auto* formDock = new QDockWidget(tr("Study"), this);
  formDock->setObjectName(QStringLiteral("studyDock"));
  formDock->setWidget(studyForm_);
  addDockWidget(Qt::LeftDockWidgetArea, formDock);
  tabifyDockWidget(treeDock, formDock);
  experimentForm_ = new ExperimentForm;
  experimentForm_->setObjectName(QStringLiteral("experimentForm"));
  experimentDock_ = new QDockWidget(tr("Experiment"), this);
  experimentDock_->setObjectName(QStringLiteral("experimentDock"));
  experimentDock_->setWidget(experimentForm_);
  addDockWidget(Qt::LeftDockWidgetArea, experimentDock_);
  tabifyDockWidget(formDock, experimentDock_);
  connect(experimentForm_, &ExperimentForm::experimentChanged, this, [this] { refreshTree(); });
  treeDock->raise();
  connect(studyForm_, &StudyForm::storeRequested, this, [this](const QString& name, const QByteArray& json) {
    if (!session_) return;
    try {
      const qint64 id = jw::db::addStudy(session_->project(), name, json, tr("edited in the study form"));
      log_->append(tr("Stored study %1 \"%2\"").arg(id).arg(name));
      refreshTree();
    } catch (const std::exception& e) {
      log_->append(tr("Cannot store the study: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
    }
  });

  log_ = new LogPanel;
  log_->setObjectName(QStringLiteral("logPanel"));
  auto* logDock = new QDockWidget(tr("Log"), this);
  logDock->setObjectName(QStringLiteral("logDock"));
  logDock->setWidget(log_);
  logDock->setAllowedAreas(Qt::BottomDockWidgetArea | Qt::TopDockWidgetArea);
  addDockWidget(Qt::BottomDockWidgetArea, logDock);

  comparisonPool_.setMaxThreadCount(1);
  readPool_.setMaxThreadCount(1);  // in order: a later read sees at least what an earlier one did
  queue_ = new RunQueue(this);
  runPanel_ = new RunPanel(queue_);
  runPanel_->setObjectName(QStringLiteral("runPanel"));
  auto* runDock = new QDockWidget(tr("Runs"), this);
  runDock->setObjectName(QStringLiteral("runDock"));
  runDock->setWidget(runPanel_);
  runDock->setAllowedAreas(Qt::BottomDockWidgetArea | Qt::TopDockWidgetArea);
  addDockWidget(Qt::BottomDockWidgetArea, runDock);
  splitDockWidget(logDock, runDock, Qt::Horizontal);
  connect(queue_, &RunQueue::jobFinished, this, &MainWindow::onRunFinished);
  connect(queue_, &RunQueue::jobAdded, this, [this](int row) {
    log_->append(tr("Queued %1").arg(queue_->job(row).name));
  });
  auto* liveTimer = new QTimer(this);
  liveTimer->setInterval(250);
  connect(liveTimer, &QTimer::timeout, this, &MainWindow::pollLive);
  liveTimer->start();

  connect(comparison_, &ComparisonView::saveComparisonRequested, this, [this] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Save Comparison"), tr("Name:"), QLineEdit::Normal,
                                               tr("Comparison %1").arg(QDateTime::currentDateTime().toString("yyyy-MM-dd HH:mm")), &ok);
    if (ok && !name.isEmpty()) saveComparison(name);
  });
  connect(comparison_->accelerationChart(), &AccelerationChart::angleRangeChanged, this, [this] { saveViewSettings(); });
  connect(comparison_->tabs(), &QTabWidget::currentChanged, this, [this] { saveViewSettings(); });
  // The mechanism and the chart cursor show one crank angle (the view's setter emits nothing: no loop).
  connect(accelerationChart(), &AccelerationChart::cursorMoved, mechanismView_, &MechanismView::setCrankAngle);
  connect(mechanismView_, &MechanismView::crankAngleChanged, accelerationChart(), &AccelerationChart::setCursorAngle);
  connect(studyForm_, &StudyForm::studyChanged, this, [this] {
    if (studyForm_->studyId() == 0) return;
    const auto study = nlohmann::json::parse(studyForm_->studyJson().toStdString(), nullptr, /*allow_exceptions=*/false);
    if (study.is_discarded()) return;
    mechanismView_->setStudy(study);
    if (session_) mechanismView_->showLatestRun(session_->path(), selection_.simulationIds, studyForm_->studyId());
  });

  projectLabel_ = new QLabel;
  projectLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  statusBar()->addPermanentWidget(projectLabel_);

  itemActions_ = new ItemActions(this);
  buildMenus();
  resize(1440, 900);
  resizeDocks({treeDock}, {320}, Qt::Horizontal);
  resizeDocks({logDock}, {190}, Qt::Vertical);

  connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this, [this](const QModelIndex& idx) {
    if (!idx.isValid()) return;
    statusBar()->showMessage(idx.data(Qt::ToolTipRole).toString().isEmpty() ? idx.data().toString()
                                                                            : idx.data(Qt::ToolTipRole).toString(),
                             8000);
    const int kind = idx.data(ProjectTreeModel::KindRole).toInt();
    if (session_ && kind == ProjectTreeModel::ExperimentKind) {
      experimentForm_->setExperiment(&session_->project(), idx.data(ProjectTreeModel::IdRole).toLongLong());
      return;
    }
    if (session_ && kind == ProjectTreeModel::SweepKind) {
      showSweep(idx.data(ProjectTreeModel::IdRole).toLongLong());
      return;
    }
    if (!session_ || (kind != ProjectTreeModel::StudyKind && kind != ProjectTreeModel::SchemeKind)) return;
    const QModelIndex studyIdx = kind == ProjectTreeModel::StudyKind ? idx : idx.parent();
    const qint64 studyId = studyIdx.data(ProjectTreeModel::IdRole).toLongLong();
    try {
      studyForm_->setEnabled(true);  // disabled while it showed a study since deleted
      studyForm_->setStudy(studyId, studyIdx.data().toString(), jw::db::loadStudyJson(session_->project(), studyId));
    } catch (const std::exception& e) {
      log_->append(QString::fromStdString(e.what()), LogPanel::Level::Error);
    }
  });

  log_->append(tr("JointWear %1 (Qt %2, VTK %3)").arg(QLatin1String(jw::kVersion), QLatin1String(qVersion()),
                                                      QLatin1String(vtkVersion::GetVTKVersion())));
  statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() {
  // Workers stop within one solver step; wait for them before the project closes.
  if (demoCancel_) demoCancel_->store(true);
  delete queue_;
  queue_ = nullptr;
  comparisonPool_.waitForDone();
  readPool_.waitForDone();
  flushViewSettings();
}

AccelerationChart* MainWindow::accelerationChart() const { return comparison_->accelerationChart(); }

void MainWindow::buildMenus() {
  QStyle* st = style();
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* newAct = file->addAction(st->standardIcon(QStyle::SP_FileIcon), tr("&New Project…"), this,
                                    &MainWindow::newProjectDialog);
  newAct->setShortcut(QKeySequence::New);
  QAction* openAct = file->addAction(st->standardIcon(QStyle::SP_DialogOpenButton), tr("&Open Project…"), this,
                                     &MainWindow::openProjectDialog);
  openAct->setShortcut(QKeySequence::Open);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::rebuildRecentMenu);
  rebuildRecentMenu();  // so the menu is not disabled-looking before the first show
  file->addSeparator();
  QAction* saveAsAct = file->addAction(st->standardIcon(QStyle::SP_DialogSaveButton), tr("Save &As…"), this,
                                       &MainWindow::saveAsDialog);
  saveAsAct->setShortcut(QKeySequence::SaveAs);
  file->addSeparator();
  itemActions_->addFileEntries(file);
  file->addSeparator();
  QAction* importAct = file->addAction(tr("&Import Measured Data…"), this, [this] { importDialog(); });
  importAct->setObjectName(QStringLiteral("importAction"));
  importAct->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_I));
  QAction* newExperimentAct = file->addAction(tr("New E&xperiment…"), this, [this] { newExperiment(); });
  newExperimentAct->setObjectName(QStringLiteral("newExperimentAction"));
  QAction* reportAct = file->addAction(tr("&Export Report…"), this, [this] { exportReportDialog(); });
  reportAct->setObjectName(QStringLiteral("exportReportAction"));
  reportAct->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  file->addSeparator();
  QAction* quitAct = file->addAction(tr("&Quit"), this, &QWidget::close);
  quitAct->setShortcut(QKeySequence::Quit);

  itemActions_->addEditEntries(menuBar()->addMenu(tr("&Edit")));

  QMenu* simMenu = menuBar()->addMenu(tr("&Simulation"));
  QAction* runAll = simMenu->addAction(st->standardIcon(QStyle::SP_MediaPlay), tr("Run &All Schemes"), this,
                                       [this] { runAllSchemes(); });
  runAll->setObjectName(QStringLiteral("runAllAction"));
  runAll->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  QAction* cancelAll = simMenu->addAction(st->standardIcon(QStyle::SP_MediaStop), tr("&Cancel All Runs"), queue_,
                                          &RunQueue::cancelAll);
  simMenu->addSeparator();
  simMenu->addAction(tr("&Save Comparison…"), comparison_, &ComparisonView::saveComparisonRequested);
  simMenu->addAction(tr("&Zoom 120–240°"), comparison_, &ComparisonView::zoomToDeadCentreRange);
  // Sweeps set up and run here, stored as the CLI stores them (ui/sweep_launcher).
  simMenu->addSeparator();
  (new SweepLauncher(this))->addMenuEntries(simMenu);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view->addAction(dock->toggleViewAction());
  view->addSeparator();
  // Another program (jointwear-cli sweep, a second window) may have written to the project.
  QAction* refreshAct = view->addAction(tr("&Refresh"), this, [this] {
    refreshTree();
    refreshComparison();
  });
  refreshAct->setObjectName(QStringLiteral("refreshAction"));
  refreshAct->setShortcut(QKeySequence::Refresh);
  view->addAction(tr("Reset 3D &Camera"), shellView_, &VtkView::resetCamera);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About JointWear"), this, &MainWindow::about);
  help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);

  QToolBar* tools = addToolBar(tr("File"));
  tools->setObjectName(QStringLiteral("fileToolBar"));
  tools->setMovable(false);
  tools->setIconSize(QSize(18, 18));
  tools->addAction(newAct);
  tools->addAction(openAct);
  tools->addAction(saveAsAct);
  tools->addSeparator();
  tools->addAction(importAct);
  tools->addAction(runAll);
  tools->addAction(cancelAll);
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = recentProjects();
  int n = 0;
  for (const QString& path : recent) {
    QAction* a = recentMenu_->addAction(QStringLiteral("&%1  %2").arg(++n).arg(QFileInfo(path).fileName()));
    a->setToolTip(path);
    a->setStatusTip(path);
    a->setEnabled(QFileInfo::exists(path));
    connect(a, &QAction::triggered, this, [this, path] {
      QString error;
      if (!openProject(path, false, &error)) {
        removeRecentProject(path);
        QMessageBox::warning(this, tr("Open Recent"), error);
      }
    });
  }
  if (recent.isEmpty()) recentMenu_->addAction(tr("(no recent projects)"))->setEnabled(false);
  recentMenu_->addSeparator();
  QAction* clear = recentMenu_->addAction(tr("&Clear List"), this, [] { clearRecentProjects(); });
  clear->setEnabled(!recent.isEmpty());
}

bool MainWindow::openProject(const QString& path, bool createIfMissing, QString* error, bool* foreignSchema) {
  QString why;
  const bool existed = QFileInfo::exists(path);
  saveViewSettings();
  // Runs of the old project stop first: their workers hold its connections.
  queue_->setProjectPath(QString());
  demoRows_.clear();
  if (demoCancel_) demoCancel_->store(true);
  auto next = ProjectSession::open(path, createIfMissing, &why, foreignSchema);
  if (!next) {
    if (session_) queue_->setProjectPath(session_->path());
    log_->append(why, LogPanel::Level::Error);
    statusBar()->showMessage(tr("Could not open %1").arg(path), 8000);
    if (error) *error = why;
    return false;
  }
  experimentForm_->setExperiment(nullptr, 0);  // it points into the session being replaced
  studyForm_->clear();  // a study of the project being closed
  session_ = std::move(next);
  itemActions_->projectChanged();  // undo steps of the old project's deletions go with it
  queue_->setProjectPath(session_->path());
  addRecentProject(session_->path());
  log_->append(existed ? tr("Opened project %1").arg(session_->path())
                       : tr("Created project %1 with the reference study").arg(session_->path()));
  showProject();
  if (!existed && autoRun_) {
    log_->append(tr("New project: running the study's schemes once so the chart shows the clearance curves "
                    "(schemes 2 and 3 with a %1 h wear prediction, for the wear maps), then adding the synthetic "
                    "demo experiments")
                     .arg(jw::db::kDefaultWearHours));
    std::vector<int> rows;
    if (const qint64 study = firstStudyId(); study != 0)
      for (const auto& r : jw::db::defaultProjectRuns(session_->project(), study))
        if (const int row = enqueue(study, r.schemeKey, r.overrides.cycles, r.overrides.wear_hours); row >= 0)
          rows.push_back(row);
    demoRows_ = std::set<int>(rows.begin(), rows.end());
  }
  return true;
}

qint64 MainWindow::firstStudyId() const {
  if (!session_) return 0;
  const auto studies = jw::db::listItems(session_->project(), jw::db::ItemKind::Study);
  return studies.empty() ? 0 : studies.front().id;
}

void MainWindow::showProject() {
  const QString name = QFileInfo(session_->path()).fileName();
  setWindowTitle(tr("%1 — JointWear").arg(name));
  setWindowFilePath(session_->path());
  projectLabel_->setText(session_->path());
  simulationSchemes_.clear();  // ids of the previous project
  try {
    selection_ = defaultSelection(session_->project());
  } catch (const std::exception& e) {
    selection_ = {};
    log_->append(tr("Cannot read the project: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
  }
  restoreViewSettings();
  refreshTree();
  refreshComparison();
  statusBar()->showMessage(tr("Project %1 open").arg(name), 5000);
}

void MainWindow::refreshTree() {
  GuiStepTimer cost("refreshTree");
  if (!session_) return;
  ++treeTicket_;  // a read still under way on a worker is older than this one
  ProjectOutline outline;
  try {
    outline = session_->outline();
  } catch (const std::exception& e) {
    log_->append(tr("Cannot read the project: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
  }
  applyOutline(outline);
}

void MainWindow::refreshTreeLater() {
  if (!session_) return;
  const int ticket = ++treeTicket_;
  const QString path = session_->path();
  struct Read {
    ProjectOutline outline;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Read>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, ticket, path] {
    watcher->deleteLater();
    if (ticket != treeTicket_ || !session_ || session_->path() != path) return;  // a newer read, or another project
    const Read r = watcher->result();
    if (!r.error.isEmpty()) {
      log_->append(tr("Cannot read the project: %1").arg(r.error), LogPanel::Level::Error);
      return;
    }
    applyOutline(r.outline);
  });
  watcher->setFuture(QtConcurrent::run(&readPool_, [path]() -> Read {
    yieldToGuiThread();
    Read r;
    try {
      auto project = jw::db::Project::open(path);
      r.outline = ProjectSession::readOutline(*project, path);
    } catch (const std::exception& e) {
      r.error = QString::fromStdString(e.what());
    }
    return r;
  }));
}

void MainWindow::applyOutline(const ProjectOutline& outline) {
  GuiStepTimer cost("applyOutline");
  fillingTree_ = true;
  const std::vector<int> rebuilt = treeModel_->setOutline(outline);
  // Simulations and experiments carry a check box: checked = shown in the comparison.
  for (int g = 0; g < treeModel_->rowCount(); ++g) {
    QStandardItem* group = treeModel_->item(g);
    for (int r = 0; r < group->rowCount(); ++r) {
      QStandardItem* it = group->child(r);
      const int kind = it->data(ProjectTreeModel::KindRole).toInt();
      const qint64 id = it->data(ProjectTreeModel::IdRole).toLongLong();
      if (kind == ProjectTreeModel::SimulationKind) {
        it->setCheckable(true);
        const bool on = std::find(selection_.simulationIds.begin(), selection_.simulationIds.end(), id) !=
                        selection_.simulationIds.end();
        it->setCheckState(on ? Qt::Checked : Qt::Unchecked);
      } else if (kind == ProjectTreeModel::ExperimentKind) {
        it->setCheckable(true);
        it->setCheckState(selection_.experimentId == id ? Qt::Checked : Qt::Unchecked);
      }
    }
  }
  fillingTree_ = false;
  for (int g : rebuilt) tree_->expandRecursively(treeModel_->index(g, 0));
  log_->append(tr("%1 studies, %2 experiments, %3 simulations, %4 comparisons")
                   .arg(outline.studies.size())
                   .arg(outline.experiments.size())
                   .arg(outline.simulations.size())
                   .arg(outline.comparisons.size()));
}

void MainWindow::onTreeItemChanged(QStandardItem* item) {
  if (fillingTree_ || !item->isCheckable()) return;
  const int kind = item->data(ProjectTreeModel::KindRole).toInt();
  const qint64 id = item->data(ProjectTreeModel::IdRole).toLongLong();
  const bool on = item->checkState() == Qt::Checked;
  ComparisonSelection s = selection_;
  if (kind == ProjectTreeModel::SimulationKind) {
    auto& v = s.simulationIds;
    v.erase(std::remove(v.begin(), v.end(), id), v.end());
    if (on) v.push_back(id);
  } else if (kind == ProjectTreeModel::ExperimentKind) {
    s.experimentId = on ? id : (s.experimentId == id ? 0 : s.experimentId);
  }
  setSelection(s);
}

void MainWindow::setSelection(const ComparisonSelection& s) {
  // What is shown is no longer the stored comparison (openComparison sets it again).
  if (s.experimentId != selection_.experimentId || s.simulationIds != selection_.simulationIds) currentComparisonId_ = 0;
  selection_ = s;
  // Keep the tree's check boxes in step (one experiment at a time).
  fillingTree_ = true;
  for (int g = 0; g < treeModel_->rowCount(); ++g) {
    QStandardItem* group = treeModel_->item(g);
    for (int r = 0; r < group->rowCount(); ++r) {
      QStandardItem* it = group->child(r);
      if (!it->isCheckable()) continue;
      const qint64 id = it->data(ProjectTreeModel::IdRole).toLongLong();
      const bool on = it->data(ProjectTreeModel::KindRole).toInt() == ProjectTreeModel::ExperimentKind
                          ? selection_.experimentId == id
                          : std::find(selection_.simulationIds.begin(), selection_.simulationIds.end(), id) !=
                                selection_.simulationIds.end();
      it->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    }
  }
  fillingTree_ = false;
  refreshComparison();
  saveViewSettings();
}

void MainWindow::refreshComparison() {
  if (!session_) return;
  // The mechanism view animates the latest selected run of the study in the Study dock.
  mechanismView_->showLatestRun(session_->path(), selection_.simulationIds, studyForm_->studyId());
  // Built on a worker with its own connection (reading and resampling stored runs and
  // building the 3D scene take time); the newest request wins and only drawing happens
  // on the GUI thread.
  const int ticket = ++comparisonTicket_;
  ++comparisonPending_;
  const QString path = session_->path();
  const ComparisonSelection sel = selection_;
  struct Built {
    ComparisonData data;
    WearScene scene;
    QString studyName;
  };
  auto* watcher = new QFutureWatcher<Built>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, ticket] {
    watcher->deleteLater();
    --comparisonPending_;
    if (ticket != comparisonTicket_ || !session_) return;
    const Built b = watcher->result();
    const ComparisonData& data = b.data;
    GuiStepTimer cost("comparison shown");
    comparison_->setData(data, tr("%1, %2 r/min")
                                   .arg(b.studyName.isEmpty() ? tr("reference platform") : b.studyName)
                                   .arg(data.crankSpeed_rpm, 0, 'g', 4));
    comparison_->analysisPanel()->setComparison(session_->path(), currentComparisonId_);
    for (const QString& n : data.notes) log_->append(n);
    wearPanel_->showComparison(data, b.scene);
    ++comparisonsShown_;
    emit comparisonShown();
  });
  watcher->setFuture(QtConcurrent::run(&comparisonPool_, [path, sel]() -> Built {
    yieldToGuiThread();
    Built b;
    try {
      auto project = jw::db::Project::open(path);
      b.data = buildComparison(*project, sel);
      // The title names the study of the curves: the first shown finished run's (whose
      // geometry and speed the comparison uses), else the project's first study.
      const auto studies = jw::db::listItems(*project, jw::db::ItemKind::Study);
      qint64 shownStudy = studies.empty() ? 0 : studies.front().id;
      for (qint64 id : sel.simulationIds) {
        try {
          const auto info = jw::db::loadSimulation(*project, id);
          if (info.status != QLatin1String("done")) continue;
          shownStudy = info.study_id;
          break;
        } catch (const std::exception&) {
        }
      }
      for (const auto& s : studies)
        if (s.id == shownStudy) b.studyName = s.name;
    } catch (const std::exception& e) {
      b.data = ComparisonData();
      b.data.notes << QObject::tr("Cannot build the comparison: %1").arg(QString::fromStdString(e.what()));
    }
    b.scene = WearPanel::buildScene(b.data);
    return b;
  }));
}

void MainWindow::showSweep(qint64 sweepId) {
  if (!session_) return;
  centralTabs_->setCurrentWidget(sweepView_);
  // Read on the comparison worker with its own connection; the newest request wins.
  const int ticket = ++sweepTicket_;
  const QString path = session_->path();
  struct Loaded {
    jw::sweep::SweepTable table;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Loaded>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, ticket, sweepId] {
    watcher->deleteLater();
    if (ticket != sweepTicket_) return;
    const Loaded l = watcher->result();
    if (!l.error.isEmpty()) {
      log_->append(tr("Cannot read sweep %1: %2").arg(sweepId).arg(l.error), LogPanel::Level::Error);
      return;
    }
    sweepView_->setTable(l.table);
    emit sweepShown(sweepId);
  });
  watcher->setFuture(QtConcurrent::run(&comparisonPool_, [path, sweepId]() -> Loaded {
    yieldToGuiThread();
    Loaded l;
    try {
      auto project = jw::db::Project::open(path);
      l.table = jw::db::loadSweepTable(*project, sweepId);
    } catch (const std::exception& e) {
      l.error = QString::fromStdString(e.what());
    }
    return l;
  }));
}

qint64 MainWindow::duplicateSchemeAsStudy(qint64 studyId, const QString& key) {
  if (!session_) return 0;
  try {
    QString schemeName = tr("scheme %1").arg(key);
    for (const auto& s : jw::db::listSchemes(session_->project(), studyId))
      if (s.key == key) schemeName = s.name;
    const std::string base = jw::db::loadStudyJson(session_->project(), studyId).toStdString();
    const QByteArray resolved = QByteArray::fromStdString(jw::db::schemeStudyJson(base, key.toStdString()));
    const QString name = tr("%1 (copy)").arg(schemeName);
    const qint64 id = jw::db::addStudy(session_->project(), name, resolved,
                                       tr("scheme %1 of study %2, resolved, as a study of its own").arg(key).arg(studyId));
    log_->append(tr("Stored scheme %1 of study %2 as study %3 \"%4\"").arg(key).arg(studyId).arg(id).arg(name));
    openStoredStudy(id);
    return id;
  } catch (const std::exception& e) {
    log_->append(tr("Cannot duplicate scheme %1: %2").arg(key, QString::fromStdString(e.what())), LogPanel::Level::Error);
    return 0;
  }
}

void MainWindow::openStoredStudy(qint64 id) {
  if (!session_) return;
  QString name = tr("study %1").arg(id);
  for (const auto& s : jw::db::listItems(session_->project(), jw::db::ItemKind::Study))
    if (s.id == id) name = s.name;
  const QByteArray json = jw::db::loadStudyJson(session_->project(), id);
  refreshTree();
  // Select it in the tree: the form opens it, ready for edits.
  selectTreeItem(ProjectTreeModel::StudyKind, id);
  if (studyForm_->studyId() != id || !studyForm_->isEnabled()) {
    studyForm_->setEnabled(true);
    studyForm_->setStudy(id, name, json);
  }
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("studyDock"))) dock->raise();
}

bool MainWindow::selectTreeItem(int treeKind, qint64 id) {
  for (int g = 0; g < treeModel_->rowCount(); ++g) {
    QStandardItem* group = treeModel_->item(g);
    for (int r = 0; r < group->rowCount(); ++r) {
      QStandardItem* it = group->child(r);
      if (it->data(ProjectTreeModel::KindRole).toInt() == treeKind &&
          it->data(ProjectTreeModel::IdRole).toLongLong() == id) {
        tree_->setCurrentIndex(it->index());
        tree_->scrollTo(it->index());
        return true;
      }
    }
  }
  return false;
}

bool MainWindow::waitForComparison(int timeout_ms) {
  QElapsedTimer t;
  t.start();
  while (comparisonPending_ > 0 && t.elapsed() < timeout_ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  return comparisonPending_ == 0;
}

int MainWindow::runScheme(qint64 studyId, const QString& schemeKey, int cycles) {
  return enqueue(studyId, schemeKey, cycles, 0.0);
}

int MainWindow::predictWear(qint64 studyId, const QString& schemeKey, double hours) {
  return enqueue(studyId, schemeKey, 0, hours);
}

int MainWindow::enqueue(qint64 studyId, const QString& schemeKey, int cycles, double wearHours) {
  if (!session_) return -1;
  try {
    QString name = tr("scheme %1").arg(schemeKey);
    for (const auto& s : jw::db::listSchemes(session_->project(), studyId))
      if (s.key == schemeKey) name = s.name;
    if (wearHours > 0) name = tr("%1 + wear %2 h").arg(name).arg(wearHours);
    return queue_->enqueueScheme(studyId, schemeKey, name, cycles, wearHours);
  } catch (const std::exception& e) {
    log_->append(tr("Cannot queue scheme %1: %2").arg(schemeKey, QString::fromStdString(e.what())),
                 LogPanel::Level::Error);
    return -1;
  }
}

// The demo experiments take three synthetic-rig runs (a few seconds): on a
// worker with its own connection; the comparisons open when stored.
void MainWindow::addDemoExperiments() {
  if (!session_) return;
  const QString path = session_->path();
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  demoCancel_ = cancel;
  struct Out {
    std::vector<qint64> comparisons;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Out>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, path, cancel] {
    watcher->deleteLater();
    const Out o = watcher->result();
    if (cancel->load() || !session_ || session_->path() != path) return;
    if (!o.error.isEmpty()) {
      log_->append(tr("Demo experiments not added: %1").arg(o.error), LogPanel::Level::Error);
      emit demoReady(false);
      return;
    }
    log_->append(tr("Added the synthetic demo experiments (schemes 1-3, labelled synthetic) and %1 comparisons")
                     .arg(o.comparisons.size()));
    refreshTreeLater();
    // Scheme 2 (the uncoated clearance joint) is the one the paper discusses most.
    if (o.comparisons.size() >= 2) openComparison(o.comparisons[1]);
    else if (!o.comparisons.empty()) openComparison(o.comparisons.front());
    emit demoReady(true);
  });
  watcher->setFuture(QtConcurrent::run(&readPool_, [path, cancel]() -> Out {
    Out o;
    try {
      auto project = jw::db::Project::open(path);
      const auto studies = jw::db::listItems(*project, jw::db::ItemKind::Study);
      if (studies.empty()) throw std::runtime_error("the project has no study");
      std::vector<qint64> sims;
      for (const auto& s : jw::db::listItems(*project, jw::db::ItemKind::Simulation)) sims.push_back(s.id);
      const auto experiments = jw::db::addDemoExperiments(*project, studies.front().id, [cancel](const QString&) { return !cancel->load(); });
      o.comparisons = jw::db::addDemoComparisons(*project, experiments, sims);
    } catch (const std::exception& e) {
      o.error = QString::fromStdString(e.what());
    }
    return o;
  }));
}

std::vector<int> MainWindow::runAllSchemes(qint64 studyId, int cycles) {
  std::vector<int> rows;
  if (!session_) return rows;
  if (studyId == 0) studyId = firstStudyId();
  if (studyId == 0) return rows;
  for (const auto& s : jw::db::listSchemes(session_->project(), studyId))
    if (const int r = runScheme(studyId, s.key, cycles); r >= 0) rows.push_back(r);
  return rows;
}

void MainWindow::pollLive() {
  GuiStepTimer cost("pollLive");
  for (int r = 0; r < queue_->count(); ++r) {
    const RunJob& j = queue_->job(r);
    if (j.state != RunState::Running) continue;
    auto s = queue_->takeNewSamples(r);
    if (s.angle_deg.empty()) continue;
    comparison_->appendLive(j.simulationId, QStringLiteral("#%1 %2").arg(j.simulationId).arg(j.name),
                            schemeColour(j.schemeKey), s.angle_deg, s.accel_mps2, s.disp_m, s.vel_mps);
  }
}

void MainWindow::onRunFinished(int row, qint64 simulationId, RunState state) {
  GuiStepTimer cost("onRunFinished");
  const RunJob& j = queue_->job(row);
  // The last samples, then the stored run replaces the live curve.
  comparison_->removeLive(simulationId);
  const auto level = state == RunState::Failed ? LogPanel::Level::Error : LogPanel::Level::Info;
  log_->append(tr("Simulation %1 (%2) %3 after %4 s%5")
                   .arg(simulationId)
                   .arg(j.name, toString(state))
                   .arg(j.elapsed_s, 0, 'f', 2)
                   .arg(j.message.isEmpty() ? QString() : QStringLiteral(": ") + j.message),
               level);
  if (!session_) return;
  // The new project's last run: the demo experiments follow. After this run is shown
  // (below), so that showing it does not add it to the demo comparison the demo opens.
  const bool startDemo = demoRows_.erase(row) && demoRows_.empty();
  if (state != RunState::Done) {
    if (startDemo) addDemoExperiments();
    refreshTreeLater();
    return;
  }
  // A finished run replaces the shown run of the same study and scheme. Which one that is,
  // and the tree, are read on a worker; the GUI thread only applies what was read.
  const QString path = session_->path();
  std::vector<qint64> unknown{simulationId};
  for (qint64 id : selection_.simulationIds)
    if (!simulationSchemes_.count(id)) unknown.push_back(id);
  const int ticket = ++treeTicket_;
  struct Read {
    std::map<qint64, QString> schemes;  // "<study>|<scheme>", "" for a simulation that is gone
    ProjectOutline outline;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Read>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, ticket, path, simulationId, startDemo] {
    watcher->deleteLater();
    if (!session_ || session_->path() != path) return;
    const Read r = watcher->result();
    if (!r.error.isEmpty()) {
      log_->append(tr("Cannot read the project: %1").arg(r.error), LogPanel::Level::Error);
      if (startDemo) addDemoExperiments();
      return;
    }
    GuiStepTimer cost("finished run applied");
    for (const auto& [id, key] : r.schemes) simulationSchemes_[id] = key;
    const QString finished = simulationSchemes_[simulationId];
    if (!finished.isEmpty()) {  // (empty: the run is gone already; nothing to show)
      ComparisonSelection s = selection_;
      auto& v = s.simulationIds;
      v.erase(std::remove_if(v.begin(), v.end(),
                             [&](qint64 other) {
                               const auto it = simulationSchemes_.find(other);
                               if (it == simulationSchemes_.end()) return false;  // not read yet: kept
                               return it->second.isEmpty() || it->second == finished;
                             }),
              v.end());
      v.push_back(simulationId);  // appended: the chart adds one curve, redraws nothing
      selection_ = s;
      refreshComparison();
      saveViewSettings();
    }
    if (ticket == treeTicket_) applyOutline(r.outline);  // else a newer read is under way
    if (startDemo) addDemoExperiments();
  });
  watcher->setFuture(QtConcurrent::run(&readPool_, [path, unknown]() -> Read {
    yieldToGuiThread();
    Read r;
    try {
      auto project = jw::db::Project::open(path);
      for (qint64 id : unknown) {
        try {
          const auto info = jw::db::loadSimulation(*project, id);
          r.schemes[id] = QStringLiteral("%1|%2").arg(info.study_id).arg(info.scheme_key);
        } catch (const std::exception&) {
          r.schemes[id] = QString();
        }
      }
      r.outline = ProjectSession::readOutline(*project, path);
    } catch (const std::exception& e) {
      r.error = QString::fromStdString(e.what());
    }
    return r;
  }));
}

qint64 MainWindow::saveComparison(const QString& name) {
  if (!session_) return 0;
  const ComparisonData& d = comparison_->data();
  const QByteArray doc = jw::db::comparisonStatisticsDocument(d.rows, d.tableText.toStdString(),
                                                              accelerationChart()->visibleFrom_deg(),
                                                              accelerationChart()->visibleTo_deg(),
                                                              comparison_->tabs()->currentIndex());
  try {
    const qint64 id =
        jw::db::addComparison(session_->project(), name, selection_.experimentId, selection_.simulationIds, doc);
    log_->append(tr("Saved comparison %1 \"%2\"").arg(id).arg(name));
    currentComparisonId_ = id;
    refreshTree();
    return id;
  } catch (const std::exception& e) {
    log_->append(tr("Cannot save the comparison: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
    return 0;
  }
}

bool MainWindow::openComparison(qint64 id) {
  if (!session_) return false;
  try {
    const auto c = session_->loadComparison(id);
    ComparisonSelection s;
    s.experimentId = c.experimentId;
    s.simulationIds = c.simulationIds;
    setSelection(s);
    const QJsonObject view = QJsonDocument::fromJson(c.statisticsJson).object().value("view").toObject();
    if (!view.isEmpty()) {
      comparison_->setAngleRange(view.value("from_deg").toDouble(0.0), view.value("to_deg").toDouble(360.0));
      comparison_->tabs()->setCurrentIndex(view.value("tab").toInt(0));
    }
    currentComparisonId_ = id;
    log_->append(tr("Opened comparison %1").arg(id));
    return true;
  } catch (const std::exception& e) {
    log_->append(tr("Cannot open comparison %1: %2").arg(id).arg(QString::fromStdString(e.what())),
                 LogPanel::Level::Error);
    return false;
  }
}

qint64 MainWindow::newExperiment(const QString& name) {
  if (!session_) return 0;
  try {
    jw::db::ExperimentInfo setup;
    setup.name = name.isEmpty() ? tr("New experiment") : name;
    setup.date = QDate::currentDate().toString(Qt::ISODate);
    const qint64 id = jw::db::addExperiment(session_->project(), setup);
    refreshTree();
    experimentForm_->setExperiment(&session_->project(), id);
    experimentDock_->raise();
    log_->append(tr("Created experiment %1: fill in its setup, then import its files").arg(id));
    return id;
  } catch (const std::exception& e) {
    log_->append(tr("Cannot create the experiment: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
    return 0;
  }
}

bool MainWindow::exportReport(qint64 comparisonId, const QString& pdfPath, const QString& htmlPath, QString* error) {
  if (!session_ || comparisonId <= 0) {
    if (error) *error = tr("no stored comparison to export: save or open a comparison first");
    return false;
  }
  // The report renders its shell images with VTK on this thread; the 3D view's render
  // thread must not render at the same time (VTK's text rendering is shared).
  const VtkView::RenderPause pauseTheShellView;
  jw::report::ReportOptions opt;
  opt.pdfPath = pdfPath;
  opt.htmlPath = htmlPath;
  // The report draws its charts in this thread (Qt Charts); the dialog keeps the window
  // responsive and offers cancel, which leaves no file behind.
  QProgressDialog progress(tr("Exporting the report…"), tr("Cancel"), 0, 100, this);
  progress.setWindowModality(Qt::WindowModal);
  progress.setMinimumDuration(300);
  opt.progress = [&progress](double f, const QString& status) {
    progress.setLabelText(status);
    progress.setValue(static_cast<int>(100.0 * f));
    QCoreApplication::processEvents();
    return !progress.wasCanceled();
  };
  const auto out = jw::report::exportReport(session_->project(), comparisonId, opt);
  progress.reset();
  for (const QString& n : out.notes) log_->append(n);
  if (!out.ok) {
    const QString why = out.cancelled ? tr("report export cancelled; no file written") : out.error;
    log_->append(tr("Report of comparison %1 not written: %2").arg(comparisonId).arg(why),
                 out.cancelled ? LogPanel::Level::Info : LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
  log_->append(tr("Report of comparison %1 written: %2").arg(comparisonId).arg(out.written.join(QStringLiteral(", "))));
  return true;
}

void MainWindow::exportReportDialog(qint64 comparisonId) {
  if (comparisonId <= 0) comparisonId = currentComparisonId_;
  if (!session_ || comparisonId <= 0) {
    QMessageBox::information(this, tr("Export Report"),
                             tr("A report is made from a stored comparison. Save the comparison shown "
                                "(Simulation > Save Comparison) or open one from the project tree first."));
    return;
  }
  QString filter = tr("PDF report (*.pdf)");
  const QString path = QFileDialog::getSaveFileName(this, tr("Export Report"),
                                                    dialogFolder() + QStringLiteral("/report.pdf"),
                                                    tr("PDF report (*.pdf);;HTML report (*.html)"), &filter);
  if (path.isEmpty()) return;
  const bool html = path.endsWith(QStringLiteral(".html"), Qt::CaseInsensitive) ||
                    path.endsWith(QStringLiteral(".htm"), Qt::CaseInsensitive) || filter.contains(QStringLiteral("HTML"));
  QString error;
  if (!exportReport(comparisonId, html ? QString() : path, html ? path : QString(), &error) &&
      !error.contains(tr("cancelled")))
    QMessageBox::warning(this, tr("Export Report"), error);
}

bool MainWindow::importFiles(const QStringList& files, QString* error) {
  if (!session_) return false;
  try {
    showImported(jw::db::importMeasuredFiles(session_->project(), files));
    return true;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    log_->append(tr("Import failed, nothing stored: %1").arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
}

void MainWindow::importDialog(const QStringList& given) {
  if (!session_) return;
  QStringList files = given;
  if (files.isEmpty())
    files = QFileDialog::getOpenFileNames(this, tr("Import Measured Data"), dialogFolder(),
                                          tr("Rig data (*.csv *.txt *.mat);;All files (*)"));
  if (files.isEmpty()) return;
  // The dialog parses and stores on a worker (its own connection); here only the tree is refreshed.
  ImportDialog dialog(files, this, session_->path());
  if (dialog.exec() != QDialog::Accepted) return;
  showImported(dialog.report());
}

// What an import stored: its notes in the log, the tree refreshed, its first experiment shown.
void MainWindow::showImported(const jw::db::ImportReport& report) {
  for (const QString& n : report.notes) log_->append(n);
  log_->append(tr("Imported %1 trials and %2 wear measurements").arg(report.trials).arg(report.wear_measurements));
  ComparisonSelection s = selection_;
  if (!report.experiment_ids.empty()) s.experimentId = report.experiment_ids.front();
  refreshTree();
  setSelection(s);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (!e->mimeData()->hasUrls()) return;
  for (const QUrl& u : e->mimeData()->urls())
    if (!u.isLocalFile()) return;
  e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  QStringList files;
  for (const QUrl& u : e->mimeData()->urls()) files << u.toLocalFile();
  e->acceptProposedAction();
  // A project file dropped alone opens; anything else goes to the import preview.
  if (files.size() == 1 && files[0].endsWith(QStringLiteral(".jwdb"), Qt::CaseInsensitive)) {
    const QString path = files[0];
    QTimer::singleShot(0, this, [this, path] { openProjectAsking(path, false); });
    return;
  }
  // After the drop returns: the preview dialog is modal.
  QTimer::singleShot(0, this, [this, files] { importDialog(files); });
}

void MainWindow::closeEvent(QCloseEvent* e) {
  saveViewSettings();
  {
    QSettings st;
    st.setValue(QStringLiteral("window/geometry"), saveGeometry());
    st.setValue(QStringLiteral("window/state"), saveState());
  }
  QMainWindow::closeEvent(e);
}

void MainWindow::treeContextMenu(const QPoint& pos) {
  const QModelIndex idx = tree_->indexAt(pos);
  if (!idx.isValid() || !session_) return;
  const int kind = idx.data(ProjectTreeModel::KindRole).toInt();
  QMenu menu(this);
  if (kind == ProjectTreeModel::SchemeKind) {
    const qint64 studyId = idx.parent().data(ProjectTreeModel::IdRole).toLongLong();
    const QString key = idx.data(ProjectTreeModel::IdRole).toString();
    menu.addAction(tr("Run scheme"), this, [this, studyId, key] { runScheme(studyId, key); });
    menu.addAction(tr("Predict wear…"), this, [this, studyId, key] {
      bool ok = false;
      const double h = QInputDialog::getDouble(this, tr("Predict Wear"), tr("Running time at the driver's speed [h]:"),
                                               7.5, 0.01, 1000.0, 2, &ok);
      if (ok) predictWear(studyId, key, h);
    });
    menu.addAction(tr("Duplicate as new study"), this, [this, studyId, key] { duplicateSchemeAsStudy(studyId, key); });
    menu.addAction(tr("Run all schemes"), this, [this, studyId] { runAllSchemes(studyId); });
  } else if (kind == ProjectTreeModel::StudyKind) {
    const qint64 studyId = idx.data(ProjectTreeModel::IdRole).toLongLong();
    const QString name = idx.data().toString();
    menu.addAction(tr("Run all schemes"), this, [this, studyId] { runAllSchemes(studyId); });
    menu.addAction(tr("Duplicate study"), this, [this, studyId, name] {
      try {
        jw::db::addStudy(session_->project(), tr("%1 (copy)").arg(name), jw::db::loadStudyJson(session_->project(), studyId),
                         tr("duplicate of study %1").arg(studyId));
        refreshTree();
      } catch (const std::exception& e) {
        log_->append(QString::fromStdString(e.what()), LogPanel::Level::Error);
      }
    });
  } else if (kind == ProjectTreeModel::ComparisonKind) {
    const qint64 id = idx.data(ProjectTreeModel::IdRole).toLongLong();
    menu.addAction(tr("Open comparison"), this, [this, id] { openComparison(id); });
    menu.addAction(tr("Export report…"), this, [this, id] { exportReportDialog(id); });
  } else if (kind == ProjectTreeModel::SimulationKind) {
    const qint64 id = idx.data(ProjectTreeModel::IdRole).toLongLong();
    menu.addAction(tr("Show only this run"), this, [this, id] {
      ComparisonSelection s = selection_;
      s.simulationIds = {id};
      setSelection(s);
    });
  }
  if (auto* sweeps = findChild<SweepLauncher*>()) sweeps->addContextEntries(menu, idx);
  itemActions_->addContextEntries(menu, idx);
  if (!menu.isEmpty()) menu.exec(tree_->viewport()->mapToGlobal(pos));
}

namespace {
QString settingsGroup(const QString& path) {
  return QStringLiteral("projectViews/") + QString::number(qHash(QFileInfo(path).absoluteFilePath()), 16);
}

// View settings are written off the GUI thread (QSettings writes its file, under a lock
// file, on every save: 5-20 ms on a busy disk; a save follows every finished run and
// every zoom). The latest values of each group win; flushViewSettings() writes what is
// still pending, on the calling thread, before the settings are read.
struct SettingsWriter {
  std::mutex mutex;
  std::condition_variable idle;
  std::map<QString, QVariantMap> pending;  // group -> key -> value
  bool queued = false, writing = false;
};

SettingsWriter& settingsWriter() {
  static auto* w = new SettingsWriter;  // never destroyed: a writer may still run at exit
  return *w;
}

void writeSettingsGroups(const std::map<QString, QVariantMap>& groups) {
  if (groups.empty()) return;
  QSettings st;
  for (const auto& [group, values] : groups) {
    st.beginGroup(group);
    for (auto it = values.begin(); it != values.end(); ++it) st.setValue(it.key(), it.value());
    st.endGroup();
  }
}  // ~QSettings writes the file

void writeViewSettingsLater(const QString& group, QVariantMap values) {
  SettingsWriter& w = settingsWriter();
  {
    std::lock_guard lock(w.mutex);
    w.pending[group] = std::move(values);
    if (w.queued) return;
    w.queued = true;
  }
  QThreadPool::globalInstance()->start([] {
    SettingsWriter& w = settingsWriter();
    std::map<QString, QVariantMap> todo;
    {
      std::lock_guard lock(w.mutex);
      todo.swap(w.pending);
      w.queued = false;
      w.writing = true;
    }
    writeSettingsGroups(todo);
    {
      std::lock_guard lock(w.mutex);
      w.writing = false;
    }
    w.idle.notify_all();
  });
}

void flushViewSettings() {
  SettingsWriter& w = settingsWriter();
  std::map<QString, QVariantMap> todo;
  {
    std::unique_lock lock(w.mutex);
    w.idle.wait(lock, [&w] { return !w.writing; });
    todo.swap(w.pending);  // a writer still queued finds nothing left
  }
  writeSettingsGroups(todo);
}
}  // namespace

void MainWindow::saveViewSettings() const {
  if (!session_) return;
  QStringList sims;
  for (qint64 id : selection_.simulationIds) sims << QString::number(id);
  QVariantMap v;
  v.insert(QStringLiteral("path"), session_->path());
  v.insert(QStringLiteral("simulations"), sims);
  v.insert(QStringLiteral("experiment"), selection_.experimentId);
  v.insert(QStringLiteral("fromDeg"), accelerationChart()->visibleFrom_deg());
  v.insert(QStringLiteral("toDeg"), accelerationChart()->visibleTo_deg());
  v.insert(QStringLiteral("tab"), comparison_->tabs()->currentIndex());
  v.insert(QStringLiteral("splitter"), splitter_->saveState());
  writeViewSettingsLater(settingsGroup(session_->path()), std::move(v));
}

void MainWindow::restoreViewSettings() {
  flushViewSettings();  // what this or another window saved last
  QSettings st;
  st.beginGroup(settingsGroup(session_->path()));
  if (!st.contains("simulations")) {
    comparison_->resetZoom();
    return;
  }
  ComparisonSelection s;
  for (const QString& id : st.value("simulations").toStringList()) s.simulationIds.push_back(id.toLongLong());
  s.experimentId = st.value("experiment").toLongLong();
  selection_ = s;
  comparison_->setAngleRange(st.value("fromDeg", 0.0).toDouble(), st.value("toDeg", 360.0).toDouble());
  comparison_->tabs()->setCurrentIndex(st.value("tab", 0).toInt());
  splitter_->restoreState(st.value("splitter").toByteArray());
}

bool MainWindow::saveProjectAs(const QString& destination, QString* error) {
  QString why = tr("No project is open.");
  if (!session_ || !session_->saveCopyAs(destination, &why)) {
    log_->append(tr("Save As failed: %1").arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
  log_->append(tr("Saved a copy as %1").arg(destination));
  return openProject(destination, false, error);
}

QString MainWindow::dialogFolder() const {
  return session_ ? QFileInfo(session_->path()).absolutePath() : QString();
}

void MainWindow::newProjectDialog() {
  QString path = QFileDialog::getSaveFileName(this, tr("New Project"), dialogFolder(), kProjectFilter);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".jwdb");
  if (QFileInfo::exists(path)) {
    // The dialog asked to replace it; never delete the open project under our feet.
    if (session_ && QFileInfo(path).absoluteFilePath() == session_->path()) {
      QMessageBox::warning(this, tr("New Project"), tr("That project is open; choose another file name."));
      return;
    }
    if (!QFile::remove(path)) {
      QMessageBox::warning(this, tr("New Project"), tr("Cannot replace %1").arg(path));
      return;
    }
  }
  QString error;
  if (!openProject(path, true, &error)) QMessageBox::warning(this, tr("New Project"), error);
}

void MainWindow::openProjectDialog() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open Project"), dialogFolder(), kProjectFilter);
  if (!path.isEmpty()) openProjectAsking(path, false);
}

bool MainWindow::openProjectAsking(const QString& path, bool createIfMissing) {
  QString error;
  bool foreign = false;
  if (openProject(path, createIfMissing, &error, &foreign)) return true;
  if (foreign) return offerSchemaCleanup(path, error);
  QMessageBox::warning(this, tr("Open Project"), error);
  return false;
}

bool MainWindow::offerSchemaCleanup(const QString& path, const QString& why) {
  QMessageBox box(QMessageBox::Warning, tr("Open Project"),
                  tr("%1 holds database objects that JointWear did not make. They could run when the "
                     "project is next written, so it was not opened and nothing in it was changed.")
                      .arg(QFileInfo(path).fileName()),
                  QMessageBox::Cancel, this);
  box.setDetailedText(why);
  box.setInformativeText(tr("Remove them and open? A copy of the file as it is now is written first."));
  QPushButton* clean = box.addButton(tr("Remove Them and Open"), QMessageBox::AcceptRole);
  box.setDefaultButton(QMessageBox::Cancel);
  box.exec();
  if (box.clickedButton() != clean) return false;
  QString backup;
  try {
    backup = jw::db::Project::removeUnknownObjects(path);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Open Project"), QString::fromStdString(e.what()));
    return false;
  }
  log_->append(tr("Removed the objects JointWear did not make from %1; the file as it was is in %2")
                   .arg(path, backup));
  QString error;
  if (openProject(path, false, &error)) return true;
  QMessageBox::warning(this, tr("Open Project"), error);
  return false;
}

void MainWindow::restoreWindowLayout() {
  QSettings st;
  restoreGeometry(st.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(st.value(QStringLiteral("window/state")).toByteArray());
}

void MainWindow::saveAsDialog() {
  if (!session_) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Save Project As"), dialogFolder(), kProjectFilter);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".jwdb");
  QString error;
  if (!saveProjectAs(path, &error)) QMessageBox::warning(this, tr("Save As"), error);
}

void MainWindow::about() {
  QMessageBox::about(
      this, tr("About JointWear"),
      tr("<h3>JointWear %1</h3>"
         "<p>Dynamics and wear of a spatial slider-crank with a clearance spherical joint, "
         "compared with test-rig measurements.</p>"
         "<p>%2<br>Qt %3 · VTK %4</p>")
          .arg(QLatin1String(jw::kVersion), QLatin1String(jw::kEngineName), QLatin1String(qVersion()),
               QLatin1String(vtkVersion::GetVTKVersion())));
}

}  // namespace jw::ui
