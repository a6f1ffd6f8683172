// Exact hydrostatics in any pose (hydrostatics.hpp, docs/free-ship.md#cost-of-the-hydrostatics).
#include "icedem/ship/hydrostatics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slicing.hpp"

namespace icedem::ship {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr std::uint32_t kLeafTriangles = 4;  ///< triangles per leaf of the tree
/// The split axis is the longest side of the centroids' box with z counted this many times:
/// boxes thin in z, so that near upright only those at the waterline straddle it.
constexpr double kSplitWeightZ = 16.0;
constexpr int kMaxDepth = 60;  ///< a leaf at this depth takes what is left

/// World-frame sums over the submerged pieces, coordinates relative to (x0, y0, z_w): the
/// integrals of hydrostatics.hpp times the factor in the name (the divisions wait for
/// finish()).
struct WorldSums {
  double vol3 = 0.0, mx12 = 0.0, my12 = 0.0, mz24 = 0.0;
  double awp = 0.0, ax3 = 0.0, ay3 = 0.0, axx12 = 0.0, ayy12 = 0.0, axy12 = 0.0, wet = 0.0;
};

/// Adds one submerged triangle piece (a, b, c), world frame. Triangle averages of products of
/// linear functions, exact: <f g> = (sum f_i g_i + sum f_i sum g_i) / 12, <f> = sum f_i / 3.
void addPiece(WorldSums& w, const Vector3d& a, const Vector3d& b, const Vector3d& c, double x0,
              double y0, double water_z) {
  const Vector3d n2 = (b - a).cross(c - a);  // 2 A n
  const double nza = 0.5 * n2.z();           // n_z A
  w.wet += 0.5 * n2.norm();
  const double za = a.z() - water_z, zb = b.z() - water_z, zc = c.z() - water_z;
  const double xa = a.x() - x0, xb = b.x() - x0, xc = c.x() - x0;
  const double ya = a.y() - y0, yb = b.y() - y0, yc = c.y() - y0;
  const double sz = za + zb + zc, sx = xa + xb + xc, sy = ya + yb + yc;
  w.vol3 += nza * sz;
  w.mx12 += nza * (xa * za + xb * zb + xc * zc + sx * sz);
  w.my12 += nza * (ya * za + yb * zb + yc * zc + sy * sz);
  w.mz24 += nza * (za * za + zb * zb + zc * zc + sz * sz);
  w.awp -= nza;
  w.ax3 -= nza * sx;
  w.ay3 -= nza * sy;
  w.axx12 -= nza * (xa * xa + xb * xb + xc * xc + sx * sx);
  w.ayy12 -= nza * (ya * ya + yb * yb + yc * yc + sy * sy);
  w.axy12 -= nza * (xa * ya + xb * yb + xc * yc + sx * sy);
}

/// Adds the triangles summed in `s` (body frame, all below the plane) in the pose (R, p):
/// with r_3 the third row of R (n_z A = r_3 . (n A)), d = (0, 0, p_z - z_w) and world
/// coordinates w_i = R b_i + d relative to (p_x, p_y, z_w):
///   sum n_z A sum w_i             = R u + 3 N d,                       u = sum (n A . r_3) s
///   sum n_z A (sum w w^T + S S^T) = R T R^T + 4 (R u d^T + d (R u)^T) + 12 N d d^T,
/// N = r_3 . sum n A, T = sum_m r_3m sum (n A)_m M.
void addBelow(WorldSums& w, const HullHydrostatics::TriangleSums& s, const Matrix3d& R,
              const Vector3d& d) {
  const Vector3d r3 = R.row(2).transpose();
  const double N = r3.dot(s.n_area);
  const Vector3d Ru = R * (s.n_area_s.transpose() * r3);
  const Matrix3d T = r3.x() * s.n_area_m[0] + r3.y() * s.n_area_m[1] + r3.z() * s.n_area_m[2];
  const Vector3d S = Ru + (3.0 * N) * d;
  const Matrix3d G = R * T * R.transpose() + 4.0 * (Ru * d.transpose() + d * Ru.transpose()) +
                     (12.0 * N) * (d * d.transpose());
  w.vol3 += S.z();
  w.mx12 += G(0, 2);
  w.my12 += G(1, 2);
  w.mz24 += G(2, 2);
  w.awp -= N;
  w.ax3 -= S.x();
  w.ay3 -= S.y();
  w.axx12 -= G(0, 0);
  w.ayy12 -= G(1, 1);
  w.axy12 -= G(0, 1);
  w.wet += s.area;
}

Submerged finish(const WorldSums& w, double x0, double y0, double water_z) {
  Submerged s;
  const double vol = w.vol3 / 3.0, awp = w.awp;
  s.volume = vol;
  s.wetted_area = w.wet;
  s.waterplane_area = awp;
  if (vol > 0.0)
    s.centroid = Vector3d(x0 + w.mx12 / (12.0 * vol), y0 + w.my12 / (12.0 * vol),
                          water_z + w.mz24 / (24.0 * vol));
  if (awp > 0.0) {
    const double xf = w.ax3 / (3.0 * awp), yf = w.ay3 / (3.0 * awp);
    s.flotation = Eigen::Vector2d(x0 + xf, y0 + yf);
    // About the centroid (parallel-axis theorem); Ixx = int (y - y_F)^2 dA (roll axis).
    const double ixy = w.axy12 / 12.0 - awp * xf * yf;
    s.waterplane_inertia << w.ayy12 / 12.0 - awp * yf * yf, ixy, ixy,
        w.axx12 / 12.0 - awp * xf * xf;
  }
  return s;
}

HullHydrostatics::TriangleSums triangleSums(const std::array<Vector3d, 3>& b) {
  HullHydrostatics::TriangleSums t;
  t.n_area = 0.5 * (b[1] - b[0]).cross(b[2] - b[0]);
  t.area = t.n_area.norm();
  const Vector3d s = b[0] + b[1] + b[2];
  t.n_area_s = t.n_area * s.transpose();
  const Matrix3d M = b[0] * b[0].transpose() + b[1] * b[1].transpose() + b[2] * b[2].transpose() +
                     s * s.transpose();
  for (int m = 0; m < 3; ++m) t.n_area_m[m] = t.n_area[m] * M;
  return t;
}

}  // namespace

void HullHydrostatics::TriangleSums::add(const TriangleSums& o) {
  n_area += o.n_area;
  n_area_s += o.n_area_s;
  for (int m = 0; m < 3; ++m) n_area_m[m] += o.n_area_m[m];
  area += o.area;
}

HullHydrostatics::HullHydrostatics(const TriangleMesh& body_mesh)
    : body_(body_mesh), world_(body_mesh) {
  for (const auto& v : body_.vertices) extent_ = std::max(extent_, v.cwiseAbs().maxCoeff());
  const auto n = static_cast<std::uint32_t>(body_.triangles.size());
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  tri_.reserve(n);
  if (n > 0) build(order, 0, n, 0);
}

std::uint32_t HullHydrostatics::build(std::vector<std::uint32_t>& order, std::uint32_t first,
                                      std::uint32_t count, int depth) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  auto vertex = [&](std::uint32_t t, int k) -> const Vector3d& {
    return body_.vertices[body_.triangles[order[t]][k]];
  };
  auto centroid = [&](std::uint32_t t) {
    return (vertex(t, 0) + vertex(t, 1) + vertex(t, 2)) / 3.0;
  };
  Vector3d lo = Vector3d::Constant(INFINITY), hi = -lo;
  Vector3d clo = lo, chi = hi;
  for (std::uint32_t t = first; t < first + count; ++t) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(vertex(t, k));
      hi = hi.cwiseMax(vertex(t, k));
    }
    clo = clo.cwiseMin(centroid(t));
    chi = chi.cwiseMax(centroid(t));
  }
  Node node;
  node.centre = 0.5 * (lo + hi);
  node.half = 0.5 * (hi - lo);
  node.count = count;
  if (count <= kLeafTriangles || depth >= kMaxDepth) {
    node.leaf = true;
    node.first = static_cast<std::uint32_t>(tri_.size());
    for (std::uint32_t t = first; t < first + count; ++t) {
      tri_.push_back({vertex(t, 0), vertex(t, 1), vertex(t, 2)});
      node.sums.add(triangleSums(tri_.back()));
    }
  } else {
    // Median split along the split axis (ties by triangle number).
    Eigen::Index axis = 0;
    (chi - clo).cwiseProduct(Vector3d(1.0, 1.0, kSplitWeightZ)).maxCoeff(&axis);
    const std::uint32_t half = count / 2;
    std::nth_element(order.begin() + first, order.begin() + first + half,
                     order.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
                       const auto& ta = body_.triangles[a];
                       const auto& tb = body_.triangles[b];
                       const double ca = body_.vertices[ta[0]][axis] + body_.vertices[ta[1]][axis] +
                                         body_.vertices[ta[2]][axis];
                       const double cb = body_.vertices[tb[0]][axis] + body_.vertices[tb[1]][axis] +
                                         body_.vertices[tb[2]][axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    const std::uint32_t left = build(order, first, half, depth + 1);
    node.second = build(order, first + half, count - half, depth + 1);
    node.sums.add(nodes_[left].sums);
    node.sums.add(nodes_[node.second].sums);
  }
  nodes_[index] = node;
  return index;
}

Submerged HullHydrostatics::submerged(const Eigen::Vector3d& position,
                                      const Eigen::Quaterniond& orientation, double water_z) const {
  const Matrix3d R = orientation.toRotationMatrix();
  const Vector3d r3 = R.row(2).transpose(), r3_abs = r3.cwiseAbs();
  const double x0 = position.x(), y0 = position.y();
  // A box counts as wholly below or above only beyond a margin far above the rounding of the
  // vertices' world z; boxes within it are opened down to the triangles.
  const double margin = 1e-9 * (extent_ + position.cwiseAbs().maxCoeff() + std::abs(water_z));
  WorldSums w;
  TriangleSums below;
  std::size_t clipped = 0;
  std::array<std::uint32_t, kMaxDepth + 2> stack;
  int top = 0;
  if (!nodes_.empty()) stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t i = stack[--top];
    const Node& n = nodes_[i];
    const double zc = r3.dot(n.centre) + position.z(), ext = r3_abs.dot(n.half);
    if (zc - ext > water_z + margin) continue;  // dry
    if (zc + ext < water_z - margin) {          // wholly submerged
      below.add(n.sums);
      continue;
    }
    if (!n.leaf) {
      stack[top++] = n.second;
      stack[top++] = i + 1;
      continue;
    }
    for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
      const auto& t = tri_[k];
      const Vector3d a = R * t[0] + position, b = R * t[1] + position, c = R * t[2] + position;
      detail::forEachPieceOfTriangleBelow(
          a, b, c, water_z, [&](const Vector3d& p0, const Vector3d& p1, const Vector3d& p2) {
            addPiece(w, p0, p1, p2, x0, y0, water_z);
          });
    }
    clipped += n.count;
  }
  addBelow(w, below, R, Vector3d(0.0, 0.0, position.z() - water_z));
  last_clipped_ = clipped;
  return finish(w, x0, y0, water_z);
}

Submerged HullHydrostatics::submergedByClipping(const Eigen::Vector3d& position,
                                                const Eigen::Quaterniond& orientation,
                                                double water_z) const {
  const Matrix3d R = orientation.toRotationMatrix();
  for (std::size_t i = 0; i < body_.vertices.size(); ++i)
    world_.vertices[i] = R * body_.vertices[i] + position;
  // Coordinates relative to the reference point (x, y) and to the water plane (z') keep the
  // sums well conditioned.
  const double x0 = position.x(), y0 = position.y();
  WorldSums w;
  detail::forEachPieceBelow(world_, water_z,
                            [&](const Vector3d& a, const Vector3d& b, const Vector3d& c) {
                              addPiece(w, a, b, c, x0, y0, water_z);
                            });
  return finish(w, x0, y0, water_z);
}

}  // namespace icedem::ship
