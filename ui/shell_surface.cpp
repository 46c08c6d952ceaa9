#include "ui/shell_surface.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <cmath>
#include <numbers>

#include "core/results/simulation_result.h"

namespace jw::ui {

vtkSmartPointer<vtkPolyData> makeWearMapSurface(const jw::results::WearMap& map, double shellRadius_m) {
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  const int rows = map.rows, cols = map.columns;
  if (rows < 2 || cols < 2 || map.depth_m.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols))
    return surface;
  const double r_mm = shellRadius_m * 1e3;
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto depth = vtkSmartPointer<vtkDoubleArray>::New();
  depth->SetName(kWearScalarName.toUtf8().constData());
  for (int i = 0; i < rows; ++i) {
    const double polar = std::numbers::pi * i / (rows - 1);
    for (int j = 0; j < cols; ++j) {
      const double az = 2.0 * std::numbers::pi * j / cols;
      points->InsertNextPoint(r_mm * std::sin(polar) * std::cos(az), r_mm * std::sin(polar) * std::sin(az),
                              r_mm * std::cos(polar));
      depth->InsertNextValue(map.depth_m[static_cast<size_t>(i * cols + j)] * 1e6);
    }
  }
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  for (int i = 0; i + 1 < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const int jn = (j + 1) % cols;
      const vtkIdType q[4] = {i * cols + j, i * cols + jn, (i + 1) * cols + jn, (i + 1) * cols + j};
      quads->InsertNextCell(4, q);
    }
  surface->SetPoints(points);
  surface->SetPolys(quads);
  surface->GetPointData()->AddArray(depth);
  return surface;
}

}  // namespace jw::ui
