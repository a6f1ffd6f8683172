// Floe labelling and floe-size statistics (see floes.hpp for the contracts).
#include "icedem/ice/floes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "icedem/ice/particles.hpp"

namespace icedem::ice {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// Root of i with full path compression (two passes, no recursion).
std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  std::uint32_t root = i;
  while (parent[root] != root) root = parent[root];
  while (parent[i] != root) {
    const std::uint32_t next = parent[i];
    parent[i] = root;
    i = next;
  }
  return root;
}

/// Edge index k with 10^(k/n) <= a < 10^((k+1)/n), robust to rounding of log10.
long binIndex(double a, int n) {
  long k = static_cast<long>(std::floor(n * std::log10(a)));
  if (a < std::pow(10.0, static_cast<double>(k) / n)) --k;
  if (a >= std::pow(10.0, static_cast<double>(k + 1) / n)) ++k;
  return k;
}

}  // namespace

FloeStats labelFloes(std::uint32_t particle_count,
                     std::span<const std::array<std::uint32_t, 2>> bond_pairs,
                     std::span<const std::uint8_t> intact, std::span<const double> cell_area) {
  if (intact.size() != bond_pairs.size()) {
    throw std::invalid_argument("labelFloes: intact has " + std::to_string(intact.size()) +
                                " entries, expected one per bond (" +
                                std::to_string(bond_pairs.size()) + ")");
  }
  if (!cell_area.empty() && cell_area.size() != particle_count) {
    throw std::invalid_argument("labelFloes: cell_area has " + std::to_string(cell_area.size()) +
                                " entries, expected one per particle (" +
                                std::to_string(particle_count) + ") or none");
  }
  FloeStats out;
  const std::uint32_t n = particle_count;
  // During the union phase: label = parent array, particles = component size at roots.
  std::vector<std::uint32_t>& parent = out.label;
  std::vector<std::uint32_t>& size = out.particles;
  parent.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
  size.assign(n, 1u);

  for (std::size_t b = 0; b < bond_pairs.size(); ++b) {
    if (intact[b] == 0) continue;
    const auto [i, j] = bond_pairs[b];
    if (i >= n || j >= n) {
      throw std::invalid_argument("labelFloes: bond " + std::to_string(b) + " joins particle " +
                                  std::to_string(std::max(i, j)) + " but there are only " +
                                  std::to_string(n));
    }
    std::uint32_t ri = findRoot(parent, i);
    std::uint32_t rj = findRoot(parent, j);
    if (ri == rj) continue;
    if (size[ri] < size[rj]) std::swap(ri, rj);  // union by size: the smaller tree goes under
    parent[rj] = ri;
    size[ri] += size[rj];
  }

  // Every parent[i] becomes its root; then roots get ids in order of their floe's lowest
  // particle index (size[] reused as root -> id map).
  for (std::uint32_t i = 0; i < n; ++i) findRoot(parent, i);
  std::fill(size.begin(), size.end(), kNone);
  std::uint32_t floe_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t root = parent[i];  // parent[j] for j > i is still a root index
    if (size[root] == kNone) size[root] = floe_count++;
    out.label[i] = size[root];
  }

  out.particles.assign(floe_count, 0u);  // capacity n >= floe_count: no reallocation
  out.area.assign(floe_count, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t f = out.label[i];
    ++out.particles[f];
    if (!cell_area.empty()) out.area[f] += cell_area[i];
  }
  return out;
}

std::vector<std::uint8_t> attachedFloes(const FloeStats& floes,
                                        std::span<const std::uint8_t> particle_flags) {
  const std::uint32_t f_count = floes.floeCount();
  std::vector<std::uint8_t> attached(f_count, 0u);
  if (f_count == 0) return attached;
  if (!particle_flags.empty() && particle_flags.size() != floes.label.size()) {
    throw std::invalid_argument(
        "attachedFloes: particle_flags has " + std::to_string(particle_flags.size()) +
        " entries, expected one per particle (" + std::to_string(floes.label.size()) + ") or none");
  }
  bool any_boundary = false;
  for (std::size_t i = 0; i < particle_flags.size(); ++i) {
    if ((particle_flags[i] & kBoundary) != 0) {
      attached[floes.label[i]] = 1u;
      any_boundary = true;
    }
  }
  if (!any_boundary) {
    // Largest by area; by member count when no areas were given. Ties: lowest id.
    std::uint32_t best = 0;
    for (std::uint32_t f = 1; f < f_count; ++f) {
      const bool larger =
          floes.area[f] > floes.area[best] ||
          (floes.area[f] == floes.area[best] && floes.particles[f] > floes.particles[best]);
      if (larger) best = f;
    }
    attached[best] = 1u;
  }
  return attached;
}

FloeHistogram floeSizeHistogram(const FloeStats& floes, std::span<const std::uint8_t> exclude,
                                int bins_per_decade) {
  if (bins_per_decade < 1) {
    throw std::invalid_argument("floeSizeHistogram: bins_per_decade must be >= 1, got " +
                                std::to_string(bins_per_decade));
  }
  if (!exclude.empty() && exclude.size() != floes.area.size()) {
    throw std::invalid_argument("floeSizeHistogram: exclude has " + std::to_string(exclude.size()) +
                                " entries, expected " + std::to_string(floes.area.size()) +
                                " (one per floe) or none");
  }
  const int n = bins_per_decade;
  FloeHistogram h;
  long k_lo = std::numeric_limits<long>::max();
  long k_hi = std::numeric_limits<long>::min();
  for (std::size_t f = 0; f < floes.area.size(); ++f) {
    if ((!exclude.empty() && exclude[f] != 0) || !(floes.area[f] > 0.0)) continue;
    const long k = binIndex(floes.area[f], n);
    k_lo = std::min(k_lo, k);
    k_hi = std::max(k_hi, k);
  }
  if (k_lo > k_hi) return h;
  h.edges.resize(static_cast<std::size_t>(k_hi - k_lo + 2));
  for (std::size_t e = 0; e < h.edges.size(); ++e) {
    h.edges[e] = std::pow(10.0, static_cast<double>(k_lo + static_cast<long>(e)) / n);
  }
  h.counts.assign(h.edges.size() - 1, 0u);
  h.areas.assign(h.edges.size() - 1, 0.0);
  for (std::size_t f = 0; f < floes.area.size(); ++f) {
    if ((!exclude.empty() && exclude[f] != 0) || !(floes.area[f] > 0.0)) continue;
    const auto bin = static_cast<std::size_t>(binIndex(floes.area[f], n) - k_lo);
    ++h.counts[bin];
    h.areas[bin] += floes.area[f];
  }
  return h;
}

BrokenFloeSummary summarizeBrokenFloes(const FloeStats& floes,
                                       std::span<const std::uint8_t> particle_flags,
                                       int bins_per_decade) {
  const std::vector<std::uint8_t> attached = attachedFloes(floes, particle_flags);
  BrokenFloeSummary s;
  double area_squared_sum = 0.0;
  for (std::uint32_t f = 0; f < floes.floeCount(); ++f) {
    if (attached[f] != 0) continue;
    ++s.count;
    s.particles += floes.particles[f];
    s.total_area += floes.area[f];
    area_squared_sum += floes.area[f] * floes.area[f];
    s.max_area = std::max(s.max_area, floes.area[f]);
  }
  if (s.count > 0) s.mean_area = s.total_area / s.count;
  if (s.total_area > 0.0) s.area_weighted_mean_area = area_squared_sum / s.total_area;
  s.histogram = floeSizeHistogram(floes, attached, bins_per_decade);
  return s;
}

}  // namespace icedem::ice
