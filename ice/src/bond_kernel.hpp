// The parallel-bond update of IceSolver::computeBonds in packs of 4 or 8 bonds (internal to
// ice/).
//
// A kernel gathers up to `lanes` intact bonds into lane vectors, computes their loads in one
// SIMD pass (the law of docs/model.md#parallel-bonds, paper Fig. 2a, [1], [2]) and scatters
// the results. Two kernels: 8 lanes in AVX-512 registers (x86-64 CPUs with AVX-512F/DQ/VL,
// GCC builds), else 4 lanes (AVX2 or SSE2); bondKernel() is the one this CPU runs, chosen once.
// Every lane does the same IEEE operations in the same order (no FMA contraction,
// -ffp-contract=off), so a bond's result is bitwise the same whatever the other bonds of its
// pack, the pack's width and the SIMD instruction set. tests/ice/bond_kernel_test.cpp checks
// that on both kernels: the grouping and the two kernels against each other bitwise, and the
// results against the one-bond-at-a-time reference law of tests/ice/bond_law_reference.hpp
// (written from docs/model.md) to 1e-13 of each bond's load scale (the two turn the bond frame
// by different formulas of the same rotation).
#pragma once

#include <cstdint>

#include "icedem/ice/solver.hpp"

namespace icedem::ice::detail {

inline constexpr int kMaxBondLanes = 8;  ///< the widest pack of any kernel

/// Raw arrays and constants the bond kernel reads and writes ([N] per particle, [M] per bond).
struct BondArrays {
  // Read.
  const Vec3* position;               ///< [N] m
  const Vec3* velocity;               ///< [N] m/s, v_{n-1/2} (increments)
  const Vec3* angular_velocity;       ///< [N] rad/s, ω_{n-1/2}
  const Vec3* damp_velocity;          ///< [N] m/s, predicted v_n (dashpots)
  const Vec3* damp_angular_velocity;  ///< [N] rad/s, predicted ω_n
  const BondHot* hot;                 ///< [M]
  // Read and written (elastic state, bonds.hpp BondState).
  double* normal_force;  ///< [M] N
  Vec3* shear_force;     ///< [M] N
  double* twist_moment;  ///< [M] N m
  Vec3* bend_moment;     ///< [M] N m
  Vec3* normal;          ///< [M]
  // Written.
  double* sigma_max;  ///< [M] Pa
  double* tau_max;    ///< [M] Pa
  Vec3* force;        ///< [M] N, on i (on j: the opposite)
  Vec3* torque_i;     ///< [M] N m
  Vec3* torque_j;     ///< [M] N m
  // Constants.
  double dt;         ///< s, the step the increments span
  double inv_ratio;  ///< 1 / (k̄_n / k̄_s)
  double cs_factor;  ///< c_s / c_n = √(1/ratio)
  double ct_factor;  ///< c_t / c_b = √(2/ratio)
};

/// A bond kernel: update(a, ids, count) updates bonds ids[0..count), 1 ≤ count ≤ lanes, all
/// intact.
struct BondKernel {
  void (*update)(const BondArrays& a, const std::uint32_t* ids, int count);
  int lanes;  ///< bonds per pack: 4 or 8
};

/// The kernel computeBonds uses: the widest this CPU runs (detected once), unless
/// useBondKernel chose another. The results are the same bits either way.
const BondKernel& bondKernel();

/// Makes every solver use the kernel of `lanes` lanes (4 always exists; 8 with AVX-512), or
/// the detected one for lanes = 0. False (nothing changed) if this CPU or build has no such
/// kernel. For tests and benchmarks: not meant to be called while a solver steps.
bool useBondKernel(int lanes);

}  // namespace icedem::ice::detail
