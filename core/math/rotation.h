#pragma once
// Small rotation helpers shared by the multibody engine. Quaternions are Euler
// parameters (w, x, y, z) stored in that order in state vectors.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace jw::math {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Skew-symmetric matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// Rotation from a body frame given by its x axis and an approximate y axis
// (both expressed in the world frame); y is re-orthogonalised against x.
inline Mat3 frameFromAxes(const Vec3& x_W, const Vec3& y_W) {
  const Vec3 x = x_W.normalized();
  const Vec3 y = (y_W - y_W.dot(x) * x).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

// A unit vector perpendicular to a (any one).
inline Vec3 anyPerpendicular(const Vec3& a) {
  const Vec3 t = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(t).normalized();
}

}  // namespace jw::math
