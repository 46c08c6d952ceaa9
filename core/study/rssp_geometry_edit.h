#pragma once
// Editing an R-S-S-P study's geometry: the inverse of study::readRsspGeometry
// (core/study/rssp_geometry.h) as an edit the user makes (the Study dock's "Rig
// geometry" group). Every value derived from geometry is rewritten consistently
// from one rssp::RsspGeometry, in the reference study's convention
// (docs/model.md, "Frame, bodies, joints"):
//   joint A: point = crank pivot, axis = +x (the crank axis);
//   joint B: the crank pin, A + r (0, -sin phi0, cos phi0);
//   joint C: the slider centre on the guide, x from the closed form
//            (core/rssp/rssp_closed_form.h) at the initial angle;
//   joint D: axis = +x (the guide), point (0, guide_y, guide_z);
//   crank: position at the midpoint of AB, local x = rotation axis, local y along A->B;
//   rod:   position at the midpoint of BC, local x along B->C, local y = world x cross that;
//   slider: position at C, axes the world's (local x along the guide).
// Masses, inertias, contact and everything else stay.
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/rssp/rssp_closed_form.h"

namespace jw::study {

// The rod must clear the farthest point of the crank pin's circle from the
// guide line by more than this (at equality the mechanism locks there); also
// the load-time check of buildStudy (core/study/study.cpp).
inline constexpr double kAssemblyTolerance_m = 1e-6;

// The study with g's assembly (see above), the assembly pose at the study's
// driver initial angle (driver.initial_angle_deg, 0 without a driver), so that
// readRsspGeometry gives g back. Throws std::invalid_argument naming the field
// when g cannot assemble: a length not positive, a value not finite, the rod
// unable to reach the guide at the initial angle or at some crank angle of
// the revolution. Throws StudyError when the study is not an R-S-S-P with
// joints A-D.
nlohmann::json withRsspGeometry(const nlohmann::json& study, const rssp::RsspGeometry& g);

// The same with the driver's initial angle set to initialAngle_deg first: the
// crank is assembled at the geometric angle g.crank_angle_offset_rad +
// initialAngle_deg, so the closed form of g is unchanged and the run starts
// there. Without a driver the study gets none (throws std::invalid_argument
// unless initialAngle_deg is 0).
nlohmann::json withRsspGeometry(const nlohmann::json& study, const rssp::RsspGeometry& g, double initialAngle_deg);

// The assembly residual of a study at its initial angle: the largest distance
// between the study's joints B and C and where the closed form of the study's
// own geometry puts them at the driver's initial angle (m). Rounding-level for
// a study written by withRsspGeometry. Throws StudyError when the study is not
// an R-S-S-P (readRsspGeometry).
double rsspClosureError_m(const nlohmann::json& study);

}  // namespace jw::study
