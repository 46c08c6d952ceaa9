// Wear predictions in the workbench and the wear-map panel: a run queued with a
// wear prediction stores the socket's wear map with its dynamics (the same map
// core's wear loop gives when run here directly); the panel shows the uncoated
// and coated shells side by side on one colour scale with the rig's measured
// quadrant depths as markers, and the quadrant table reads the database's
// numbers; a scheme's "Predict wear" runs on the run queue's worker thread. Without
// any wear map the panel shows no shell, only a note; with maps made by hand (a patch
// of known place and depth) the camera looks at the patch, the shells stay side by
// side on screen, "r" returns to that view, and the unwrapped maps beside the shells
// share one colour scale.
#include <QApplication>
#include <QDir>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkMapper.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include "core/study/study.h"
#include "core/wear/wear_prediction.h"
#include "db/default_project.h"
#include "db/measured_import.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "image_checks.h"
#include "synthetic_wear_map.h"
#include "ui/comparison_data.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/report/wear_render.h"
#include "ui/run_queue.h"
#include "ui/shell_surface.h"
#include "ui/vtk_view.h"
#include "ui/wear_panel.h"
#include "ui/wear_unwrapped_view.h"

using namespace jw;

namespace {
constexpr double kHours = 0.02;  // 72 crank cycles at 60 r/min: seconds of engine time
}

class TestWearPanel : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void wearRunStoresTheMapCoreComputes();
  void panelShowsBothShellsOnOneScaleWithMeasuredMarkers();
  void withoutWearMapsNoShellOnlyANote();
  void cameraFacesTheWornZoneWithShellsSideBySide();
  void predictWearRunsOnTheQueue();

 private:
  QTemporaryDir dir_;
  QString path_;
  std::unique_ptr<db::Project> p_;
  qint64 study_ = 0, sim2_ = 0, sim3_ = 0, experiment_ = 0;
  const std::array<double, 4> measured_m_{7.0e-6, NAN, 1.1e-6, 0.9e-6};  // quadrant 90-180 not measured
};

void TestWearPanel::initTestCase() {
  QVERIFY(dir_.isValid());
  QDir().mkpath("screenshots");
  path_ = dir_.filePath("wear.jwdb");
  p_ = db::Project::open(path_);
  study_ = db::addStudy(*p_, "reference", db::referenceStudyJson());
  db::RunOverrides o;
  o.cycles = 1;
  o.wear_hours = kHours;
  sim2_ = db::queueScheme(*p_, study_, "2", o);
  QVERIFY(db::executeSimulation(*p_, sim2_).status == db::SimulationStatus::Done);
  sim3_ = db::queueScheme(*p_, study_, "3", o);
  QVERIFY(db::executeSimulation(*p_, sim3_).status == db::SimulationStatus::Done);
  const QString wear = dir_.filePath("rig_wear.csv");
  std::ofstream(wear.toStdString()) << "# rig: RSSP-1\n# scheme: 2\nregion_deg_from,region_deg_to,max_depth[mm]\n"
                                       "0,90,0.0070\n180,270,0.0011\n270,360,0.0009\n";
  const auto rep = db::importMeasuredFiles(*p_, {wear});
  QCOMPARE(rep.experiment_ids.size(), size_t(1));
  experiment_ = rep.experiment_ids[0];
}

void TestWearPanel::wearRunStoresTheMapCoreComputes() {
  const db::SimulationInfo info = db::loadSimulation(*p_, sim2_);
  QVERIFY2(info.name.contains("wear"), qPrintable(info.name));
  QVERIFY(!db::loadSimulationChannels(*p_, sim2_).empty());  // the dynamics are stored too
  const auto maps = db::loadWearMaps(*p_, sim2_);
  QCOMPARE(maps.size(), size_t(1));
  QCOMPARE(QString::fromStdString(maps[0].surface), QString("socket"));
  // Core's wear loop run here on the same study gives the same shell (deterministic).
  const study::Study st = study::buildStudy(study::parseStudyJson(info.study_json.toStdString()), std::nullopt);
  wear::WearOptions wo;
  wo.hours = kHours;
  const wear::WearResult w = wear::predictWear(st, wo);
  QVERIFY(w.max_depth_m > 0);
  const auto expected = wear::toWearMap(w.mesh, 181, 360);
  QCOMPARE(maps[0].rows, expected.rows);
  QCOMPARE(maps[0].depth_m.size(), expected.depth_m.size());
  double worst = 0, peak = 0;
  for (size_t i = 0; i < expected.depth_m.size(); ++i) {
    worst = std::max(worst, std::abs(maps[0].depth_m[i] - expected.depth_m[i]));
    peak = std::max(peak, maps[0].depth_m[i]);
  }
  QVERIFY2(worst <= 1e-12 * std::max(1.0, peak * 1e6), qPrintable(QString::number(worst)));
  // The map's quadrant maxima against the mesh's own maxima over its nodes: the 1-degree
  // grid interpolates between nodes, so it never exceeds them, and it finds at least 85 %
  // of a worn quadrant's peak (the track after 72 cycles is narrow).
  const auto q = ui::quadrantMaxDepth_m(maps[0]);
  for (int k = 0; k < 4; ++k) {
    const QString msg = QString("quadrant %1: %2 vs %3").arg(k).arg(q[k]).arg(w.quadrant_max_depth_m[k]);
    QVERIFY2(q[k] <= w.quadrant_max_depth_m[k] * (1 + 1e-9) + 1e-18, qPrintable(msg));
    if (w.quadrant_max_depth_m[k] > 0.01 * w.max_depth_m) QVERIFY2(q[k] >= 0.85 * w.quadrant_max_depth_m[k], qPrintable(msg));
  }
}

void TestWearPanel::panelShowsBothShellsOnOneScaleWithMeasuredMarkers() {
  const ui::ComparisonData d = ui::buildComparison(*p_, {experiment_, {sim2_, sim3_}});
  QCOMPARE(d.shellMaps.size(), size_t(2));
  for (int k = 0; k < 4; ++k) {
    if (std::isnan(measured_m_[k]))
      QVERIFY(std::isnan(d.measuredQuadrantMax_m[k]));
    else
      QVERIFY(std::abs(d.measuredQuadrantMax_m[k] - measured_m_[k]) < 1e-12);
  }
  // The scene: both shells and 3 markers per shell; one scalar range spans all of them.
  std::vector<std::array<double, 3>> centres;
  auto scene = ui::makeWearComparisonScene(d.shellMaps, d.shellRadius_m, d.measuredQuadrantMax_m, &centres);
  QCOMPARE(centres.size(), size_t(2));
  const double gap = std::hypot(centres[1][0] - centres[0][0], centres[1][1] - centres[0][1]);
  QVERIFY(gap > 2.0 * d.shellRadius_m * 1e3);  // side by side, not overlapping
  double range[2];
  scene->GetPointData()->GetArray(ui::kWearScalarName.toUtf8().constData())->GetRange(range, 0);
  double top_um = 7.0;  // the largest measured depth
  for (const auto& m : d.shellMaps)
    for (double v : m.map.depth_m) top_um = std::max(top_um, v * 1e6);
  QVERIFY(std::abs(range[1] - top_um) < 1e-9);
  const vtkIdType shellPoints = 2 * 181 * 360;
  QVERIFY(scene->GetNumberOfPoints() > shellPoints);  // + the markers

  ui::WearPanel panel;
  panel.resize(900, 700);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.showComparison(d);
  QCOMPARE(panel.shellsShown(), 2);
  QTableWidget* t = panel.quadrantTable();
  QCOMPARE(t->rowCount(), 4);
  QCOMPARE(t->columnCount(), 4);
  for (int k = 0; k < 4; ++k) {
    const QString m = t->item(k, 1)->text();
    if (std::isnan(measured_m_[k]))
      QCOMPARE(m, QString("–"));
    else
      QVERIFY(std::abs(m.toDouble() - measured_m_[k] * 1e6) < 1e-9);
    for (int i = 0; i < 2; ++i)
      QVERIFY(std::abs(t->item(k, 2 + i)->text().toDouble() - d.shellMaps[size_t(i)].quadrantMax_m[k] * 1e6) <=
              1e-3 * std::max(1e-9, d.shellMaps[size_t(i)].quadrantMax_m[k] * 1e6));
  }
  QVERIFY(panel.quadrantCsv().startsWith("quadrant [deg],measured [um],sim "));
  QTest::qWait(300);
  const QImage img = panel.view()->grabFramebuffer();
  QVERIFY(jw::test::imageStats(img).distinctColours > 100);
  QVERIFY(panel.grab().save("screenshots/wear_panel.png"));
}

namespace {
constexpr QRgb kUnworn = 0xff440154, kDeepest = 0xfffde725;  // viridis' ends, as published
// Viridis at 1/2: halfway between the published samples at 4/9 (0x26828e) and 5/9 (0x1f9e89).
const QRgb kHalf = qRgb(int(std::lround(0.5 * (0x26 + 0x1f))), int(std::lround(0.5 * (0x82 + 0x9e))),
                        int(std::lround(0.5 * (0x8e + 0x89))));

double angle_deg(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (std::hypot(a[0], a[1], a[2]) * std::hypot(b[0], b[1], b[2]));
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

std::array<double, 3> towardsEye(ui::VtkView* v) {
  double dop[3];
  v->renderer()->GetActiveCamera()->GetDirectionOfProjection(dop);
  return {-dop[0], -dop[1], -dop[2]};
}

// Pixels of the main renderer's visible actors with any points (the shells, the markers).
vtkIdType visiblePoints(ui::VtkView* v) {
  vtkIdType n = 0;
  vtkActorCollection* actors = v->renderer()->GetActors();
  actors->InitTraversal();
  while (vtkActor* a = actors->GetNextActor())
    if (a->GetVisibility() && a->GetMapper() && a->GetMapper()->GetInput())
      n += a->GetMapper()->GetInput()->GetNumberOfPoints();
  return n;
}
}  // namespace

void TestWearPanel::withoutWearMapsNoShellOnlyANote() {
  ui::ComparisonData d;  // e.g. the closed-form curve and runs without a wear prediction
  d.measuredQuadrantMax_m = measured_m_;
  ui::WearPanel panel;
  panel.resize(900, 700);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.showComparison(d);
  QCOMPARE(panel.shellsShown(), 0);
  QVERIFY2(panel.message().startsWith("No wear predicted for the runs shown"), qPrintable(panel.message()));
  QVERIFY(panel.message().contains("Predict wear (7.5 h)"));
  QVERIFY(!panel.unwrappedView()->isVisible());
  QCOMPARE(visiblePoints(panel.view()), vtkIdType(0));
  // No pixel of viridis' purple end (nor near it): no coloured sphere anywhere.
  QTest::qWait(200);
  const QImage img = panel.view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  QVERIFY(!img.isNull());
  int purple = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) purple += jw::test::colourDistance(img.pixel(x, y), kUnworn) <= 12;
  QCOMPARE(purple, 0);
  // The note is drawn: light text in the middle of the dark view.
  const QImage middle = img.copy(img.width() / 4, img.height() * 2 / 5, img.width() / 2, img.height() / 5);
  int light = 0;
  for (int y = 0; y < middle.height(); ++y)
    for (int x = 0; x < middle.width(); ++x) light += qGray(middle.pixel(x, y)) > 200;
  QVERIFY2(light > 50, qPrintable(QString::number(light)));
  QVERIFY(panel.grab().save("screenshots/wear_panel_no_wear.png"));
}

void TestWearPanel::cameraFacesTheWornZoneWithShellsSideBySide() {
  // Uncoated and coated shells worn at the same place, 4 and 2 µm deep.
  const std::array<double, 3> patch = jw::test::socketDirection(225.0, 100.0);
  ui::ComparisonData d;
  d.shellRadius_m = 0.01025;
  for (double peak_m : {4e-6, 2e-6}) {
    ui::ShellWearMap m;
    m.schemeKey = peak_m > 3e-6 ? "2" : "3";
    m.simulationId = peak_m > 3e-6 ? 5 : 6;
    m.label = QString("Scheme %1 (sim %2)").arg(m.schemeKey).arg(m.simulationId);
    m.map = jw::test::gaussianWearMap(peak_m, patch, 12.0);
    m.quadrantMax_m = ui::quadrantMaxDepth_m(m.map);
    d.shellMaps.push_back(m);
  }
  d.measuredQuadrantMax_m = {NAN, NAN, 3.0e-6, NAN};

  const ui::WearScene scene = ui::WearPanel::buildScene(d);
  // The home camera looks at the patch from outside (the mean of a symmetric patch is its centre).
  QVERIFY2(angle_deg(scene.towardsViewer, patch) < 1.0, qPrintable(QString::number(angle_deg(scene.towardsViewer, patch))));
  // The shells lie along the screen's horizontal: across the line of sight and level.
  QCOMPARE(scene.centres_mm.size(), size_t(2));
  const std::array<double, 3> gap{scene.centres_mm[1][0] - scene.centres_mm[0][0], scene.centres_mm[1][1] - scene.centres_mm[0][1],
                                  scene.centres_mm[1][2] - scene.centres_mm[0][2]};
  QVERIFY(std::hypot(gap[0], gap[1], gap[2]) > 2.0 * d.shellRadius_m * 1e3);
  QVERIFY(std::abs(angle_deg(gap, scene.towardsViewer) - 90.0) < 1e-6);
  QVERIFY(std::abs(angle_deg(gap, scene.up) - 90.0) < 1e-6);
  QVERIFY(scene.up[2] > 0.5);  // z stays up on screen

  ui::WearPanel panel;
  panel.resize(1200, 640);  // wide: the unwrapped maps beside the shells
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QSignalSpy painted(panel.view(), &ui::VtkView::frameSwapped);
  panel.showComparison(d, scene);
  QCOMPARE(panel.shellsShown(), 2);
  QVERIFY(panel.message().isEmpty());
  if (painted.isEmpty()) QVERIFY(painted.wait(10000));
  QVERIFY2(angle_deg(towardsEye(panel.view()), patch) < 1.0, qPrintable(QString::number(angle_deg(towardsEye(panel.view()), patch))));

  // The worn patch faces the viewer: the deepest colour is on screen (lit, so roughly),
  // and the middle of the view is not uniform.
  QTest::qWait(200);
  const QImage img = panel.view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  int yellow = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      yellow += qRed(p) > 180 && qGreen(p) > 170 && qBlue(p) < 110;
    }
  QVERIFY2(yellow > 30, qPrintable(QString::number(yellow)));
  const auto centre = jw::test::imageStats(img.copy(img.width() / 5, img.height() / 4, img.width() * 3 / 5, img.height() / 2));
  QVERIFY2(centre.distinctColours > 100 && centre.nonBackgroundFraction > 0.2,
           qPrintable(QString("%1 colours, non-bg %2").arg(centre.distinctColours).arg(centre.nonBackgroundFraction)));

  // Turned away by the mouse, then "r": back to the same view.
  ui::VtkView* v = panel.view();
  const QPoint c = v->rect().center();
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, c);
  for (int i = 1; i <= 10; ++i) {
    const QPointF p = c + QPoint(12 * i, 4 * i);
    QMouseEvent move(QEvent::MouseMove, p, v->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v, &move);
  }
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, c + QPoint(120, 40));
  v->grabFramebuffer();
  QVERIFY(angle_deg(towardsEye(v), patch) > 5.0);
  QTest::keyClick(v, Qt::Key_R);
  v->grabFramebuffer();
  QVERIFY2(angle_deg(towardsEye(v), patch) < 1.0, qPrintable(QString::number(angle_deg(towardsEye(v), patch))));

  // The unwrapped maps: one per shell, titled with its scheme, on one scale (the 4 µm
  // shell's deepest colour is the top; the 2 µm shell's peak reads half way up).
  ui::WearUnwrappedView* u = panel.unwrappedView();
  QVERIFY(u->isVisible());
  QCOMPARE(u->mapsShown(), 2);
  const auto& imgs = u->images();
  QCOMPARE(imgs.size(), size_t(2));
  for (int i = 0; i < 2; ++i) {
    const QImage m = imgs[size_t(i)].convertToFormat(QImage::Format_RGB32);
    const QRect plot = report::unwrappedPlotRect(m.width(), m.height());
    const QPoint peak(int(plot.left() + 225.0 / 360.0 * plot.width()), int(plot.top() + 100.0 / 180.0 * plot.height()));
    const QRgb expected = i == 0 ? kDeepest : kHalf;
    QVERIFY2(jw::test::colourDistance(m.pixel(peak), expected) <= 6,
             qPrintable(QString("map %1: %2").arg(i).arg(m.pixel(peak), 0, 16)));
    m.save(QString("screenshots/wear_panel_unwrapped_%1.png").arg(i));
  }
  QVERIFY(panel.grab().save("screenshots/wear_panel_two_maps.png"));
}

void TestWearPanel::predictWearRunsOnTheQueue() {
  ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(path_, false));
  QSignalSpy finished(w.runQueue(), &ui::RunQueue::jobFinished);
  const int row = w.predictWear(study_, "3", kHours);
  QVERIFY(row >= 0);
  QVERIFY(finished.wait(120000));
  QVERIFY2(w.runQueue()->job(row).state == ui::RunState::Done, qPrintable(w.runQueue()->job(row).message));
  const qint64 id = w.runQueue()->job(row).simulationId;
  QCOMPARE(db::loadWearMaps(*p_, id).size(), size_t(1));

  // The workbench shows the new run in place of the older run of its scheme: its shell in
  // the 3D view beside scheme 2's, and its column in the quadrant table.
  QTableWidget* t = w.wearPanel()->quadrantTable();
  auto shown = [&] {
    for (int c = 0; c < t->columnCount(); ++c)
      if (t->horizontalHeaderItem(c) && t->horizontalHeaderItem(c)->text().startsWith(QString("sim %1 ").arg(id)))
        return true;
    return false;
  };
  QTRY_VERIFY_WITH_TIMEOUT(shown(), 20000);
  QCOMPARE(w.wearPanel()->shellsShown(), 2);
  QSignalSpy painted(w.shellView(), &ui::VtkView::frameSwapped);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  if (painted.isEmpty()) QVERIFY(painted.wait(10000));
  const QImage view = w.shellView()->grabFramebuffer();
  const auto vs = jw::test::imageStats(view);
  QVERIFY2(vs.distinctColours > 100, qPrintable(QString("3D: %1 colours").arg(vs.distinctColours)));
  QVERIFY2(vs.nonBackgroundFraction > 0.05, qPrintable(QString("3D: non-bg %1").arg(vs.nonBackgroundFraction)));
  QTest::qWait(100);
  QVERIFY(w.grab().save("screenshots/main_window_wear.png"));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_wear_panel");
  QApplication app(argc, argv);
  TestWearPanel t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_wear_panel.moc"
