#include "core/analysis/effect_library.h"

#include <algorithm>
#include <numbers>

#include "core/study/rssp_geometry.h"
#include "core/study/study.h"

namespace jw::analysis {

using nlohmann::json;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// An RSSP the closed form describes: the geometric variants need its geometry.
bool isRssp(const json& s) {
  try {
    study::readRsspGeometry(s);
    return true;
  } catch (const study::StudyError&) {
    return false;
  }
}

std::string prismaticJoint(const json& s) {
  if (!s.contains("joints")) return "";
  for (auto it = s["joints"].begin(); it != s["joints"].end(); ++it)
    if (it.value().value("type", "") == "prismatic") return it.key();
  return "";
}

bool clearanceActive(const json& s) {
  if (!s.contains("joints")) return false;
  for (auto it = s["joints"].begin(); it != s["joints"].end(); ++it)
    if (it.value().value("type", "") == "clearance_spherical" && !it.value().value("ideal", false)) return true;
  return false;
}

}  // namespace

std::vector<EffectVariant> effectLibrary(const json& s, double crank_hz, double fs) {
  std::vector<EffectVariant> lib;
  if (s.contains("driver")) {
    for (int n = 1; n <= 4; ++n) {
      EffectVariant v{"drive_speed_ripple", "order " + std::to_string(n), {}, {}, true};
      v.params.push_back({"a_cos", "", -0.2, 0.2, 0.0, 0.01});
      v.params.push_back({"a_sin", "", -0.2, 0.2, 0.0, 0.01});
      lib.push_back(v);
    }
  }
  // Like the masses, guide friction changes only forces when every joint is
  // ideal and the crank speed prescribed: it acts on the kinematics only through a clearance.
  if (!prismaticJoint(s).empty() && clearanceActive(s)) {
    EffectVariant v{"guide_friction", prismaticJoint(s), {}, {}, true};
    v.params.push_back({"coulomb_coefficient", "", 0.0, 0.5, 0.0, 0.05});
    v.params.push_back({"viscous_Nspm", "N s/m", 0.0, 100.0, 0.0, 5.0});
    // with clearance the response moves with the impacts, not smoothly: start points for the screening
    if (clearanceActive(s)) v.starts = {{0.07, 0.0}, {0.16, 0.0}, {0.27, 0.0}, {0.38, 0.0}, {0.0, 15.0}, {0.0, 45.0}};
    lib.push_back(v);
  }
  if (s.contains("sensor")) {
    const double flo = std::max(20.0, 10.0 * crank_hz), fhi = 0.45 * fs;
    EffectVariant r{"sensor_resonance", "", {}, {}, true};
    r.params.push_back({"natural_frequency_hz", "Hz", flo, fhi, NAN, 0.02, true});
    r.params.push_back({"damping_ratio", "", 0.005, 1.0, NAN, 0.05, true});
    for (int k = 0; k < 6; ++k) r.starts.push_back({flo * std::pow(fhi / flo, (k + 0.5) / 6.0), 0.05});
    lib.push_back(r);
    EffectVariant m{"sensor_misalignment", "", {}, {}, true};
    if (s["sensor"].value("measures_gravity", false))
      m.params.push_back({"pitch_deg", "deg", -30.0, 30.0, 0.0, 1.0});
    else  // only the tilt's magnitude acts (gain cos(tilt)); fitted as 1 - cos(tilt)
      m.params.push_back({"one_minus_cos_tilt", "", 0.0, 1.0 - std::cos(30.0 / kDeg), 0.0, 0.004});
    m.params.push_back({"offset_mps2", "m/s^2", -5.0, 5.0, 0.0, 0.05});
    lib.push_back(m);
  }
  if (isRssp(s)) {
    for (const char* g : {"crank_length", "rod_length", "crank_pivot_y", "crank_pivot_z"}) {
      EffectVariant v{"geometry_error", g, {}, {}, true};
      const double range = std::string(g) == "rod_length" ? 10.0 : 5.0;
      v.params.push_back({"delta_mm", "mm", -range, range, 0.0, 0.5});
      lib.push_back(v);
    }
  }
  if (s.contains("bodies") && clearanceActive(s)) {
    // With a prescribed crank and ideal joints the slider kinematics do not
    // depend on any mass: the effect exists only with clearance.
    for (const std::string& b : {std::string("slider"), std::string("rod")}) {
      if (!s["bodies"].contains(b)) continue;
      const double m = s["bodies"][b].value("mass_kg", 1.0);
      EffectVariant v{"mass_error", b, {}, {}, true};
      v.params.push_back({"delta_mass_kg", "kg", -0.5 * m, 1.0 * m, 0.0, 0.05 * m});
      v.starts = {{-0.3 * m}, {-0.12 * m}, {0.07 * m}, {0.18 * m}, {0.4 * m}, {0.75 * m}};
      lib.push_back(v);
    }
  }
  return lib;
}

json applyEffect(const json& study, const EffectVariant& v, const std::vector<double>& x) {
  json s = study;
  if (v.id == "drive_speed_ripple") {
    const int order = std::stoi(v.variant.substr(6));
    json& d = s["driver"];
    if (d.value("type", "constant_speed") != "speed_harmonics_of_angle") {
      d["type"] = "speed_harmonics_of_angle";
      d["harmonics"] = json::array();
    }
    d["harmonics"].push_back({{"order", order},
                              {"relative_amplitude", std::hypot(x[0], x[1])},
                              {"phase_deg", std::atan2(x[1], x[0]) * kDeg}});
  } else if (v.id == "guide_friction") {
    s["joints"][v.variant]["friction"] = {{"coulomb_coefficient", std::max(0.0, x[0])}, {"viscous_Nspm", std::max(0.0, x[1])}};
  } else if (v.id == "sensor_resonance") {
    s["sensor"]["resonance"] = {{"natural_frequency_hz", x[0]}, {"damping_ratio", x[1]}};
  } else if (v.id == "sensor_misalignment") {
    double pitch = 0.0;
    if (v.params[0].name == "pitch_deg") pitch = x[0];
    else pitch = std::acos(std::clamp(1.0 - x[0], -1.0, 1.0)) * kDeg;
    json t = s["sensor"].value("tilt_deg", json::array({0.0, 0.0}));
    s["sensor"]["tilt_deg"] = {t[0].get<double>() + pitch, t[1].get<double>()};
    s["sensor"]["offset_mps2"] = s["sensor"].value("offset_mps2", 0.0) + x[1];
  } else if (v.id == "geometry_error") {
    auto g = study::readRsspGeometry(s);
    const double d = x[0] * 1e-3;
    if (v.variant == "crank_length") g.crank_length_m += d;
    else if (v.variant == "rod_length") g.rod_length_m += d;
    else if (v.variant == "crank_pivot_y") g.crank_pivot_y_m += d;
    else if (v.variant == "crank_pivot_z") g.crank_pivot_z_m += d;
    s = study::applyRsspAssembly(s, g);
  } else if (v.id == "mass_error") {
    s["bodies"][v.variant]["mass_kg"] = s["bodies"][v.variant]["mass_kg"].get<double>() + x[0];
  } else if (v.id == "base_vibration") {
    s["base_motion"] = {{"axis", {1.0, 0.0, 0.0}}, {"frequency_hz", x[0]}, {"acceleration_amplitude_mps2", x[1]},
                        {"phase_deg", x.size() > 2 ? x[2] : 0.0}};
  }
  return s;
}

json effectParametersJson(const EffectVariant& v, const std::vector<double>& x, const std::vector<double>& sg) {
  json p = json::object();
  auto sig = [&](size_t i) { return i < sg.size() ? sg[i] : 0.0; };
  if (v.id == "drive_speed_ripple") {
    const double a = std::hypot(x[0], x[1]);
    p["order"] = std::stoi(v.variant.substr(6));
    p["relative_amplitude"] = a;
    p["phase_deg"] = std::atan2(x[1], x[0]) * kDeg;
    p["relative_amplitude_sigma"] = std::hypot(sig(0), sig(1)) / std::sqrt(2.0);
    p["phase_deg_sigma"] = a > 0 ? std::hypot(sig(0), sig(1)) / std::sqrt(2.0) / a * kDeg : 180.0;
  } else if (v.id == "sensor_misalignment" && v.params[0].name != "pitch_deg") {
    const double t = std::acos(std::clamp(1.0 - x[0], -1.0, 1.0));
    p["tilt_deg"] = t * kDeg;
    p["tilt_deg_sigma"] = (t > 1e-6 ? sig(0) / std::sin(t) : std::sqrt(2.0 * sig(0))) * kDeg;
    p["yaw_deg"] = 0.0;
    p["offset_mps2"] = x[1];
    p["offset_mps2_sigma"] = sig(1);
    p["note"] = "on a translating slider only the angle between sensor and guide acts; reported as pitch";
  } else {
    for (size_t i = 0; i < v.params.size() && i < x.size(); ++i) {
      p[v.params[i].name] = x[i];
      p[v.params[i].name + "_sigma"] = sig(i);
    }
    if (v.id == "geometry_error") p["dimension"] = v.variant;
    if (v.id == "mass_error") p["body"] = v.variant;
    if (v.id == "guide_friction") p["joint"] = v.variant;
  }
  return p;
}

std::vector<Perturbation> modelFormPerturbations(const json& s) {
  std::vector<Perturbation> out;
  if (s.contains("joints"))
    for (auto it = s["joints"].begin(); it != s["joints"].end(); ++it) {
      const json& j = it.value();
      if (j.value("type", "") != "clearance_spherical" || j.value("ideal", false)) continue;
      const std::string k = it.key();
      if (j.contains("radial_clearance_m")) {
        json t = s;
        t["joints"][k]["radial_clearance_m"] = j["radial_clearance_m"].get<double>() * 1.04;
        out.push_back({"joint " + k + " clearance +4 %", t, ""});
      }
      if (j.contains("friction") && j["friction"].contains("coefficient")) {
        json t = s;
        t["joints"][k]["friction"]["coefficient"] = j["friction"]["coefficient"].get<double>() + 0.015;
        out.push_back({"joint " + k + " friction coefficient +0.015", t, ""});
      }
      if (j.contains("contact") && j["contact"].contains("restitution")) {
        json t = s;
        t["joints"][k]["contact"]["restitution"] = std::max(0.05, j["contact"]["restitution"].get<double>() - 0.02);
        out.push_back({"joint " + k + " restitution -0.02", t, ""});
      }
    }
  if (s.contains("bodies") && clearanceActive(s))
    for (auto it = s["bodies"].begin(); it != s["bodies"].end(); ++it) {
      json t = s;
      t["bodies"][it.key()]["mass_kg"] = it.value()["mass_kg"].get<double>() * 1.01;
      out.push_back({it.key() + " mass +1 %", t, "mass_error/" + it.key()});
    }
  if (isRssp(s)) {
    auto g0 = study::readRsspGeometry(s);
    auto g = g0;
    g.crank_length_m += 0.05e-3;
    out.push_back({"crank length +0.05 mm (drawing tolerance)", study::applyRsspAssembly(s, g), "geometry_error/crank_length"});
    g = g0;
    g.rod_length_m += 0.1e-3;
    out.push_back({"rod length +0.1 mm (drawing tolerance)", study::applyRsspAssembly(s, g), "geometry_error/rod_length"});
  }
  if (s.contains("solver") && s["solver"].contains("relative_tolerance")) {
    json t = s;
    t["solver"]["relative_tolerance"] = s["solver"]["relative_tolerance"].get<double>() * 10.0;
    out.push_back({"solver tolerance x10", t, ""});
  }
  return out;
}

}  // namespace jw::analysis
