#include "ui/shell_surface.h"

#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

namespace jw::ui {

vtkSmartPointer<vtkPolyData> makeShellSurface(double shellRadius_m) {
  constexpr double kMmPerM = 1e3;
  constexpr double kUmPerMm = 1e3;
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(shellRadius_m * kMmPerM);
  sphere->SetThetaResolution(96);
  sphere->SetPhiResolution(64);
  sphere->Update();

  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->DeepCopy(sphere->GetOutput());
  auto field = vtkSmartPointer<vtkDoubleArray>::New();
  field->SetName(kPlaceholderScalarName.toUtf8().constData());
  field->SetNumberOfValues(surface->GetNumberOfPoints());
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i) {
    double p[3];
    surface->GetPoint(i, p);
    field->SetValue(i, p[2] * kUmPerMm);
  }
  surface->GetPointData()->AddArray(field);
  return surface;
}

}  // namespace jw::ui
