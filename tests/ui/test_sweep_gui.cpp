// A sweep set up and run from the workbench: Simulation > New Sweep… opens the
// setup dialog; clearance (2 values) x friction (2 values), full factorial, one
// settling and one recorded cycle, is entered through its widgets and run. The
// project then holds one sweep with 4 done runs whose stored parameters are the
// 4 combinations (read back by SQL), each linked to a done simulation, and the
// Sweeps tab shows the 4 runs.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <set>

#include <nlohmann/json.hpp>

#include "db/default_project.h"
#include "db/project.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/sweep_launcher.h"
#include "ui/sweep_setup_dialog.h"
#include "ui/sweep_view.h"

using json = nlohmann::json;

class TestSweepGui : public QObject {
  Q_OBJECT
 private slots:
  void sweepFromTheDialogRunsAndIsStored();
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
    d->nameEdit()->setText(QStringLiteral("gui sweep"));
    d->schemeCombo()->setCurrentIndex(d->schemeCombo()->findData(2));
    d->designCombo()->setCurrentIndex(d->designCombo()->findData(QStringLiteral("full_factorial")));
    d->cyclesSpin()->setValue(1);
    d->settlingSpin()->setValue(1);
    auto vary = [&](const QString& ptr, const QString& values) {
      const int r = d->rowOf(ptr);
      if (r < 0) return false;
      d->parameterTable()->item(r, jw::ui::SweepSetupDialog::UseColumn)->setCheckState(Qt::Checked);
      d->parameterTable()->item(r, jw::ui::SweepSetupDialog::ValuesColumn)->setText(values);
      return true;
    };
    if (!vary("/joints/C/radial_clearance_m", "0.0002, 0.0003") || !vary("/joints/C/friction/coefficient", "0.1, 0.2")) {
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
  QVERIFY(finished.wait(180000) || finished.count() == 1);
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

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_sweep_gui");
  QApplication app(argc, argv);
  TestSweepGui t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_sweep_gui.moc"
