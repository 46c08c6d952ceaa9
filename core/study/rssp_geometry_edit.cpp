#include "core/study/rssp_geometry_edit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "core/study/rssp_geometry.h"
#include "core/study/study.h"

namespace jw::study {

using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void refuse(const std::string& why) { throw std::invalid_argument(why); }

double driverInitialAngle_deg(const json& s) {
  if (s.is_object() && s.contains("driver") && s["driver"].is_object() && s["driver"].contains("initial_angle_deg") &&
      s["driver"]["initial_angle_deg"].is_number())
    return s["driver"]["initial_angle_deg"].get<double>();
  return 0.0;
}

// Crank angle as the study reports it, in [0, 360) deg, for messages.
double reportedDeg(double phi_rad, const rssp::RsspGeometry& g) {
  double d = (phi_rad - g.crank_angle_offset_rad) / kDeg;
  d = std::fmod(d, 360.0);
  if (d < 0.0) d += 360.0;
  return std::abs(d - 360.0) < 1e-9 ? 0.0 : d;
}

// Refuses a geometry that cannot assemble at the initial angle or turn a full
// revolution: the crank pin B moves on a circle of radius r about A in the
// plane x = xA; its distance to the guide line (along x through (guide_y,
// guide_z)) is |c + r u(phi)| with c = A - guide in (y, z), largest, |c| + r,
// where u points along c. The rod must be longer than that.
void checkAssembles(const rssp::RsspGeometry& g, double initial_deg) {
  const std::pair<const char*, double> values[] = {
      {"crank pivot x", g.crank_pivot_x_m},     {"crank pivot y", g.crank_pivot_y_m},
      {"crank pivot z", g.crank_pivot_z_m},     {"crank length", g.crank_length_m},
      {"rod length", g.rod_length_m},           {"guide y", g.guide_offset_y_m},
      {"guide z", g.guide_offset_z_m},          {"crank angle offset", g.crank_angle_offset_rad},
      {"initial crank angle", initial_deg}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) refuse(std::string(name) + " " + num(v) + " is not a finite number");
  if (!(g.crank_length_m > 0.0)) refuse("crank length " + num(g.crank_length_m) + " m must be positive");
  if (!(g.rod_length_m > 0.0)) refuse("rod length " + num(g.rod_length_m) + " m must be positive");

  const double L = g.rod_length_m, r = g.crank_length_m;
  const double cy = g.crank_pivot_y_m - g.guide_offset_y_m, cz = g.crank_pivot_z_m - g.guide_offset_z_m;
  auto pinToGuide_m = [&](double phi) { return std::hypot(cy - r * std::sin(phi), cz + r * std::cos(phi)); };
  auto why = [&](double d, double phi, const char* where) {
    const std::string angle = where + num(reportedDeg(phi, g)) + " deg";
    if (L < d)
      return "rod length " + num(L) + " m is shorter than the " + num(d) + " m from the crank pin to the guide " + angle +
             ": the rig cannot assemble";
    return "rod length " + num(L) + " m exceeds the " + num(d) + " m from the crank pin to the guide " + angle +
           " by less than " + num(kAssemblyTolerance_m * 1e3) + " mm: the rig would lock there";
  };
  const double phi0 = g.crank_angle_offset_rad + initial_deg * kDeg;
  // At the initial angle, through the closed form (the slider position there).
  const double d0 = pinToGuide_m(phi0);
  bool assembles = L - d0 >= kAssemblyTolerance_m;
  if (assembles) {
    try {
      (void)rssp::sliderKinematics(g, initial_deg * kDeg, 0.0);
    } catch (const std::domain_error&) {
      assembles = false;
    }
  }
  if (!assembles) refuse(why(d0, phi0, "at the initial crank angle "));
  const double phiFar = std::hypot(cy, cz) > 0.0 ? std::atan2(-cy, cz) : phi0;
  const double dFar = std::hypot(cy, cz) + r;
  if (L - dFar < kAssemblyTolerance_m) refuse(why(dFar, phiFar, "at "));
  // The rod's frame (local y = world x cross the rod axis) needs the rod off the x direction.
  if (d0 < 1e-9)
    refuse("initial crank angle " + num(initial_deg) +
           " deg puts the crank pin on the guide line: the rod would lie along the crank axis (choose another initial angle)");
}

}  // namespace

json withRsspGeometry(const json& study, const rssp::RsspGeometry& g) {
  checkAssembles(g, driverInitialAngle_deg(study));
  json s = applyRsspAssembly(study, g);  // points A-D, crank and rod frames, slider position
  // The axes the geometry fixes: the crank turns about +x, the guide is world x.
  const json ex = json::array({1.0, 0.0, 0.0}), ey = json::array({0.0, 1.0, 0.0});
  s["joints"]["A"]["axis"] = ex;
  s["joints"]["D"]["axis"] = ex;
  const json& jC = s["joints"]["C"];
  const std::string slider = jC.value("socket_body", jC.value("body_j", std::string("slider")));
  s["bodies"][slider]["x_axis"] = ex;
  s["bodies"][slider]["y_axis"] = ey;
  if (s.contains("outputs") && s["outputs"].is_object() && s["outputs"].contains("slider_axis"))
    s["outputs"]["slider_axis"] = ex;
  return s;
}

json withRsspGeometry(const json& study, const rssp::RsspGeometry& g, double initialAngle_deg) {
  json s = study;
  if (s.is_object() && s.contains("driver") && s["driver"].is_object()) {
    if (!std::isfinite(initialAngle_deg)) refuse("initial crank angle " + num(initialAngle_deg) + " is not a finite number");
    s["driver"]["initial_angle_deg"] = initialAngle_deg;
  } else if (initialAngle_deg != 0.0) {
    refuse("initial crank angle: the study has no driver (its crank starts where it is assembled)");
  }
  return withRsspGeometry(s, g);
}

double rsspClosureError_m(const json& study) {
  const rssp::RsspGeometry g = readRsspGeometry(study);
  const double init_rad = driverInitialAngle_deg(study) * kDeg, phi = init_rad + g.crank_angle_offset_rad;
  double xC = 0.0;
  try {
    xC = rssp::sliderKinematics(g, init_rad, 0.0).x_m;
  } catch (const std::domain_error&) {
    return std::numeric_limits<double>::infinity();
  }
  const double Bcf[3] = {g.crank_pivot_x_m, g.crank_pivot_y_m - g.crank_length_m * std::sin(phi),
                         g.crank_pivot_z_m + g.crank_length_m * std::cos(phi)};
  const double Ccf[3] = {xC, g.guide_offset_y_m, g.guide_offset_z_m};
  auto off = [&](const char* joint, const double* p) {
    const json& q = study["joints"][joint]["point_m"];
    return std::hypot(q[0].get<double>() - p[0], q[1].get<double>() - p[1], q[2].get<double>() - p[2]);
  };
  return std::max(off("B", Bcf), off("C", Ccf));
}

}  // namespace jw::study
