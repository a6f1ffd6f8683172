// Hull particulars and hydrostatics from a closed body-frame mesh at a given draught
// (docs/model.md#hull-particulars, summary.json `hull`). Definitions (ice-engineering convention of
// Lindqvist 1989, Riska et al. 1997 and the Finnish-Swedish ice class rules):
//
//            z                         stem angle phi: between the stem line on the
//            ^   deck                  centreline and the horizontal, at the waterline
//            |  ______________ /       (phi = 90 deg: vertical stem).
//   WL ------+-|--------------/phi---  entrance half-angle alpha: between the waterline
//            | |_____________/         tangent and the centreline where the waterline
//   keel -----------------------> x    half-breadth is B/4 (B = waterline beam).
//                                      flare psi = atan(tan phi / sin alpha)
//                                      (docs/model.md#hull-particulars).
//
// Bow length: from the waterline stem aft to the first waterline point whose half-breadth
// is within `kMidbodyTolerance` (relative) of the maximum half-breadth; the parallel
// midbody is the stretch between the first and the last such point.
#pragma once

#include <Eigen/Core>

#include "icedem/ship/mesh.hpp"

namespace icedem::ship {

/// Relative tolerance on the waterline half-breadth that defines the parallel midbody.
inline constexpr double kMidbodyTolerance = 1e-3;

/// The summary.json `hull` keys plus what the simulation and the empirical formulas need.
/// Lengths in m, in the frame of the mesh given to computeParticulars. NaN: cannot be
/// computed for this hull (e.g. no waterline).
struct Particulars {
  double length_waterline = 0.0;         ///< m
  double beam_waterline = 0.0;           ///< m
  double depth = 0.0;                    ///< m, keel to highest point of the mesh
  double draught = 0.0;                  ///< m, keel to waterline
  double displacement_volume = 0.0;      ///< m^3, below the waterline
  double displacement_mass = 0.0;        ///< kg, water density x displacement_volume
  double waterplane_area = 0.0;          ///< m^2
  double bow_length = 0.0;               ///< m, waterline stem to start of parallel midbody
  double parallel_midbody_length = 0.0;  ///< m
  double stem_angle_deg = 0.0;           ///< deg, phi from the horizontal
  double entrance_angle_deg = 0.0;       ///< deg, alpha, waterline half-angle at B/4
  double flare_angle_deg = 0.0;          ///< deg, psi = atan(tan phi / sin alpha)
  int triangles = 0;
  int vertices = 0;
  bool closed = false;  ///< no boundary edges

  Eigen::Vector3d centre_of_buoyancy = Eigen::Vector3d::Zero();  ///< m, mesh frame
  Eigen::Vector2d centre_of_flotation =
      Eigen::Vector2d::Zero();     ///< m, (x, y) of waterplane centroid
  double waterline_z = 0.0;        ///< m, height of the waterline in the mesh frame
  double bow_x = 0.0;              ///< m, x of the stem at the waterline
  double stern_x = 0.0;            ///< m, x of the aftmost waterline point
  double shoulder_x = 0.0;         ///< m, x where the parallel midbody starts (forward end)
  double length_overall = 0.0;     ///< m, x extent of the mesh
  double beam_overall = 0.0;       ///< m, y extent of the mesh
  double block_coefficient = 0.0;  ///< V / (L_wl B_wl T)
  double water_density = 1025.0;   ///< kg/m^3 used for displacement_mass
};

/// Particulars of a closed outward-wound mesh floating with its keel (lowest point)
/// `draught` below the waterline, i.e. waterline at z = min z + draught. Volumes and the
/// waterplane come from clipping the surface at the waterline and the divergence theorem
/// (exact for the polyhedron). Does not throw; impossible values are NaN.
Particulars computeParticulars(const TriangleMesh& mesh, double draught,
                               double water_density = 1025.0);

}  // namespace icedem::ship
