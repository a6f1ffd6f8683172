// Helpers shared by the IceSolver's stage files (internal to ice/): the pair incidence CSR,
// the per-stage timer, capacity growth.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "icedem/ice/parallel.hpp"
#include "icedem/ice/particles.hpp"

namespace icedem::ice::detail {

constexpr std::uint32_t kSideJ = 0x80000000u;  // incidence entry: the particle is the pair's j
constexpr std::uint32_t kIdMask = 0x7fffffffu;

/// Wall-clock seconds (monotonic) for the phase timers.
inline double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Adds the time since `start` to `acc` on scope exit.
struct PhaseTimer {
  double& acc;
  double start = now();
  ~PhaseTimer() { acc += now() - start; }
};

/// Capacity for `count` items with 50 % headroom when it must grow: the Verlet list grows as
/// broken ice packs, and the per-pair arrays then reallocate a few times per run instead of
/// at every rebuild that adds a pair (no allocation in the step once grown).
template <class V>
void reserveFor(V& v, std::size_t count) {
  if (v.capacity() < count) v.reserve(count + count / 2 + 64);
}

/// Builds the particle -> pair incidence CSR for pairs [P]; order: for each particle, all
/// pairs in ascending pair id (deterministic; identical for any thread count). `cursor` is
/// scratch (capacity kept: no allocation once grown).
template <class PairAt>
void buildIncidence(std::uint32_t n, std::uint32_t count, PairAt pair_at,
                    std::vector<std::uint32_t>& offset, std::vector<std::uint32_t>& entries,
                    std::vector<std::uint32_t>& cursor) {
  offset.assign(n + 1, 0);
  reserveFor(entries, 2 * std::size_t(count));
  for (std::uint32_t p = 0; p < count; ++p) {
    const auto [i, j] = pair_at(p);
    ++offset[i + 1];
    ++offset[j + 1];
  }
  for (std::uint32_t k = 0; k < n; ++k) offset[k + 1] += offset[k];
  entries.resize(offset[n]);
  cursor.assign(offset.begin(), offset.end() - 1);
  for (std::uint32_t p = 0; p < count; ++p) {
    const auto [i, j] = pair_at(p);
    entries[cursor[i]++] = p;
    entries[cursor[j]++] = p | kSideJ;
  }
}

/// A pair stage's per-pair results and the incidence CSR particle -> pairs that gatherPairs sums.
struct PairResults {
  const std::uint32_t* offset;     ///< [N+1] pairs of particle a: incidence[offset[a], offset[a+1])
  const std::uint32_t* incidence;  ///< [2P] pair id, kSideJ set when the particle is the pair's j
  const Vec3* force;               ///< [P] N, on i (on j the opposite)
  const Vec3* torque_i;            ///< [P] N m, on i
  const Vec3* torque_j;            ///< [P] N m, on j
};

/// Adds into F[a], T[a] (N, N m) the results of particle a's pairs, for a over `subset` (the
/// awake particles) or all n, skipping the pairs p with !exerts(p). Each particle sums its pairs
/// in the CSR's fixed order: the same bits for any thread count.
template <class Exerts>
void gatherPairs(const PairResults& r, Exerts&& exerts, const std::vector<std::uint32_t>* subset,
                 std::int64_t n, const Parallel& par, Vec3* F, Vec3* T) {
  parallelForSome(subset, n, par, [&](std::int64_t a) ICEDEM_LOOP_BODY {
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
    for (std::uint32_t k = r.offset[a]; k < r.offset[a + 1]; ++k) {
      const std::uint32_t e = r.incidence[k];
      const std::uint32_t p = e & kIdMask;
      if (!exerts(p)) continue;
      if (e & kSideJ) {
        f -= r.force[p];
        tq += r.torque_j[p];
      } else {
        f += r.force[p];
        tq += r.torque_i[p];
      }
    }
    F[a] += f;
    T[a] += tq;
  });
}

}  // namespace icedem::ice::detail
