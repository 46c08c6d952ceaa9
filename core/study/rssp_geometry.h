#pragma once
// Regenerates the assembly (bodies' positions and axes, joint points A-D) of
// an R-S-S-P slider-crank study for a given geometry, at crank angle 0, with
// the closed form of core/rssp/rssp_closed_form.h. Used by the geometry_error
// candidate of the measured-data analysis: a link length that differs from the
// drawing needs a consistently re-assembled mechanism, not a patched number.
//
// Conventions (docs/model.md, "Frame, bodies, joints"): guide along world x through
// (0, guide_y, guide_z); crank pivot A = (0, yA, zA), crank axis world x; at
// crank angle 0 the crank points along +z, so B = A + r e_z; C is the slider
// centre on the guide line at x = sqrt(L^2 - (yB - guide_y)^2 - (zB - guide_z)^2).
// Crank and rod centres of mass at the link midpoints, slider's at C.
#include <nlohmann/json.hpp>

namespace jw::study {

struct RsspAssembly {
  double crank_pivot_y_m = 0.10, crank_pivot_z_m = 0.12;
  double crank_length_m = 0.08, rod_length_m = 0.30;
  double guide_offset_y_m = 0.0, guide_offset_z_m = 0.0;
};

// Reads the geometry back from a study (joints A, B, C, D and their points).
// Throws StudyError when the study is not an RSSP with joints named A-D.
RsspAssembly readRsspAssembly(const nlohmann::json& study);

// Returns a copy of the study with bodies crank/rod/slider (the bodies of
// joints A, B, C/D) and the points of joints A-D rewritten for geometry g.
// Throws StudyError when the mechanism cannot be assembled.
nlohmann::json applyRsspAssembly(const nlohmann::json& study, const RsspAssembly& g);

}  // namespace jw::study
