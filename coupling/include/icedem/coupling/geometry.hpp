// Exact point-triangle geometry for the hull-ice coupling (docs/model.md#hull-ice-coupling, paper
// Fig. 3b). Pure functions, no state, no allocation: the narrow phase of HullIceCoupling and the
// brute-force oracles of the tests use the same definitions of "closest point" and
// "feature".
//
//            c (2)
//           / \          Voronoi regions of a triangle (Ericson, Real-Time Collision
//   edge 2 /   \ edge 1  Detection §5.1.5): the closest point to p lies in the face,
//         / face\        on one of the edges 0 = (0,1), 1 = (1,2), 2 = (2,0), or at a
//   (0) a ------- b (1)  vertex 0, 1, 2. The region is decided by exact sign tests of
//          edge 0        dot products, so the classification needs no tolerance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace icedem::coupling {

/// Which part of a hull triangle the closest point lies on (paper Fig. 3b: plane, edge, corner).
enum class Feature : std::uint8_t { Face, Edge, Vertex };

/// Closest point of a triangle to a query point, with its Voronoi region.
struct TrianglePoint {
  Eigen::Vector3d point;  ///< m, closest point on the triangle (same frame as the input)
  Feature feature;        ///< region of the closest point
  /// Edge: 0 = (v0,v1), 1 = (v1,v2), 2 = (v2,v0); Vertex: 0, 1, 2; Face: 0. No default
  /// initialiser: the narrow phase keeps a large uninitialised stack buffer of these.
  std::uint8_t index;
};

/// Closest point on triangle (a, b, c) to p (Ericson §5.1.5). Face points are computed as the
/// projection p - n (n·(p - a)) with the unit normal n = (b-a)×(c-a)/|..| so the distance to
/// the plane keeps full relative precision. Precondition: non-degenerate triangle.
TrianglePoint closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Welds vertices closer than `tolerance` (m) and returns, for every input vertex, the index
/// of its representative (the lowest input index of its cluster). Meshes from STL repeat each
/// vertex once per triangle; after welding, a shared edge or vertex has one identity, which is
/// what "one force per touching feature" (docs/model.md#hull-ice-coupling) is keyed on.
std::vector<std::uint32_t> weldVertices(const std::vector<Eigen::Vector3d>& vertices,
                                        double tolerance);

}  // namespace icedem::coupling
