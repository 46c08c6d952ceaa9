#include "core/study/paper_rig.h"

#include <cmath>
#include <exception>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/study/rssp_geometry.h"

namespace jw::study {

bool isPaperRig(const nlohmann::json& study) {
  rssp::RsspGeometry g;
  try {
    g = readRsspGeometry(study);
  } catch (const std::exception&) {
    return false;
  }
  // RsspGeometry's defaults are the reference rig (rssp_closed_form.h); 1 um
  // is the assembly tolerance, far below any deliberate change of a dimension.
  const rssp::RsspGeometry paper;
  const double tol_m = 1e-6;
  const bool sameGeometry =
      std::abs(g.crank_pivot_x_m - paper.crank_pivot_x_m) < tol_m &&
      std::abs(g.crank_pivot_y_m - paper.crank_pivot_y_m) < tol_m &&
      std::abs(g.crank_pivot_z_m - paper.crank_pivot_z_m) < tol_m &&
      std::abs(g.crank_length_m - paper.crank_length_m) < tol_m && std::abs(g.rod_length_m - paper.rod_length_m) < tol_m &&
      std::abs(g.guide_offset_y_m - paper.guide_offset_y_m) < tol_m &&
      std::abs(g.guide_offset_z_m - paper.guide_offset_z_m) < tol_m;
  if (!sameGeometry) return false;
  const auto d = study.find("driver");
  if (d == study.end() || !d->is_object() || d->value("type", std::string()) != "constant_speed") return false;
  double rpm = 0.0;
  if (const auto v = d->find("speed_rpm"); v != d->end() && v->is_number())
    rpm = v->get<double>();
  else if (const auto w = d->find("speed_radps"); w != d->end() && w->is_number())
    rpm = w->get<double>() * 60.0 / (2.0 * std::numbers::pi);
  return std::abs(rpm - kPaperCrankSpeed_rpm) < 1e-9 * kPaperCrankSpeed_rpm;
}

}  // namespace jw::study
