#pragma once
// Triangulated surface of the socket shell for the 3D view, in millimetres.
#include <QString>

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace jw::ui {

// Name of the point array holding the placeholder field (see makeShellSurface).
inline const QString kPlaceholderScalarName = QStringLiteral("placeholder_z_um");

// A sphere of radius `shellRadius_m` centred on the joint, drawn in mm. Until wear maps
// exist it carries a PLACEHOLDER point field: the shell's z coordinate in micrometres,
// so the colour bar and the map are exercised. It is not wear.
vtkSmartPointer<vtkPolyData> makeShellSurface(double shellRadius_m);

}  // namespace jw::ui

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
