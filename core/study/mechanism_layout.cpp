#include "core/study/mechanism_layout.h"

#include <string>

#include "core/study/rssp_geometry.h"

namespace jw::study {

using nlohmann::json;

namespace {

std::string str(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

double num(const json& j, const char* key, double fallback) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

// The non-ground body of a joint to ground (A: the crank, D: the slider).
std::string groundedBody(const json& j) {
  const std::string i = str(j, "body_i"), k = str(j, "body_j");
  return i == "ground" ? k : i;
}

}  // namespace

rssp::MechanismLayout readMechanismLayout(const json& s) {
  rssp::MechanismLayout l = rssp::layoutForGeometry(readRsspGeometry(s));
  const json& joints = s["joints"];
  const std::string crank = groundedBody(joints["A"]), slider = groundedBody(joints["D"]);
  if (s.contains("driver") && s["driver"].is_object())
    l.assembly_crank_angle_rad = num(s["driver"], "initial_angle_deg", 0.0) * 3.14159265358979323846 / 180.0;

  for (const char* name : {"B", "C"}) {
    const json& j = joints[name];
    if (str(j, "type") != "clearance_spherical" || (j.contains("ideal") && j["ideal"].is_boolean() && j["ideal"].get<bool>()))
      continue;
    l.clearance.joint = name[0];
    // The rod is the joint's body that is not the crank (B) or the slider (C).
    const std::string other = name[0] == 'B' ? crank : slider;
    l.clearance.ball_on_rod = str(j, "ball_body") != other;
    l.clearance.ball_radius_m = num(j, "ball_radius_m", l.clearance.ball_radius_m);
    l.clearance.radial_clearance_m = num(j, "radial_clearance_m", 0.0);
    break;
  }

  if (s.contains("sensor") && s["sensor"].is_object()) {
    const json& sn = s["sensor"];
    const std::string body = str(sn, "body");
    l.sensor.present = true;
    l.sensor.body = body == slider ? rssp::LinkBody::Slider : body == crank ? rssp::LinkBody::Crank : rssp::LinkBody::Rod;
    if (sn.contains("axis") && sn["axis"].is_array() && sn["axis"].size() == 3) {
      const math::Vec3 a(sn["axis"][0].get<double>(), sn["axis"][1].get<double>(), sn["axis"][2].get<double>());
      if (a.norm() > 0.0) l.sensor.axis_W = a.normalized();
    }
  }
  return l;
}

}  // namespace jw::study
