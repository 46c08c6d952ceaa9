// The workbench's item menus on a real window: File > New Study from the blank
// template stores a study the tree shows and the Study dock opens; Delete (the key)
// asks, deletes, clears the dock, and Edit > Undo brings the study back (the undo
// steps end with the project); a bad study file is refused in a message box that
// names the file and the JSON path, nothing stored; File > Export Study writes the
// file the database would, and it imports back; F2 renames; the context menu's
// Delete… on an experiment that a comparison uses asks about the comparison, takes
// it along (no row refers to the experiment), clears the views, and undo/redo work.
#include <QApplication>
#include <QDockWidget>
#include <QFile>
#include <QInputDialog>
#include <QMenu>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeView>
#include <QUndoStack>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>

#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/item_edit.h"
#include "db/measured_import.h"
#include "db/project_items.h"
#include "db/simulation_store.h"
#include "db/study_files.h"
#include "ui/experiment_form.h"
#include "ui/gl_format.h"
#include "ui/item_actions.h"
#include "ui/log_panel.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/study_form.h"
#include "tests/ui/modal_watch.h"

using jw::db::ItemKind;
using jw::ui::ProjectTreeModel;

namespace {

using jw::testing::onNext;

QModelIndex treeItem(QAbstractItemModel* m, int kind, qint64 id) {
  for (int g = 0; g < m->rowCount(); ++g)
    for (int r = 0; r < m->rowCount(m->index(g, 0)); ++r) {
      const QModelIndex it = m->index(r, 0, m->index(g, 0));
      if (it.data(ProjectTreeModel::KindRole).toInt() == kind && it.data(ProjectTreeModel::IdRole).toLongLong() == id)
        return it;
    }
  return {};
}

int studiesInTree(QAbstractItemModel* m) {
  int n = 0;
  for (int r = 0; r < m->rowCount(m->index(0, 0)); ++r)
    n += m->index(r, 0, m->index(0, 0)).data(ProjectTreeModel::KindRole).toInt() == ProjectTreeModel::StudyKind;
  return n;
}

// Rows of any table whose foreign key points at row `id` of `table` (as the file's schema states its keys).
int rowsReferring(jw::db::Project& p, const QString& table, qint64 id) {
  int n = 0;
  QSqlQuery t(p.db());
  t.exec(QStringLiteral("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'"));
  while (t.next()) {
    const QString child = t.value(0).toString();
    QSqlQuery f(p.db());
    f.prepare(QStringLiteral("SELECT \"table\", \"from\" FROM pragma_foreign_key_list(?)"));
    f.addBindValue(child);
    f.exec();
    while (f.next()) {
      if (f.value(0).toString() != table) continue;
      QSqlQuery c(p.db());
      c.prepare(QStringLiteral("SELECT COUNT(*) FROM \"%1\" WHERE \"%2\" = ?").arg(child, f.value(1).toString()));
      c.addBindValue(id);
      c.exec();
      c.next();
      n += c.value(0).toInt();
    }
  }
  return n;
}

// One synthetic rig trial of scheme 2: 5 revolutions at 60 r/min, 720 samples per second.
QString writeTrial(const QString& dir) {
  const QString path = QDir(dir).filePath(QStringLiteral("rig_trial1.csv"));
  std::ofstream f(path.toStdString());
  f << "# rig: RSSP-1\n# scheme: 2\n# trial: 1\n# operator: test\n# date: 2026-12-01\n";
  f << "time_s,crank_angle_deg,accel_x[m/s^2]\n";
  f.precision(17);
  for (int i = 0; i <= 5 * 720; ++i) {
    const double theta = 2 * std::numbers::pi * i / 720.0;
    f << i / 720.0 << "," << std::fmod(i * 0.5, 360.0) << "," << 20.0 * std::cos(theta) + 0.3 * std::sin(7 * theta)
      << "\n";
  }
  return path;
}

}  // namespace

class TestItemMenus : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void newBlankStudyShowsInTreeDeleteAndUndo();
  void badStudyFileIsRefusedInAMessageBox();
  void exportedStudyImportsBack();
  void f2RenamesTheSelectedItem();
  void deletingAnExperimentTakesItsComparison();

 private:
  QTemporaryDir dir_;
  // A window on a new project holding the reference study only (no runs, no demo).
  std::unique_ptr<jw::ui::MainWindow> openFresh(const QString& name) {
    jw::db::createDefaultProject(dir_.filePath(name));
    return openExisting(dir_.filePath(name));
  }
  static std::unique_ptr<jw::ui::MainWindow> openExisting(const QString& path) {
    auto w = std::make_unique<jw::ui::MainWindow>();
    w->setAutoRunNewProjects(false);
    QString error;
    if (!w->openProject(path, false, &error)) qWarning("%s", qPrintable(error));
    return w;
  }
  // Shown, active, the Project dock in front and the tree focused: what a key press needs.
  static bool focusTree(jw::ui::MainWindow& w) {
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) return false;
    w.activateWindow();
    // A display without a window manager may not hand over the focus: then Qt is told.
    if (!QTest::qWaitForWindowActive(&w, 3000)) QApplication::setActiveWindow(&w);
    if (QApplication::activeWindow() != &w) return false;
    w.findChild<QDockWidget*>(QStringLiteral("projectDock"))->raise();
    w.projectTree()->setFocus();
    return QTest::qWaitFor([&] { return w.projectTree()->hasFocus(); }, 5000);
  }
  static QAction* action(jw::ui::MainWindow& w, const char* name) {
    QAction* a = w.findChild<QAction*>(QLatin1String(name));
    if (!a) qWarning("no action %s", name);
    return a;
  }
};

void TestItemMenus::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
}

void TestItemMenus::newBlankStudyShowsInTreeDeleteAndUndo() {
  auto w = openFresh(QStringLiteral("new.jwdb"));
  QVERIFY(w->session());
  jw::db::Project& p = w->session()->project();
  QAbstractItemModel* m = w->projectTree()->model();
  QCOMPARE(studiesInTree(m), 1);

  QAction* blank = action(*w, "newBlankStudyAction");
  QVERIFY(blank && blank->isEnabled());
  blank->trigger();
  const auto studies = jw::db::listItems(p, ItemKind::Study);
  QCOMPARE(studies.size(), std::size_t(2));
  const qint64 id = studies.back().id;
  QCOMPARE(jw::db::loadStudyJson(p, id), jw::db::blankStudyJson());
  QCOMPARE(studiesInTree(m), 2);
  const QModelIndex item = treeItem(m, ProjectTreeModel::StudyKind, id);
  QVERIFY(item.isValid());
  QCOMPARE(item.data().toString(), studies.back().name);
  QCOMPARE(w->projectTree()->currentIndex(), item);  // selected ...
  QCOMPARE(w->studyForm()->studyId(), id);            // ... and open in the Study dock

  // The Delete key on it: asked with its name (no runs: a plain Delete), then gone.
  QVERIFY(focusTree(*w));
  QCOMPARE(w->projectTree()->currentIndex(), treeItem(m, ProjectTreeModel::StudyKind, id));
  QString asked;
  auto box = onNext<QMessageBox>([&](QMessageBox* b) {
    asked = b->text();
    if (auto* yes = b->findChild<QPushButton*>(QStringLiteral("confirmDelete"))) yes->click();
    else b->reject();
  });
  QTest::keyClick(w->projectTree(), Qt::Key_Delete);
  QVERIFY(box->seen);
  QVERIFY2(asked.contains(studies.back().name), qPrintable(asked));
  QCOMPARE(jw::db::listItems(p, ItemKind::Study).size(), std::size_t(1));
  QVERIFY(!treeItem(m, ProjectTreeModel::StudyKind, id).isValid());
  QVERIFY(!w->studyForm()->isEnabled());  // it showed the study deleted

  // Edit > Undo: the same study, same id, in the tree and the dock again.
  QAction* undo = action(*w, "undoDeleteAction");
  QVERIFY(undo && undo->isEnabled());
  QVERIFY2(undo->text().contains(QStringLiteral("delete study")), qPrintable(undo->text()));
  undo->trigger();
  QCOMPARE(jw::db::listItems(p, ItemKind::Study).back().id, id);
  QCOMPARE(jw::db::loadStudyJson(p, id), jw::db::blankStudyJson());
  QVERIFY(treeItem(m, ProjectTreeModel::StudyKind, id).isValid());
  QVERIFY(w->studyForm()->isEnabled());
  QCOMPARE(w->studyForm()->studyId(), id);

  // Another project: the undo steps of this one are gone.
  QVERIFY(w->itemActions()->undoStack()->canRedo());
  jw::db::createDefaultProject(dir_.filePath(QStringLiteral("other.jwdb")));
  QVERIFY(w->openProject(dir_.filePath(QStringLiteral("other.jwdb")), false));
  QCOMPARE(w->itemActions()->undoStack()->count(), 0);
  QVERIFY(!undo->isEnabled());
}

void TestItemMenus::badStudyFileIsRefusedInAMessageBox() {
  auto w = openFresh(QStringLiteral("bad.jwdb"));
  QVERIFY(w->session());
  jw::db::Project& p = w->session()->project();
  nlohmann::json doc = nlohmann::json::parse(jw::db::studyTemplateJson(jw::db::StudyTemplate::Reference).toStdString());
  doc["joints"]["C"]["radial_clearance_m"] = -1;
  const QString bad = dir_.filePath(QStringLiteral("bad-rig.json"));
  std::ofstream(bad.toStdString()) << doc.dump(2);

  w->itemActions()->chooseStudyFile = [&](const QString&, const QString&, bool save) { return save ? QString() : bad; };
  QString shown;
  auto box = onNext<QMessageBox>([&](QMessageBox* b) {
    shown = b->text();
    b->accept();
  });
  QAction* import = action(*w, "importStudyAction");
  QVERIFY(import);
  import->trigger();
  QVERIFY(box->seen);
  QVERIFY2(shown.contains(QStringLiteral("bad-rig.json")) && shown.contains(QStringLiteral("/joints/C/radial_clearance_m")),
           qPrintable(shown));
  QVERIFY(w->logPanel()->text()->toPlainText().contains(shown));
  QCOMPARE(jw::db::listItems(p, ItemKind::Study).size(), std::size_t(1));  // nothing stored
  QCOMPARE(studiesInTree(w->projectTree()->model()), 1);
}

void TestItemMenus::exportedStudyImportsBack() {
  auto w = openFresh(QStringLiteral("export.jwdb"));
  QVERIFY(w->session());
  jw::db::Project& p = w->session()->project();
  QAbstractItemModel* m = w->projectTree()->model();
  const qint64 study = jw::db::listItems(p, ItemKind::Study).front().id;

  // Enabled only while a study is selected.
  QAction* exportAct = action(*w, "exportStudyAction");
  QVERIFY(exportAct);
  w->projectTree()->setCurrentIndex(m->index(0, 0));  // the "Studies" group
  QVERIFY(!exportAct->isEnabled());
  w->projectTree()->setCurrentIndex(treeItem(m, ProjectTreeModel::StudyKind, study));
  QVERIFY(exportAct->isEnabled());

  QString chosen = dir_.filePath(QStringLiteral("exported"));  // no suffix: ".json" is added
  w->itemActions()->chooseStudyFile = [&](const QString&, const QString&, bool) { return chosen; };
  auto unexpected = onNext<QDialog>([](QDialog* d) { d->reject(); });
  exportAct->trigger();
  QFile f(chosen + QStringLiteral(".json"));
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QByteArray written = f.readAll();
  QCOMPARE(written, jw::db::exportStudyJson(p, study));

  chosen = f.fileName();
  action(*w, "importStudyAction")->trigger();
  unexpected->cancelled = true;
  QVERIFY(!unexpected->seen);  // no error box
  const auto studies = jw::db::listItems(p, ItemKind::Study);
  QCOMPARE(studies.size(), std::size_t(2));
  const qint64 imported = studies.back().id;
  QCOMPARE(jw::db::exportStudyJson(p, imported), written);
  QVERIFY(treeItem(m, ProjectTreeModel::StudyKind, imported).isValid());
  QCOMPARE(w->studyForm()->studyId(), imported);
}

void TestItemMenus::f2RenamesTheSelectedItem() {
  auto w = openFresh(QStringLiteral("rename.jwdb"));
  QVERIFY(w->session());
  jw::db::Project& p = w->session()->project();
  QAbstractItemModel* m = w->projectTree()->model();
  const auto before = jw::db::listItems(p, ItemKind::Study).front();
  w->projectTree()->setCurrentIndex(treeItem(m, ProjectTreeModel::StudyKind, before.id));
  QVERIFY(focusTree(*w));

  QString offered;
  auto dialog = onNext<QInputDialog>([&](QInputDialog* d) {
    offered = d->textValue();
    d->setTextValue(QStringLiteral("  Rig in hall 3 "));
    d->accept();
  });
  QTest::keyClick(w->projectTree(), Qt::Key_F2);
  QVERIFY(dialog->seen);
  QCOMPARE(offered, before.name);  // the current name to edit
  QCOMPARE(jw::db::listItems(p, ItemKind::Study).front().name, QStringLiteral("Rig in hall 3"));
  const QModelIndex item = treeItem(m, ProjectTreeModel::StudyKind, before.id);
  QCOMPARE(item.data().toString(), QStringLiteral("Rig in hall 3"));
  QCOMPARE(w->projectTree()->currentIndex(), item);  // still selected after the refresh
}

void TestItemMenus::deletingAnExperimentTakesItsComparison() {
  // A small project: one short run, one synthetic rig experiment, a comparison of the two.
  const QString path = dir_.filePath(QStringLiteral("delete.jwdb"));
  qint64 sim = 0, experiment = 0, comparison = 0;
  {
    const qint64 study = jw::db::createDefaultProject(path);
    auto p = jw::db::Project::open(path);
    jw::db::RunOverrides quick;
    quick.cycles = 1;
    quick.settling_cycles = 1;
    sim = jw::db::queueScheme(*p, study, QStringLiteral("2"), quick);
    QVERIFY(jw::db::executeSimulation(*p, sim).status == jw::db::SimulationStatus::Done);
    const auto rep = jw::db::importMeasuredFiles(*p, {writeTrial(dir_.path())});
    QCOMPARE(rep.experiment_ids.size(), std::size_t(1));
    experiment = rep.experiment_ids.front();
    comparison = jw::db::addComparison(*p, QStringLiteral("rig vs run"), experiment, {sim}, "{}");
  }
  auto w = openExisting(path);
  QVERIFY(w->session());
  jw::db::Project& p = w->session()->project();
  QAbstractItemModel* m = w->projectTree()->model();
  QVERIFY(w->openComparison(comparison));
  QVERIFY(w->waitForComparison());
  QCOMPARE(w->selection().experimentId, experiment);
  const QString question = jw::db::deleteDependents(p, ItemKind::Experiment, experiment);
  QVERIFY(!question.isEmpty());

  // The context menu of the experiment, Delete…, then the box's "Delete With Its Comparisons".
  w->show();
  QVERIFY(QTest::qWaitForWindowExposed(w.get()));
  w->findChild<QDockWidget*>(QStringLiteral("projectDock"))->raise();
  const QModelIndex item = treeItem(m, ProjectTreeModel::ExperimentKind, experiment);
  QVERIFY(item.isValid());
  w->projectTree()->setCurrentIndex(item);
  QCOMPARE(w->experimentForm()->experimentId(), experiment);
  QStringList entries;
  auto menu = onNext<QMenu>([&](QMenu* popup) {
    QAction* del = nullptr;
    for (QAction* a : popup->actions()) {
      entries << a->text();
      if (a->objectName() == QLatin1String("deleteItemAction")) del = a;
    }
    if (!del) {
      popup->close();
      return;
    }
    popup->setActiveAction(del);
    QTest::keyClick(popup, Qt::Key_Return);
  });
  QString informative, button;
  auto box = onNext<QMessageBox>([&](QMessageBox* b) {
    informative = b->informativeText();
    auto* yes = b->findChild<QPushButton*>(QStringLiteral("confirmDelete"));
    if (!yes) {
      b->reject();
      return;
    }
    button = yes->text();
    yes->click();
  });
  QTest::qWait(100);  // the raised dock laid out
  QVERIFY(w->projectTree()->isVisible());
  const QRect r = w->projectTree()->visualRect(item);
  QCOMPARE(w->projectTree()->indexAt(r.center()), item);
  emit w->projectTree()->customContextMenuRequested(r.center());
  QVERIFY(QTest::qWaitFor([&] { return box->seen || (menu->seen && entries.isEmpty()); }, 15000));
  QVERIFY2(menu->seen && entries.contains(QStringLiteral("&Rename…")), qPrintable(entries.join(", ")));
  QVERIFY(box->seen);
  QVERIFY2(informative.contains(question), qPrintable(informative));
  QCOMPARE(button, QStringLiteral("Delete With Its Comparisons"));

  // Gone with its comparison; no row refers to it; the run stays.
  QVERIFY(jw::db::listItems(p, ItemKind::Experiment).empty());
  QVERIFY(jw::db::listItems(p, ItemKind::Comparison).empty());
  QCOMPARE(rowsReferring(p, QStringLiteral("experiments"), experiment), 0);
  QCOMPARE(rowsReferring(p, QStringLiteral("comparisons"), comparison), 0);
  QCOMPARE(jw::db::listItems(p, ItemKind::Simulation).size(), std::size_t(1));
  QVERIFY(!treeItem(m, ProjectTreeModel::ExperimentKind, experiment).isValid());
  QVERIFY(!treeItem(m, ProjectTreeModel::ComparisonKind, comparison).isValid());
  // Nothing shown refers to it.
  QCOMPARE(w->selection().experimentId, qint64(0));
  QCOMPARE(w->currentComparisonId(), qint64(0));
  QCOMPARE(w->experimentForm()->experimentId(), qint64(0));
  QVERIFY(w->waitForComparison());

  // Undo: both back as they were; redo: both gone again.
  QAction* undo = action(*w, "undoDeleteAction");
  QVERIFY2(undo->text().contains(QStringLiteral("delete experiment")), qPrintable(undo->text()));
  undo->trigger();
  QCOMPARE(jw::db::listItems(p, ItemKind::Experiment).size(), std::size_t(1));
  QCOMPARE(jw::db::listItems(p, ItemKind::Comparison).size(), std::size_t(1));
  QCOMPARE(jw::db::comparisonSimulations(p, comparison), std::vector<qint64>{sim});
  QVERIFY(treeItem(m, ProjectTreeModel::ExperimentKind, experiment).isValid());
  QVERIFY(treeItem(m, ProjectTreeModel::ComparisonKind, comparison).isValid());
  action(*w, "redoDeleteAction")->trigger();
  QVERIFY(jw::db::listItems(p, ItemKind::Experiment).empty());
  QVERIFY(jw::db::listItems(p, ItemKind::Comparison).empty());
  QVERIFY(!treeItem(m, ProjectTreeModel::ExperimentKind, experiment).isValid());
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_item_menus");
  QApplication app(argc, argv);
  TestItemMenus t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_item_menus.moc"
