#include "ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QTreeView>

#include <numbers>

#include <vtkPolyData.h>
#include <vtkVersion.h>

#include "jw/version.h"
#include "ui/acceleration_chart.h"
#include "ui/log_panel.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/recent_projects.h"
#include "ui/reference_curves.h"
#include "ui/shell_surface.h"
#include "ui/vtk_view.h"

namespace jw::ui {

namespace {
const QString kProjectFilter = QObject::tr("JointWear projects (*.jwdb);;All files (*)");
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("JointWear"));
  setObjectName(QStringLiteral("MainWindow"));
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);

  chart_ = new AccelerationChart;
  chart_->setObjectName(QStringLiteral("accelerationChart"));
  shellView_ = new VtkView;
  shellView_->setObjectName(QStringLiteral("shellView"));
  splitter_ = new QSplitter(Qt::Horizontal);
  splitter_->setObjectName(QStringLiteral("centralSplitter"));
  splitter_->setChildrenCollapsible(false);
  splitter_->addWidget(chart_);
  splitter_->addWidget(shellView_);
  splitter_->setStretchFactor(0, 1);
  splitter_->setStretchFactor(1, 1);
  setCentralWidget(splitter_);

  treeModel_ = new ProjectTreeModel(this);
  tree_ = new QTreeView;
  tree_->setObjectName(QStringLiteral("projectTree"));
  tree_->setModel(treeModel_);
  tree_->setHeaderHidden(false);
  tree_->header()->setStretchLastSection(true);
  tree_->setUniformRowHeights(true);
  tree_->setAnimated(true);
  auto* treeDock = new QDockWidget(tr("Project"), this);
  treeDock->setObjectName(QStringLiteral("projectDock"));
  treeDock->setWidget(tree_);
  treeDock->setAllowedAreas(Qt::LeftDockWidgetArea | Qt::RightDockWidgetArea);
  addDockWidget(Qt::LeftDockWidgetArea, treeDock);

  log_ = new LogPanel;
  log_->setObjectName(QStringLiteral("logPanel"));
  auto* logDock = new QDockWidget(tr("Log"), this);
  logDock->setObjectName(QStringLiteral("logDock"));
  logDock->setWidget(log_);
  logDock->setAllowedAreas(Qt::BottomDockWidgetArea | Qt::TopDockWidgetArea);
  addDockWidget(Qt::BottomDockWidgetArea, logDock);

  projectLabel_ = new QLabel;
  projectLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  statusBar()->addPermanentWidget(projectLabel_);

  buildMenus();
  resize(1440, 900);
  resizeDocks({treeDock}, {320}, Qt::Horizontal);
  resizeDocks({logDock}, {150}, Qt::Vertical);

  connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this, [this](const QModelIndex& idx) {
    if (idx.isValid()) statusBar()->showMessage(idx.data(Qt::ToolTipRole).toString().isEmpty()
                                                    ? idx.data().toString()
                                                    : idx.data(Qt::ToolTipRole).toString(), 8000);
  });

  log_->append(tr("JointWear %1 (Qt %2, VTK %3)").arg(QLatin1String(jw::kVersion), QLatin1String(qVersion()),
                                                      QLatin1String(vtkVersion::GetVTKVersion())));
  statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() = default;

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
  QAction* quitAct = file->addAction(tr("&Quit"), this, &QWidget::close);
  quitAct->setShortcut(QKeySequence::Quit);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view->addAction(dock->toggleViewAction());
  view->addSeparator();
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

bool MainWindow::openProject(const QString& path, bool createIfMissing, QString* error) {
  QString why;
  const bool existed = QFileInfo::exists(path);
  auto next = ProjectSession::open(path, createIfMissing, &why);
  if (!next) {
    log_->append(why, LogPanel::Level::Error);
    statusBar()->showMessage(tr("Could not open %1").arg(path), 8000);
    if (error) *error = why;
    return false;
  }
  session_ = std::move(next);
  addRecentProject(session_->path());
  log_->append(existed ? tr("Opened project %1").arg(session_->path())
                       : tr("Created project %1 with the reference study").arg(session_->path()));
  showProject();
  return true;
}

void MainWindow::showProject() {
  ProjectOutline outline;
  try {
    outline = session_->outline();
  } catch (const std::exception& e) {
    log_->append(tr("Cannot read the project: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
  }
  treeModel_->setOutline(outline);
  tree_->expandAll();

  const QString name = QFileInfo(session_->path()).fileName();
  setWindowTitle(tr("%1 — JointWear").arg(name));
  setWindowFilePath(session_->path());
  projectLabel_->setText(session_->path());

  // The first study drives what is shown until simulations exist.
  const StudyOutline* study = outline.studies.empty() ? nullptr : &outline.studies.front();
  const double rpm = study && study->crankSpeed_rpm > 0 ? study->crankSpeed_rpm : 60.0;
  const double omega_radps = rpm * 2.0 * std::numbers::pi / 60.0;
  chart_->clearCurves();
  // The closed form's default geometry is the reference platform's.
  chart_->addCurve(idealAccelerationCurve(jw::rssp::RsspGeometry{}, omega_radps));
  chart_->setTitle(tr("Slider acceleration — %1, %2 r/min")
                       .arg(study ? study->study.name : tr("reference platform"))
                       .arg(rpm, 0, 'g', 4));

  const double radius_m = study && study->shellRadius_m > 0 ? study->shellRadius_m : 0.01025;
  shellView_->setSurface(makeShellSurface(radius_m), kPlaceholderScalarName,
                         tr("z [µm]"));
  shellView_->setCaption(tr("Socket shell of joint C, inner radius %1 mm\n"
                            "PLACEHOLDER colouring: shell z coordinate in µm, not wear\n(no wear map computed yet)")
                             .arg(radius_m * 1e3, 0, 'f', 2));
  log_->append(tr("%1 studies, %2 experiments, %3 simulations, %4 comparisons")
                   .arg(outline.studies.size())
                   .arg(outline.experiments.size())
                   .arg(outline.simulations.size())
                   .arg(outline.comparisons.size()));
  statusBar()->showMessage(tr("Project %1 open").arg(name), 5000);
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
  if (path.isEmpty()) return;
  QString error;
  if (!openProject(path, false, &error)) QMessageBox::warning(this, tr("Open Project"), error);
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
