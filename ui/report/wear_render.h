#pragma once
// Wear-map images drawn in software into a QImage (no VTK, no X display: works with
// QT_QPA_PLATFORM=offscreen, as reports made headless need), for the report and for the
// workbench's unwrapped map alike (one drawing code on screen and on paper). Colours:
// viridis over 0..scale top (report/wear_colours.h); bar unit and labels from
// report::wearScale, so the 3D view, the images and the report read the same.
#include <QImage>
#include <QRect>
#include <QString>

#include <array>
#include <cmath>

#include "core/results/simulation_result.h"

namespace jw::report {

struct WearImageOptions {
  double scaleMax_m = NAN;  // top of the colour scale; NaN: this map's own maximum
  std::array<double, 4> measuredQuadrantMax_m{NAN, NAN, NAN, NAN};
  QString title;            // drawn above the image, e.g. "Scheme 2 (sim 5)"
};

// The shell seen from outside towards its deepest wear (orthographic, per-pixel: each pixel of the disc maps to a
// point of the sphere, whose depth is looked up in the map; Lambert shading), with a colour bar.
QImage renderShellView(const results::WearMap& map, const WearImageOptions& options, int width, int height);
// The unwrapped map as an image, with a colour bar: depth over the azimuth psi about the socket x axis
// (0-360 deg, from +y towards +z: the quadrants of the wear measurements) and the polar angle from +x
// (0-180 deg, 0 at the top); quadrant borders, the predicted maximum of each quadrant (rings) and the
// measured ones (discs filled with their colour on the same scale), values as text.
QImage renderUnwrappedMap(const results::WearMap& map, const WearImageOptions& options, int width, int height);
// The largest depth of a map (for a common scale); 0 for a map without wear or grid.
double maxDepth_m(const results::WearMap& map);

// Where the images put things (pixels of a width x height image), for callers and tests:
// the unwrapped map's plot (psi 0..360 left to right, polar angle 0..180 top to bottom)
// and the shell view's disc (its centre faces the viewer).
QRect unwrappedPlotRect(int width, int height);
QRect shellDiscRect(int width, int height);

}  // namespace jw::report
