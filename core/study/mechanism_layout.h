#pragma once
// The drawing layout of an R-S-S-P study (rssp::MechanismLayout,
// core/rssp/mechanism_pose.h): its geometry (readRsspGeometry), which spherical
// joint has clearance (type clearance_spherical, not "ideal") with its ball
// radius and clearance, and the sensor's body and axis.
#include <nlohmann/json.hpp>

#include "core/rssp/mechanism_pose.h"

namespace jw::study {

// From a resolved study (Study::resolved; a base study reads as itself).
// Throws StudyError when it is not an R-S-S-P (readRsspGeometry).
rssp::MechanismLayout readMechanismLayout(const nlohmann::json& resolvedStudy);

}  // namespace jw::study
