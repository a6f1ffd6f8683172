// Parallel bonds (Potyondy & Cundall 2004; paper Fig. 2a, [1], [2]; docs/model.md#parallel-bonds).
//
//        i  ( R̄ )  j        n = (x_j - x_i)/|x_j - x_i|, contact point x_c on the axis at
//      (  o==|==o  )        distance l_i = |x_j - x_i| r_i/(r_i + r_j) from x_i.
//           x_c
//
// A bond is a short elastic cylinder of radius R̄ glued at x_c. Loads are those the bond
// exerts on particle j (on i: the opposite), split in the bond frame:
//   F_n  normal force, scalar, tension positive, total: k̄_n A (|x_j - x_i| - L_0)
//   F_s  shear force, vector ⟂ n, incremental: ΔF_s = -k̄_s A Δu_s
//   M_n  twisting moment, scalar about n, incremental: ΔM_n = -k̄_s J Δθ_n
//   M_s  bending moment, vector ⟂ n, incremental: ΔM_s = -k̄_n I Δθ_s
// Δu_s is the tangential relative displacement of j's surface point at x_c with respect to
// i's over the last step, Δθ the relative rotation. Before each increment the stored F_s
// and M_s are turned with the bond frame (exact rotation n_old -> n, then the twist about
// n by the mean spin of the two particles), so a rigid motion of a bonded cluster loads
// no bond (objectivity) and the magnitudes are preserved by the turn.
// Damping is viscous with ratio ζ_b on each of the four relative rates (c = 2 ζ_b √(m* k)
// for forces, 2 ζ_b √(I* k) for moments); the dashpot forces act on the particles but are
// not stored in the elastic loads and do not count towards failure ([1], [2] test the glue
// stress, as in Potyondy & Cundall).
// Failure: σ_max = F_n/A + |M_s| R̄/I ≥ σ_t (tensile) or τ_max = |F_s|/A + |M_n| R̄/J ≥ τ_s
// (shear); permanent; when both are reached in the same step the larger ratio names the mode.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "icedem/ice/particles.hpp"

namespace icedem::ice {

/// Constant data of the bonds (set at construction).
struct BondModel {
  std::vector<std::array<std::uint32_t, 2>> pairs;  ///< [M] particle indices (i, j)
  std::vector<double> radius;                       ///< [M] m, R̄ = λ̄ min(r_i, r_j)
  std::vector<double> area;                         ///< [M] m², A = π R̄²
  std::vector<double> inertia;                      ///< [M] m⁴, I = π R̄⁴ / 4
  std::vector<double> polar;                        ///< [M] m⁴, J = π R̄⁴ / 2
  std::vector<double> normal_stiffness;             ///< [M] N/m, k̄_n A, k̄_n = E_b / (r_i + r_j)
  std::vector<double> shear_stiffness;  ///< [M] N/m, k̄_s A, k̄_s = k̄_n / stiffness_ratio
  std::vector<double> twist_stiffness;  ///< [M] N m/rad, k̄_s J
  std::vector<double> bend_stiffness;   ///< [M] N m/rad, k̄_n I
  std::vector<double> rest_length;      ///< [M] m, |x_j - x_i| at generation
  std::vector<double> normal_damping;   ///< [M] N s/m, 2 ζ_b √(m* k̄_n A)
  std::vector<double> shear_damping;    ///< [M] N s/m, 2 ζ_b √(m* k̄_s A)
  std::vector<double> twist_damping;    ///< [M] N m s/rad, 2 ζ_b √(I* k̄_s J)
  std::vector<double> bend_damping;     ///< [M] N m s/rad, 2 ζ_b √(I* k̄_n I)

  std::uint32_t size() const { return static_cast<std::uint32_t>(pairs.size()); }
};

/// Mutable bond data: flags and elastic loads (what a checkpoint must keep).
struct BondState {
  std::vector<std::uint8_t> intact;  ///< [M] 1 intact, 0 broken (permanent)
  std::vector<double> normal_force;  ///< [M] N, elastic F_n, tension positive (pulls j towards i)
  std::vector<Vec3> shear_force;     ///< [M] N, elastic F_s on j, ⟂ normal, world frame
  std::vector<double> twist_moment;  ///< [M] N m, elastic M_n on j about normal
  std::vector<Vec3> bend_moment;     ///< [M] N m, elastic M_s on j, ⟂ normal, world frame
  std::vector<Vec3> normal;          ///< [M] unit i -> j at the last bond update
  std::vector<double> sigma_max;     ///< [M] Pa, [1] F_n/A + |M_s| R̄/I at the last update
  std::vector<double> tau_max;       ///< [M] Pa, [2] |F_s|/A + |M_n| R̄/J at the last update
  // A broken bond keeps the loads it had when it failed; it exerts nothing afterwards.
};

/// One bond failure (/fracture, docs/model.md#bond-failure).
struct BondBreak {
  double time;         ///< s
  std::uint32_t bond;  ///< index into BondModel::pairs
  std::uint8_t mode;   ///< 0 tensile ([1] reached), 1 shear ([2] reached)
  Vec3 position;       ///< m, bond contact point x_c when it broke
};

}  // namespace icedem::ice
