// Gravity, buoyancy, the sealed sheet's foundation and drag of IceSolver::computeWater, per
// particle and in packs of 8 (internal to ice/).
//
// The law is that of docs/model.md#buoyancy, #sealed-floating-sheet and #drag (the header
// comment of IceSolver::computeWater states it in full). waterOne() is the particle-at-a-time
// form; waterPacks() does the same IEEE operations in the same order on 8 particles at once
// (GCC vector extensions; AVX-512, AVX2 or SSE2 registers, chosen at run time), so a
// particle's forces are bitwise the same whichever of the two computes them
// (tests/ice/water_kernel_test.cpp). The flooding front is left to the caller: both return
// the particles whose front may advance (sealed, still water over the top).
#pragma once

#include <cstdint>

#include "icedem/ice/particles.hpp"

namespace icedem::ice::detail {

inline constexpr int kWaterLanes = 8;  ///< particles per pack of waterPacks

/// Raw arrays and constants of the water pass ([N] per particle).
struct WaterArrays {
  // Read.
  const Vec3* position;          ///< [N] m
  const Vec3* velocity;          ///< [N] m/s, the predicted v_n the drag acts on
  const Vec3* angular_velocity;  ///< [N] rad/s, the predicted ω_n
  const double* radius;          ///< [N] m
  const double* mass;            ///< [N] kg
  const double* cell_area;       ///< [N] m², A_c of the sealed sheet
  const double* sealed_base;     ///< [N] m³, V(s_rest) + A_c z_rest of the prism; NaN: none
  const std::uint8_t* flooded;   ///< [N] 1: flooded (per-sphere buoyancy)
  // Added into.
  Vec3* force;   ///< [N] N
  Vec3* torque;  ///< [N] N m
  // Constants.
  double gravity;    ///< m/s², g
  double surface_z;  ///< m, z_w
  double rho_g;      ///< N/m³, ρ_w g
  double k_lin;      ///< kg/m³, ½ C_d ρ_w
  double k_rot;      ///< kg/m³, ½ C_m ρ_w
  Vec3 current;      ///< m/s, v_w
  bool water;        ///< water.enabled (false: gravity only)
  bool winkler;      ///< water.sealed_foundation = "winkler" (the prism), else the column
};

/// Adds particle i's gravity, buoyancy and drag into force[i] and torque[i]. True when i is
/// sealed (not flooded), in the water and has still water over its top, Δz = z_w - (z_i + r_i)
/// > 0: its flooding front may advance (the caller checks its neighbours).
bool waterOne(const WaterArrays& a, std::int64_t i);

/// waterOne for every i in [begin, end), end - begin a multiple of kWaterLanes, bitwise the same
/// forces. Writes the particles for which waterOne would return true to fronts (room for
/// end - begin entries), in increasing order, and returns their count. lanes: 0 for the widest
/// packs this CPU runs (8 with AVX-512, else 4), or 4 or 8 (tests; 8 must be supported).
int waterPacks(const WaterArrays& a, std::int64_t begin, std::int64_t end, std::uint32_t* fronts,
               int lanes = 0);

/// waterOne for the particles ids[0 .. count) (distinct; the awake list of sleeping ice), in
/// packs gathered lane by lane and the last count % lanes one at a time, bitwise the same
/// forces. Writes the particles for which waterOne would return true to fronts (room for count
/// entries) in the order of ids, and returns their count. lanes as for waterPacks.
int waterListPacks(const WaterArrays& a, const std::uint32_t* ids, std::int64_t count,
                   std::uint32_t* fronts, int lanes = 0);

/// The widest packs of waterPacks on this CPU and build: 8 or 4.
int widestWaterLanes();

}  // namespace icedem::ice::detail
