// Exact hydrostatics of a rigid hull mesh in any pose (docs/free-ship.md).
//
// The closed, outward-wound body-frame mesh is moved to the world by the pose, clipped at
// the still-water plane z = z_w, and the submerged polyhedron (the clipped surface closed
// by the waterplane) is integrated exactly by the divergence theorem:
//
//   V     = sum over submerged pieces of  n_z A <z'>             (z' = z - z_w <= 0)
//   V x_B = sum n_z A <x z'>,  V y_B = sum n_z A <y z'>,  V z'_B = sum n_z A <z'^2 / 2>
//   A_wp  = -sum n_z A,  waterplane moments -sum n_z A <x>, <y>, <x^2>, <y^2>, <x y>
//
// (the fields (0, 0, f) with f vanishing on z' = 0, or f independent of z, have zero flux
// through the waterplane or zero divergence, so only the hull pieces contribute). The
// buoyancy is rho_w g V upward through the centre of buoyancy (x_B, y_B, z_B).
//
// The fast path (docs/free-ship.md#cost-of-the-hydrostatics): a triangle entirely below the
// plane contributes closed forms that are polynomials in the pose, so sums over groups of
// triangles are precomputed in the body frame (a bounding-box tree) and turned into the world
// terms once per call; only the triangles of groups that may straddle the plane are moved and
// clipped. Same terms as clipping every triangle, up to rounding (tested).
//
// No allocation after construction.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "icedem/ship/mesh.hpp"

namespace icedem::ship {

/// The submerged part of the hull in one pose, world frame.
struct Submerged {
  double volume = 0.0;                                  ///< m^3, displaced volume V
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();   ///< m, centre of buoyancy (world)
  double waterplane_area = 0.0;                         ///< m^2, A_wp
  Eigen::Vector2d flotation = Eigen::Vector2d::Zero();  ///< m, (x, y) of the waterplane centroid
  Eigen::Matrix2d waterplane_inertia = Eigen::Matrix2d::Zero();  ///< m^4, [[Ixx, Ixy], [Ixy, Iyy]]
                                                                 ///< of the waterplane about its
                                                                 ///< centroid (Ixx = int y^2 dA)
  double wetted_area = 0.0;  ///< m^2, area of the hull surface below the water
};

class HullHydrostatics {
 public:
  /// body_mesh: closed, outward-wound, body frame (the checks of hull_loader.hpp).
  explicit HullHydrostatics(const TriangleMesh& body_mesh);

  /// The hull with its body frame at `position`, turned by `orientation` (body -> world),
  /// clipped at the still-water plane z = water_z. Fast path: whole groups of triangles
  /// below or above the plane are taken from the body-frame sums.
  Submerged submerged(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                      double water_z) const;

  /// The same by moving and clipping every triangle (the reference of the fast path).
  Submerged submergedByClipping(const Eigen::Vector3d& position,
                                const Eigen::Quaterniond& orientation, double water_z) const;

  const TriangleMesh& bodyMesh() const { return body_; }

  /// Triangles moved and clipped by the last submerged() call (for tests and profiles).
  std::size_t lastClippedTriangles() const { return last_clipped_; }

  /// Sums over a set of triangles, body frame b (vertices b_0, b_1, b_2): n A, with the
  /// vertex sum s = sum b_i and M = sum b_i b_i^T + s s^T: sum (n A) s^T, sum (n A)_m M
  /// (m = x, y, z), and sum A.
  struct TriangleSums {
    Eigen::Vector3d n_area = Eigen::Vector3d::Zero();
    Eigen::Matrix3d n_area_s = Eigen::Matrix3d::Zero();
    std::array<Eigen::Matrix3d, 3> n_area_m{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(),
                                            Eigen::Matrix3d::Zero()};
    double area = 0.0;
    void add(const TriangleSums& o);
  };

 private:
  /// A node of the tree: a body-frame box around its triangles [first, first + count) of
  /// tri_, their sums, and (inner nodes) the second child (the first is the next node).
  struct Node {
    Eigen::Vector3d centre, half;
    TriangleSums sums;
    std::uint32_t first = 0, count = 0, second = 0;
    bool leaf = false;
  };
  std::uint32_t build(std::vector<std::uint32_t>& order, std::uint32_t first, std::uint32_t count,
                      int depth);

  TriangleMesh body_;
  mutable TriangleMesh world_;                       ///< submergedByClipping: the moved vertices
  std::vector<std::array<Eigen::Vector3d, 3>> tri_;  ///< body-frame triangles, tree order
  std::vector<Node> nodes_;                          ///< depth first, root at 0
  double extent_ = 0.0;                              ///< m, largest |body coordinate|
  mutable std::size_t last_clipped_ = 0;
};

}  // namespace icedem::ship
