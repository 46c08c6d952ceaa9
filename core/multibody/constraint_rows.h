#pragma once
// The primitive constraints every joint is assembled from (Nikravesh,
// "Computer-Aided Analysis of Mechanical Systems", 1988, ch. 11-12):
//   point coincidence (3 rows), dot-1 (two body-fixed vectors stay
//   perpendicular), dot-2 (a body-fixed vector stays perpendicular to the line
//   between two points) and the rotational driver (relative angle = phase).
// Velocities are u_b = [v_b (world), w_b (body frame)]; each row gives its
// position error, its Jacobian blocks and the right-hand side gamma of the
// acceleration equation C du/dt = gamma.
#include <vector>

#include "core/math/rotation.h"

namespace jw::mb {

using math::Mat3;
using math::Vec3;

struct Primitive {
  enum class Kind { Point, Dot1, Dot2, Driver };
  Kind kind = Kind::Point;
  int body_i = -1, body_j = -1;  // -1: ground (then the vectors are world vectors)
  Vec3 s_i_B = Vec3::Zero();     // attachment point in body i (Point, Dot2)
  Vec3 s_j_B = Vec3::Zero();     // attachment point in body j (Point, Dot2)
  Vec3 a_i_B = Vec3::Zero();     // vector fixed in body i (Dot1, Dot2, Driver axis)
  Vec3 b_j_B = Vec3::Zero();     // vector fixed in body j (Dot1)
  Vec3 f_i_B = Vec3::Zero();     // driver: reference direction in body i, perpendicular to the axis
  Vec3 g_j_B = Vec3::Zero();     // driver: the same direction fixed in body j at zero angle
  int rows() const { return kind == Kind::Point ? 3 : 1; }
};

// Kinematic quantities of one body at the current state.
struct BodyKinematics {
  Vec3 r_W = Vec3::Zero();
  Mat3 R_WB = Mat3::Identity();
  Vec3 v_W = Vec3::Zero();
  Vec3 w_B = Vec3::Zero();
  Vec3 w_W = Vec3::Zero();
};

}  // namespace jw::mb
