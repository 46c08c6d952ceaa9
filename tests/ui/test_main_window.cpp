// The main window shows a project: tree, acceleration chart and 3D shell view all draw
// something real (not blank, not transparent); dragging rotates the 3D view; Save As
// writes a complete SQLite copy; Open Recent keeps the last 8 projects.
#include <QApplication>
#include <QChart>
#include <QLineSeries>
#include <QSignalSpy>

#include <numbers>
#include <QDir>
#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTreeView>
#include <QtTest>

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "core/rssp/rssp_closed_form.h"
#include "image_checks.h"
#include "ui/acceleration_chart.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/recent_projects.h"
#include "ui/vtk_view.h"

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void showsTreeChartAnd3DView();
  void mouseDragOn3DViewRotatesCamera();
  void saveAsWritesCompleteSqliteCopy();
  void openingAFileThatIsNotAProjectKeepsTheCurrentOne();
  void recentProjectsKeepsLastEight();

 private:
  QTemporaryDir dir_;
  // Shows the window and waits until the 3D view has put a frame on screen.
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

void TestMainWindow::mouseDragOn3DViewRotatesCamera() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("drag.jwdb"), true));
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
