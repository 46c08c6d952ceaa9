#pragma once
// A VTK scene rendered inside a Qt 6 QOpenGLWidget (no Qt 5, no GUISupportQt).
// Shows one surface coloured by a named point scalar, with a colour bar, and
// rotates/zooms it with the mouse (trackball camera). Later work shows wear maps here.
#include <QOpenGLWidget>
#include <QString>

#include <vtkSmartPointer.h>

class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTextActor;
class vtkObject;

namespace jw::ui {

class VtkView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  // Displays `surface` coloured by its point array `scalarName`; `barTitle` names the
  // quantity and unit on the colour bar. The view keeps a reference to `surface`.
  void setSurface(vtkPolyData* surface, const QString& scalarName, const QString& barTitle);
  // A line of text in the top-left corner (e.g. what the field is, or that it is a placeholder).
  void setCaption(const QString& text);
  void resetCamera();

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* renderWindow() const;

  QSize sizeHint() const override { return {640, 520}; }
  QSize minimumSizeHint() const override { return {240, 200}; }

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;

  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void enterEvent(QEnterEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  void onMakeCurrent();
  void onIsCurrent(void* callData);
  void onFrame();
  void releaseGraphics();
  void setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool repeat = false);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkScalarBarActor> scalarBar_;
  vtkSmartPointer<vtkTextActor> caption_;
  bool inPaint_ = false;
};

}  // namespace jw::ui
