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

/// The level-ice sheet (docs/model.md#packing): x ∈ [0, L], y ∈ [−B/2, B/2], hexagonal rows along x
/// (spheres wholly inside the rectangle), `layers` close-packed (ABAB) layers of
/// d = H / layers, radii r (1 − jitter U[0,1)) from a seeded generator, each sphere at
/// its free floating equilibrium for one layer (for several layers the whole lattice is
/// shifted to the height where total buoyancy equals total weight), boundary flags by
/// docs/model.md#boundaries (centre within boundary.width of a held edge), bonds for every pair
/// whose gap is below gap_tolerance·d. cell_area = L·B / N (sums to the plan-view area L·B); free
/// edges flooded by floodFreeEdges.
Scene levelIceSheet(const IceParams& p);

/// Two equal spheres on the x axis, centres at ∓(r + gap/2), approaching each other with
/// relative speed `approach_speed` (each at half of it). No bonds.
Scene twoSpheres(const IceParams& p, double radius, double gap, double approach_speed);

/// A straight chain of `count` touching spheres along +x from the origin (centre k at
/// x = 2 r k), consecutive ones bonded. Particle 0 is flagged kFixed when clamp_first.
Scene chain(const IceParams& p, std::uint32_t count, double radius, bool clamp_first = false);

/// A small level-ice sheet: levelIceSheet with ice.length = length, ice.width = width.
Scene smallSheet(IceParams p, double length, double width);

}  // namespace icedem::ice
