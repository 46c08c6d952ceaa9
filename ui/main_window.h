#pragma once
// The workbench window: project tree (left dock), chart and 3D view side by side
// (centre), log and progress (bottom dock), File/View/Help menus and a status bar.
#include <QMainWindow>

#include <memory>

class QLabel;
class QMenu;
class QSplitter;
class QTreeView;

namespace jw::ui {

class AccelerationChart;
class LogPanel;
class ProjectSession;
class ProjectTreeModel;
class VtkView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens (or, with createIfMissing, creates) a project and shows it. On failure the
  // current project stays open, the log says why, and `error` is set. No dialogs.
  bool openProject(const QString& path, bool createIfMissing, QString* error = nullptr);
  // Save As without dialogs: copies the project to `destination`, then opens the copy.
  bool saveProjectAs(const QString& destination, QString* error = nullptr);

  const ProjectSession* session() const { return session_.get(); }
  AccelerationChart* accelerationChart() const { return chart_; }
  VtkView* shellView() const { return shellView_; }
  QTreeView* projectTree() const { return tree_; }
  LogPanel* logPanel() const { return log_; }
  QSplitter* centralSplitter() const { return splitter_; }

 public slots:
  void newProjectDialog();
  void openProjectDialog();
  void saveAsDialog();
  void about();

 private:
  void buildMenus();
  void rebuildRecentMenu();
  void showProject();
  QString dialogFolder() const;

  std::unique_ptr<ProjectSession> session_;
  ProjectTreeModel* treeModel_ = nullptr;
  QTreeView* tree_ = nullptr;
  QSplitter* splitter_ = nullptr;
  AccelerationChart* chart_ = nullptr;
  VtkView* shellView_ = nullptr;
  LogPanel* log_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QLabel* projectLabel_ = nullptr;
};

}  // namespace jw::ui
