// A sweep set up and run from the workbench: Simulation > New Sweep… opens the
// setup dialog; clearance (2 values) x friction (2 values), full factorial, one
// settling and one recorded cycle, is entered through its widgets and run. Its 4
// runs are jobs of the run queue (and rows of the run panel); the project then
// holds one sweep with 4 done runs whose stored parameters are the 4 combinations
// (read back by SQL), each linked to a done simulation, and the Sweeps tab shows
// the 4 runs.
//
// Cancel All on a running sweep: runs not finished are not stored (pending, no
// simulation); the context menu's Resume sweep then runs only those, and every
// run ends stored exactly once.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <map>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "ui/gl_format.h"
#include "ui/item_actions.h"
#include "ui/main_window.h"
#include "ui/project_tree_model.h"
#include "ui/run_queue.h"
#include "ui/sweep_launcher.h"
#include "ui/sweep_setup_dialog.h"
#include "ui/sweep_view.h"

using json = nlohmann::json;
using jw::ui::RunState;

namespace {

// Clearance x friction, 2 x 2, full factorial, scheme 2: the setup of both tests.
bool fillTwoByTwo(jw::ui::SweepSetupDialog* d, const QString& name, int cycles, int settling) {
  d->nameEdit()->setText(name);
  d->schemeCombo()->setCurrentIndex(d->schemeCombo()->findData(2));
  d->designCombo()->setCurrentIndex(d->designCombo()->findData(QStringLiteral("full_factorial")));
  d->cyclesSpin()->setValue(cycles);
  d->settlingSpin()->setValue(settling);
  auto vary = [&](const QString& ptr, const QString& values) {
    const int r = d->rowOf(ptr);
    if (r < 0) return false;
    d->parameterTable()->item(r, jw::ui::SweepSetupDialog::UseColumn)->setCheckState(Qt::Checked);
    d->parameterTable()->item(r, jw::ui::SweepSetupDialog::ValuesColumn)->setText(values);
    return true;
  };
  return vary("/joints/C/radial_clearance_m", "0.0002, 0.0003") && vary("/joints/C/friction/coefficient", "0.1, 0.2");
}

// The queue rows of a sweep's runs, by their job name ("sweep <name> run k/N").
std::vector<int> sweepJobs(const jw::ui::RunQueue& q, const QString& name) {
  std::vector<int> rows;
  for (int r = 0; r < q.count(); ++r)
    if (q.job(r).name.startsWith(QStringLiteral("sweep %1 run ").arg(name))) rows.push_back(r);
  return rows;
}

int runIndexOf(const jw::ui::RunJob& j) {  // "… run k/N" -> k - 1
  return j.name.section(' ', -1).section('/', 0, 0).toInt() - 1;
}

QModelIndex findInTree(const QAbstractItemModel* m, int kind, qint64 id, const QModelIndex& parent = {}) {
  for (int r = 0; r < m->rowCount(parent); ++r) {
    const QModelIndex i = m->index(r, 0, parent);
    if (i.data(jw::ui::ProjectTreeModel::KindRole).toInt() == kind && i.data(jw::ui::ProjectTreeModel::IdRole).toLongLong() == id)
      return i;
    if (const QModelIndex c = findInTree(m, kind, id, i); c.isValid()) return c;
  }
  return {};
}

struct StoredRuns {
  std::map<int, QString> status;  // run index -> sweep_runs.status
  int linked = 0;                 // runs linked to a simulation
  int distinctSimulations = 0;
  int taggedSimulations = 0;      // simulations of the sweep, linked or not
};

StoredRuns readRuns(const QString& path, qint64 sweepId) {  // by SQL, not through the store
  StoredRuns out;
  auto p = jw::db::Project::open(path);
  QSqlQuery q(p->db());
  q.prepare("SELECT run_index, status, simulation_id FROM sweep_runs WHERE sweep_id = ?");
  q.addBindValue(sweepId);
  q.exec();
  std::set<qint64> sims;
  while (q.next()) {
    out.status[q.value(0).toInt()] = q.value(1).toString();
    if (!q.value(2).isNull()) {
      ++out.linked;
      sims.insert(q.value(2).toLongLong());
    }
  }
  out.distinctSimulations = static_cast<int>(sims.size());
  QSqlQuery t(p->db());
  t.prepare("SELECT count(*) FROM simulations WHERE json_extract(solver_settings_json, '$.sweep_id') = ?");
  t.addBindValue(sweepId);
  if (t.exec() && t.next()) out.taggedSimulations = t.value(0).toInt();
  return out;
}

}  // namespace

class TestSweepGui : public QObject {
  Q_OBJECT
 private slots:
  void sweepFromTheDialogRunsAndIsStored();
  void cancelAllStopsARunningSweepAndResumeCompletesIt();
};

void TestSweepGui::sweepFromTheDialogRunsAndIsStored() {
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  QStandardPaths::setTestModeEnabled(true);
  const QString path = dir.filePath("gui-sweep.jwdb");
  jw::db::createDefaultProject(path);
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(path, false));
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  auto* launcher = w.findChild<jw::ui::SweepLauncher*>();
  QVERIFY(launcher);
  QAction* act = w.findChild<QAction*>(QStringLiteral("newSweepAction"));
  QVERIFY(act);

  // The dialog is modal: fill it from the event loop it runs.
  bool filled = false;
  QString why;
  QTimer::singleShot(200, this, [&] {
    auto* d = qobject_cast<jw::ui::SweepSetupDialog*>(QApplication::activeModalWidget());
    if (!d) return;
    if (!fillTwoByTwo(d, QStringLiteral("gui sweep"), 1, 1)) {
      d->reject();
      return;
    }
    d->sweepDocument(&why);
    filled = true;
    d->accept();
  });
  QSignalSpy finished(launcher, &jw::ui::SweepLauncher::sweepFinished);
  act->trigger();
  QVERIFY2(filled, qPrintable(why));
  QVERIFY2(why.isEmpty(), qPrintable(why));
  // The runs are jobs of the run queue, shown in the run panel.
  const auto jobs = sweepJobs(*w.runQueue(), QStringLiteral("gui sweep"));
  QCOMPARE(jobs.size(), std::size_t(4));
  std::set<QString> names;
  for (int r : jobs) names.insert(w.runQueue()->job(r).name);
  QVERIFY(names == (std::set<QString>{"sweep gui sweep run 1/4", "sweep gui sweep run 2/4", "sweep gui sweep run 3/4",
                                      "sweep gui sweep run 4/4"}));
  auto* runTable = w.findChild<QTableWidget*>(QStringLiteral("runTable"));
  QVERIFY(runTable);
  QCOMPARE(runTable->rowCount(), w.runQueue()->count());
  QVERIFY(finished.wait(180000) || finished.count() == 1);
  for (int r : jobs) QCOMPARE(jw::ui::toString(w.runQueue()->job(r).state), jw::ui::toString(RunState::Done));
  const qint64 sweepId = finished.at(0).at(0).toLongLong();

  {  // What the database holds, read by SQL (not through the store or the view).
    auto p = jw::db::Project::open(path);
    QSqlQuery n(p->db());
    QVERIFY(n.exec("SELECT count(*) FROM sweeps") && n.next());
    QCOMPARE(n.value(0).toInt(), 1);
    QSqlQuery q(p->db());
    q.prepare("SELECT r.status, r.parameters_json, s.status FROM sweep_runs r LEFT JOIN simulations s ON s.id = r.simulation_id "
              "WHERE r.sweep_id = ? ORDER BY r.run_index");
    q.addBindValue(sweepId);
    QVERIFY(q.exec());
    std::set<std::pair<double, double>> combos;
    int runs = 0;
    while (q.next()) {
      ++runs;
      QCOMPARE(q.value(0).toString(), QStringLiteral("done"));
      QCOMPARE(q.value(2).toString(), QStringLiteral("done"));
      const json params = json::parse(q.value(1).toString().toStdString());
      combos.insert({params.at("radial_clearance_m").get<double>(), params.at("coefficient").get<double>()});
    }
    QCOMPARE(runs, 4);
    const std::set<std::pair<double, double>> want{{0.0002, 0.1}, {0.0002, 0.2}, {0.0003, 0.1}, {0.0003, 0.2}};
    QVERIFY(combos == want);
  }

  // The Sweeps tab shows the sweep's 4 runs once its last refresh is drawn.
  QTRY_COMPARE_WITH_TIMEOUT(w.sweepView()->table().sweep_id, sweepId, 10000);
  QTRY_COMPARE_WITH_TIMEOUT(w.sweepView()->model()->rowCount(), 4, 10000);
  auto doneRows = [&] {
    int done = 0;
    for (const auto& r : w.sweepView()->table().rows) done += r.status == "done";
    return done;
  };
  QTRY_COMPARE_WITH_TIMEOUT(doneRows(), 4, 10000);
}

void TestSweepGui::cancelAllStopsARunningSweepAndResumeCompletesIt() {
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  QStandardPaths::setTestModeEnabled(true);
  const QString path = dir.filePath("gui-sweep-cancel.jwdb");
  jw::db::createDefaultProject(path);
  json studyDoc;
  {
    auto p = jw::db::Project::open(path);
    const qint64 study = jw::db::listItems(*p, jw::db::ItemKind::Study).at(0).id;
    studyDoc = json::parse(jw::db::loadStudyJson(*p, study).toStdString());
  }
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(path, false));
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  auto* launcher = w.findChild<jw::ui::SweepLauncher*>();
  QVERIFY(launcher);
  jw::ui::RunQueue& queue = *w.runQueue();

  // Runs long enough to be cancelled while they run.
  jw::ui::SweepSetupDialog d(studyDoc, QStringLiteral("study"));
  QVERIFY(fillTwoByTwo(&d, QStringLiteral("long sweep"), 8, 2));
  QString why;
  const json doc = d.sweepDocument(&why);
  QVERIFY2(why.isEmpty(), qPrintable(why));
  QSignalSpy finished(launcher, &jw::ui::SweepLauncher::sweepFinished);
  const qint64 sweepId = launcher->start(doc);
  QVERIFY(sweepId > 0);
  QCOMPARE(sweepJobs(queue, "long sweep").size(), std::size_t(4));

  // A run under way (progress reported), then the run panel's Cancel all.
  auto running = [&] {
    for (int r : sweepJobs(queue, "long sweep"))
      if (queue.job(r).state == RunState::Running && queue.job(r).fraction > 0) return true;
    return false;
  };
  QTRY_VERIFY_WITH_TIMEOUT(running(), 60000);
  // Its rows are not deleted under its running jobs.
  QVERIFY(!w.itemActions()->remove(jw::db::ItemKind::Sweep, sweepId, true, &why));
  QVERIFY2(why.contains("runs in the queue"), qPrintable(why));
  why.clear();
  auto* cancelAll = w.findChild<QPushButton*>(QStringLiteral("cancelAllRuns"));
  QVERIFY(cancelAll);
  QTest::mouseClick(cancelAll, Qt::LeftButton);
  QVERIFY(finished.wait(60000) || finished.count() == 1);
  QTRY_VERIFY_WITH_TIMEOUT(!queue.busy(), 10000);

  std::set<int> doneRuns;
  int cancelled = 0;
  for (int r : sweepJobs(queue, "long sweep")) {
    const jw::ui::RunJob& j = queue.job(r);
    QVERIFY2(j.state == RunState::Done || j.state == RunState::Cancelled, qPrintable(j.name + ": " + j.message));
    if (j.state == RunState::Done) doneRuns.insert(runIndexOf(j));
    cancelled += j.state == RunState::Cancelled;
  }
  QVERIFY(cancelled > 0);  // the sweep was stopped, not finished
  {
    const StoredRuns s = readRuns(path, sweepId);
    QCOMPARE(s.status.size(), std::size_t(4));
    for (const auto& [index, status] : s.status)
      QCOMPARE(status, doneRuns.count(index) ? QStringLiteral("done") : QStringLiteral("pending"));
    // Nothing of a cancelled run: only the finished runs' simulations.
    QCOMPARE(s.linked, static_cast<int>(doneRuns.size()));
    QCOMPARE(s.taggedSimulations, static_cast<int>(doneRuns.size()));
  }

  // Resume sweep from the tree's context menu: only the runs not done are queued.
  QModelIndex item;
  QTRY_VERIFY_WITH_TIMEOUT((item = findInTree(w.projectTree()->model(), jw::ui::ProjectTreeModel::SweepKind, sweepId)).isValid(),
                           10000);
  QMenu menu;
  launcher->addContextEntries(menu, item);
  QAction* resume = nullptr;
  for (QAction* a : menu.actions())
    if (a->text() == QStringLiteral("Resume sweep")) resume = a;
  QVERIFY(resume);
  const int before = queue.count();
  finished.clear();
  resume->trigger();
  QCOMPARE(queue.count() - before, 4 - static_cast<int>(doneRuns.size()));
  QVERIFY(finished.wait(240000) || finished.count() == 1);
  QTRY_VERIFY_WITH_TIMEOUT(!queue.busy(), 10000);
  for (int r = before; r < queue.count(); ++r) {
    QCOMPARE(jw::ui::toString(queue.job(r).state), jw::ui::toString(RunState::Done));
    QVERIFY(!doneRuns.count(runIndexOf(queue.job(r))));
  }
  const StoredRuns s = readRuns(path, sweepId);
  for (const auto& [index, status] : s.status) QCOMPARE(status, QStringLiteral("done"));
  QCOMPARE(s.linked, 4);
  QCOMPARE(s.distinctSimulations, 4);
  QCOMPARE(s.taggedSimulations, 4);  // each run stored once
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_sweep_gui");
  QApplication app(argc, argv);
  TestSweepGui t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_sweep_gui.moc"
