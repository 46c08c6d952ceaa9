#pragma once
// Wear maps rendered off-screen by VTK for reports: the depth on the shell as
// a colour map on the sphere, seen along the shell's x axis from both sides
// (the quadrants are about that axis), with a colour bar in micrometres.
// Debian's VTK renders through X/GLX: without a display there is no image and
// wearRenderingUnavailable() says why.
#include <QImage>
#include <QString>

#include "core/results/simulation_result.h"

namespace jw::report {

// "" when off-screen rendering can work here, else the reason for the user.
QString wearRenderingUnavailable();

// A width x height image of the map on the unit sphere; a null image and *error set on failure.
QImage renderWearMap(const results::WearMap& map, int width, int height, QString* error);

}  // namespace jw::report
