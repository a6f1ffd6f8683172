// Internal: clipping a triangle mesh at a horizontal plane (hull_loader, particulars).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "icedem/ship/mesh.hpp"

namespace icedem::ship::detail {

/// A segment of the intersection of the surface with the plane z = z0.
using Segment = std::array<Eigen::Vector3d, 2>;

/// Where the edge (a, b), one end below z = z0 and one not, meets the plane: an end on the
/// plane exactly, else the interpolated point with z set to z0.
inline Eigen::Vector3d planeCrossing(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double z0) {
  if (a.z() == z0) return a;
  if (b.z() == z0) return b;
  const double s = (z0 - a.z()) / (b.z() - a.z());
  Eigen::Vector3d c = a + s * (b - a);
  c.z() = z0;
  return c;
}

/// Intersection of the surface with the plane z = z0. Vertices with z >= z0 count as above
/// (symbolic perturbation), so a plane through vertices gives each crossing once; a
/// crossing at a vertex returns that vertex exactly. Zero-length segments are dropped.
std::vector<Segment> sliceAt(const TriangleMesh& mesh, double z0);

/// Calls f(p0, p1, p2) for every piece of the triangle (a, b, c) below z = z0 (the part with
/// z < z0; a vertex with z >= z0 counts as above), each piece a triangle wound like (a, b, c).
template <class F>
void forEachPieceOfTriangleBelow(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                 const Eigen::Vector3d& a2, double z0, F&& f) {
  const Eigen::Vector3d* p[3] = {&a0, &a1, &a2};
  int below = 0;
  for (const auto* q : p) below += (q->z() < z0) ? 1 : 0;
  if (below == 0) return;
  if (below == 3) {
    f(*p[0], *p[1], *p[2]);
    return;
  }
  // Sutherland-Hodgman on one triangle: at most 4 vertices.
  std::array<Eigen::Vector3d, 4> poly;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = *p[i];
    const Eigen::Vector3d& b = *p[(i + 1) % 3];
    const bool a_in = a.z() < z0;
    const bool b_in = b.z() < z0;
    if (a_in) poly[n++] = a;
    if (a_in != b_in) poly[n++] = planeCrossing(a, b, z0);
  }
  for (int i = 1; i + 1 < n; ++i) f(poly[0], poly[i], poly[i + 1]);
}

/// Calls f(p0, p1, p2) for every piece of every triangle below z = z0 (the part of the
/// surface with z < z0, same "z >= z0 is above" rule), each piece a triangle wound like
/// its parent.
template <class F>
void forEachPieceBelow(const TriangleMesh& mesh, double z0, F&& f) {
  for (const auto& t : mesh.triangles)
    forEachPieceOfTriangleBelow(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], z0,
                                f);
}

}  // namespace icedem::ship::detail
