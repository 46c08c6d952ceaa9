#pragma once
// An R-S-S-P study's geometry (rssp::RsspGeometry, core/rssp/rssp_closed_form.h)
// read from the study, and written back into it. Reading is how everything
// derived from geometry (the closed-form ideal curve, the statistics against
// it, sweeps) gets the geometry of the study at hand instead of the reference
// rig's. Writing regenerates the assembly (bodies' positions and axes, joint
// points A-D) for a given geometry: the geometry_error candidate of the
// measured-data analysis needs a consistently re-assembled mechanism when a
// link length differs from the drawing, not a patched number.
//
// Conventions (docs/model.md, "Frame, bodies, joints"): guide along world x through
// (0, guide_y, guide_z); crank pivot A = (xA, yA, zA), crank axis world +x; the
// assembly pose has the crank at geometric angle phi0 (0: along +z, so
// B = A + r e_z), and the crank angle the study reports is the driver's angle,
// initial_angle_deg at the assembly pose; C is the slider centre on the guide
// line at x = xA + sqrt(L^2 - (yB - guide_y)^2 - (zB - guide_z)^2). Crank and
// rod centres of mass at the link midpoints, slider's at C.
#include <nlohmann/json.hpp>

#include "core/rssp/rssp_closed_form.h"

namespace jw::study {

// The geometry of a resolved study (the base with its scheme patch applied,
// Study::resolved), from the points of joints A-D and the driver's initial
// angle. Throws StudyError naming the study when it is not an R-S-S-P the
// closed form describes: joints A (revolute, ground-crank, axis +x), B
// (spherical), C (spherical, clearance_spherical or universal) and D
// (prismatic along x), C on the guide line on the +x side of B, driver (if
// any) on A, slider output along +x.
rssp::RsspGeometry readRsspGeometry(const nlohmann::json& resolvedStudy);

// Returns a copy of the study with bodies crank/rod/slider (the bodies of
// joints A, B, C/D) and the points of joints A-D rewritten for geometry g (the
// assembly pose at g's crank angle offset plus the study's driver initial
// angle, so that readRsspGeometry gives g back).
// Throws StudyError when the mechanism cannot be assembled.
nlohmann::json applyRsspAssembly(const nlohmann::json& study, const rssp::RsspGeometry& g);

}  // namespace jw::study
