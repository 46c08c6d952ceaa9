// The VTK view renders off-screen into the widget: a coloured, opaque image that a
// mouse drag rotates; its home view is set by the owner and "r" returns to it.
#include <QDir>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QtTest>
#include <QApplication>
#include <QThread>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <mutex>
#include <set>

#include "image_checks.h"
#include "synthetic_wear_map.h"
#include "ui/gl_format.h"
#include "ui/shell_surface.h"
#include "ui/vtk_view.h"

namespace {
// A shell of the socket's radius with a 4 µm Gaussian patch facing the default camera
// (from (1, -1.6, 0.9)), as the wear panel would show it.
vtkSmartPointer<vtkPolyData> wornShell() {
  return jw::ui::makeWearMapSurface(jw::test::gaussianWearMap(4e-6, {1.0, -1.6, 0.9}, 15.0), 0.01025);
}
void showWornShell(jw::ui::VtkView& view) { view.setSurface(wornShell(), jw::ui::kWearScalarName, "wear depth [µm]"); }
}  // namespace

class TestVtkView : public QObject {
  Q_OBJECT
 private slots:
  void rendersColouredOpaqueShell();
  void mouseDragRotatesCamera();
  void homeViewAndTheRKey();
  void rendersAgainAfterReparenting();
  void framesRenderOffTheGuiThread();

 private:
  static QImage renderShown(jw::ui::VtkView& view) {
    QSignalSpy painted(&view, &jw::ui::VtkView::frameSwapped);
    view.show();
    if (!QTest::qWaitForWindowExposed(&view)) return {};
    if (painted.isEmpty() && !painted.wait(10000)) return {};
    return view.grabFramebuffer();
  }
};

void TestVtkView::rendersColouredOpaqueShell() {
  jw::ui::VtkView view;
  view.resize(600, 480);
  showWornShell(view);
  const QImage img = renderShown(view);
  QVERIFY(!img.isNull());
  QDir().mkpath("screenshots");
  img.save("screenshots/vtk_view.png");
  const auto s = jw::test::imageStats(img);
  QVERIFY2(s.opaqueFraction > 0.999, qPrintable(QString("opaque fraction %1").arg(s.opaqueFraction)));
  QVERIFY2(s.distinctColours > 200, qPrintable(QString("%1 distinct colours").arg(s.distinctColours)));
  QVERIFY2(s.nonBackgroundFraction > 0.10, qPrintable(QString("non-bg %1").arg(s.nonBackgroundFraction)));
}

void TestVtkView::mouseDragRotatesCamera() {
  jw::ui::VtkView view;
  view.resize(600, 480);
  showWornShell(view);
  const QImage before = renderShown(view);
  QVERIFY(!before.isNull());
  double pos0[3];
  view.renderer()->GetActiveCamera()->GetPosition(pos0);

  const QPoint start(300, 240);
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, start);
  for (int i = 1; i <= 10; ++i) {
    QMouseEvent move(QEvent::MouseMove, QPointF(start + QPoint(12 * i, 4 * i)), view.mapToGlobal(QPointF(start + QPoint(12 * i, 4 * i))),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
  }
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, start + QPoint(120, 40));
  QTest::qWait(100);
  const QImage after = view.grabFramebuffer();
  after.save("screenshots/vtk_view_rotated.png");

  double pos1[3];
  view.renderer()->GetActiveCamera()->GetPosition(pos1);
  const double moved = std::hypot(pos1[0] - pos0[0], pos1[1] - pos0[1], pos1[2] - pos0[2]);
  QVERIFY2(moved > 1e-3, "camera did not move");
  const double changed = jw::test::changedFraction(before, after);
  QVERIFY2(changed > 0.02, qPrintable(QString("only %1 of pixels changed").arg(changed)));
}

// The owner sets the home view (the wear panel: looking at the worn zone); resetCamera and
// the "r" key go back to it after the mouse has turned the camera away.
void TestVtkView::homeViewAndTheRKey() {
  jw::ui::VtkView view;
  view.resize(600, 480);
  const std::array<double, 3> eye{-0.3, 0.4, -0.866}, up{0.0, 0.0, 1.0};
  view.setHomeView(eye, up);
  showWornShell(view);  // setSurface resets the camera: to the home view
  QVERIFY(!renderShown(view).isNull());
  auto towardsEye = [&view] {
    double dop[3];
    view.renderer()->GetActiveCamera()->GetDirectionOfProjection(dop);
    return std::array<double, 3>{-dop[0], -dop[1], -dop[2]};
  };
  const double n = std::hypot(eye[0], eye[1], eye[2]);
  auto fromHome = [&](const std::array<double, 3>& d) {
    return std::acos(std::clamp((d[0] * eye[0] + d[1] * eye[1] + d[2] * eye[2]) / n, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  };
  QVERIFY2(fromHome(towardsEye()) < 0.01, qPrintable(QString::number(fromHome(towardsEye()))));
  QCOMPARE(view.homeDirection(), eye);

  const QPoint start(300, 240);
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, start);
  for (int i = 1; i <= 10; ++i) {
    const QPointF p = start + QPoint(14 * i, 5 * i);
    QMouseEvent move(QEvent::MouseMove, p, view.mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
  }
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, start + QPoint(140, 50));
  view.grabFramebuffer();
  QVERIFY2(fromHome(towardsEye()) > 5.0, "the drag did not turn the camera");

  QTest::keyClick(&view, Qt::Key_R);
  view.grabFramebuffer();
  QVERIFY2(fromHome(towardsEye()) < 0.01, qPrintable(QString::number(fromHome(towardsEye()))));
  double upNow[3];
  view.renderer()->GetActiveCamera()->GetViewUp(upNow);
  QVERIFY(std::abs(upNow[2]) > 0.99 * std::sqrt(1 - eye[2] * eye[2] / (n * n)));  // z up (as far as it can be)
}

// Moving the widget to another top-level window gives it a new GL context (as docking
// does): VTK must release the old one's resources and render in the new one.
void TestVtkView::rendersAgainAfterReparenting() {
  QWidget first, second;
  first.resize(600, 480);
  second.resize(640, 500);
  auto* view = new jw::ui::VtkView(&first);
  view->resize(600, 480);
  showWornShell(*view);
  first.show();
  QVERIFY(QTest::qWaitForWindowExposed(&first));
  QTest::qWait(100);
  QVERIFY(jw::test::imageStats(view->grabFramebuffer()).distinctColours > 200);

  view->setParent(&second);
  view->resize(640, 500);
  view->show();
  second.show();
  QVERIFY(QTest::qWaitForWindowExposed(&second));
  QTest::qWait(200);
  const QImage img = view->grabFramebuffer();
  img.save("screenshots/vtk_view_reparented.png");
  const auto s = jw::test::imageStats(img);
  QVERIFY2(s.distinctColours > 200, qPrintable(QString("%1 distinct colours").arg(s.distinctColours)));
  QVERIFY2(s.opaqueFraction > 0.999, qPrintable(QString("opaque fraction %1").arg(s.opaqueFraction)));
}

// VTK renders on the view's render thread, never on the GUI thread: a drag moves the
// camera at once (in the GUI thread, between frames) and the frames follow.
void TestVtkView::framesRenderOffTheGuiThread() {
  struct Seen {
    std::mutex mutex;
    std::set<Qt::HANDLE> threads;
  };
  auto seen = std::make_shared<Seen>();  // outlives the view and its observer
  jw::ui::VtkView view;
  view.resize(600, 480);
  showWornShell(view);
  QVERIFY(!renderShown(view).isNull());
  view.edit([seen](vtkRenderer* r) {  // runs on the render thread before the next frame
    auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
    cb->SetClientData(seen.get());
    cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
      auto* s = static_cast<Seen*>(data);
      std::lock_guard lock(s->mutex);
      s->threads.insert(QThread::currentThreadId());
    });
    r->AddObserver(vtkCommand::StartEvent, cb);
  });
  const int before = view.framesRendered();
  const QPoint start(300, 240);
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, start);
  for (int i = 1; i <= 20; ++i) {
    const QPointF p = start + QPoint(6 * i, 2 * i);
    QMouseEvent move(QEvent::MouseMove, p, view.mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
    QTest::qWait(15);  // frames are rendered meanwhile, the moves held back and applied between them
  }
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, start + QPoint(120, 40));
  const QImage last = view.grabFramebuffer();  // waits for the frame under way, renders the last moves
  QVERIFY(!last.isNull());
  QVERIFY2(view.framesRendered() >= before + 2, qPrintable(QString::number(view.framesRendered() - before)));
  std::lock_guard lock(seen->mutex);
  QVERIFY(!seen->threads.empty());
  QVERIFY2(!seen->threads.count(QThread::currentThreadId()), "VTK rendered on the GUI thread");
  qInfo("%d frames during the drag, the last in %.1f ms on the render thread", view.framesRendered() - before,
        view.lastRenderMs());
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();  // before QApplication, as the app does
  QApplication app(argc, argv);
  TestVtkView t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_vtk_view.moc"
