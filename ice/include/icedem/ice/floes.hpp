// Floes: connected components of the intact-bond graph (docs/model.md#floes;
// `/snapshots/NNNNNN/floe`, `summary.json` `floes`).
//
//   particles ──(intact bonds)──> union-find ──> label[N] ──> area[F], particles[F]
//                                                     └──> broken-floe mask ──> histogram
//
// Runs at snapshot times, never inside the time step: it allocates only the vectors
// it returns. A particle with no intact bond is a floe of its own (a one-sphere floe).
//
// "Broken floes" vs the parent sheet: the statistics of the broken channel must count
// the pieces broken off the sheet, not the sheet itself. The rule used here
// (`attachedFloes`): a floe is part of the parent sheet if it holds at least one
// boundary particle (ParticleFlag::kBoundary, docs/model.md#boundaries: held by the rigid edges, so
// still attached to the surrounding ice); when no particle is flagged, the largest floe
// (ties: lowest id) is the sheet. Every other floe is a broken floe.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace icedem::ice {

/// Result of labelFloes. F = number of floes = area.size() = particles.size().
struct FloeStats {
  /// [N] floe id per particle, 0..F-1. Ids are ordered by the lowest particle index
  /// in the floe: floe 0 holds particle 0, floe 1 holds the lowest-indexed particle
  /// not in floe 0, ... (deterministic, independent of bond order and thread count).
  std::vector<std::uint32_t> label;
  std::vector<double> area;              ///< [F] m², plan-view area (sum of member cell areas)
  std::vector<std::uint32_t> particles;  ///< [F] member count

  std::uint32_t floeCount() const { return static_cast<std::uint32_t>(area.size()); }
};

/// Connected components of the graph whose vertices are the particles and whose
/// edges are the bonds with intact[b] != 0. Union-find with union by size (the
/// `particles` result array doubles as the size array) and full path compression.
/// bond_pairs: [M] particle index pairs (each < particle_count); intact: [M] 0/1;
/// cell_area: [N] m², the plan-view area each particle represents (for one layer of
/// hexagonal rows of diameter d: √3/2·d²; for n layers divide by n), or empty, in which
/// case every area is 0. Throws std::invalid_argument on inconsistent sizes or an
/// out-of-range index (an input error at the edge, not a step failure).
FloeStats labelFloes(std::uint32_t particle_count,
                     std::span<const std::array<std::uint32_t, 2>> bond_pairs,
                     std::span<const std::uint8_t> intact, std::span<const double> cell_area);

/// [F] 1 if floe f belongs to the parent (unbroken) sheet by the rule in the file
/// header, else 0. particle_flags: [N] ParticleFlag bits (particles.hpp) or empty
/// (then: the largest floe is the sheet). An empty FloeStats gives an empty mask.
std::vector<std::uint8_t> attachedFloes(const FloeStats& floes,
                                        std::span<const std::uint8_t> particle_flags);

/// Histogram of floe plan-view areas with log-spaced bins aligned on fixed decades so
/// that runs are comparable: edges are 10^(k/bins_per_decade) m² for consecutive
/// integers k, from the largest edge ≤ the smallest counted area to the smallest edge >
/// the largest counted area. Bin j counts areas in [edges[j], edges[j+1]).
/// counts.size() == areas.size() == edges.size() - 1; all empty when no floe is counted.
struct FloeHistogram {
  std::vector<double> edges;          ///< [K+1] m², increasing
  std::vector<std::uint32_t> counts;  ///< [K] floes per bin
  std::vector<double> areas;          ///< [K] m², summed plan-view area of the floes per bin
};

/// Histogram over the floes with exclude[f] == 0 (exclude: [F] or empty = count all)
/// and area > 0. bins_per_decade ≥ 1 (default 4: edges 1, 1.78, 3.16, 5.62, 10 m², ...).
FloeHistogram floeSizeHistogram(const FloeStats& floes, std::span<const std::uint8_t> exclude,
                                int bins_per_decade = 4);

/// The `summary.json` `floes` object: statistics of the broken floes only.
struct BrokenFloeSummary {
  std::uint32_t count = 0;  ///< number of broken floes (attached floes excluded)
  double mean_area = 0.0;   ///< m², mean plan-view area of the broken floes (0 if none)
  double max_area = 0.0;    ///< m², largest broken floe (0 if none)
  double total_area = 0.0;  ///< m², Σ a_f over the broken floes
  /// m², Σ a_f² / Σ a_f: the mean area of the floe that a randomly chosen point of broken
  /// ice belongs to (0 if none). Unlike mean_area it is not dominated by the many one- and
  /// few-sphere fragments, so it tells where the broken ice's area is.
  double area_weighted_mean_area = 0.0;
  std::uint32_t particles = 0;  ///< spheres in broken floes
  FloeHistogram histogram;      ///< floeSizeHistogram of the broken floes
};

/// Broken-floe statistics with the parent sheet excluded by attachedFloes().
BrokenFloeSummary summarizeBrokenFloes(const FloeStats& floes,
                                       std::span<const std::uint8_t> particle_flags,
                                       int bins_per_decade = 4);

}  // namespace icedem::ice
