// The main window shows a project: tree, acceleration chart and 3D shell view all draw
// something real (not blank, not transparent); dragging rotates the 3D view; Save As
// writes a complete SQLite copy; Open Recent keeps the last 8 projects. The demo project
// opens on its newest experiment, that scheme's run and the closed-form ideal, scaled to
// them; Scheme 1 is one tree click away, and a legend click hides it again.
#include <QApplication>
#include <QChart>
#include <QLineSeries>
#include <QSignalSpy>

#include <map>
#include <numbers>
#include <QDir>
#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTreeView>
#include <QValueAxis>
#include <QtTest>

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "core/rssp/rssp_closed_form.h"
#include "db/default_project.h"
#include "db/demo_experiment.h"
#include "db/project_items.h"
#include "image_checks.h"
#include "ui/acceleration_chart.h"
#include "ui/comparison_view.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/recent_projects.h"
#include "ui/vtk_view.h"

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void showsTreeChartAnd3DView();
  void demoProjectOpensOnItsExperimentsScheme();
  void mouseDragOn3DViewRotatesCamera();
  void saveAsWritesCompleteSqliteCopy();
  void openingAFileThatIsNotAProjectKeepsTheCurrentOne();
  void recentProjectsKeepsLastEight();

 private:
  QTemporaryDir dir_;
  // Shows the window and waits until the 3D view has put a frame on screen.
  // The value range the chart's shown sources span over 0-360 degrees (the measured mean
  // with its band), from the comparison's data (not from the chart); `only` > 0: that source alone.
  static std::pair<double, double> sourceRange(const jw::ui::ComparisonData& d, qint64 only = 0) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : d.sources) {
      if (only > 0 && (s.kind != "simulation" || s.id != only)) continue;
      for (size_t i = 0; i < s.accel_mps2.size() && i < s.angle_deg.size(); ++i) {
        if (s.angle_deg[i] < 0.0 || s.angle_deg[i] > 360.0) continue;
        const double band = i < s.accelSpread_mps2.size() ? s.accelSpread_mps2[i] : 0.0;
        lo = std::min(lo, s.accel_mps2[i] - band);
        hi = std::max(hi, s.accel_mps2[i] + band);
      }
    }
    return {lo, hi};
  }
  static QModelIndex treeItem(QAbstractItemModel* m, int kind, qint64 id) {
    for (int g = 0; g < m->rowCount(); ++g)
      for (int r = 0; r < m->rowCount(m->index(g, 0)); ++r) {
        const QModelIndex it = m->index(r, 0, m->index(g, 0));
        if (it.data(jw::ui::ProjectTreeModel::KindRole).toInt() == kind &&
            it.data(jw::ui::ProjectTreeModel::IdRole).toLongLong() == id)
          return it;
      }
    return {};
  }
  static bool showAndWait(jw::ui::MainWindow& w) {
    QSignalSpy painted(w.shellView(), &jw::ui::VtkView::frameSwapped);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) return false;
    if (painted.isEmpty() && !painted.wait(10000)) return false;
    QTest::qWait(200);  // let the docks settle after the first frame
    return true;
  }
};

void TestMainWindow::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
  jw::ui::clearRecentProjects();
}

void TestMainWindow::showsTreeChartAnd3DView() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);  // the closed-form curve alone; runs are tested in test_runs
  const QString path = dir_.filePath("shown.jwdb");
  QString error;
  QVERIFY2(w.openProject(path, true, &error), qPrintable(error));
  QVERIFY(w.waitForComparison());
  QVERIFY(QFile::exists(path));
  QVERIFY(showAndWait(w));

  // Tree: the five groups (studies, experiments, simulations, comparisons, sweeps), the reference study with its four schemes.
  QAbstractItemModel* m = w.projectTree()->model();
  QCOMPARE(m->rowCount(), 5);
  QVERIFY(m->index(4, 0).data().toString().startsWith("Sweeps"));
  const QModelIndex studies = m->index(0, 0);
  QVERIFY(studies.data().toString().startsWith("Studies"));
  QCOMPARE(m->rowCount(studies), 1);
  QCOMPARE(m->rowCount(m->index(0, 0, studies)), 4);

  // Chart: one curve, core's closed form as given (the chart computes nothing).
  QCOMPARE(w.accelerationChart()->curveCount(), 1);
  const auto* series = qobject_cast<QLineSeries*>(w.accelerationChart()->chart()->series().front());
  QVERIFY(series);
  QCOMPARE(series->count(), 721);
  const double a0 = jw::rssp::sliderKinematics(jw::rssp::RsspGeometry{}, 0.0, 2.0 * std::numbers::pi).a_mps2;
  QCOMPARE(series->at(0).x(), 0.0);
  QVERIFY(qFuzzyCompare(series->at(0).y(), a0));
  QCOMPARE(series->at(720).x(), 360.0);
  const QImage whole = w.grab().toImage();
  QDir().mkpath("screenshots");
  QVERIFY(whole.save("screenshots/main_window.png"));

  const QImage chart = w.accelerationChart()->grab().toImage();
  const auto cs = jw::test::imageStats(chart);
  QVERIFY2(chart.width() > 300 && chart.height() > 300, "chart area too small");
  QVERIFY2(cs.distinctColours > 30, qPrintable(QString("chart: %1 colours").arg(cs.distinctColours)));
  QVERIFY2(cs.nonBackgroundFraction > 0.01, qPrintable(QString("chart: non-bg %1").arg(cs.nonBackgroundFraction)));
  QVERIFY2(cs.opaqueFraction > 0.999, qPrintable(QString("chart: opaque %1").arg(cs.opaqueFraction)));

  const QImage view = w.shellView()->grabFramebuffer();
  view.save("screenshots/main_window_3d.png");
  const auto vs = jw::test::imageStats(view);
  QVERIFY2(view.width() > 300 && view.height() > 300, "3D view too small");
  QVERIFY2(vs.distinctColours > 200, qPrintable(QString("3D: %1 colours").arg(vs.distinctColours)));
  QVERIFY2(vs.nonBackgroundFraction > 0.10, qPrintable(QString("3D: non-bg %1").arg(vs.nonBackgroundFraction)));
  QVERIFY2(vs.opaqueFraction > 0.999, qPrintable(QString("3D: opaque %1").arg(vs.opaqueFraction)));

  // The 3D view inside the whole-window grab is not blank either (the GL widget composes).
  const QRect r(w.shellView()->mapTo(&w, QPoint(0, 0)), w.shellView()->size());
  const auto ws = jw::test::imageStats(whole.copy(r));
  QVERIFY2(ws.distinctColours > 200, qPrintable(QString("3D in window grab: %1 colours").arg(ws.distinctColours)));
}

void TestMainWindow::demoProjectOpensOnItsExperimentsScheme() {
  // As `jointwear-cli demo-project` writes it: four runs, three synthetic experiments (schemes 1-3).
  const QString path = dir_.filePath("demo.jwdb");
  const jw::db::DemoProject demo = jw::db::createDemoProject(path);
  QCOMPARE(demo.simulation_ids.size(), size_t(4));
  QVERIFY(!demo.experiment_ids.empty());
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QString error;
  QVERIFY2(w.openProject(path, false, &error), qPrintable(error));
  QVERIFY(w.waitForComparison());
  QVERIFY(showAndWait(w));

  // The newest experiment, the run of its scheme, nothing else.
  jw::db::Project& p = w.session()->project();
  const qint64 experiment = demo.experiment_ids.back();
  const QString scheme = jw::db::loadExperiment(p, experiment).scheme;
  std::map<QString, qint64> runOf;
  for (qint64 id : demo.simulation_ids) runOf[jw::db::loadSimulation(p, id).scheme_key] = id;
  QVERIFY(runOf.count(scheme) && runOf.count("1"));
  QCOMPARE(w.selection().experimentId, experiment);
  QCOMPARE(w.selection().simulationIds, std::vector<qint64>{runOf[scheme]});
  QAbstractItemModel* m = w.projectTree()->model();
  for (qint64 id : demo.simulation_ids) {
    const QModelIndex it = treeItem(m, jw::ui::ProjectTreeModel::SimulationKind, id);
    QVERIFY(it.isValid());
    QCOMPARE(it.data(Qt::CheckStateRole).toInt(), int(id == runOf[scheme] ? Qt::Checked : Qt::Unchecked));
  }
  for (qint64 id : demo.experiment_ids)
    QCOMPARE(treeItem(m, jw::ui::ProjectTreeModel::ExperimentKind, id).data(Qt::CheckStateRole).toInt(),
             int(id == experiment ? Qt::Checked : Qt::Unchecked));

  // The chart: the closed-form ideal, the measured mean, the scheme's run; every name in full.
  jw::ui::AccelerationChart* a = w.accelerationChart();
  QCOMPARE(a->curveCount(), 3);
  QCOMPARE(a->curve(0)->name(), QStringLiteral("Ideal joints (closed form)"));
  QCOMPARE(a->legendEntryCount(), 3);
  for (int i = 0; i < a->legendEntryCount(); ++i) {
    const QString name = a->legendSeries(i)->name();
    QCOMPARE(a->legendText(i), name);
    QVERIFY2(!a->legendText(i).contains(QChar(0x2026)), qPrintable(a->legendText(i)));
    QVERIFY(a->legendToolTip(i).startsWith(name));
    QVERIFY2(a->viewport()->rect().contains(a->legendEntryRect(i)), qPrintable(name));
    for (int j = 0; j < i; ++j) QVERIFY(!a->legendEntryRect(j).intersects(a->legendEntryRect(i)));
  }
  // Scaled to what is shown, with a small margin.
  auto* y = qobject_cast<QValueAxis*>(a->chart()->axes(Qt::Vertical).front());
  QVERIFY(y);
  const auto [lo, hi] = sourceRange(w.comparisonView()->data());
  const double span = hi - lo;
  auto scaledToShown = [&] { return y->max() >= hi && y->max() <= hi + 0.1 * span && y->min() <= lo && y->min() >= lo - 0.1 * span; };
  QVERIFY2(scaledToShown(), qPrintable(QString("axis %1..%2, shown %3..%4").arg(y->min()).arg(y->max()).arg(lo).arg(hi)));

  QTest::qWait(150);
  const QImage whole = w.grab().toImage();
  QVERIFY(whole.save("screenshots/demo_project_open.png"));
  const QImage chart = a->grab().toImage();
  const auto cs = jw::test::imageStats(chart);
  QVERIFY2(cs.distinctColours > 30 && cs.nonBackgroundFraction > 0.01,
           qPrintable(QString("chart: %1 colours, non-bg %2").arg(cs.distinctColours).arg(cs.nonBackgroundFraction)));
  // The legend draws (text and line samples, not a blank strip), each entry its own pixels.
  QRect legend;
  for (int i = 0; i < a->legendEntryCount(); ++i) legend |= a->legendEntryRect(i);
  QVERIFY(jw::test::imageStats(chart.copy(legend)).distinctColours > 8);
  QVERIFY(chart.copy(a->legendEntryRect(0)) != chart.copy(a->legendEntryRect(1)));

  // Scheme 1, one tree click away: shown, its impacts set the scale ...
  const qint64 scheme1 = runOf["1"];
  QVERIFY(m->setData(treeItem(m, jw::ui::ProjectTreeModel::SimulationKind, scheme1), int(Qt::Checked), Qt::CheckStateRole));
  QVERIFY(w.waitForComparison());
  QCOMPARE(a->curveCount(), 4);
  const double impacts = sourceRange(w.comparisonView()->data(), scheme1).second;
  QVERIFY2(impacts > hi, qPrintable(QString("Scheme 1 up to %1, the others %2").arg(impacts).arg(hi)));
  QVERIFY2(y->max() >= impacts, qPrintable(QString("axis max %1, Scheme 1 up to %2").arg(y->max()).arg(impacts)));
  // ... and a click on its legend entry hides it: the scale of the others comes back.
  int entry = -1;
  for (int i = 0; i < a->legendEntryCount(); ++i)
    if (a->legendSeries(i)->name().contains(QStringLiteral("(sim %1)").arg(scheme1))) entry = i;
  QVERIFY(entry >= 0);
  QTest::mouseClick(a->viewport(), Qt::LeftButton, Qt::NoModifier, a->legendEntryRect(entry).center());
  QVERIFY(!a->legendSeries(entry)->isVisible());
  QVERIFY2(scaledToShown(), qPrintable(QString("axis %1..%2, shown %3..%4").arg(y->min()).arg(y->max()).arg(lo).arg(hi)));
}

void TestMainWindow::mouseDragOn3DViewRotatesCamera() {
  // A shell with a wear map to look at (the view shows no shell without one): a short
  // Scheme 2 run with a 0.02 h wear prediction.
  {
    const qint64 study = jw::db::createDefaultProject(dir_.filePath("drag.jwdb"));
    auto p = jw::db::Project::open(dir_.filePath("drag.jwdb"));
    jw::db::RunOverrides o;
    o.cycles = 1;
    o.settling_cycles = 1;
    o.wear_hours = 0.02;
    QVERIFY(jw::db::executeSimulation(*p, jw::db::queueScheme(*p, study, QStringLiteral("2"), o)).status ==
            jw::db::SimulationStatus::Done);
  }
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("drag.jwdb"), false));
  QVERIFY(showAndWait(w));
  jw::ui::VtkView* v = w.shellView();
  const QImage before = v->grabFramebuffer();
  double p0[3];
  v->renderer()->GetActiveCamera()->GetPosition(p0);

  const QPoint c = v->rect().center();
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, c);
  for (int i = 1; i <= 12; ++i) {
    const QPointF p = c + QPoint(10 * i, -3 * i);
    QMouseEvent move(QEvent::MouseMove, p, v->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v, &move);
  }
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, c + QPoint(120, -36));
  QTest::qWait(100);
  const QImage after = v->grabFramebuffer();
  after.save("screenshots/main_window_3d_rotated.png");

  double p1[3];
  v->renderer()->GetActiveCamera()->GetPosition(p1);
  QVERIFY2(std::hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]) > 1e-3, "camera did not move");
  const double changed = jw::test::changedFraction(before, after);
  QVERIFY2(changed > 0.02, qPrintable(QString("only %1 of the pixels changed").arg(changed)));
}

void TestMainWindow::saveAsWritesCompleteSqliteCopy() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  const QString original = dir_.filePath("original.jwdb");
  QVERIFY(w.openProject(original, true));
  const QString copy = dir_.filePath("copy.jwdb");
  QFile stale(copy);  // an existing destination is replaced, not appended to
  QVERIFY(stale.open(QIODevice::WriteOnly));
  stale.write("not a database");
  stale.close();
  QString error;
  QVERIFY2(w.saveProjectAs(copy, &error), qPrintable(error));
  QFile f(copy);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QCOMPARE(f.read(16), QByteArray("SQLite format 3\0", 16));
  QCOMPARE(w.session()->path(), QFileInfo(copy).absoluteFilePath());
  const QStringList leftovers = QDir(dir_.path()).entryList({"*.partial-*"});
  QVERIFY2(leftovers.isEmpty(), qPrintable(leftovers.join(", ")));
  // Copying onto the open project itself is refused.
  QVERIFY(!w.saveProjectAs(copy, &error));
}

void TestMainWindow::openingAFileThatIsNotAProjectKeepsTheCurrentOne() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  const QString good = dir_.filePath("good.jwdb");
  QVERIFY(w.openProject(good, true));
  const QString junk = dir_.filePath("junk.jwdb");
  QFile f(junk);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(QByteArray(4096, 'x'));
  f.close();
  QString error;
  QVERIFY(!w.openProject(junk, false, &error));
  QVERIFY(!error.isEmpty());
  QCOMPARE(w.session()->path(), QFileInfo(good).absoluteFilePath());
  QVERIFY(!w.openProject(dir_.filePath("missing.jwdb"), false, &error));
  QVERIFY(!QFile::exists(dir_.filePath("missing.jwdb")));
}

void TestMainWindow::recentProjectsKeepsLastEight() {
  jw::ui::clearRecentProjects();
  for (int i = 0; i < 10; ++i) jw::ui::addRecentProject(dir_.filePath(QString("r%1.jwdb").arg(i)));
  jw::ui::addRecentProject(dir_.filePath("r3.jwdb"));  // reopened: moves to the front
  const QStringList recent = jw::ui::recentProjects();
  QCOMPARE(recent.size(), jw::ui::kMaxRecentProjects);
  QCOMPARE(recent.front(), QFileInfo(dir_.filePath("r3.jwdb")).absoluteFilePath());
  QCOMPARE(recent.count(QFileInfo(dir_.filePath("r3.jwdb")).absoluteFilePath()), 1);
  QVERIFY(!recent.contains(QFileInfo(dir_.filePath("r0.jwdb")).absoluteFilePath()));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_main_window");
  QApplication app(argc, argv);
  TestMainWindow t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_main_window.moc"
