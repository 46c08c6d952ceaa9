#pragma once
// The one colour map of wear maps, on screen (ui/vtk_view.cpp, the unwrapped map) and in
// reports (ui/report/wear_render.cpp, drawn without VTK): viridis, perceptually uniform and readable in grey and
// by colour-blind readers, unlike the rainbow it replaces; and the colour bar set up
// from a WearScale (its unit, ticks and labels).
#include <QRgb>

#include <vtkSmartPointer.h>

#include "ui/report/wear_scale.h"

class vtkLookupTable;
class vtkScalarBarActor;

namespace jw::report {

// Viridis at `fraction` of the scale (0: deep purple, 1: yellow; clamped to 0..1; NaN: grey).
// The VTK table below holds the same colours, so the 3D view and the images agree.
QRgb viridisRgb(double fraction);

// 256 colours of viridis over lo..hi (deep purple at lo, yellow at hi).
vtkSmartPointer<vtkLookupTable> makeViridisLookupTable(double lo, double hi);

// Gives `bar` a viridis table over the scale's range (in its unit), the scale's ticks
// and labels, and its title; `titleLines`: the unit on a line of its own, for a narrow bar.
void setUpWearBar(vtkScalarBarActor* bar, const WearScale& scale, bool titleLines = false);

}  // namespace jw::report
