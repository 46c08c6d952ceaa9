#include "ui/vtk_view.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QPointer>
#include <QRegularExpression>
#include <QThread>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QPainter>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCaptionActor2D.h>
#include <vtkDataArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <set>

#include "ui/report/wear_colours.h"

namespace jw::ui {

namespace {

// A bar title "quantity [unit]" or "quantity (unit)" naming a length unit ("wear depth [µm]"):
// the quantity and the metres per unit of the scalars, so that the bar can pick a unit that
// suits the values (report::wearScale). False for other titles.
bool splitLengthTitle(const QString& title, QString* quantity, double* metresPerUnit) {
  static const QRegularExpression re(QStringLiteral(R"(^(.*\S)\s*[\[(]\s*([^\])]+?)\s*[\])]\s*$)"));
  const QRegularExpressionMatch m = re.match(title);
  if (!m.hasMatch()) return false;
  const double f = report::metresPerLengthUnit(m.captured(2));
  if (!std::isfinite(f)) return false;
  *quantity = m.captured(1);
  *metresPerUnit = f;
  return true;
}

// A small triad in the lower-left corner, in its own renderer whose camera follows
// the main camera's orientation: the user always knows where x/y/z are.
void addOrientationTriad(vtkRenderWindow* window, vtkRenderer* main) {
  auto corner = vtkSmartPointer<vtkRenderer>::New();
  corner->SetViewport(0.0, 0.0, 0.2, 0.24);
  corner->SetLayer(1);
  corner->InteractiveOff();
  corner->SetNearClippingPlaneTolerance(0.001);  // (0 makes VTK ask OpenGL for the depth bits)
  auto axes = vtkSmartPointer<vtkAxesActor>::New();
  axes->SetShaftTypeToCylinder();
  axes->SetTotalLength(1.0, 1.0, 1.0);
  for (vtkCaptionActor2D* c :
       {axes->GetXAxisCaptionActor2D(), axes->GetYAxisCaptionActor2D(), axes->GetZAxisCaptionActor2D()}) {
    c->GetCaptionTextProperty()->SetFontSize(14);
    c->GetCaptionTextProperty()->ShadowOff();
    c->GetCaptionTextProperty()->ItalicOff();
  }
  corner->AddActor(axes);
  window->SetNumberOfLayers(2);
  window->AddRenderer(corner);

  auto sync = vtkSmartPointer<vtkCallbackCommand>::New();
  sync->SetClientData(corner.GetPointer());
  sync->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    auto* src = static_cast<vtkRenderer*>(caller)->GetActiveCamera();
    auto* dst = static_cast<vtkRenderer*>(clientData)->GetActiveCamera();
    double dir[3];
    src->GetDirectionOfProjection(dir);
    dst->SetFocalPoint(0, 0, 0);
    dst->SetPosition(-5.0 * dir[0], -5.0 * dir[1], -5.0 * dir[2]);
    dst->SetViewUp(src->GetViewUp());
    static_cast<vtkRenderer*>(clientData)->ResetCameraClippingRange();
  });
  main->AddObserver(vtkCommand::StartEvent, sync);
}

// Frames under way on the views' render threads, and the RenderPause objects alive.
std::mutex g_mutex;
std::condition_variable g_idle;
int g_framesUnderWay = 0;  // guarded by g_mutex
int g_pauses = 0;          // GUI thread only
std::set<VtkView*> g_views;  // GUI thread only
// One frame at a time over all views: VTK's text rendering (FreeType caches) is shared.
std::mutex g_renderSerial;

}  // namespace

// What the GUI thread and the render thread share about the frame under way.
struct VtkView::Shared {
  std::mutex mutex;
  std::condition_variable done;
  bool busy = false;  // guarded by mutex
  QImage image;       // the finished frame (null: rendering failed)
  double ms = 0.0;
};

VtkView::VtkView(QWidget* parent) : QWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  // paintEvent covers every pixel with the frame: nothing to erase underneath.
  setAttribute(Qt::WA_OpaquePaintEvent);

  shared_ = std::make_shared<Shared>();
  g_views.insert(this);

  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // Not ready until ensureContext has made our context; VTK must not render before that.
  window_->SetReadyForRendering(false);
  // VTK renders into its own framebuffers; the render thread reads the display framebuffer back.
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);
  window_->SetSize(640, 520);

  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.10, 0.11, 0.16);
  renderer_->SetBackground2(0.32, 0.34, 0.43);
  renderer_->SetLayer(0);
  // Set, so that resetting the clipping range (resetCamera, the interactor, on the GUI
  // thread) never asks OpenGL for the depth buffer's bits (24: the default format's).
  renderer_->SetNearClippingPlaneTolerance(0.001);
  window_->AddRenderer(renderer_);
  addOrientationTriad(window_, renderer_);

  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  // The widget decides when to render: the interactor only moves the camera.
  interactor_->EnableRenderOff();
  interactor_->SetRenderWindow(window_);
  auto style = vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New();
  interactor_->SetInteractorStyle(style);
  interactor_->Initialize();

  auto makeCurrent = vtkSmartPointer<vtkCallbackCommand>::New();
  makeCurrent->SetClientData(this);
  makeCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<VtkView*>(self)->onMakeCurrent();
  });
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, makeCurrent);

  auto isCurrent = vtkSmartPointer<vtkCallbackCommand>::New();
  isCurrent->SetClientData(this);
  isCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void* callData) {
    static_cast<VtkView*>(self)->onIsCurrent(callData);
  });
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, isCurrent);

  mapper_ = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper_->SetLookupTable(report::makeViridisLookupTable(0.0, 1.0));  // the report's colour map too
  mapper_->SetColorModeToMapScalars();
  mapper_->SetScalarModeToUsePointFieldData();
  mapper_->ScalarVisibilityOn();
  mapper_->InterpolateScalarsBeforeMappingOn();

  actor_ = vtkSmartPointer<vtkActor>::New();
  actor_->SetMapper(mapper_);
  actor_->GetProperty()->SetSpecular(0.25);
  actor_->GetProperty()->SetSpecularPower(30);
  actor_->VisibilityOff();
  renderer_->AddActor(actor_);

  scalarBar_ = vtkSmartPointer<vtkScalarBarActor>::New();
  scalarBar_->SetLookupTable(mapper_->GetLookupTable());
  scalarBar_->SetNumberOfLabels(5);
  scalarBar_->SetLabelFormat("%.3g");
  scalarBar_->SetPosition(0.82, 0.08);
  scalarBar_->SetWidth(0.15);
  scalarBar_->SetHeight(0.68);
  scalarBar_->SetBarRatio(0.3);
  scalarBar_->UnconstrainedFontSizeOn();
  scalarBar_->GetTitleTextProperty()->SetFontSize(14);
  scalarBar_->GetTitleTextProperty()->ItalicOff();
  scalarBar_->GetTitleTextProperty()->ShadowOff();
  scalarBar_->GetLabelTextProperty()->SetFontSize(12);
  scalarBar_->GetLabelTextProperty()->ItalicOff();
  scalarBar_->GetLabelTextProperty()->ShadowOff();
  scalarBar_->VisibilityOff();
  renderer_->AddViewProp(scalarBar_);

  caption_ = vtkSmartPointer<vtkTextActor>::New();
  caption_->GetTextProperty()->SetFontSize(14);
  caption_->GetTextProperty()->SetColor(1.0, 1.0, 1.0);
  caption_->GetTextProperty()->SetVerticalJustificationToTop();
  caption_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  caption_->GetPositionCoordinate()->SetValue(0.02, 0.97);
  renderer_->AddViewProp(caption_);

  message_ = vtkSmartPointer<vtkTextActor>::New();
  message_->GetTextProperty()->SetFontSize(16);
  message_->GetTextProperty()->SetColor(1.0, 1.0, 1.0);
  message_->GetTextProperty()->SetJustificationToCentered();
  message_->GetTextProperty()->SetVerticalJustificationToCentered();
  message_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  message_->GetPositionCoordinate()->SetValue(0.5, 0.5);
  message_->VisibilityOff();
  renderer_->AddViewProp(message_);
}

VtkView::~VtkView() {
  g_views.erase(this);
  if (busy_) {  // the frame under way uses the scene: let it finish
    std::unique_lock lock(shared_->mutex);
    shared_->done.wait(lock, [this] { return !shared_->busy; });
    busy_ = false;
  }
  held_.clear();
  if (thread_) {
    // VTK's GL resources go with the context, on the thread the context lives on; then the
    // context comes back to this thread to be deleted here.
    QThread* home = thread();
    vtkGenericOpenGLRenderWindow* window = window_;
    QOpenGLContext* context = context_;
    QOffscreenSurface* surface = surface_.get();
    QMetaObject::invokeMethod(
        worker_,
        [window, context, surface, home] {
          if (window->GetReadyForRendering() && context->makeCurrent(surface)) window->Finalize();
          window->SetReadyForRendering(false);
          context->doneCurrent();
          context->moveToThread(home);
        },
        Qt::BlockingQueuedConnection);
    thread_->quit();
    thread_->wait();
    delete worker_;
  }
  delete context_;
  window_->RemoveAllObservers();
}

void VtkView::setSurface(vtkPolyData* surface, const QString& scalarName, const QString& barTitle, double rangeLo,
                         double rangeHi) {
  vtkSmartPointer<vtkPolyData> keep = surface;
  change([this, keep, scalarName, barTitle, rangeLo, rangeHi] {
    const QByteArray name = scalarName.toUtf8();
    mapper_->SetInputData(keep);
    mapper_->SelectColorArray(name.constData());
    if (vtkDataArray* a = keep ? keep->GetPointData()->GetArray(name.constData()) : nullptr) {
      double range[2] = {rangeLo, rangeHi};
      if (!std::isfinite(rangeLo) || !std::isfinite(rangeHi)) a->GetRange(range, 0);
      if (range[1] <= range[0]) range[1] = range[0] + 1.0;  // a uniform field still needs a bar
      mapper_->SetScalarRange(range);
      mapper_->GetLookupTable()->SetRange(range);
      QString quantity;
      double metresPerUnit = 1.0;
      if (splitLengthTitle(barTitle, &quantity, &metresPerUnit)) {
        // A length: the bar in nm, µm or mm as the values suit, with its own table over that range
        // (the same colours as the mapper's), unit on its own line so a narrow view does not cut it.
        report::setUpWearBar(scalarBar_,
                             report::wearScale(range[0] * metresPerUnit, range[1] * metresPerUnit, quantity), true);
      } else {
        scalarBar_->SetLookupTable(mapper_->GetLookupTable());
        scalarBar_->UseCustomLabelsOff();
        scalarBar_->SetLabelFormat("%.3g");
        scalarBar_->SetTitle(barTitle.toUtf8().constData());
      }
      scalarBar_->VisibilityOn();
    } else {
      scalarBar_->VisibilityOff();
    }
    actor_->SetVisibility(keep != nullptr);
  });
  resetCamera();
}

void VtkView::setCaption(const QString& text) {
  change([this, text] { caption_->SetInput(text.toUtf8().constData()); });
}

void VtkView::setMessage(const QString& text) {
  change([this, text] {
    message_->SetInput(text.toUtf8().constData());
    message_->SetVisibility(!text.isEmpty());
  });
}

void VtkView::setHomeView(const std::array<double, 3>& towardsViewer, const std::array<double, 3>& viewUp) {
  homeTowardsViewer_ = towardsViewer;
  homeUp_ = viewUp;
}

void VtkView::resetCamera() {
  // The home as it is now (the change may run after the frame under way).
  change([this, eye = homeTowardsViewer_, up = homeUp_] {
    vtkCamera* cam = renderer_->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(eye[0], eye[1], eye[2]);
    cam->SetViewUp(up[0], up[1], up[2]);
    // Centred on the scene's bounds, seen from the same direction.
    renderer_->ResetCamera();
    cam->Zoom(0.95);
  });
}

void VtkView::edit(std::function<void(vtkRenderer*)> edit) {
  // Run on the render thread with the context current: removing a prop releases its GL resources.
  onRenderThread_.push_back(std::move(edit));
  dirty_ = true;
  update();
}

void VtkView::change(std::function<void()> op) {
  if (busy_) held_.push_back(std::move(op));
  else op();
  dirty_ = true;
  update();
}

vtkRenderer* VtkView::renderer() {
  waitForFrame();
  return renderer_;
}

vtkGenericOpenGLRenderWindow* VtkView::renderWindow() {
  waitForFrame();
  return window_;
}

QSize VtkView::deviceSize() const {
  const qreal dpr = devicePixelRatioF();
  return {std::max(1, static_cast<int>(width() * dpr)), std::max(1, static_cast<int>(height() * dpr))};
}

bool VtkView::stale() const { return dirty_ || frameSize_ != deviceSize(); }

bool VtkView::ensureContext() {
  if (context_) return true;
  if (contextFailed_) return false;
  // The application's default format (OpenGL 3.2 core, see setDefaultSurfaceFormat).
  const QSurfaceFormat fmt = QSurfaceFormat::defaultFormat();
  auto context = std::make_unique<QOpenGLContext>();
  context->setFormat(fmt);
  auto surface = std::make_unique<QOffscreenSurface>();
  surface->setFormat(fmt);
  surface->create();
  if (!context->create() || !surface->isValid() || !context->makeCurrent(surface.get())) {
    contextFailed_ = true;
    error_ = tr("No OpenGL context for the 3D view (OpenGL %1.%2 core needed)")
                 .arg(fmt.majorVersion())
                 .arg(fmt.minorVersion());
    qWarning("VtkView: %s", qPrintable(error_));
    return false;
  }
  context->doneCurrent();
  thread_ = std::make_unique<QThread>();
  thread_->setObjectName(QStringLiteral("VtkView render"));
  worker_ = new QObject;
  worker_->setObjectName(QStringLiteral("VtkView render worker"));
  worker_->moveToThread(thread_.get());
  context->moveToThread(thread_.get());
  context_ = context.release();
  surface_ = std::move(surface);
  thread_->start();
  return true;
}

bool VtkView::startFrame(bool evenWhilePaused) {
  if (busy_ || (g_pauses > 0 && !evenWhilePaused) || !ensureContext()) return false;
  const QSize size = deviceSize();
  // The scene is idle here: the interactor maps mouse positions with this size too.
  const int* current = interactor_->GetSize();
  if (current[0] != size.width() || current[1] != size.height()) interactor_->UpdateSize(size.width(), size.height());
  frameSize_ = size;
  dirty_ = false;
  busy_ = true;
  {
    std::lock_guard lock(shared_->mutex);
    shared_->busy = true;
  }
  {
    std::lock_guard lock(g_mutex);
    ++g_framesUnderWay;
  }
  const std::shared_ptr<Shared> shared = shared_;
  vtkGenericOpenGLRenderWindow* window = window_;
  QOpenGLContext* context = context_;
  QOffscreenSurface* surface = surface_.get();
  const qreal dpr = devicePixelRatioF();
  std::vector<std::function<void(vtkRenderer*)>> edits;
  edits.swap(onRenderThread_);
  vtkRenderer* renderer = renderer_;
  QMetaObject::invokeMethod(worker_, [this, shared, window, context, surface, size, dpr, renderer,
                                      edits = std::move(edits)] {
    QElapsedTimer t;
    t.start();
    QImage img;
    {
      std::lock_guard serial(g_renderSerial);
      if (context->makeCurrent(surface)) {
        if (!window->GetReadyForRendering()) {
          window->SetOwnContext(false);
          window->SetForceMaximumHardwareLineWidth(1);
          window->SetReadyForRendering(true);
          window->OpenGLInitContext();
        }
        for (const auto& edit : edits) edit(renderer);
        window->Render();
        // The display framebuffer holds the finished frame (RGBA, bottom row first).
        auto pixels = vtkSmartPointer<vtkUnsignedCharArray>::New();
        const int w = size.width(), h = size.height();
        if (window->GetRGBACharPixelData(0, 0, w - 1, h - 1, 1, pixels) &&
            pixels->GetNumberOfValues() >= vtkIdType(4) * w * h) {
          img = QImage(size, QImage::Format_RGB32);
          const unsigned char* src = pixels->GetPointer(0);
          for (int y = 0; y < h; ++y) {
            const unsigned char* row = src + std::size_t(4) * w * (h - 1 - y);
            auto* out = reinterpret_cast<QRgb*>(img.scanLine(y));
            for (int x = 0; x < w; ++x) out[x] = qRgb(row[4 * x], row[4 * x + 1], row[4 * x + 2]);
          }
          img.setDevicePixelRatio(dpr);
        }
      }
    }
    {
      // Posted under the lock: the view's destructor waits on it, so `this` is alive here.
      std::lock_guard lock(shared->mutex);
      shared->image = std::move(img);
      shared->ms = t.nsecsElapsed() / 1e6;
      shared->busy = false;
      QMetaObject::invokeMethod(this, &VtkView::takeFrame, Qt::QueuedConnection);
    }
    shared->done.notify_all();
    {
      std::lock_guard lock(g_mutex);
      --g_framesUnderWay;
    }
    g_idle.notify_all();
  });
  return true;
}

void VtkView::takeFrame() {
  if (!busy_) return;  // taken already (waitForFrame)
  QImage img;
  {
    std::lock_guard lock(shared_->mutex);
    if (shared_->busy) return;
    img = std::move(shared_->image);
    lastRenderMs_ = shared_->ms;
  }
  busy_ = false;
  if (!img.isNull()) {
    frame_ = std::move(img);
    ++frames_;
    newFrame_ = true;
    static const bool trace = qEnvironmentVariableIsSet("JW_TRACE_SLOW_EVENTS");
    if (trace)
      qInfo("VtkView frame %d: %dx%d in %.1f ms (render thread)", frames_, frame_.width(), frame_.height(),
            lastRenderMs_);
  } else if (error_.isEmpty()) {
    error_ = tr("VTK could not render the 3D view");
  }
  // The changes held back while the frame was rendered (they asked for the next frame).
  std::vector<std::function<void()>> held;
  held.swap(held_);
  for (auto& op : held) op();
  update();
}

void VtkView::waitForFrame() {
  if (!busy_) return;
  {
    std::unique_lock lock(shared_->mutex);
    shared_->done.wait(lock, [this] { return !shared_->busy; });
  }
  takeFrame();
}

QImage VtkView::grabFramebuffer() {
  waitForFrame();
  if (stale() && startFrame(true)) waitForFrame();
  return frame_;
}

void VtkView::paintEvent(QPaintEvent*) {
  if (stale()) startFrame();
  QPainter p(this);
  if (frame_.isNull()) {
    p.fillRect(rect(), QColor(26, 28, 41));
    if (!error_.isEmpty()) {
      p.setPen(Qt::white);
      p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, error_);
    }
    return;
  }
  // Stretched while the frame at a new size is rendered.
  p.drawImage(rect(), frame_);
  if (newFrame_) {
    newFrame_ = false;
    QMetaObject::invokeMethod(this, &VtkView::frameSwapped, Qt::QueuedConnection);
  }
}

void VtkView::onMakeCurrent() {
  // Called by VTK on the render thread, where the context lives. Anywhere else is a bug
  // (VTK doing OpenGL work on the GUI thread); Qt would abort: say so and do nothing.
  if (!context_ || QOpenGLContext::currentContext() == context_) return;
  if (context_->thread() != QThread::currentThread()) {
    static bool warned = false;
    if (!warned) qWarning("VtkView: VTK asked for its OpenGL context off the render thread (ignored)");
    warned = true;
    return;
  }
  context_->makeCurrent(surface_.get());
}

void VtkView::onIsCurrent(void* callData) {
  *static_cast<bool*>(callData) = context_ && QOpenGLContext::currentContext() == context_;
}

void VtkView::setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool repeat) {
  // The interactor flips y with its size: that of the widget now (the scene is idle here).
  const QSize size = deviceSize();
  const int* current = interactor_->GetSize();
  if (current[0] != size.width() || current[1] != size.height()) interactor_->UpdateSize(size.width(), size.height());
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(pos.x() * dpr), static_cast<int>(pos.y() * dpr),
                                        (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0,
                                        0, repeat ? 1 : 0);
  interactor_->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

void VtkView::mousePressEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  const auto mods = e->modifiers();
  const bool repeat = e->type() == QEvent::MouseButtonDblClick;
  const Qt::MouseButton button = e->button();
  change([this, pos, mods, repeat, button] {
    setEventPosition(pos, mods, repeat);
    switch (button) {
      case Qt::LeftButton: interactor_->LeftButtonPressEvent(); break;
      case Qt::MiddleButton: interactor_->MiddleButtonPressEvent(); break;
      case Qt::RightButton: interactor_->RightButtonPressEvent(); break;
      default: break;
    }
  });
}

void VtkView::mouseReleaseEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  const auto mods = e->modifiers();
  const Qt::MouseButton button = e->button();
  change([this, pos, mods, button] {
    setEventPosition(pos, mods);
    switch (button) {
      case Qt::LeftButton: interactor_->LeftButtonReleaseEvent(); break;
      case Qt::MiddleButton: interactor_->MiddleButtonReleaseEvent(); break;
      case Qt::RightButton: interactor_->RightButtonReleaseEvent(); break;
      default: break;
    }
  });
}

void VtkView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  const auto mods = e->modifiers();
  change([this, pos, mods] {
    setEventPosition(pos, mods);
    interactor_->MouseMoveEvent();
  });
}

void VtkView::wheelEvent(QWheelEvent* e) {
  const QPointF pos = e->position();
  const auto mods = e->modifiers();
  const int dy = e->angleDelta().y();
  e->accept();
  change([this, pos, mods, dy] {
    setEventPosition(pos, mods);
    if (dy > 0) interactor_->MouseWheelForwardEvent();
    else if (dy < 0) interactor_->MouseWheelBackwardEvent();
  });
}

void VtkView::keyPressEvent(QKeyEvent* e) {
  // "r" as in VTK's own interactor styles: back to the home view.
  if (e->key() == Qt::Key_R && !(e->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))) {
    resetCamera();
    e->accept();
    return;
  }
  QWidget::keyPressEvent(e);
}

void VtkView::enterEvent(QEnterEvent* e) {
  const QPointF pos = e->position();
  // Nothing to draw: applied now, or after the frame under way.
  auto op = [this, pos] {
    setEventPosition(pos, Qt::NoModifier);
    interactor_->EnterEvent();
  };
  if (busy_) held_.push_back(op);
  else op();
  QWidget::enterEvent(e);
}

void VtkView::leaveEvent(QEvent* e) {
  auto op = [this] { interactor_->LeaveEvent(); };
  if (busy_) held_.push_back(op);
  else op();
  QWidget::leaveEvent(e);
}

VtkView::RenderPause::RenderPause() {
  ++g_pauses;
  std::unique_lock lock(g_mutex);
  g_idle.wait(lock, [] { return g_framesUnderWay == 0; });
}

VtkView::RenderPause::~RenderPause() {
  if (--g_pauses == 0) resumeAll();
}

void VtkView::resumeAll() {
  for (VtkView* v : g_views)
    if (v->stale()) v->update();
}

}  // namespace jw::ui
