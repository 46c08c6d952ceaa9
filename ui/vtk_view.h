#pragma once
// A VTK scene in a Qt 6 widget (no Qt 5, no GUISupportQt). Shows one surface coloured
// by a named point scalar, with a colour bar, and rotates/zooms it with the mouse
// (trackball camera). The wear panel shows wear maps here. The camera's home (where
// resetCamera, the "r" key and View > Reset 3D Camera return to) is set by the owner,
// e.g. looking at the worn zone.
//
// VTK renders off-screen on a render thread of the view's own, in an OpenGL context of
// its own (a QOpenGLContext on a QOffscreenSurface); the widget paints the last frame
// read back as an image. So the GUI thread never waits for a frame, and the window stays
// on plain raster flushes. (A QOpenGLWidget in a window makes Qt 6 compose the whole
// top-level through OpenGL on every repaint of any widget in it: 45-90 ms a repaint
// under Mesa's software GL, which stalled the event loop during runs.)
//
// While a frame is being rendered the scene belongs to the render thread: changes made
// through this class (setSurface, setCaption, edit, the mouse) are applied as soon as
// that frame is done, and the accessors renderer() and renderWindow() wait for it.
#include <QImage>
#include <QString>
#include <QWidget>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include <vtkSmartPointer.h>

class QOffscreenSurface;
class QOpenGLContext;
class QThread;
class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTextActor;

namespace jw::ui {

class VtkView : public QWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  // Displays `surface` coloured by its point array `scalarName`; `barTitle` names the
  // quantity and unit on the colour bar. The colours span rangeLo..rangeHi (the array's
  // units) where both are given, else the array's range. The view keeps a reference to
  // `surface`; null shows no surface and no bar.
  void setSurface(vtkPolyData* surface, const QString& scalarName, const QString& barTitle, double rangeLo = NAN,
                  double rangeHi = NAN);
  // A line of text in the top-left corner (e.g. what the field is).
  void setCaption(const QString& text);
  // Text in the middle of the view (e.g. why nothing is shown); "" for none.
  void setMessage(const QString& text);
  // The home view: the camera looks at the scene's centre from `towardsViewer` (from the
  // centre to the eye) with `viewUp` up; resetCamera goes there. Default: obliquely from
  // above, (1, -1.6, 0.9), z up.
  void setHomeView(const std::array<double, 3>& towardsViewer, const std::array<double, 3>& viewUp);
  std::array<double, 3> homeDirection() const { return homeTowardsViewer_; }
  // Back to the home view, the whole scene in sight.
  void resetCamera();
  // Changes the scene (e.g. adds or removes actors) and draws it again: `change` runs on
  // the render thread, with the OpenGL context current, before the next frame (in the
  // order given). It must not refer to the caller's locals.
  void edit(std::function<void(vtkRenderer*)> change);

  // The scene's main renderer and its window. Both wait for a frame being rendered.
  vtkRenderer* renderer();
  vtkGenericOpenGLRenderWindow* renderWindow();

  // The frame as shown (device pixels), rendered first (waiting for it) if the scene or
  // the size changed since. Null when no OpenGL context could be made (see errorString()).
  QImage grabFramebuffer();
  QString errorString() const { return error_; }
  // Frames rendered so far and the time the last one took on the render thread, for tests.
  int framesRendered() const { return frames_; }
  double lastRenderMs() const { return lastRenderMs_; }

  QSize sizeHint() const override { return {640, 520}; }
  QSize minimumSizeHint() const override { return {240, 200}; }

  // While one exists, no view starts a frame on its render thread, and its constructor
  // waits for the frames under way: for code that renders VTK on the GUI thread itself
  // (VTK's text rendering is not thread-safe), e.g. the report's shell images.
  class RenderPause {
   public:
    RenderPause();
    ~RenderPause();
    RenderPause(const RenderPause&) = delete;
    RenderPause& operator=(const RenderPause&) = delete;
  };

 signals:
  // A newly rendered frame has been painted (as QOpenGLWidget::frameSwapped).
  void frameSwapped();

 protected:
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void enterEvent(QEnterEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  struct Shared;
  bool ensureContext();
  bool stale() const;
  // Hands the scene to the render thread for one frame at the current size (false: none started).
  bool startFrame(bool evenWhilePaused = false);
  void takeFrame();     // the render thread's frame is done: show it, apply the changes held back
  void waitForFrame();  // blocks until no frame is under way
  void change(std::function<void()> op);  // runs now or after the frame under way; then draws again
  QSize deviceSize() const;
  void onMakeCurrent();
  void onIsCurrent(void* callData);
  void setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool repeat = false);
  static void resumeAll();

  std::shared_ptr<Shared> shared_;
  std::unique_ptr<QThread> thread_;
  QObject* worker_ = nullptr;  // lives on thread_: frames are rendered in its slots
  QOpenGLContext* context_ = nullptr;  // lives on thread_ once made (owned: deleted in the destructor)
  std::unique_ptr<QOffscreenSurface> surface_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkScalarBarActor> scalarBar_;
  vtkSmartPointer<vtkTextActor> caption_;
  vtkSmartPointer<vtkTextActor> message_;
  std::array<double, 3> homeTowardsViewer_{1.0, -1.6, 0.9};
  std::array<double, 3> homeUp_{0.0, 0.0, 1.0};
  std::vector<std::function<void()>> held_;  // changes waiting for the frame under way
  std::vector<std::function<void(vtkRenderer*)>> onRenderThread_;  // edit()s for the next frame
  QImage frame_;       // the last rendered frame, RGB32, devicePixelRatio set
  QSize frameSize_;    // device size of the frame last started
  QString error_;
  bool dirty_ = true;  // the scene changed since the frame last started
  bool busy_ = false;  // a frame is under way on the render thread
  bool newFrame_ = false;  // a frame arrived that paintEvent has not shown yet
  bool contextFailed_ = false;
  int frames_ = 0;
  double lastRenderMs_ = 0.0;
};

}  // namespace jw::ui
