#pragma once
// Closed-form kinematics of the reference R-S-S-P slider-crank with ideal joints
// (docs/model.md, "Frame, bodies, joints"):
//   yB = yA - r sin(theta), zB = zA + r cos(theta), x(theta) = sqrt(L^2 - yB^2 - zB^2),
// theta measured from +z about +x. Derivatives follow by the chain rule.
namespace jw::rssp {

struct RsspGeometry {
  double crank_pivot_y_m = 0.10;  // A = (0, yA, zA)
  double crank_pivot_z_m = 0.12;
  double crank_length_m = 0.08;
  double rod_length_m = 0.30;
};

struct SliderKinematics {
  double x_m;     // slider position along the guide
  double v_mps;   // dx/dt
  double a_mps2;  // d2x/dt2
};

// Slider position, velocity and acceleration at crank angle theta_rad with crank
// speed omega_radps and crank angular acceleration alpha_radps2.
SliderKinematics sliderKinematics(const RsspGeometry& g, double theta_rad, double omega_radps,
                                  double alpha_radps2 = 0.0);

}  // namespace jw::rssp
