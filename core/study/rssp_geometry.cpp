#include "core/study/rssp_geometry.h"

#include <array>
#include <cmath>
#include <numbers>

#include "core/study/study.h"

namespace jw::study {

using nlohmann::json;

namespace {

// Geometric tolerance of the checks: far above rounding of the points in a
// study file, far below any real offset.
constexpr double kTol_m = 1e-9;

json vec(double x, double y, double z) { return json::array({x, y, z}); }

std::string studyName(const json& s) {
  return s.is_object() && s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>() : "(unnamed)";
}

[[noreturn]] void notRssp(const json& s, const std::string& why) {
  throw StudyError("study '" + studyName(s) + "' is not an R-S-S-P with joints A-D the closed form describes: " + why);
}

const json& joint(const json& s, const char* name) {
  if (!s.is_object() || !s.contains("joints") || !s["joints"].is_object() || !s["joints"].contains(name))
    notRssp(s, std::string("joints.") + name + " missing (the RSSP geometry needs joints A, B, C and D)");
  return s["joints"][name];
}

std::array<double, 3> triple(const json& s, const json& j, const std::string& path, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array() || j[key].size() != 3 || !j[key][0].is_number() ||
      !j[key][1].is_number() || !j[key][2].is_number())
    notRssp(s, path + "." + key + " missing or not three numbers");
  return {j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>()};
}

std::array<double, 3> point(const json& s, const char* name) { return triple(s, joint(s, name), std::string("joints.") + name, "point_m"); }

std::string type(const json& s, const char* name) {
  const json& j = joint(s, name);
  return j.contains("type") && j["type"].is_string() ? j["type"].get<std::string>() : std::string();
}

// Cosine of the angle between v and world +x.
double cosToX(const std::array<double, 3>& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return n > 0.0 ? v[0] / n : 0.0;
}

// The driver's initial angle: the crank angle the study reports at the assembly pose.
double initialAngle_rad(const json& s) {
  if (!s.contains("driver") || !s["driver"].is_object()) return 0.0;
  const json& d = s["driver"];
  if (d.contains("initial_angle_deg") && d["initial_angle_deg"].is_number())
    return d["initial_angle_deg"].get<double>() * std::numbers::pi / 180.0;
  return 0.0;
}

rssp::RsspGeometry readGeometry(const json& s) {
  const auto A = point(s, "A"), B = point(s, "B"), C = point(s, "C"), D = point(s, "D");
  const json& jA = joint(s, "A");
  if (type(s, "A") != "revolute") notRssp(s, "joints.A must be revolute (the crank pivot)");
  if (type(s, "B") != "spherical") notRssp(s, "joints.B must be spherical");
  const std::string tC = type(s, "C");
  if (tC != "spherical" && tC != "clearance_spherical" && tC != "universal")
    notRssp(s, "joints.C must be spherical, clearance_spherical or universal");
  if (type(s, "D") != "prismatic") notRssp(s, "joints.D must be prismatic (the guide)");
  // The closed form turns the crank positively about +x from the ground.
  if (jA.value("body_i", std::string()) != "ground") notRssp(s, "joints.A.body_i must be ground");
  if (cosToX(triple(s, jA, "joints.A", "axis")) < 1.0 - 1e-12) notRssp(s, "joints.A.axis must be +x");
  if (std::abs(cosToX(triple(s, joint(s, "D"), "joints.D", "axis"))) < 1.0 - 1e-12) notRssp(s, "joints.D.axis must be along x");
  if (std::abs(B[0] - A[0]) > kTol_m) notRssp(s, "joint B must lie in the crank's plane x = A.x");
  if (std::abs(C[1] - D[1]) > kTol_m || std::abs(C[2] - D[2]) > kTol_m) notRssp(s, "joint C must lie on the guide line through D");
  if (!(C[0] > B[0])) notRssp(s, "joint C must be on the +x side of B");
  if (s.contains("driver") && s["driver"].is_object() && s["driver"].value("joint", std::string("A")) != "A")
    notRssp(s, "the driver must turn joint A (the crank angle is its angle)");
  if (s.contains("outputs") && s["outputs"].is_object() && s["outputs"].contains("slider_axis") &&
      cosToX(triple(s, s["outputs"], "outputs", "slider_axis")) < 1.0 - 1e-12)
    notRssp(s, "outputs.slider_axis must be +x");

  rssp::RsspGeometry g;
  g.crank_pivot_x_m = A[0];
  g.crank_pivot_y_m = A[1];
  g.crank_pivot_z_m = A[2];
  g.crank_length_m = std::hypot(B[1] - A[1], B[2] - A[2]);
  g.rod_length_m = std::sqrt((C[0] - B[0]) * (C[0] - B[0]) + (C[1] - B[1]) * (C[1] - B[1]) + (C[2] - B[2]) * (C[2] - B[2]));
  if (!(g.crank_length_m > 0.0)) notRssp(s, "joints A and B coincide");
  g.guide_offset_y_m = D[1];
  g.guide_offset_z_m = D[2];
  // yB - yA = -r sin(phi0), zB - zA = r cos(phi0): the assembly pose's angle; the
  // reported angle there is the driver's initial angle.
  const double phi0_rad = std::atan2(-(B[1] - A[1]), B[2] - A[2]);
  // In [-pi, pi]: the same rig whatever whole turns the initial angle carries
  // (a driver starting at 200 deg must not read back an offset of -360 deg).
  g.crank_angle_offset_rad = std::remainder(phi0_rad - initialAngle_rad(s), 2.0 * std::numbers::pi);
  return g;
}

}  // namespace

rssp::RsspGeometry readRsspGeometry(const json& s) {
  try {
    return readGeometry(s);
  } catch (const json::exception& e) {  // a field of the wrong type in an unvalidated document
    notRssp(s, e.what());
  }
}

json applyRsspAssembly(const json& study, const rssp::RsspGeometry& g) {
  json s = study;
  const json &jA = joint(s, "A"), &jB = joint(s, "B"), &jC = joint(s, "C");
  const std::string crank = jA.value("body_j", "crank"), rod = jB.value("body_j", "rod");
  const std::string slider = jC.value("socket_body", jC.value("body_j", "slider"));
  if (!(g.crank_length_m > 0.0) || !(g.rod_length_m > 0.0)) throw StudyError("RSSP geometry: link lengths must be positive");
  // The assembly pose: the geometric angle at which the study reports its driver's initial angle.
  const double phi0 = g.crank_angle_offset_rad + initialAngle_rad(s);
  const double uy = 0.0 - std::sin(phi0), uz = std::cos(phi0);  // A->B direction (0.0 - : no -0 at phi0 = 0)
  const double xA = g.crank_pivot_x_m;
  const double yB = g.crank_pivot_y_m + g.crank_length_m * uy, zB = g.crank_pivot_z_m + g.crank_length_m * uz;
  const double dy = yB - g.guide_offset_y_m, dz = zB - g.guide_offset_z_m;
  const double x2 = g.rod_length_m * g.rod_length_m - dy * dy - dz * dz;
  if (!(x2 > 0.0)) throw StudyError("RSSP geometry: the rod cannot reach the guide in the assembly pose");
  const double xC = xA + std::sqrt(x2);
  const double C[3] = {xC, g.guide_offset_y_m, g.guide_offset_z_m};
  const double B[3] = {xA, yB, zB};
  double ex[3] = {(C[0] - B[0]) / g.rod_length_m, (C[1] - B[1]) / g.rod_length_m, (C[2] - B[2]) / g.rod_length_m};
  // Rod y axis: world x cross rod axis, normalised (perpendicular to both).
  double ey[3] = {0.0, -ex[2], ex[1]};
  const double n = std::hypot(ey[1], ey[2]);
  if (n < 1e-12) throw StudyError("RSSP geometry: rod parallel to the crank axis");
  ey[1] /= n;
  ey[2] /= n;

  json& b = s["bodies"];
  b[crank]["position_m"] = vec(xA, g.crank_pivot_y_m + 0.5 * g.crank_length_m * uy, g.crank_pivot_z_m + 0.5 * g.crank_length_m * uz);
  b[crank]["x_axis"] = vec(1.0, 0.0, 0.0);
  b[crank]["y_axis"] = vec(0.0, uy, uz);
  b[rod]["position_m"] = vec(0.5 * (B[0] + C[0]), 0.5 * (B[1] + C[1]), 0.5 * (B[2] + C[2]));
  b[rod]["x_axis"] = vec(ex[0], ex[1], ex[2]);
  b[rod]["y_axis"] = vec(ey[0], ey[1], ey[2]);
  b[slider]["position_m"] = vec(C[0], C[1], C[2]);
  json& j = s["joints"];
  j["A"]["point_m"] = vec(xA, g.crank_pivot_y_m, g.crank_pivot_z_m);
  j["B"]["point_m"] = vec(B[0], B[1], B[2]);
  j["C"]["point_m"] = vec(C[0], C[1], C[2]);
  j["D"]["point_m"] = vec(0.0, g.guide_offset_y_m, g.guide_offset_z_m);
  return s;
}

}  // namespace jw::study
