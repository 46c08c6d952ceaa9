#include "core/study/study.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

namespace jw::study {

using nlohmann::json;
using math::Mat3;
using math::Vec3;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw StudyError(path + ": " + why); }

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A JSON object with the path that leads to it, for error messages.
class Node {
 public:
  Node(const json& j, std::string path) : j_(j), path_(std::move(path)) {}
  const json& raw() const { return j_; }
  const std::string& path() const { return path_; }
  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return j_.is_object() && j_.contains(key) && !j_.at(key).is_null(); }

  void requireObject() const {
    if (!j_.is_object()) fail(path_.empty() ? "study" : path_, "must be a JSON object");
  }
  void allowOnly(const std::set<std::string>& keys) const {
    requireObject();
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!keys.count(it.key()) && it.key() != "description" && it.key() != "notes")
        fail(sub(it.key()), "unknown field (a typo?)");
  }
  Node child(const std::string& key) const {
    if (!has(key)) fail(sub(key), "is missing");
    return Node(j_.at(key), sub(key));
  }
  double number(const std::string& key) const {
    if (!has(key)) fail(sub(key), "is missing");
    const json& v = j_.at(key);
    if (!v.is_number()) fail(sub(key), "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(sub(key), "must be finite");
    return d;
  }
  double number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }
  double positive(const std::string& key) const {
    const double d = number(key);
    if (!(d > 0.0)) fail(sub(key), "must be positive (got " + fmt(d) + ")");
    return d;
  }
  double positive(const std::string& key, double fallback) const { return has(key) ? positive(key) : fallback; }
  double nonNegative(const std::string& key, double fallback) const {
    const double d = number(key, fallback);
    if (d < 0.0) fail(sub(key), "must not be negative (got " + fmt(d) + ")");
    return d;
  }
  std::string string(const std::string& key) const {
    if (!has(key)) fail(sub(key), "is missing");
    if (!j_.at(key).is_string()) fail(sub(key), "must be a string");
    return j_.at(key).get<std::string>();
  }
  std::string string(const std::string& key, const std::string& fallback) const {
    return has(key) ? string(key) : fallback;
  }
  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_boolean()) fail(sub(key), "must be true or false");
    return j_.at(key).get<bool>();
  }
  int integer(const std::string& key, int fallback) const {
    if (!has(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_number_integer()) fail(sub(key), "must be an integer");
    return v.get<int>();
  }
  Vec3 vec3(const std::string& key) const {
    if (!has(key)) fail(sub(key), "is missing");
    const json& v = j_.at(key);
    if (!v.is_array() || v.size() != 3) fail(sub(key), "must be an array of 3 numbers");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) fail(sub(key), "must be an array of 3 finite numbers");
      out[i] = v[i].get<double>();
    }
    return out;
  }
  Vec3 vec3(const std::string& key, const Vec3& fallback) const { return has(key) ? vec3(key) : fallback; }
  Vec3 direction(const std::string& key) const {
    const Vec3 v = vec3(key);
    if (v.norm() < 1e-12) fail(sub(key), "must be a non-zero direction");
    return v.normalized();
  }

 private:
  const json& j_;
  std::string path_;
};

contact::Material readMaterial(const Node& mats, const std::string& name, const std::string& refPath) {
  if (!mats.has(name)) fail(refPath, "material '" + name + "' is not defined in materials");
  Node m = mats.child(name);
  m.allowOnly({"youngs_modulus_Pa", "poisson_ratio", "hardness_Pa"});
  contact::Material out;
  out.name = name;
  out.youngs_modulus_Pa = m.positive("youngs_modulus_Pa");
  out.poisson_ratio = m.number("poisson_ratio");
  if (!(out.poisson_ratio > -1.0 && out.poisson_ratio < 0.5))
    fail(m.sub("poisson_ratio"), "must lie in (-1, 0.5) (got " + fmt(out.poisson_ratio) + ")");
  out.hardness_Pa = m.positive("hardness_Pa");
  return out;
}

int bodyRef(const mb::Model& model, const Node& n, const std::string& key) {
  const std::string name = n.string(key);
  const int idx = model.bodyIndex(name);
  if (idx == -2) fail(n.sub(key), "references a missing body '" + name + "'");
  return idx;
}

mb::ClearanceJoint readClearanceJoint(const mb::Model& model, const Node& mats, const Node& j, const std::string& name) {
  j.allowOnly({"type", "ball_body", "socket_body", "point_m", "ideal", "ball_radius_m", "radial_clearance_m",
               "ball_material", "shell_material", "substrate_thickness_m", "coating", "contact", "friction", "wear"});
  mb::ClearanceJoint cj;
  cj.name = name;
  cj.ball_body = bodyRef(model, j, "ball_body");
  cj.socket_body = bodyRef(model, j, "socket_body");
  if (cj.ball_body == cj.socket_body) fail(j.sub("socket_body"), "must differ from ball_body");
  cj.p_centre_W = j.vec3("point_m");
  cj.ideal = j.boolean("ideal", false);
  contact::ClearanceContactParams& p = cj.contact;
  p.ball_radius_m = j.positive("ball_radius_m");
  p.radial_clearance_m = j.number("radial_clearance_m");
  if (p.radial_clearance_m < 0.0) fail(j.sub("radial_clearance_m"), "must not be negative (got " + fmt(p.radial_clearance_m) + ")");
  if (!cj.ideal && !(p.radial_clearance_m > 0.0))
    fail(j.sub("radial_clearance_m"), "must be positive for a clearance joint (set \"ideal\": true for none)");
  if (p.radial_clearance_m >= p.ball_radius_m) fail(j.sub("radial_clearance_m"), "must be smaller than ball_radius_m");
  p.ball_material = readMaterial(mats, j.string("ball_material"), j.sub("ball_material"));
  p.shell_material = readMaterial(mats, j.string("shell_material"), j.sub("shell_material"));
  p.substrate_thickness_m = j.positive("substrate_thickness_m", 0.005);
  if (j.has("coating")) {
    Node c = j.child("coating");
    c.allowOnly({"material", "thickness_m"});
    p.coating = contact::Coating{readMaterial(mats, c.string("material"), c.sub("material")), c.positive("thickness_m")};
  }
  Node ct = j.child("contact");
  ct.allowOnly({"elastic_model", "damping_model", "restitution", "impact_velocity_floor_mps"});
  const std::string em = ct.string("elastic_model");
  if (em == "hertz") p.elastic = contact::ElasticModel::Hertz;
  else if (em == "elastic_foundation") p.elastic = contact::ElasticModel::ElasticFoundation;
  else if (em == "coating_published") p.elastic = contact::ElasticModel::CoatingPublished;
  else if (em == "coating_foundation") p.elastic = contact::ElasticModel::CoatingFoundation;
  else fail(ct.sub("elastic_model"), "unknown model '" + em + "' (hertz, elastic_foundation, coating_published, coating_foundation)");
  if ((p.elastic == contact::ElasticModel::CoatingPublished || p.elastic == contact::ElasticModel::CoatingFoundation) &&
      !p.coating)
    fail(ct.sub("elastic_model"), "'" + em + "' needs a coating (joints." + name + ".coating)");
  const std::string dm = ct.string("damping_model", "flores");
  if (dm == "none") p.damping = contact::DampingModel::None;
  else if (dm == "lankarani_nikravesh") p.damping = contact::DampingModel::LankaraniNikravesh;
  else if (dm == "flores") p.damping = contact::DampingModel::Flores;
  else if (dm == "hu_guo") p.damping = contact::DampingModel::HuGuo;
  else fail(ct.sub("damping_model"), "unknown model '" + dm + "' (none, lankarani_nikravesh, flores, hu_guo)");
  p.restitution = ct.number("restitution", 0.9);
  if (!(p.restitution > 0.0 && p.restitution <= 1.0)) fail(ct.sub("restitution"), "must lie in (0, 1] (got " + fmt(p.restitution) + ")");
  p.impact_velocity_floor_mps = ct.positive("impact_velocity_floor_mps", 1e-3);
  if (j.has("friction")) {
    Node f = j.child("friction");
    f.allowOnly({"model", "coefficient", "stick_velocity_mps", "slip_velocity_mps"});
    const std::string fm = f.string("model", "ambrosio");
    if (fm != "ambrosio" && fm != "none") fail(f.sub("model"), "unknown model '" + fm + "' (ambrosio, none)");
    p.friction.enabled = fm == "ambrosio";
    p.friction.coefficient = f.nonNegative("coefficient", 0.0);
    p.friction.stick_velocity_mps = f.nonNegative("stick_velocity_mps", 1e-4);
    p.friction.slip_velocity_mps = f.positive("slip_velocity_mps", 1e-3);
    if (!(p.friction.slip_velocity_mps > p.friction.stick_velocity_mps))
      fail(f.sub("slip_velocity_mps"), "must exceed stick_velocity_mps");
  } else {
    p.friction.enabled = false;
  }
  if (j.has("wear")) {
    Node w = j.child("wear");
    w.allowOnly({"coefficient_m2_per_N", "jump_tolerance", "mesh_nodes"});
    p.wear_coefficient_m2_per_N = w.nonNegative("coefficient_m2_per_N", 0.0);
    p.wear_jump_tolerance = w.positive("jump_tolerance", p.wear_jump_tolerance);
    if (!(p.wear_jump_tolerance < 1.0)) fail(w.sub("jump_tolerance"), "must be below 1 (a relative change)");
    p.wear_mesh_nodes = w.integer("mesh_nodes", p.wear_mesh_nodes);
    if (p.wear_mesh_nodes < 600 || p.wear_mesh_nodes > 20'000'000)
      fail(w.sub("mesh_nodes"), "must be between 600 and 20000000");
  }
  return cj;
}


std::string fmtPoint(const Vec3& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")"; }

// An R-S-S-P (docs/model.md: A revolute ground-crank, B spherical crank-rod, C
// rod-slider, D prismatic ground-slider) must assemble and turn: the engine
// takes every joint point as given, so a C off the guide or a rod too short
// for part of the revolution would otherwise only show as a run that stops
// ("diverged or too stiff") where the crank pin leaves the rod's reach.
// Studies of another topology are not concerned. Tolerance: 1e-6 m, as
// withRsspGeometry (core/study/rssp_geometry_edit.h).
void checkRsspAssembly(const mb::Model& model) {
  constexpr double kTol_m = 1e-6;
  auto find = [&](const char* name) -> const mb::Joint* {
    for (const auto& j : model.joints)
      if (j.name == name) return &j;
    return nullptr;
  };
  auto other = [](const mb::Joint& j, int body) { return j.body_i == body ? j.body_j : j.body_j == body ? j.body_i : -3; };
  const mb::Joint *A = find("A"), *B = find("B"), *D = find("D");
  if (!A || !B || !D || A->type != mb::JointType::Revolute || B->type != mb::JointType::Spherical ||
      D->type != mb::JointType::Prismatic)
    return;
  const int crank = other(*A, mb::kGround), rod = crank >= 0 ? other(*B, crank) : -3, slider = other(*D, mb::kGround);
  if (crank < 0 || rod < 0 || slider < 0 || rod == slider || crank == slider) return;
  // C: an ideal or clearance spherical joint, or a universal one, between rod and slider.
  std::optional<Vec3> C;
  auto links = [&](int a, int b) { return (a == rod && b == slider) || (a == slider && b == rod); };
  if (const mb::Joint* c = find("C"); c && c->type != mb::JointType::Prismatic && c->type != mb::JointType::Fixed &&
                                      links(c->body_i, c->body_j))
    C = c->p_joint_W;
  for (const auto& cj : model.clearance_joints)
    if (cj.name == "C" && links(cj.ball_body, cj.socket_body)) C = cj.p_centre_W;
  if (!C) return;

  // C on the guide line of D (the slider's centre runs on its guide).
  const Vec3 e = D->axis_W.normalized();
  const Vec3 rel = *C - D->p_joint_W;
  const double off_m = (rel - rel.dot(e) * e).norm();
  if (off_m > kTol_m)
    fail("joints.C", "joint C " + fmtPoint(*C) + " m is " + fmt(off_m * 1e3) + " mm off the guide line of joint D (through " +
                         fmtPoint(D->p_joint_W) + " m along " + fmtPoint(e) + "): the mechanism cannot assemble");

  // Driven round a full revolution, the crank pin B stays within the rod's reach of the guide line.
  if (!model.driver || model.driver->joint < 0 || &model.joints[model.driver->joint] != A) return;
  const Vec3 a = A->axis_W.normalized();
  const Vec3 u = B->p_joint_W - A->p_joint_W;
  const Vec3 w = u.dot(a) * a, p = u - w, q = a.cross(p);  // B(t) = A + w + p cos t + q sin t
  const double L = (*C - B->p_joint_W).norm();
  auto toGuide_m = [&](double t) {
    const Vec3 r = A->p_joint_W + w + p * std::cos(t) + q * std::sin(t) - D->p_joint_W;
    return (r - r.dot(e) * e).norm();
  };
  // The distance is smooth in t (a second-order trigonometric polynomial when
  // squared): a grid finds the farthest bracket, a golden-section search refines it.
  constexpr int kGrid = 720;
  const double h = 2.0 * std::numbers::pi / kGrid;
  int best = 0;
  for (int k = 1; k < kGrid; ++k)
    if (toGuide_m(k * h) > toGuide_m(best * h)) best = k;
  double lo = (best - 1) * h, hi = (best + 1) * h;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 80; ++it) {
    const double m1 = hi - gr * (hi - lo), m2 = lo + gr * (hi - lo);
    if (toGuide_m(m1) < toGuide_m(m2)) lo = m1;
    else hi = m2;
  }
  const double tFar = 0.5 * (lo + hi), dFar = std::max(toGuide_m(tFar), toGuide_m(best * h));
  if (L - dFar < kTol_m) {
    // The crank angle the study reports there: the driver's, initial at the assembly pose (sign: joint A's sense).
    const double sense = A->body_i == mb::kGround ? 1.0 : -1.0;
    double deg = std::fmod((model.driver->initial_angle_rad + sense * tFar) / kDeg, 360.0);
    if (deg < 0.0) deg += 360.0;
    fail("joints.B", "the rod from joint B to joint C is " + fmt(L * 1e3) + " mm long, " +
                         (L < dFar ? fmt((dFar - L) * 1e3) + " mm shorter than" : "not more than 0.001 mm longer than") +
                         " the " + fmt(dFar * 1e3) + " mm from the crank pin to the guide line of joint D at crank angle " +
                         fmt(std::round(deg * 10.0) / 10.0) + " deg: the mechanism cannot turn a full revolution");
  }
}
}  // namespace

json parseStudyJson(const std::string& text, const std::string& sourceName) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset: turn it into line and column.
    size_t line = 1, col = 1;
    for (size_t i = 0; i < text.size() && i + 1 < e.byte; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw StudyError(sourceName + ":" + std::to_string(line) + ":" + std::to_string(col) + ": not valid JSON (" +
                     e.what() + ")");
  } catch (const json::exception& e) {  // e.g. out_of_range 406, a number beyond double (fuzz_study_json)
    throw StudyError(sourceName + ": not valid JSON (" + e.what() + ")");
  }
}

std::vector<SchemeInfo> listSchemes(const json& doc) {
  std::vector<SchemeInfo> out;
  if (!doc.is_object() || !doc.contains("schemes") || !doc["schemes"].is_object()) return out;
  for (auto it = doc["schemes"].begin(); it != doc["schemes"].end(); ++it) {
    SchemeInfo s;
    try {
      s.id = std::stoi(it.key());
    } catch (...) {
      fail("schemes." + it.key(), "a scheme key must be an integer");
    }
    s.name = it.value().value("name", "Scheme " + it.key());
    s.description = it.value().value("description", "");
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const SchemeInfo& a, const SchemeInfo& b) { return a.id < b.id; });
  return out;
}

Study buildStudy(const json& doc, std::optional<int> scheme) {
  Study st;
  Node top(doc, "");
  top.requireObject();
  if (top.string("format", "jointwear-study") != "jointwear-study")
    fail("format", "must be \"jointwear-study\" (is this a JointWear study file?)");
  if (top.integer("format_version", 1) > 1)
    fail("format_version", "this study was written by a newer JointWear (version " +
                               std::to_string(top.integer("format_version", 1)) + "; this one reads 1)");
  json resolved = doc;
  if (scheme) {
    const std::string key = std::to_string(*scheme);
    if (!doc.contains("schemes") || !doc["schemes"].contains(key)) {
      std::string have;
      for (const auto& s : listSchemes(doc)) have += (have.empty() ? "" : ", ") + std::to_string(s.id);
      fail("schemes", "there is no scheme " + key + (have.empty() ? " (the study has none)" : " (have " + have + ")"));
    }
    const json& sc = doc["schemes"][key];
    st.scheme_name = sc.value("name", "Scheme " + key);
    if (sc.contains("patch")) resolved.merge_patch(sc["patch"]);
    st.scheme = *scheme;
  }
  resolved.erase("schemes");
  st.resolved = resolved;
  Node root(st.resolved, "");
  root.allowOnly({"format", "format_version", "name", "gravity_mps2", "materials", "bodies", "joints", "driver",
                  "loads", "outputs", "solver", "sensor", "base_motion"});
  st.name = root.string("name", "unnamed study");
  mb::Model& model = st.model;
  model.gravity_W_mps2 = root.vec3("gravity_mps2", Vec3(0, 0, -9.81));
  static const json kNoMaterials = json::object();
  Node mats = root.has("materials") ? root.child("materials") : Node(kNoMaterials, "materials");
  mats.requireObject();

  Node bodies = root.child("bodies");
  bodies.requireObject();
  if (bodies.raw().empty()) fail("bodies", "the study has no bodies");
  for (auto it = bodies.raw().begin(); it != bodies.raw().end(); ++it) {
    if (it.key() == "ground") fail("bodies.ground", "'ground' is the fixed world and cannot be a body");
    Node b = bodies.child(it.key());
    b.allowOnly({"mass_kg", "inertia_kgm2", "position_m", "x_axis", "y_axis", "velocity_mps", "angular_velocity_radps"});
    mb::Body body;
    body.name = it.key();
    body.mass_kg = b.positive("mass_kg");
    const json& I = b.child("inertia_kgm2").raw();
    if (!I.is_array() || (I.size() != 3 && I.size() != 6))
      fail(b.sub("inertia_kgm2"), "must be [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]");
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (size_t k = 0; k < I.size(); ++k) {
      if (!I[k].is_number() || !std::isfinite(I[k].get<double>())) fail(b.sub("inertia_kgm2"), "entries must be finite numbers");
      v[k] = I[k].get<double>();
    }
    body.inertia_B_kgm2 << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    Eigen::SelfAdjointEigenSolver<Mat3> es(body.inertia_B_kgm2);
    if (!(es.eigenvalues().minCoeff() > 0.0))
      fail(b.sub("inertia_kgm2"), "is not positive definite (smallest principal moment " + fmt(es.eigenvalues().minCoeff()) + ")");
    const Vec3 d = es.eigenvalues();
    if (d[0] + d[1] < d[2] * (1 - 1e-9) || d[0] + d[2] < d[1] * (1 - 1e-9) || d[1] + d[2] < d[0] * (1 - 1e-9))
      fail(b.sub("inertia_kgm2"), "violates the triangle inequality of principal moments (not a physical body)");
    body.p_WBo_W = b.vec3("position_m");
    const Vec3 x = b.direction("x_axis"), y = b.direction("y_axis");
    if (x.cross(y).norm() < 1e-6) fail(b.sub("y_axis"), "must not be parallel to x_axis");
    body.R_WB = math::frameFromAxes(x, y);
    body.v_WBo_W = b.vec3("velocity_mps", Vec3::Zero());
    body.w_WB_W = b.vec3("angular_velocity_radps", Vec3::Zero());
    model.bodies.push_back(body);
  }

  Node joints = root.child("joints");
  joints.requireObject();
  for (auto it = joints.raw().begin(); it != joints.raw().end(); ++it) {
    Node j = joints.child(it.key());
    j.requireObject();
    const std::string type = j.string("type");
    if (type == "clearance_spherical") {
      model.clearance_joints.push_back(readClearanceJoint(model, mats, j, it.key()));
      continue;
    }
    mb::Joint jt;
    jt.name = it.key();
    if (type == "revolute") jt.type = mb::JointType::Revolute;
    else if (type == "spherical") jt.type = mb::JointType::Spherical;
    else if (type == "universal") jt.type = mb::JointType::Universal;
    else if (type == "prismatic") jt.type = mb::JointType::Prismatic;
    else if (type == "fixed") jt.type = mb::JointType::Fixed;
    else fail(j.sub("type"), "unknown joint type '" + type + "' (revolute, spherical, universal, prismatic, fixed, clearance_spherical)");
    j.allowOnly({"type", "body_i", "body_j", "point_m", "axis", "axis_j", "friction"});
    jt.body_i = bodyRef(model, j, "body_i");
    jt.body_j = bodyRef(model, j, "body_j");
    if (jt.body_i == jt.body_j) fail(j.sub("body_j"), "must differ from body_i");
    jt.p_joint_W = j.vec3("point_m");
    if (jt.type == mb::JointType::Revolute || jt.type == mb::JointType::Prismatic || jt.type == mb::JointType::Universal)
      jt.axis_W = j.direction("axis");
    if (j.has("friction")) {
      if (jt.type != mb::JointType::Prismatic) fail(j.sub("friction"), "friction is modelled on prismatic joints only");
      Node f = j.child("friction");
      f.allowOnly({"coulomb_coefficient", "viscous_Nspm", "stick_velocity_mps", "slip_velocity_mps"});
      mb::GuideFriction gf;
      gf.coulomb_coefficient = f.nonNegative("coulomb_coefficient", 0.0);
      if (gf.coulomb_coefficient > 2.0) fail(f.sub("coulomb_coefficient"), "must not exceed 2");
      gf.viscous_Nspm = f.nonNegative("viscous_Nspm", 0.0);
      gf.stick_velocity_mps = f.nonNegative("stick_velocity_mps", 1e-4);
      gf.slip_velocity_mps = f.positive("slip_velocity_mps", 1e-3);
      if (!(gf.slip_velocity_mps > gf.stick_velocity_mps)) fail(f.sub("slip_velocity_mps"), "must exceed stick_velocity_mps");
      jt.friction = gf;
    }
    if (jt.type == mb::JointType::Universal) {
      jt.axis_j_W = j.direction("axis_j");
      if (std::abs(jt.axis_W.dot(jt.axis_j_W)) > 1e-9) fail(j.sub("axis_j"), "must be perpendicular to axis");
    }
    model.joints.push_back(jt);
  }

  if (root.has("driver")) {
    Node d = root.child("driver");
    d.allowOnly({"type", "joint", "speed_rpm", "speed_radps", "initial_angle_deg", "harmonics", "table"});
    mb::Driver drv;
    const std::string jn = d.string("joint");
    drv.joint = -1;
    for (size_t k = 0; k < model.joints.size(); ++k)
      if (model.joints[k].name == jn) drv.joint = static_cast<int>(k);
    if (drv.joint < 0) fail(d.sub("joint"), "references a missing joint '" + jn + "'");
    if (model.joints[drv.joint].type != mb::JointType::Revolute) fail(d.sub("joint"), "the driven joint must be revolute");
    if (d.has("speed_rpm")) drv.speed_radps = d.number("speed_rpm") * kRpm;
    else drv.speed_radps = d.number("speed_radps");
    if (drv.speed_radps == 0.0) fail(d.sub("speed_rpm"), "must not be zero");
    drv.initial_angle_rad = d.number("initial_angle_deg", 0.0) * kDeg;
    const std::string type = d.string("type", "constant_speed");
    if (type == "constant_speed") {
      drv.law = mb::Driver::Law::ConstantSpeed;
    } else if (type == "speed_harmonics_of_angle") {
      drv.law = mb::Driver::Law::SpeedHarmonicsOfAngle;
      const json& hs = d.child("harmonics").raw();
      if (!hs.is_array()) fail(d.sub("harmonics"), "must be an array");
      for (size_t k = 0; k < hs.size(); ++k) {
        Node h(hs[k], d.sub("harmonics") + "[" + std::to_string(k) + "]");
        h.allowOnly({"order", "relative_amplitude", "phase_deg"});
        mb::Driver::Harmonic hh{h.positive("order"), h.number("relative_amplitude"), h.number("phase_deg", 0.0) * kDeg};
        if (std::abs(hh.relative_amplitude) >= 0.5) fail(h.sub("relative_amplitude"), "must be below 0.5 in magnitude");
        drv.harmonics.push_back(hh);
      }
    } else if (type == "speed_table_of_time") {
      drv.law = mb::Driver::Law::SpeedTableOfTime;
      Node tb = d.child("table");
      tb.allowOnly({"time_s", "speed_rpm"});
      const json &ts = tb.child("time_s").raw(), &ws = tb.child("speed_rpm").raw();
      if (!ts.is_array() || !ws.is_array() || ts.size() != ws.size() || ts.size() < 2)
        fail(tb.path(), "time_s and speed_rpm must be arrays of the same length, at least 2");
      for (size_t k = 0; k < ts.size(); ++k) {
        if (!ts[k].is_number() || !ws[k].is_number()) fail(tb.path(), "entries must be numbers");
        if (k > 0 && !(ts[k].get<double>() > ts[k - 1].get<double>())) fail(tb.sub("time_s"), "must be strictly increasing");
        drv.table_time_s.push_back(ts[k].get<double>());
        drv.table_speed_radps.push_back(ws[k].get<double>() * kRpm);
      }
    } else {
      fail(d.sub("type"), "unknown driver type '" + type + "' (constant_speed, speed_harmonics_of_angle, speed_table_of_time)");
    }
    model.driver = drv;
  }

  if (root.has("loads")) {
    const json& ls = root.child("loads").raw();
    if (!ls.is_array()) fail("loads", "must be an array");
    for (size_t k = 0; k < ls.size(); ++k) {
      Node l(ls[k], "loads[" + std::to_string(k) + "]");
      l.allowOnly({"body", "force_N", "point_m", "torque_Nm"});
      mb::AppliedLoad al;
      al.body = bodyRef(model, l, "body");
      if (al.body < 0) fail(l.sub("body"), "a load on the ground does nothing");
      al.force_W_N = l.vec3("force_N", Vec3::Zero());
      al.point_B_m = l.vec3("point_m", Vec3::Zero());
      al.torque_W_Nm = l.vec3("torque_Nm", Vec3::Zero());
      model.loads.push_back(al);
    }
  }

  if (root.has("base_motion")) {
    Node b = root.child("base_motion");
    b.allowOnly({"axis", "frequency_hz", "acceleration_amplitude_mps2", "phase_deg"});
    mb::BaseMotion bm;
    bm.axis_W = b.direction("axis");
    bm.frequency_hz = b.positive("frequency_hz");
    bm.acceleration_amplitude_mps2 = b.nonNegative("acceleration_amplitude_mps2", 0.0);
    bm.phase_rad = b.number("phase_deg", 0.0) * kDeg;
    model.base_motion = bm;
  }
  if (root.has("sensor")) {
    Node s = root.child("sensor");
    s.allowOnly({"body", "axis", "tilt_deg", "offset_mps2", "measures_gravity", "resonance"});
    mb::Sensor sn;
    sn.body = bodyRef(model, s, "body");
    if (sn.body < 0) fail(s.sub("body"), "the sensor must sit on a body, not on the ground");
    const Vec3 axisW = s.has("axis") ? s.direction("axis") : Vec3::UnitX();
    // Tilt of the sensor axis: rotations about the body's y then z axes (pitch, yaw), degrees.
    Vec3 tilt = Vec3::Zero();
    if (s.has("tilt_deg")) {
      const json& t = s.child("tilt_deg").raw();
      if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
        fail(s.sub("tilt_deg"), "must be [pitch_deg, yaw_deg]");
      tilt = Vec3(0.0, t[0].get<double>(), t[1].get<double>());
      if (std::abs(tilt.y()) > 45.0 || std::abs(tilt.z()) > 45.0) fail(s.sub("tilt_deg"), "tilts beyond 45 degrees are not a misalignment");
    }
    const mb::Body& body = model.bodies[sn.body];
    const Vec3 axisB = body.R_WB.transpose() * axisW;
    sn.axis_B = (Eigen::AngleAxisd(tilt.z() * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(tilt.y() * kDeg, Vec3::UnitY()) *
                 axisB).normalized();
    sn.offset_mps2 = s.number("offset_mps2", 0.0);
    sn.measures_gravity = s.boolean("measures_gravity", false);
    if (s.has("resonance")) {
      Node r = s.child("resonance");
      r.allowOnly({"natural_frequency_hz", "damping_ratio"});
      sn.resonant = true;
      sn.natural_frequency_hz = r.positive("natural_frequency_hz");
      sn.damping_ratio = r.positive("damping_ratio");
      if (sn.damping_ratio > 10.0) fail(r.sub("damping_ratio"), "must not exceed 10");
    }
    model.sensor = sn;
  }
  if (root.has("outputs")) {
    Node o = root.child("outputs");
    o.allowOnly({"slider_body", "slider_axis", "crank_body", "sample_rate_hz"});
    if (o.has("slider_body")) st.outputs.slider_body = bodyRef(model, o, "slider_body");
    st.outputs.slider_axis_W = o.has("slider_axis") ? o.direction("slider_axis") : Vec3::UnitX();
    if (o.has("crank_body")) st.outputs.crank_body = bodyRef(model, o, "crank_body");
    st.outputs.sample_rate_hz = o.positive("sample_rate_hz", 5000.0);
  }

  if (root.has("solver")) {
    Node s = root.child("solver");
    s.allowOnly({"method", "relative_tolerance", "length_scale_m", "velocity_scale_mps", "max_step_s", "settling_cycles",
                 "cycles", "duration_s", "projection_tolerance"});
    const std::string method = s.string("method", "dopri5");
    if (method != "dopri5") fail(s.sub("method"), "unknown method '" + method + "' (dopri5)");
    auto& is = st.run.integrator;
    is.relative_tolerance = s.positive("relative_tolerance", 1e-6);
    if (is.relative_tolerance >= 0.1) fail(s.sub("relative_tolerance"), "must be below 0.1");
    st.run.length_scale_given = s.has("length_scale_m");
    is.length_scale_m = s.positive("length_scale_m", is.length_scale_m);
    is.velocity_scale_mps = s.positive("velocity_scale_mps", is.velocity_scale_mps);
    is.max_step_s = s.positive("max_step_s", is.max_step_s);
    is.projection_tolerance = s.positive("projection_tolerance", is.projection_tolerance);
    st.run.settling_cycles = s.integer("settling_cycles", 3);
    if (st.run.settling_cycles < 0) fail(s.sub("settling_cycles"), "must not be negative");
    st.run.cycles = s.integer("cycles", 1);
    if (st.run.cycles < 1) fail(s.sub("cycles"), "must be at least 1");
    st.run.duration_s = s.nonNegative("duration_s", 0.0);
  }
  if (!st.run.length_scale_given) {
    // Positions are resolved relative to the smallest clearance (the contact
    // penetrations live on that scale), or to 1 cm without clearance joints.
    double L = 0.01;
    for (const auto& cj : model.clearance_joints)
      if (!cj.ideal) L = std::min(L, cj.contact.radial_clearance_m);
    st.run.integrator.length_scale_m = L;
  }
  if (!model.driver && st.run.duration_s <= 0.0 && root.has("solver"))
    fail("solver.duration_s", "a study without a driver needs a positive duration_s");
  // Building the engine's System checks joint topology (missing bodies, redundancy).
  try {
    mb::System check(model);
  } catch (const std::invalid_argument& e) {
    throw StudyError(std::string("joints: ") + e.what());
  }
  checkRsspAssembly(model);
  return st;
}

Study loadStudyFile(const std::string& path, std::optional<int> scheme) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyError(path + ": cannot open the study file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return buildStudy(parseStudyJson(ss.str(), path), scheme);
}

}  // namespace jw::study
