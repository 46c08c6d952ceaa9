#pragma once
// The immutable description of a spatial rigid multibody system (MuJoCo-style
// model/data split: a Model is shared read-only by any number of runs; each run
// owns its own mutable state). Everything is given in the world frame W at the
// assembly configuration; the engine converts attachment points and axes to
// body frames once, when a System is built.
#include <optional>
#include <string>
#include <vector>

#include "core/contact/clearance_contact_params.h"
#include "core/math/rotation.h"

namespace jw::mb {

using math::Mat3;
using math::Vec3;

inline constexpr int kGround = -1;  // body index of the fixed world

struct Body {
  std::string name;
  double mass_kg = 0.0;
  Mat3 inertia_B_kgm2 = Mat3::Zero();  // about the centre of mass, in the body frame
  Vec3 p_WBo_W = Vec3::Zero();         // centre of mass at assembly
  Mat3 R_WB = Mat3::Identity();        // body frame at assembly
  // Initial velocities (world frame). Made consistent with the joints and the
  // driver by a mass-weighted projection before a run.
  Vec3 v_WBo_W = Vec3::Zero();
  Vec3 w_WB_W = Vec3::Zero();
};

enum class JointType { Revolute, Spherical, Universal, Prismatic, Fixed };

// Friction in a prismatic guide (the guide_friction effect): Coulomb friction
// through the joint's normal reaction (the magnitude of its lateral constraint
// force) with the Ambrosio velocity blend, plus viscous friction.
struct GuideFriction {
  double coulomb_coefficient = 0.0;
  double viscous_Nspm = 0.0;
  double stick_velocity_mps = 1e-4;
  double slip_velocity_mps = 1e-3;
};

struct Joint {
  std::string name;
  JointType type = JointType::Spherical;
  int body_i = kGround;
  int body_j = kGround;
  Vec3 p_joint_W = Vec3::Zero();  // joint point at assembly
  Vec3 axis_W = Vec3::UnitX();    // revolute / prismatic axis; universal: axis fixed in body i
  Vec3 axis_j_W = Vec3::UnitY();  // universal: axis fixed in body j (perpendicular to axis_W)
  std::optional<GuideFriction> friction;  // prismatic joints only
};

// The ground itself vibrates (the base_vibration effect): a translation with
// acceleration a(t) = A sin(2 pi f t + phase) along axis. Simulated in the
// ground frame, where it adds the inertial force -m a(t) to every body.
struct BaseMotion {
  Vec3 axis_W = Vec3::UnitX();
  double frequency_hz = 0.0;
  double acceleration_amplitude_mps2 = 0.0;
  double phase_rad = 0.0;
  Vec3 acceleration_W(double t) const;
};

// The accelerometer: what the rig records. It senses the absolute acceleration
// of its body's centre of mass along its axis (tilted axes pick up other
// components: the sensor_misalignment effect), optionally gravity (a DC
// accelerometer senses specific force a - g), plus an offset, optionally
// through a second-order resonance of the sensor or its mount
// (sensor_resonance): s'' + 2 zeta wn s' + wn^2 s = wn^2 raw.
struct Sensor {
  int body = kGround;
  Vec3 axis_B = Vec3::UnitX();
  double offset_mps2 = 0.0;
  bool measures_gravity = false;
  bool resonant = false;
  double natural_frequency_hz = 0.0;
  double damping_ratio = 0.0;
};

// A rotational driver on a revolute joint: the angle of body_j relative to
// body_i about the joint axis follows a speed law.
struct Driver {
  enum class Law { ConstantSpeed, SpeedHarmonicsOfAngle, SpeedTableOfTime };
  int joint = -1;
  Law law = Law::ConstantSpeed;
  double speed_radps = 0.0;        // mean speed
  double initial_angle_rad = 0.0;  // angle at t = 0, measured from the assembly pose
  // SpeedHarmonicsOfAngle: omega(theta) = speed * (1 + sum_k a_k sin(n_k theta + phi_k)).
  struct Harmonic {
    double order = 1.0;
    double relative_amplitude = 0.0;
    double phase_rad = 0.0;
  };
  std::vector<Harmonic> harmonics;
  // SpeedTableOfTime: omega(t) linear between (time, speed) points, held outside.
  std::vector<double> table_time_s, table_speed_radps;
};

// A constant force (and torque) on a body, for loads beyond gravity.
struct AppliedLoad {
  int body = kGround;
  Vec3 force_W_N = Vec3::Zero();
  Vec3 point_B_m = Vec3::Zero();  // where the force acts, from the centre of mass, body frame
  Vec3 torque_W_Nm = Vec3::Zero();
};

// A spherical joint with clearance: ball on one body, socket on the other.
struct ClearanceJoint {
  std::string name;
  int ball_body = kGround;
  int socket_body = kGround;
  Vec3 p_centre_W = Vec3::Zero();  // ball and socket centres coincide at assembly
  bool ideal = false;              // treated as an ideal spherical joint
  contact::ClearanceContactParams contact;
};

struct Model {
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<ClearanceJoint> clearance_joints;
  std::vector<AppliedLoad> loads;
  std::optional<Driver> driver;
  std::optional<BaseMotion> base_motion;
  std::optional<Sensor> sensor;
  Vec3 gravity_W_mps2 = Vec3(0.0, 0.0, -9.81);

  int bodyIndex(const std::string& name) const;  // kGround for "ground", -2 if unknown
};

}  // namespace jw::mb
