#include "ui/report/wear_render.h"

#include <QObject>

#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCaptionActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "ui/report/wear_colours.h"

namespace jw::report {

bool canOpenXDisplay(const char* name);  // x_display.cpp

QString wearRenderingUnavailable() {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) return QObject::tr("wear map rendering needs a display (DISPLAY is not set; run under Xvfb)");
  if (!canOpenXDisplay(display)) return QObject::tr("wear map rendering needs a display (cannot open DISPLAY=%1)").arg(QString::fromLocal8Bit(display));
  return {};
}

namespace {

void addView(vtkRenderWindow* win, vtkPolyData* mesh, vtkLookupTable* lut, double x0, double x1, const double eye[3],
             const char* label) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  mapper->SetLookupTable(lut);
  mapper->SetScalarRange(lut->GetRange());
  mapper->SetScalarModeToUsePointData();
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetInterpolationToGouraud();
  actor->GetProperty()->SetAmbient(0.35);
  actor->GetProperty()->SetDiffuse(0.7);
  vtkNew<vtkRenderer> ren;
  ren->SetViewport(x0, 0.0, x1, 1.0);
  ren->SetBackground(1.0, 1.0, 1.0);
  ren->AddActor(actor);
  vtkNew<vtkTextActor> text;
  text->SetInput(label);
  text->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  text->GetTextProperty()->SetFontSize(26);
  text->SetPosition(10, 10);
  ren->AddActor2D(text);
  // The socket frame's axes through the sphere, tips labelled, to read the quadrants by.
  vtkNew<vtkAxesActor> axes;
  axes->SetTotalLength(1.45, 1.45, 1.45);
  axes->SetShaftTypeToCylinder();
  axes->SetCylinderRadius(0.012);
  axes->SetConeRadius(0.25);
  for (vtkCaptionActor2D* c : {axes->GetXAxisCaptionActor2D(), axes->GetYAxisCaptionActor2D(), axes->GetZAxisCaptionActor2D()}) {
    c->GetCaptionTextProperty()->SetColor(0.1, 0.1, 0.1);
    c->GetCaptionTextProperty()->SetFontSize(30);
    c->GetCaptionTextProperty()->ShadowOff();
    c->GetCaptionTextProperty()->ItalicOff();
    c->GetTextActor()->SetTextScaleModeToNone();
  }
  ren->AddActor(axes);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(5.0 * eye[0], 5.0 * eye[1], 5.0 * eye[2]);
  cam->SetViewUp(0, 0, 1);
  ren->ResetCamera();
  cam->Zoom(1.45);
  win->AddRenderer(ren);
}

}  // namespace

QImage renderWearMap(const results::WearMap& m, int width, int height, QString* error) {
  const QString why = wearRenderingUnavailable();
  if (!why.isEmpty()) {
    if (error) *error = why;
    return {};
  }
  if (m.rows < 2 || m.columns < 1 || m.depth_m.size() != static_cast<size_t>(m.rows) * m.columns) {
    if (error) *error = QObject::tr("wear map %1 has no valid grid").arg(QString::fromStdString(m.name));
    return {};
  }
  // The lat-long grid on the unit sphere (rows: polar angle about z, columns: azimuth),
  // the seam column repeated so the quads close.
  // Depths in the bar's unit (nm, µm or mm, as the deepest point suits: report::wearScale).
  double max_m = 0.0;
  for (double d : m.depth_m)
    if (std::isfinite(d)) max_m = std::max(max_m, d);
  const WearScale scale = wearScale(0.0, max_m);
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> depth;
  depth->SetName("wear_depth");
  const int cols = m.columns + 1;
  for (int r = 0; r < m.rows; ++r) {
    const double th = std::numbers::pi * r / (m.rows - 1);
    for (int c = 0; c < cols; ++c) {
      const double ph = 2.0 * std::numbers::pi * c / m.columns;
      pts->InsertNextPoint(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      depth->InsertNextValue(m.depth_m[static_cast<size_t>(r) * m.columns + (c % m.columns)] / scale.metresPerUnit);
    }
  }
  vtkNew<vtkCellArray> quads;
  for (int r = 0; r + 1 < m.rows; ++r)
    for (int c = 0; c + 1 < cols; ++c) {
      const vtkIdType ids[4] = {r * cols + c, r * cols + c + 1, (r + 1) * cols + c + 1, (r + 1) * cols + c};
      quads->InsertNextCell(4, ids);
    }
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(pts);
  mesh->SetPolys(quads);
  mesh->GetPointData()->SetScalars(depth);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->Update();

  // The workbench's colour map (viridis, report/wear_colours.h): screen and paper match.
  const vtkSmartPointer<vtkLookupTable> lut = makeViridisLookupTable(scale.lo, scale.hi);

  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(width, height);
  win->SetMultiSamples(0);
  vtkPolyData* surface = normals->GetOutput();
  const double front[3] = {0.5, 1.0, 0.8}, back[3] = {-0.5, -1.0, -0.8};
  addView(win, surface, lut, 0.0, 0.41, front, "seen from +y");
  addView(win, surface, lut, 0.41, 0.82, back, "seen from -y");
  vtkNew<vtkRenderer> barRen;
  barRen->SetViewport(0.82, 0.0, 1.0, 1.0);
  barRen->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkScalarBarActor> bar;
  setUpWearBar(bar, scale, true);  // "wear depth" over "(µm)": the title fits the bar's strip
  bar->GetTitleTextProperty()->SetColor(0.1, 0.1, 0.1);
  bar->GetLabelTextProperty()->SetColor(0.1, 0.1, 0.1);
  bar->GetTitleTextProperty()->SetFontSize(28);
  bar->GetLabelTextProperty()->SetFontSize(24);
  bar->GetTitleTextProperty()->ShadowOff();
  bar->GetLabelTextProperty()->ShadowOff();
  bar->GetTitleTextProperty()->ItalicOff();
  bar->UnconstrainedFontSizeOn();
  bar->SetPosition(0.1, 0.08);
  bar->SetWidth(0.8);
  bar->SetHeight(0.8);
  barRen->AddActor2D(bar);
  win->AddRenderer(barRen);
  win->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  auto* data = static_cast<unsigned char*>(img->GetScalarPointer());
  if (!data || dims[0] != width || dims[1] != height) {
    if (error) *error = QObject::tr("VTK off-screen rendering returned no image");
    return {};
  }
  QImage out(width, height, QImage::Format_RGB888);
  for (int y = 0; y < height; ++y)  // VTK's rows start at the bottom
    std::copy_n(data + static_cast<size_t>(height - 1 - y) * width * 3, width * 3, out.scanLine(y));
  win->Finalize();
  return out;
}

}  // namespace jw::report
