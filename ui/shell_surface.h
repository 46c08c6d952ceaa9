#pragma once
// Triangulated surface of the socket shell for the 3D view, in millimetres, coloured by
// a stored wear map. (No placeholder field: without a wear map the panel shows none.)
#include <QString>

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace jw::results {
struct WearMap;
}

namespace jw::ui {

inline const QString kWearScalarName = QStringLiteral("wear_depth_um");

// A stored wear map (rows = polar angle 0..pi, columns = azimuth 0..2 pi) drawn on
// the shell sphere of radius `shellRadius_m` (in mm), the depth as point field
// kWearScalarName in micrometres.
vtkSmartPointer<vtkPolyData> makeWearMapSurface(const jw::results::WearMap& map, double shellRadius_m);

}  // namespace jw::ui
