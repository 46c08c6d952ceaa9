#pragma once
// Parameters of a clearance spherical joint's contact: geometry, materials,
// normal force model, hysteresis damping, friction and wear coefficient.
#include <optional>

#include "core/contact/material.h"

namespace jw::contact {

enum class ElasticModel {
  Hertz,               // Hertz sphere-in-socket with the materials' E*
  ElasticFoundation,   // Winkler foundation of the (uncoated) shell substrate
  CoatingPublished,    // Hertz with the paper's equivalent modulus E*_w (eqs. 7-9 as published)
  CoatingFoundation,   // Winkler foundation with the layered (coating + substrate) stiffness
};
enum class DampingModel { None, LankaraniNikravesh, Flores, HuGuo };

struct Coating {
  Material material;
  double thickness_m = 0.0;
};

struct FrictionParams {
  bool enabled = true;
  double coefficient = 0.0;
  double stick_velocity_mps = 1e-4;  // v0 of the Ambrosio blend: no friction below
  double slip_velocity_mps = 1e-3;   // v1: full Coulomb friction above
};

struct ClearanceContactParams {
  double ball_radius_m = 0.0;        // R1
  double radial_clearance_m = 0.0;   // c = R2 - R1 (to the coating surface when coated)
  Material ball_material;
  Material shell_material;           // the substrate when coated
  std::optional<Coating> coating;
  double substrate_thickness_m = 0.005;
  ElasticModel elastic = ElasticModel::Hertz;
  DampingModel damping = DampingModel::Flores;
  double restitution = 0.9;
  double impact_velocity_floor_mps = 1e-3;
  FrictionParams friction;
  double wear_coefficient_m2_per_N = 0.0;  // k = K_W / H of Archard's law
  // Wear prediction (core/wear): the cycle jump's tolerance on the relative change
  // of the maximum depth against two half jumps, and the shell mesh size (nodes).
  double wear_jump_tolerance = 0.01;
  int wear_mesh_nodes = 393216;  // a cubed sphere of 6 x 256^2 cells: about 0.06 mm spacing at R2 = 10.25 mm

  double socketRadius_m() const { return ball_radius_m + radial_clearance_m; }  // R2
};

const char* toString(ElasticModel m);
const char* toString(DampingModel m);

}  // namespace jw::contact
