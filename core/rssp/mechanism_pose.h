#pragma once
// Where every part of an R-S-S-P rig is at one crank angle, for drawing the
// mechanism (the 3D view of the workbench): pivot A, crank pin B, the rod's
// ends, the clearance joint's ball and socket (the gap magnified), the slider
// on the guide, the guide's ends and the accelerometer with its axis. Without
// run data the ideal closed form (rssp_closed_form.h) places the slider; with a
// stored sample the slider and the ball's eccentricity are the run's.
// Conventions: core/study/rssp_geometry.h. A study's layout: core/study/mechanism_layout.h.
#include <optional>

#include "core/math/rotation.h"
#include "core/rssp/rssp_closed_form.h"

namespace jw::rssp {

enum class LinkBody { Crank, Rod, Slider };

// The clearance spherical joint, if the study has one (joint B or C, not ideal).
struct ClearanceJoint {
  char joint = 0;          // 'B', 'C' or 0: none (both spherical joints ideal)
  bool ball_on_rod = true;  // the rod carries the ball (else the socket)
  double ball_radius_m = 0.01;
  double radial_clearance_m = 0.0;
};

// The accelerometer: on the centre of mass of a link; axis in the world frame at
// the assembly pose (it turns with its body).
struct SensorMount {
  bool present = false;
  LinkBody body = LinkBody::Slider;
  math::Vec3 axis_W{1.0, 0.0, 0.0};
};

// What of a study the drawing needs besides the kinematic geometry.
struct MechanismLayout {
  RsspGeometry geometry;
  ClearanceJoint clearance;
  SensorMount sensor;
  double assembly_crank_angle_rad = 0.0;  // the study's crank angle at its assembly pose (driver initial angle)
  double guide_from_x_m = -0.1, guide_to_x_m = 0.5;  // the drawn guide: the slider's travel and some margin
};

// A layout for a bare geometry: no clearance joint, no sensor, the guide over
// the closed-form travel of a revolution plus a margin either side.
MechanismLayout layoutForGeometry(const RsspGeometry& g);

// One stored sample of a run at the crank angle shown.
struct RunSample {
  double slider_x_m = 0.0;  // joint C's position along the guide (disp_x_m)
  math::Vec3 e_m = math::Vec3::Zero();  // ball centre minus socket centre, world (e_x_m, e_y_m, e_z_m)
};

struct MechanismPose {
  double crank_angle_rad = 0.0;  // as the study reports it
  double slider_x_m = 0.0;
  math::Vec3 pivot_A, crank_pin_B;
  math::Vec3 rod_B, rod_C;  // the rod's ends; at a clearance joint the (magnified) ball or socket centre
  math::Vec3 slider_C;      // the slider's joint point, on the guide line
  char clearance_joint = 0;  // 'B', 'C' or 0
  math::Vec3 ball_centre, socket_centre;  // of the clearance joint, the gap magnified
  double ball_radius_m = 0.0, socket_radius_m = 0.0;  // socket: ball + magnified clearance
  math::Vec3 guide_from, guide_to;  // the guide line's drawn ends
  bool has_sensor = false;
  math::Vec3 sensor_point, sensor_axis;  // centre of mass of the sensor's body; unit axis
};

// The pose at crank angle crank_angle_rad (the study's angle), the slider and
// gap from `sample` if given (else ideal: the closed form, no gap), the gap
// drawn gap_factor times its size. Throws std::domain_error when the ideal
// mechanism cannot be assembled at that angle.
MechanismPose mechanismPose(const MechanismLayout& layout, double crank_angle_rad,
                            const std::optional<RunSample>& sample = std::nullopt, double gap_factor = 1.0);

}  // namespace jw::rssp
