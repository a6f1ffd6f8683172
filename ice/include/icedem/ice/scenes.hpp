// Scenes defined once: the level-ice generator (docs/model.md#packing) and the small
// rigs the tests, validation checks and benchmarks share. Each returns the particle
// arrays and the bond pairs an IceSolver is built from. All throw std::invalid_argument
// (naming the case key) on impossible input; they run at set-up, never in the step.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "icedem/ice/params.hpp"
#include "icedem/ice/particles.hpp"

namespace icedem::ice {

struct Scene {
  ParticleModel model;
  ParticleState state;
  std::vector<std::array<std::uint32_t, 2>> bonds;  ///< [M] bonded particle pairs
  std::vector<double> cell_area;  ///< [N] m², plan-view area per sphere; empty: √3/2 d² each
  /// [N] 1: water reaches the particle's top from the start (a free edge of the sheet;
  /// docs/model.md#sealed-floating-sheet); empty: every particle sealed. Ignored (all flooded) with
  /// water.sealed_sheet = false.
  std::vector<std::uint8_t> flooded;
};

/// Appends a sphere at rest (zero velocities, identity orientation) of the given radius
/// and density; rest_position = position. Returns its index. A non-empty scene.flooded
/// gets 1 (water reaches a loose sphere's top), a non-empty scene.cell_area π r².
std::uint32_t addSphere(Scene& scene, const Vec3& position, double radius, double density,
                        std::uint8_t flags = 0);

/// Floating equilibrium height of a free sphere's centre (docs/model.md#buoyancy): z_w - s + r,
/// with s from law::equilibriumImmersion (z_w when the water is off: the centre on the surface).
double floatingCentreHeight(const IceParams& p, double radius);

/// Floods the particles of the sheet's free edges (docs/model.md#sealed-floating-sheet): those
/// whose centre lies within one lattice diameter d of an edge of the rectangle
/// [0, L] x [-B/2, B/2] that is not in boundary.edges (a held edge stands for the sheet
/// continuing beyond the domain, sealed). Sizes scene.flooded to N; marks, never clears.
void floodFreeEdges(const IceParams& p, Scene& scene);

/// The level-ice sheet (docs/model.md#packing) by ice.packing: randomSheet or hexagonalSheet.
Scene levelIceSheet(const IceParams& p);

/// Area fraction of the random packing's discs (plan view) at the lattice's count per area:
/// far enough below the ≈ 0.84 at which a disordered disc packing jams that the relaxation
/// removes every overlap within 400 sweeps (measured: 0.80 and 0.82 do not; docs/model.md#packing).
/// The hexagonal lattice's is π/(2√3) = 0.907, so r̄ = 0.92 d/2.
inline constexpr double kRandomAreaFraction = 0.77;
/// Random packing: a Delaunay edge longer than this times r_i + r_j is not a bond: it would
/// span a hole wider than a sphere (0.1 % of the edges; docs/model.md#packing).
inline constexpr double kRandomBondLengthRatio = 2.0;

/// Spheres of the hexagonal sheet for p's size and layers (what hexagonalSheet generates).
std::uint32_t hexagonalCount(const IceParams& p);
/// Mean radius r̄ of the random packing: hexagonalCount(p) discs covering the fraction
/// kRandomAreaFraction of L·B with radii uniform in r̄ [1 − s, 1 + s], s = ice.size_spread.
double randomMeanRadius(const IceParams& p);

/// The disordered sheet (ice.packing = "random", layers = 1 only; docs/model.md#packing):
/// hexagonalCount(p) spheres with radii r̄ (1 + s (2u − 1)) (then × (1 − jitter U)), centres
/// from the seeded relaxed disc packing (no two spheres overlap, all wholly inside the
/// rectangle), each at its free floating height (docs/model.md#buoyancy); bonds along the Delaunay
/// edges of the centres up to kRandomBondLengthRatio (r_i + r_j) (rest length = the distance at
/// generation, so nothing is preloaded); cell_area = each centre's Voronoi cell clipped to
/// the rectangle (sums to L·B; A_c of docs/model.md#sealed-floating-sheet); free edges flooded by
/// floodFreeEdges; boundary flags by docs/model.md#boundaries (band one nominal diameter H wide
/// unless boundary.width is set). Same seed, same sheet bit for bit.
Scene randomSheet(const IceParams& p);

/// The hexagonal sheet: x ∈ [0, L], y ∈ [−B/2, B/2], hexagonal rows along x
/// (spheres wholly inside the rectangle), `layers` close-packed (ABAB) layers of
/// d = H / layers, radii r (1 − jitter U[0,1)) from a seeded generator, each sphere at
/// its free floating equilibrium for one layer (for several layers the whole lattice is
/// shifted to the height where total buoyancy equals total weight), boundary flags by
/// docs/model.md#boundaries (centre within boundary.width of a held edge), bonds for every pair
/// whose gap is below gap_tolerance·d. cell_area = L·B / N (sums to the plan-view area L·B); free
/// edges flooded by floodFreeEdges. Ignores ice.packing (and ice.size_spread).
Scene hexagonalSheet(const IceParams& p);

/// Two equal spheres on the x axis, centres at ∓(r + gap/2), approaching each other with
/// relative speed `approach_speed` (each at half of it). No bonds.
Scene twoSpheres(const IceParams& p, double radius, double gap, double approach_speed);

/// A straight chain of `count` touching spheres along +x from the origin (centre k at
/// x = 2 r k), consecutive ones bonded. Particle 0 is flagged kFixed when clamp_first.
Scene chain(const IceParams& p, std::uint32_t count, double radius, bool clamp_first = false);

/// A small level-ice sheet: levelIceSheet with ice.length = length, ice.width = width
/// (the packing of p).
Scene smallSheet(IceParams p, double length, double width);

}  // namespace icedem::ice
