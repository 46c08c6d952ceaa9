#include "ui/vtk_view.h"

#include <QMouseEvent>
#include <QOpenGLContext>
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
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

namespace jw::ui {

namespace {

// Blue (low) to red (high), the usual convention of wear-depth maps.
vtkSmartPointer<vtkLookupTable> makeLookupTable() {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetHueRange(0.667, 0.0);
  lut->SetSaturationRange(0.85, 0.85);
  lut->SetValueRange(0.95, 0.95);
  lut->Build();
  return lut;
}

// A small triad in the lower-left corner, in its own renderer whose camera follows
// the main camera's orientation: the user always knows where x/y/z are.
void addOrientationTriad(vtkRenderWindow* window, vtkRenderer* main) {
  auto corner = vtkSmartPointer<vtkRenderer>::New();
  corner->SetViewport(0.0, 0.0, 0.2, 0.24);
  corner->SetLayer(1);
  corner->InteractiveOff();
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

}  // namespace

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);

  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // Not ready until initializeGL has a context; VTK must not render before that.
  window_->SetReadyForRendering(false);
  // paintGL blits VTK's display framebuffer into Qt's FBO itself.
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);

  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.10, 0.11, 0.16);
  renderer_->SetBackground2(0.32, 0.34, 0.43);
  renderer_->SetLayer(0);
  window_->AddRenderer(renderer_);
  addOrientationTriad(window_, renderer_);

  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  // Qt decides when to paint: the interactor only moves the camera, then we update().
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

  auto frame = vtkSmartPointer<vtkCallbackCommand>::New();
  frame->SetClientData(this);
  frame->SetCallback([](vtkObject*, unsigned long, void* self, void*) { static_cast<VtkView*>(self)->onFrame(); });
  window_->AddObserver(vtkCommand::WindowFrameEvent, frame);

  mapper_ = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper_->SetLookupTable(makeLookupTable());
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
  scalarBar_->SetLabelFormat("%.0f");
  scalarBar_->SetPosition(0.84, 0.08);
  scalarBar_->SetWidth(0.12);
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
}

VtkView::~VtkView() {
  // ~QOpenGLWidget deletes the context later and would signal a half-destroyed object.
  if (context()) disconnect(context(), nullptr, this, nullptr);
  releaseGraphics();
  window_->RemoveAllObservers();
}

void VtkView::setSurface(vtkPolyData* surface, const QString& scalarName, const QString& barTitle) {
  const QByteArray name = scalarName.toUtf8();
  mapper_->SetInputData(surface);
  mapper_->SelectColorArray(name.constData());
  if (vtkDataArray* a = surface ? surface->GetPointData()->GetArray(name.constData()) : nullptr) {
    double range[2];
    a->GetRange(range, 0);
    if (range[1] <= range[0]) range[1] = range[0] + 1.0;  // a uniform field still needs a bar
    mapper_->SetScalarRange(range);
    mapper_->GetLookupTable()->SetRange(range);
    scalarBar_->SetTitle(barTitle.toUtf8().constData());
    scalarBar_->VisibilityOn();
  } else {
    scalarBar_->VisibilityOff();
  }
  actor_->SetVisibility(surface != nullptr);
  resetCamera();
}

void VtkView::setCaption(const QString& text) {
  caption_->SetInput(text.toUtf8().constData());
  update();
}

void VtkView::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  // Oblique view from above: the socket's pole (z) stays up on screen.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(1.0, -1.6, 0.9);
  cam->SetViewUp(0, 0, 1);
  renderer_->ResetCamera();
  cam->Zoom(0.95);
  update();
}

vtkRenderer* VtkView::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkView::renderWindow() const { return window_; }

void VtkView::initializeGL() {
  // Called again after a context change (e.g. re-parenting): drop the old context's
  // resources and listen for the new one going away.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VtkView::releaseGraphics,
          Qt::UniqueConnection);
  window_->SetOwnContext(false);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
  const qreal dpr = devicePixelRatioF();
  interactor_->UpdateSize(static_cast<int>(width() * dpr), static_cast<int>(height() * dpr));
}

void VtkView::resizeGL(int w, int h) {
  const qreal dpr = devicePixelRatioF();
  // UpdateSize also resizes the render window.
  interactor_->UpdateSize(static_cast<int>(w * dpr), static_cast<int>(h * dpr));
}

void VtkView::paintGL() {
  if (!window_->GetReadyForRendering()) return;
  inPaint_ = true;
  vtkOpenGLState* state = window_->GetState();
  // Qt changed GL state behind VTK's cache since the last frame.
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS; VTK expects GL_LEQUAL
  window_->Render();

  onMakeCurrent();
  const int* size = window_->GetSize();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  state->vtkglDrawBuffer(GL_COLOR_ATTACHMENT0);
  window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT,
                                  GL_NEAREST);
  // VTK's alpha is not 1 everywhere: make the widget opaque, or grabs come out transparent.
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  state->Pop();
  inPaint_ = false;
}

void VtkView::onMakeCurrent() {
  // Not QOpenGLWidget::makeCurrent(): it rebinds Qt's FBO behind VTK's state cache.
  QOpenGLContext* ctx = context();
  if (ctx && QOpenGLContext::currentContext() != ctx) ctx->makeCurrent(ctx->surface());
}

void VtkView::onIsCurrent(void* callData) {
  *static_cast<bool*>(callData) = context() && QOpenGLContext::currentContext() == context();
}

void VtkView::onFrame() {
  // A render VTK started on its own (not from paintGL): show it.
  if (!inPaint_) update();
}

void VtkView::releaseGraphics() {
  if (!window_ || !window_->GetReadyForRendering()) return;
  window_->Finalize();  // releases VTK's GL resources; the make-current observer binds our context
  window_->SetReadyForRendering(false);
}

void VtkView::setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool repeat) {
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(pos.x() * dpr), static_cast<int>(pos.y() * dpr),
                                        (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0,
                                        0, repeat ? 1 : 0);
  interactor_->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

void VtkView::mousePressEvent(QMouseEvent* e) {
  setEventPosition(e->position(), e->modifiers(), e->type() == QEvent::MouseButtonDblClick);
  switch (e->button()) {
    case Qt::LeftButton: interactor_->LeftButtonPressEvent(); break;
    case Qt::MiddleButton: interactor_->MiddleButtonPressEvent(); break;
    case Qt::RightButton: interactor_->RightButtonPressEvent(); break;
    default: break;
  }
  update();
}

void VtkView::mouseReleaseEvent(QMouseEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  switch (e->button()) {
    case Qt::LeftButton: interactor_->LeftButtonReleaseEvent(); break;
    case Qt::MiddleButton: interactor_->MiddleButtonReleaseEvent(); break;
    case Qt::RightButton: interactor_->RightButtonReleaseEvent(); break;
    default: break;
  }
  update();
}

void VtkView::mouseMoveEvent(QMouseEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  interactor_->MouseMoveEvent();
  update();
}

void VtkView::wheelEvent(QWheelEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  const int dy = e->angleDelta().y();
  if (dy > 0) interactor_->MouseWheelForwardEvent();
  else if (dy < 0) interactor_->MouseWheelBackwardEvent();
  e->accept();
  update();
}

void VtkView::enterEvent(QEnterEvent* e) {
  setEventPosition(e->position(), Qt::NoModifier);
  interactor_->EnterEvent();
  QOpenGLWidget::enterEvent(e);
}

void VtkView::leaveEvent(QEvent* e) {
  interactor_->LeaveEvent();
  QOpenGLWidget::leaveEvent(e);
}

}  // namespace jw::ui
