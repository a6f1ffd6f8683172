// The disordered disc packing of one random ice layer and its Delaunay/Voronoi geometry
// (docs/model.md#packing). Set-up code only: it allocates and runs before the first step.
//
//   seeded uniform centres ──> overlap relaxation (discs pushed apart, walls) ──> discs
//        └──> CGAL Delaunay of the centres + their mirror images in the four edges
//               ├──> bonds: Delaunay edges between sheet discs, long edges dropped
//               └──> cell areas: each disc's Voronoi cell, clipped to the sheet rectangle
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace icedem::ice::detail {

/// Plan-view discs in the rectangle x ∈ [0, L], y ∈ [−B/2, B/2].
struct DiscPacking {
  std::vector<Eigen::Vector2d> centre;  ///< [N] m
  std::vector<double> radius;           ///< [N] m
  int iterations = 0;                   ///< relaxation sweeps used
  double residual = 0.0;  ///< worst overlap / r_min left by the sweeps (before trimming)
  int shrunk = 0;         ///< pairs whose radii were trimmed to remove a last overlap
};

/// `count` discs with radii r̄ (1 + spread (2u − 1)), u ∈ U[0, 1) from splitmix64(seed),
/// wholly inside the rectangle and pairwise disjoint (|x_i − x_j| ≥ r_i + r_j exactly in
/// double arithmetic). Centres start uniform (Poisson: no preferred direction); overlaps are
/// removed by Gauss–Seidel sweeps in index order that push each overlapping pair apart along
/// its line of centres and project discs back inside the walls, with the radii 0.1 % larger
/// than the final ones so that the final discs keep a small gap. Deterministic: serial, fixed
/// order. Throws std::runtime_error when the sweeps do not remove the overlaps (the area
/// fraction is too high for a disordered packing).
DiscPacking relaxedDiscPacking(double length, double width, std::uint32_t count, double mean_radius,
                               double spread, std::uint64_t seed);

/// Bonds and cells of a disc packing from the Delaunay triangulation of its centres.
struct PlanarCells {
  std::vector<std::array<std::uint32_t, 2>> bonds;  ///< [M] (i, j), i < j, sorted
  std::vector<double> cell_area;                    ///< [N] m², sums to L·B
};

/// Delaunay edges between the centres, dropped when longer than max_ratio (r_i + r_j) (the
/// long, thin triangles along the sheet's edges); Voronoi cells clipped to the rectangle,
/// exactly: the centres near an edge are mirrored in it (and in the corners), so that each
/// sheet centre's cell in the mirrored set is its cell within the rectangle (CGAL,
/// Delaunay_triangulation_2, exact predicates).
PlanarCells delaunayCells(const DiscPacking& discs, double length, double width, double max_ratio);

}  // namespace icedem::ice::detail
