#pragma once
// Closed-form kinematics of an R-S-S-P slider-crank with ideal joints
// (docs/model.md, "Frame, bodies, joints"): with phi = theta + crank_angle_offset,
//   yB = yA - r sin(phi), zB = zA + r cos(phi),
//   x(theta) = xA + sqrt(L^2 - (yB - guide_y)^2 - (zB - guide_z)^2),
// phi measured from +z about +x. Derivatives follow by the chain rule.
//
// This is the only description of an RSSP rig's geometry in the code: a study's
// own comes from study::readRsspGeometry (core/study/rssp_geometry.h), and
// study::applyRsspAssembly writes one back into a study.
namespace jw::rssp {

// The defaults are the reference rig (resources/studies/rssp-reference.json):
// anything shown for, or computed from, a study takes that study's geometry
// (study::readRsspGeometry), never these numbers.
struct RsspGeometry {
  double crank_pivot_y_m = 0.10;  // A = (xA, yA, zA)
  double crank_pivot_z_m = 0.12;
  double crank_length_m = 0.08;   // r = |AB|
  double rod_length_m = 0.30;     // L = |BC|
  double guide_offset_y_m = 0.0;  // the guide: the line along world x through (0, guide_y, guide_z)
  double guide_offset_z_m = 0.0;
  double crank_pivot_x_m = 0.0;   // the crank turns in the plane x = xA
  // Geometric crank angle (from +z about +x) minus the crank angle the study
  // reports (its driver's angle): the assembly pose's angle minus the driver's
  // initial angle. 0 when the crank is assembled along +z and the driver starts at 0.
  double crank_angle_offset_rad = 0.0;
};

struct SliderKinematics {
  double x_m;     // joint C's position along the guide (world x)
  double v_mps;   // dx/dt
  double a_mps2;  // d2x/dt2
};

// Slider position, velocity and acceleration at crank angle theta_rad (as the
// study reports it) with crank speed omega_radps and crank angular
// acceleration alpha_radps2.
SliderKinematics sliderKinematics(const RsspGeometry& g, double theta_rad, double omega_radps,
                                  double alpha_radps2 = 0.0);

}  // namespace jw::rssp
