#pragma once
// Whether a study is the paper's rig (the reference platform, docs/model.md
// "The reference rig"): its geometry and crank speed are those the paper's
// measurements were made at. Only then are the paper's measured figures (Table
// 7's coating change) quoted beside ours. A study copied from the reference
// keeps its name after its rig is edited, so the name does not decide.
#include <nlohmann/json.hpp>

namespace jw::study {

inline constexpr double kPaperCrankSpeed_rpm = 60.0;

// From a study's JSON (resolved or base); false for anything that is not an
// R-S-S-P the closed form describes, or whose driver is not a constant speed.
bool isPaperRig(const nlohmann::json& study);

}  // namespace jw::study
