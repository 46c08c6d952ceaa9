#pragma once
// The socket's inner sphere (radius R2) as a surface mesh in the socket body's
// frame S, carrying the wear depth of every node. The mesh is an equiangular
// cubed sphere (C. Ronchi, R. Iacono & P. S. Paolucci, "The cubed sphere",
// J. Comput. Phys. 124 (1996)): six faces, each an N x N grid in the angles
// (xi, eta) in [-pi/4, pi/4]^2 with direction d = normalise(a + tan(xi) u + tan(eta) v);
// one node at the centre of every cell, so 6 N^2 nodes with spacings within a
// factor 1.3 of each other, no poles, and an O(1) lookup from a direction to
// its cell. Node areas are exact spherical areas of the cells (the gnomonic
// rectangle X1..X2, Y1..Y2 subtends sum(+-atan(X Y / sqrt(1 + X^2 + Y^2)))).
//
// Quadrants around the shell's x axis: the azimuth psi = atan2(z_S, y_S) of a
// node about +x, measured from +y towards +z, in [0, 360) degrees; quadrant q
// holds psi in [90 q, 90 (q + 1)).
#include <array>
#include <functional>
#include <vector>

#include "core/math/rotation.h"

namespace jw::wear {

using math::Vec3;

class ShellMesh {
 public:
  // A cubed sphere of radius R2_m with cellsPerEdge^2 cells per face.
  ShellMesh(double R2_m, int cellsPerEdge);
  // The cubed sphere with at least about `nodes` nodes (N = ceil(sqrt(nodes / 6))).
  static ShellMesh withNodes(double R2_m, int nodes);

  double radius_m() const { return R2_; }
  int cellsPerEdge() const { return N_; }
  int nodeCount() const { return static_cast<int>(area_.size()); }
  const Vec3& direction(int i) const { return dir_[i]; }  // unit, socket frame
  Vec3 position_S_m(int i) const { return R2_ * dir_[i]; }  // unworn surface point, socket frame
  double area_m2(int i) const { return area_[i]; }
  double meanSpacing_m() const;

  std::vector<double>& depth_m() { return depth_; }
  const std::vector<double>& depth_m() const { return depth_; }
  // Worn depth in direction n_S (unit, socket frame): bilinear in the cell-centre
  // grid of n's face (clamped to the face's outer half cells). Continuous within a face.
  double depthAt_m(const Vec3& n_S) const;

  // Calls fn(node, cosAngle) for every node whose direction lies within angle_rad of n_S.
  void forEachNodeWithin(const Vec3& n_S, double angle_rad, const std::function<void(int, double)>& fn) const;
  // The same as a list (reused buffer).
  void nodesWithin(const Vec3& n_S, double angle_rad, std::vector<int>& out) const;

  double maxDepth_m() const;
  double wornVolume_m3() const;                   // sum of depth * area
  std::array<double, 4> quadrantMaxDepth_m() const;  // see the header comment
  static int quadrantOf(const Vec3& n_S);

 private:
  struct FaceCoords {
    int face;
    double xi, eta;
  };
  FaceCoords faceCoords(const Vec3& n) const;

  double R2_;
  int N_;
  double dAngle_;  // (pi/2) / N
  std::array<Vec3, 6> a_, u_, v_;
  std::vector<Vec3> dir_;
  std::vector<double> area_, depth_;
};

}  // namespace jw::wear
