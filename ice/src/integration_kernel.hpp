// The leapfrog update of IceSolver::integrate, per particle and in packs of 8 (internal to ice/).
//
// The scheme is that of docs/model.md#integration (the header comment of
// IceSolver::integrate states it in full). integrateOne() is the particle-at-a-time form;
// integratePacks() does the same IEEE operations in the same order on 8 particles at once (GCC
// vector extensions; AVX-512, AVX2 or SSE2 registers, chosen at run time), so a particle's
// state is bitwise the same whichever of the two computes it
// (tests/ice/integration_kernel_test.cpp).
#pragma once

#include <cstdint>

#include "icedem/ice/particles.hpp"

namespace icedem::ice::detail {

inline constexpr int kIntegrationLanes = 8;  ///< particles per pack of integratePacks

/// Raw arrays and constants of the integration pass ([N] per particle).
struct IntegrationArrays {
  // Read.
  const std::uint8_t* flags;  ///< [N] kFixed: left alone; kBoundary: held horizontally
  const double* inv_mass;     ///< [N] 1/kg
  const double* inv_inertia;  ///< [N] 1/(kg m²)
  const Vec3* rest_position;  ///< [N] m, where a kBoundary particle is held in x and y
  const Vec3* force;          ///< [N] N, F_n
  const Vec3* torque;         ///< [N] N m, T_n
  // Updated.
  Vec3* position;          ///< [N] m, x_n -> x_{n+1}
  Vec3* velocity;          ///< [N] m/s, v_{n-1/2} -> v_{n+1/2}
  Vec3* angular_velocity;  ///< [N] rad/s, ω_{n-1/2} -> ω_{n+1/2}
  Quat* orientation;       ///< [N] body -> world, q_n -> q_{n+1}
  std::uint8_t* moving;    ///< [N] set to 1 where |v| > v_s or |ω| > ω_s (only when sleeping)
  // Constants.
  double dt;      ///< s
  bool sleeping;  ///< solver.sleeping: mark the moving particles
  double vs2;     ///< (m/s)², v_s²
  double ws2;     ///< (rad/s)², ω_s²
};

/// Advances particle i by dt: v += F dt/m, ω += T dt/I, x += v dt, q ← normalise((1, ω dt/2) q);
/// a kBoundary particle keeps its rest x, y and no horizontal velocity; a kFixed one is left as it
/// is.
void integrateOne(const IntegrationArrays& a, std::int64_t i);

/// integrateOne for every i in [begin, end), end - begin a multiple of kIntegrationLanes, bitwise
/// the same state. lanes: 0 for the widest packs this CPU runs (8 with AVX-512, else 4), or 4 or
/// 8 (tests; 8 must be supported).
void integratePacks(const IntegrationArrays& a, std::int64_t begin, std::int64_t end,
                    int lanes = 0);

/// The widest packs of integratePacks and predictPacks on this CPU and build: 8 or 4.
int widestIntegrationLanes();

/// integrateOne for the particles ids[0 .. count) (distinct; the awake list of sleeping ice), in
/// packs gathered lane by lane and the last count % lanes one at a time, bitwise the same state.
/// lanes as for integratePacks.
void integrateListPacks(const IntegrationArrays& a, const std::uint32_t* ids, std::int64_t count,
                        int lanes = 0);

/// Raw arrays and constants of the start of a step (IceSolver::beginStep): the predicted
/// full-step velocities, the forces zeroed, the Verlet-list check ([N] per particle).
struct PredictionArrays {
  // Read.
  const std::uint8_t* flags;     ///< [N] kFixed: keeps its given velocities; kBoundary: v̂_x,y = 0
  const double* inv_mass;        ///< [N] 1/kg
  const double* inv_inertia;     ///< [N] 1/(kg m²)
  const Vec3* velocity;          ///< [N] m/s, v_{n-1/2}
  const Vec3* angular_velocity;  ///< [N] rad/s, ω_{n-1/2}
  const Vec3* position;          ///< [N] m, x_n
  const Vec3* built_at;          ///< [N] m, positions at the Verlet list's build (have_list only)
  // Read, then zeroed.
  Vec3* force;   ///< [N] N, F_{n-1}
  Vec3* torque;  ///< [N] N m, T_{n-1}
  // Written.
  Vec3* damp_velocity;          ///< [N] m/s, v̂_n = v_{n-1/2} + F_{n-1} dt_{n-1}/(2m)
  Vec3* damp_angular_velocity;  ///< [N] rad/s, ω̂_n likewise
  // Constants.
  double half_dt;  ///< s, dt_{n-1}/2
  bool have_list;  ///< built_at holds a position per particle
  double limit2;   ///< m², (skin/2)²: a particle moved farther than this needs a new list
};

/// The start of particle i's step: v̂ and ω̂ from the last forces, then F = T = 0. True when
/// have_list and |x_i - built_i|² > limit2 (i moved more than half the skin since the build).
bool predictOne(const PredictionArrays& a, std::int64_t i);

/// predictOne for every i in [begin, end), end - begin a multiple of kIntegrationLanes, bitwise
/// the same; true when any of them returned true. lanes as for integratePacks.
bool predictPacks(const PredictionArrays& a, std::int64_t begin, std::int64_t end, int lanes = 0);

/// predictOne for the particles ids[0 .. count) (the awake list), packs gathered lane by lane and
/// the remainder one at a time; true when any returned true. lanes as for integratePacks.
bool predictListPacks(const PredictionArrays& a, const std::uint32_t* ids, std::int64_t count,
                      int lanes = 0);

}  // namespace icedem::ice::detail
