#include "core/study/rssp_geometry.h"

#include <array>
#include <cmath>

#include "core/study/study.h"

namespace jw::study {

using nlohmann::json;

namespace {

json vec(double x, double y, double z) { return json::array({x, y, z}); }

const json& joint(const json& s, const char* name) {
  if (!s.contains("joints") || !s["joints"].contains(name))
    throw StudyError(std::string("joints.") + name + ": the RSSP geometry needs joints A, B, C and D");
  return s["joints"][name];
}

std::array<double, 3> point(const json& j, const char* name) {
  if (!j.contains("point_m") || !j["point_m"].is_array() || j["point_m"].size() != 3)
    throw StudyError(std::string("joints.") + name + ".point_m: missing");
  return {j["point_m"][0].get<double>(), j["point_m"][1].get<double>(), j["point_m"][2].get<double>()};
}

}  // namespace

RsspAssembly readRsspAssembly(const json& s) {
  const auto A = point(joint(s, "A"), "A"), B = point(joint(s, "B"), "B"), C = point(joint(s, "C"), "C"),
             D = point(joint(s, "D"), "D");
  RsspAssembly g;
  g.crank_pivot_y_m = A[1];
  g.crank_pivot_z_m = A[2];
  g.crank_length_m = std::hypot(B[1] - A[1], B[2] - A[2]);
  g.rod_length_m = std::sqrt((C[0] - B[0]) * (C[0] - B[0]) + (C[1] - B[1]) * (C[1] - B[1]) + (C[2] - B[2]) * (C[2] - B[2]));
  g.guide_offset_y_m = D[1];
  g.guide_offset_z_m = D[2];
  return g;
}

json applyRsspAssembly(const json& study, const RsspAssembly& g) {
  json s = study;
  const json &jA = joint(s, "A"), &jB = joint(s, "B"), &jC = joint(s, "C");
  const std::string crank = jA.value("body_j", "crank"), rod = jB.value("body_j", "rod");
  const std::string slider = jC.value("socket_body", jC.value("body_j", "slider"));
  if (!(g.crank_length_m > 0.0) || !(g.rod_length_m > 0.0)) throw StudyError("RSSP geometry: link lengths must be positive");
  const double yB = g.crank_pivot_y_m, zB = g.crank_pivot_z_m + g.crank_length_m;
  const double dy = yB - g.guide_offset_y_m, dz = zB - g.guide_offset_z_m;
  const double x2 = g.rod_length_m * g.rod_length_m - dy * dy - dz * dz;
  if (!(x2 > 0.0)) throw StudyError("RSSP geometry: the rod cannot reach the guide at crank angle 0");
  const double xC = std::sqrt(x2);
  const double C[3] = {xC, g.guide_offset_y_m, g.guide_offset_z_m};
  const double B[3] = {0.0, yB, zB};
  double ex[3] = {(C[0] - B[0]) / g.rod_length_m, (C[1] - B[1]) / g.rod_length_m, (C[2] - B[2]) / g.rod_length_m};
  // Rod y axis: world x cross rod axis, normalised (perpendicular to both).
  double ey[3] = {0.0, -ex[2], ex[1]};
  const double n = std::hypot(ey[1], ey[2]);
  if (n < 1e-12) throw StudyError("RSSP geometry: rod parallel to the crank axis");
  ey[1] /= n;
  ey[2] /= n;

  json& b = s["bodies"];
  b[crank]["position_m"] = vec(0.0, g.crank_pivot_y_m, g.crank_pivot_z_m + 0.5 * g.crank_length_m);
  b[crank]["x_axis"] = vec(1.0, 0.0, 0.0);
  b[crank]["y_axis"] = vec(0.0, 0.0, 1.0);
  b[rod]["position_m"] = vec(0.5 * (B[0] + C[0]), 0.5 * (B[1] + C[1]), 0.5 * (B[2] + C[2]));
  b[rod]["x_axis"] = vec(ex[0], ex[1], ex[2]);
  b[rod]["y_axis"] = vec(ey[0], ey[1], ey[2]);
  b[slider]["position_m"] = vec(C[0], C[1], C[2]);
  json& j = s["joints"];
  j["A"]["point_m"] = vec(0.0, g.crank_pivot_y_m, g.crank_pivot_z_m);
  j["B"]["point_m"] = vec(B[0], B[1], B[2]);
  j["C"]["point_m"] = vec(C[0], C[1], C[2]);
  j["D"]["point_m"] = vec(0.0, g.guide_offset_y_m, g.guide_offset_z_m);
  return s;
}

}  // namespace jw::study
