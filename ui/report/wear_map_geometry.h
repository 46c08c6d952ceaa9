#pragma once
// Where things are on a stored wear map, shared by the report's images and the
// workbench's 3D view. A map (results::WearMap) is stored on a grid about the socket's
// z axis: rows = polar angle t from +z over [0, pi], columns = azimuth p about z over
// [0, 2 pi), point (sin t cos p, sin t sin p, cos t). Readers look at it in the frame of
// the wear measurements: azimuth psi about the socket x axis, from +y towards +z (the
// quadrants 0-90 ... 270-360 deg), and the polar angle from +x.
#include <array>
#include <optional>
#include <vector>

#include "core/results/simulation_result.h"

namespace jw::report {

using Vec3 = std::array<double, 3>;

// The unit direction at azimuth psi about x (from +y towards +z) and polar angle from +x:
// (cos a, sin a cos psi, sin a sin psi).
Vec3 directionFromSocketAngles(double psi_deg, double polarFromX_deg);
// The inverse: {psi in [0, 360), polar angle from +x in [0, 180]} of a direction.
std::array<double, 2> socketAnglesOf(const Vec3& direction);

// The depth at a direction (need not be unit length), bilinear on the stored grid and
// wrapping in azimuth; NaN for a map without a valid grid.
double sampleDepth_m(const results::WearMap& map, const Vec3& direction);

// Whether the map's grid is usable (rows >= 2, columns >= 2, depth_m sized rows x columns).
bool validGrid(const results::WearMap& map);

// The direction to look at the worn zone from: the depth- and area-weighted mean
// direction of the nodes of all `maps` at least half as deep as the deepest, or that
// deepest node's direction when the mean nearly cancels (worn zones on opposite sides).
// Nothing when no map has any wear.
std::optional<Vec3> wornDirection(const std::vector<const results::WearMap*>& maps);

// A camera looking at the shell's centre from `towardsViewer` (unit: from the centre to
// the eye): screen up keeps +z up where it can (+x when looking along z), screen right is
// the view direction times up, as VTK's camera has it.
struct ViewFrame {
  Vec3 towardsViewer, up, right;
};
ViewFrame viewFrameTowards(const Vec3& towardsViewer);
// The workbench's view when there is no wear to look at: obliquely from above.
Vec3 defaultViewDirection();

// The deepest node of each quadrant (as ui::quadrantMaxDepth_m: quadrant k holds psi in
// [90 k, 90 (k + 1)) deg) and where it is; depth NaN without a valid grid.
struct QuadrantPeak {
  double depth_m = 0.0;
  double psi_deg = 0.0, polarFromX_deg = 90.0;
};
std::array<QuadrantPeak, 4> quadrantPeaks(const results::WearMap& map);

}  // namespace jw::report
