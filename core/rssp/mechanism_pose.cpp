#include "core/rssp/mechanism_pose.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace jw::rssp {

using math::Vec3;

namespace {

Vec3 crankPin(const RsspGeometry& g, double theta_rad) {
  const double phi = theta_rad + g.crank_angle_offset_rad;
  return {g.crank_pivot_x_m, g.crank_pivot_y_m - g.crank_length_m * std::sin(phi),
          g.crank_pivot_z_m + g.crank_length_m * std::cos(phi)};
}

Vec3 onGuide(const RsspGeometry& g, double x_m) { return {x_m, g.guide_offset_y_m, g.guide_offset_z_m}; }

}  // namespace

MechanismLayout layoutForGeometry(const RsspGeometry& g) {
  MechanismLayout l;
  l.geometry = g;
  double lo = INFINITY, hi = -INFINITY;
  // The travel over a revolution (sampled finely enough for drawing); a rig that
  // locks somewhere has no full travel: the reachable angles give it.
  for (int k = 0; k < 360; ++k) {
    try {
      const double x = sliderKinematics(g, k * std::numbers::pi / 180.0, 0.0).x_m;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    } catch (const std::domain_error&) {
    }
  }
  if (!std::isfinite(lo)) lo = hi = g.crank_pivot_x_m + g.rod_length_m;
  // Margin: room for the slider block at either end of its stroke.
  const double margin = 0.25 * g.rod_length_m;
  l.guide_from_x_m = std::min(lo, g.crank_pivot_x_m) - margin;
  l.guide_to_x_m = hi + margin;
  return l;
}

MechanismPose mechanismPose(const MechanismLayout& layout, double theta_rad, const std::optional<RunSample>& sample,
                            double gap_factor) {
  const RsspGeometry& g = layout.geometry;
  MechanismPose p;
  p.crank_angle_rad = theta_rad;
  p.pivot_A = {g.crank_pivot_x_m, g.crank_pivot_y_m, g.crank_pivot_z_m};
  p.crank_pin_B = crankPin(g, theta_rad);
  p.slider_x_m = sample ? sample->slider_x_m : sliderKinematics(g, theta_rad, 0.0).x_m;
  p.slider_C = onGuide(g, p.slider_x_m);
  p.guide_from = onGuide(g, layout.guide_from_x_m);
  p.guide_to = onGuide(g, layout.guide_to_x_m);

  // The clearance joint: its point on the crank (B) or slider (C) is where the
  // kinematics put it; the rod's end there is off by the eccentricity e (ball
  // minus socket), drawn gap_factor times as large.
  const ClearanceJoint& cj = layout.clearance;
  const Vec3 gap = sample && cj.joint ? Vec3(gap_factor * sample->e_m) : Vec3::Zero();
  p.rod_B = p.crank_pin_B;
  p.rod_C = p.slider_C;
  p.clearance_joint = cj.joint;
  if (cj.joint) {
    const Vec3 anchor = cj.joint == 'B' ? p.crank_pin_B : p.slider_C;  // on the link that is not the rod
    const Vec3 rodEnd = cj.ball_on_rod ? Vec3(anchor + gap) : Vec3(anchor - gap);
    (cj.joint == 'B' ? p.rod_B : p.rod_C) = rodEnd;
    p.ball_centre = cj.ball_on_rod ? rodEnd : anchor;
    p.socket_centre = cj.ball_on_rod ? anchor : rodEnd;
    p.ball_radius_m = cj.ball_radius_m;
    p.socket_radius_m = cj.ball_radius_m + gap_factor * cj.radial_clearance_m;
  }

  const SensorMount& s = layout.sensor;
  p.has_sensor = s.present;
  if (s.present) {
    switch (s.body) {
      case LinkBody::Slider:  // translates only
        p.sensor_point = p.slider_C;
        p.sensor_axis = s.axis_W;
        break;
      case LinkBody::Crank:  // turns about +x with the crank from the assembly pose
        p.sensor_point = 0.5 * (p.pivot_A + p.crank_pin_B);
        p.sensor_axis =
            Eigen::AngleAxisd(theta_rad - layout.assembly_crank_angle_rad, Vec3::UnitX()) * s.axis_W;
        break;
      case LinkBody::Rod: {  // turns as the rod's line does (its spin about itself is not drawn)
        p.sensor_point = 0.5 * (p.rod_B + p.rod_C);
        const double th0 = layout.assembly_crank_angle_rad;
        const Vec3 b0 = crankPin(g, th0), c0 = onGuide(g, sliderKinematics(g, th0, 0.0).x_m);
        p.sensor_axis = Eigen::Quaterniond::FromTwoVectors(c0 - b0, p.rod_C - p.rod_B) * s.axis_W;
        break;
      }
    }
    p.sensor_axis.normalize();
  }
  return p;
}

}  // namespace jw::rssp
