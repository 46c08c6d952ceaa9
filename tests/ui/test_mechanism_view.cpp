// The 3D view of the mechanism (ui/mechanism_view.h) in a real window: it draws
// the reference rig and a rig of other dimensions; scrubbing to a crank angle
// puts the slider where the closed form does (worked out by hand too); the
// chart's cursor moves it without a signal back; play advances the crank; a
// stored run's slider and magnified gap are drawn, and an edited geometry
// replaces the run by its ideal kinematics; in the main window the chart cursor
// and the view follow each other. Screenshot: screenshots/mechanism_view.png.
#include <QApplication>
#include <QDir>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/study/mechanism_layout.h"
#include "core/study/rssp_geometry_edit.h"
#include "core/study/study.h"
#include "db/project.h"
#include "db/simulation_store.h"
#include "db/study_store.h"
#include "image_checks.h"
#include "ui/acceleration_chart.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/mechanism_view.h"
#include "ui/vtk_view.h"
#include "ui/wear_panel.h"

using namespace jw;
using nlohmann::json;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kReference = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

json referenceDocument() {
  std::ifstream in(kReference);
  return study::parseStudyJson(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
                               kReference);
}
json referenceScheme2() { return study::buildStudy(referenceDocument(), 2).resolved; }

// Crank 0.07 m, rod 0.28 m, pivot (0, 0.09, 0.11) m.
json otherRigScheme2() {
  rssp::RsspGeometry g;
  g.crank_length_m = 0.07;
  g.rod_length_m = 0.28;
  g.crank_pivot_y_m = 0.09;
  g.crank_pivot_z_m = 0.11;
  return study::buildStudy(study::withRsspGeometry(referenceDocument(), g), 2).resolved;
}

results::Channel channel(const char* name, std::vector<double> v) {
  results::Channel c;
  c.name = name;
  c.sample_rate_hz = 1000.0;
  c.values = std::move(v);
  return c;
}

// A made-up run of the reference rig over 1.5 revolutions at 0.1 degree steps: the slider
// 1 mm beyond the closed form, the ball 0.2 mm off the socket centre, turning with the crank.
constexpr double kSliderShift_m = 1e-3, kGap_m = 2e-4;
std::vector<results::Channel> madeUpRun() {
  const rssp::RsspGeometry g;  // the reference rig
  std::vector<double> a, x, ex, ey, ez;
  for (int k = 0; k < 5400; ++k) {
    const double th = std::fmod(k * 0.1, 360.0) * kDeg;
    a.push_back(th);
    x.push_back(rssp::sliderKinematics(g, th, 0.0).x_m + kSliderShift_m);
    ex.push_back(0.0);
    ey.push_back(kGap_m * std::cos(th));
    ez.push_back(kGap_m * std::sin(th));
  }
  return {channel("crank_angle_rad", a), channel("disp_x_m", x), channel("e_x_m", ex), channel("e_y_m", ey),
          channel("e_z_m", ez)};
}

bool shown(ui::MechanismView& v) {
  v.resize(960, 640);
  v.show();
  return QTest::qWaitForWindowExposed(&v);
}
}  // namespace

class TestMechanismView : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QDir().mkpath("screenshots");
    QStandardPaths::setTestModeEnabled(true);  // the main window's settings stay out of the user's
  }

  void scrubPutsTheReferenceSliderAtTheClosedForm() {
    ui::MechanismView v;
    QVERIFY(v.setStudy(referenceScheme2()));
    QVERIFY(shown(v));
    QSignalSpy moved(&v, &ui::MechanismView::crankAngleChanged);
    v.scrubSlider()->setValue(900);  // tenths of a degree
    QCOMPARE(moved.count(), 1);
    QCOMPARE(moved.at(0).at(0).toDouble(), 90.0);
    // B = (0, 0.02, 0.12): x = sqrt(0.3^2 - 0.02^2 - 0.12^2).
    QCOMPARE_LE(std::abs(v.shownPose().slider_x_m - std::sqrt(0.0752)), 1e-12);
    QCOMPARE_LE(std::abs(v.shownPose().slider_C.x() - std::sqrt(0.0752)), 1e-12);
    QVERIFY(!v.showsRun());
    const jw::test::ImageStats s = jw::test::imageStats(v.view()->grabFramebuffer());
    QVERIFY2(s.distinctColours > 200 && s.nonBackgroundFraction > 0.02, "nothing drawn");
  }

  void otherRigIsDrawnWithItsOwnDimensions() {
    ui::MechanismView v;
    QVERIFY(v.setStudy(otherRigScheme2()));
    QVERIFY(shown(v));
    v.scrubSlider()->setValue(1800);
    const rssp::MechanismPose& p = v.shownPose();
    // B = (0, 0.09, 0.04): x = sqrt(0.28^2 - 0.09^2 - 0.04^2).
    QCOMPARE_LE(std::abs(p.slider_x_m - std::sqrt(0.0687)), 1e-12);
    QCOMPARE_LE(std::abs((p.crank_pin_B - p.pivot_A).norm() - 0.07), 1e-12);
    QCOMPARE_LE(std::abs((p.rod_C - p.rod_B).norm() - 0.28), 1e-12);
    const QImage img = v.view()->grabFramebuffer();
    QVERIFY(jw::test::imageStats(img).nonBackgroundFraction > 0.02);
    img.save("screenshots/mechanism_view_other_rig.png");
  }

  void followingTheCursorSendsNothingBack() {
    ui::MechanismView v;
    QVERIFY(v.setStudy(referenceScheme2()));
    QSignalSpy moved(&v, &ui::MechanismView::crankAngleChanged);
    v.setCrankAngle(45.0);
    QCOMPARE(moved.count(), 0);
    QCOMPARE(v.crankAngle_deg(), 45.0);
    QCOMPARE(v.scrubSlider()->value(), 450);
    const double x = rssp::sliderKinematics(rssp::RsspGeometry(), 45.0 * kDeg, 0.0).x_m;
    QCOMPARE_LE(std::abs(v.shownPose().slider_x_m - x), 1e-12);
    v.setCrankAngle(-1.0);  // the chart's "no cursor"
    QCOMPARE(v.crankAngle_deg(), 45.0);
  }

  void playAdvancesTheCrank() {
    ui::MechanismView v;
    QVERIFY(v.setStudy(referenceScheme2()));
    QVERIFY(shown(v));
    v.setCrankAngle(10.0);
    QSignalSpy moved(&v, &ui::MechanismView::crankAngleChanged);
    v.play();
    QVERIFY(v.isPlaying());
    QTRY_VERIFY(moved.count() >= 3);
    QVERIFY(v.crankAngle_deg() > 10.0);
    v.pause();
    QVERIFY(!v.isPlaying());
    const double at = v.crankAngle_deg();
    QTest::qWait(150);
    QCOMPARE(v.crankAngle_deg(), at);
  }

  void storedRunAndMagnifiedGapAreDrawn() {
    ui::MechanismView v;
    QVERIFY(v.setStudy(referenceDocument()));
    v.setRun(referenceScheme2(), madeUpRun(), QStringLiteral("made up"), 7);
    QVERIFY(v.showsRun());
    QCOMPARE(v.runSimulationId(), qint64(7));
    QVERIFY(shown(v));
    v.setGapFactor(100.0);
    QCOMPARE(v.gapSpinBox()->value(), 100);
    v.setCrankAngle(60.05);  // between two samples
    const rssp::MechanismPose& p = v.shownPose();
    const double th = 60.05 * kDeg;
    const double x = rssp::sliderKinematics(rssp::RsspGeometry(), th, 0.0).x_m + kSliderShift_m;
    QCOMPARE_LE(std::abs(p.slider_x_m - x), 1e-7);  // linear between samples 0.1 degree apart
    const math::Vec3 gap = p.ball_centre - p.socket_centre;
    QCOMPARE_LE(std::abs(gap.y() - 100.0 * kGap_m * std::cos(th)), 1e-7);
    QCOMPARE_LE(std::abs(gap.z() - 100.0 * kGap_m * std::sin(th)), 1e-7);
    QCOMPARE_LE(std::abs(p.socket_radius_m - (0.010 + 100.0 * 0.00025)), 1e-15);
    // The spin box steps by decades.
    v.gapSpinBox()->stepBy(1);
    QCOMPARE(v.gapFactor(), 1000.0);
    v.gapSpinBox()->stepBy(-2);
    QCOMPARE(v.gapFactor(), 10.0);
    v.setGapFactor(100.0);
    const QImage img = v.view()->grabFramebuffer();
    const jw::test::ImageStats s = jw::test::imageStats(img);
    QVERIFY2(s.distinctColours > 200 && s.nonBackgroundFraction > 0.02, "nothing drawn");
    QVERIFY(img.save("screenshots/mechanism_view.png"));

    // The geometry edited to other dimensions: the run no longer fits, the ideal motion is drawn.
    QVERIFY(v.setStudy(otherRigScheme2()));
    QVERIFY(!v.showsRun());
    v.setCrankAngle(180.0);
    QCOMPARE_LE(std::abs(v.shownPose().slider_x_m - std::sqrt(0.0687)), 1e-12);
  }

  void latestSelectedRunOfTheStudyIsReadFromTheProject() {
    QTemporaryDir dir;
    const QString path = dir.filePath("runs.jwdb");
    qint64 mine = 0, other = 0, study = 0;
    {
      auto project = db::Project::open(path);
      study = db::addStudy(*project, "reference", QByteArray::fromStdString(referenceDocument().dump()));
      const qint64 otherStudy = db::addStudy(*project, "other", QByteArray::fromStdString(referenceDocument().dump()));
      const auto stored = [&](qint64 studyId) {
        db::SimulationRequest r;
        r.study_id = studyId;
        r.scheme_key = "2";
        r.name = "Scheme 2";
        r.study_json = referenceScheme2().dump();
        const qint64 id = db::queueSimulation(*project, r);
        results::SimulationResult res;
        res.channels = madeUpRun();
        db::saveFinishedSimulation(*project, id, res);
        return id;
      };
      mine = stored(study);
      other = stored(otherStudy);
    }
    ui::MechanismView v;
    QSignalSpy done(&v, &ui::MechanismView::runShown);
    // The latest selected run belongs to another study: the one before it is shown.
    v.showLatestRun(path, {mine, other}, study);
    QVERIFY(done.wait(10000));
    QCOMPARE(v.runSimulationId(), mine);
    QVERIFY(v.showsRun());
    v.setCrankAngle(90.0);
    QCOMPARE_LE(std::abs(v.shownPose().slider_x_m - (std::sqrt(0.0752) + kSliderShift_m)), 1e-7);
    v.showLatestRun(path, {}, study);  // nothing selected: no run
    QVERIFY(done.wait(10000));
    QVERIFY(!v.showsRun());
  }

  void mainWindowCursorAndViewFollowEachOther() {
    ui::MainWindow w;
    ui::MechanismView* v = w.mechanismView();
    QVERIFY(v);
    QVERIFY(v->setStudy(referenceScheme2()));
    w.accelerationChart()->setCursorAngle(123.0);
    QCOMPARE(v->crankAngle_deg(), 123.0);
    v->scrubSlider()->setValue(2345);
    QCOMPARE(w.accelerationChart()->cursorAngle(), 234.5);
    QCOMPARE(v->crankAngle_deg(), 234.5);
    // It is a tab beside the wear map.
    auto* tabs = w.findChild<QTabWidget*>("wearMechanismTabs");
    QVERIFY(tabs && tabs->indexOf(v) >= 0 && tabs->indexOf(w.wearPanel()) >= 0);
    tabs->setCurrentWidget(v);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(jw::test::imageStats(v->view()->grabFramebuffer()).nonBackgroundFraction > 0.02);
    QVERIFY(w.grab().save("screenshots/main_window_mechanism.png"));
  }
};

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();  // before QApplication, as the app does
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_mechanism_view");
  QApplication app(argc, argv);
  TestMechanismView t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_mechanism_view.moc"
