// Floe labelling (ice/src/floes.cpp) against a brute-force oracle: breadth-first search
// over an adjacency list of the intact bonds, on random graphs and on a hexagonal
// lattice with random bond breakage.
#include "icedem/ice/floes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <queue>
#include <random>
#include <vector>

#include "icedem/ice/particles.hpp"
#include "icedem/ice/scenes.hpp"

namespace icedem::ice {
namespace {

using Pair = std::array<std::uint32_t, 2>;

/// Oracle: labels by BFS, floes numbered in order of their lowest particle index.
std::vector<std::uint32_t> bfsLabels(std::uint32_t n, const std::vector<Pair>& pairs,
                                     const std::vector<std::uint8_t>& intact) {
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (std::size_t b = 0; b < pairs.size(); ++b) {
    if (!intact[b]) continue;
    adj[pairs[b][0]].push_back(pairs[b][1]);
    adj[pairs[b][1]].push_back(pairs[b][0]);
  }
  constexpr std::uint32_t kUnseen = 0xFFFFFFFFu;
  std::vector<std::uint32_t> label(n, kUnseen);
  std::uint32_t next = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (label[s] != kUnseen) continue;
    std::queue<std::uint32_t> q;
    q.push(s);
    label[s] = next;
    while (!q.empty()) {
      const std::uint32_t u = q.front();
      q.pop();
      for (std::uint32_t v : adj[u]) {
        if (label[v] == kUnseen) {
          label[v] = next;
          q.push(v);
        }
      }
    }
    ++next;
  }
  return label;
}

void expectMatchesOracle(std::uint32_t n, const std::vector<Pair>& pairs,
                         const std::vector<std::uint8_t>& intact,
                         const std::vector<double>& cell_area) {
  const FloeStats floes = labelFloes(n, pairs, intact, cell_area);
  const std::vector<std::uint32_t> oracle = bfsLabels(n, pairs, intact);
  ASSERT_EQ(floes.label, oracle);  // same partition and the same documented numbering
  std::uint32_t f_count = 0;
  for (auto l : oracle) f_count = std::max(f_count, l + 1);
  ASSERT_EQ(floes.floeCount(), f_count);
  ASSERT_EQ(floes.particles.size(), f_count);
  std::vector<std::uint32_t> members(f_count, 0);
  std::vector<double> area(f_count, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    ++members[oracle[i]];
    area[oracle[i]] += cell_area[i];
  }
  EXPECT_EQ(floes.particles, members);
  for (std::uint32_t f = 0; f < f_count; ++f) EXPECT_NEAR(floes.area[f], area[f], 1e-9);
}

TEST(Floes, RandomGraphsMatchBreadthFirstSearch) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint32_t n = 1 + static_cast<std::uint32_t>(rng() % 300);
    const std::size_t m = rng() % (3 * n + 1);
    std::uniform_int_distribution<std::uint32_t> pick(0, n - 1);
    std::vector<Pair> pairs(m);
    for (auto& p : pairs) p = {pick(rng), pick(rng)};  // self-loops and duplicates allowed
    const double keep = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    std::bernoulli_distribution intact_d(keep);
    std::vector<std::uint8_t> intact(m);
    for (auto& b : intact) b = intact_d(rng) ? 1 : 0;
    std::vector<double> cell(n);
    for (auto& a : cell) a = std::uniform_real_distribution<double>(0.1, 2.0)(rng);
    SCOPED_TRACE(trial);
    expectMatchesOracle(n, pairs, intact, cell);
  }
}

/// Hexagonal lattice of nx × ny spheres (rows offset by half a diameter), bonds to the
/// 6 neighbours, like the ice sheet generator builds it (docs/model.md#packing).
std::vector<Pair> hexLattice(std::uint32_t nx, std::uint32_t ny) {
  std::vector<Pair> pairs;
  auto id = [nx](std::uint32_t ix, std::uint32_t iy) { return iy * nx + ix; };
  for (std::uint32_t iy = 0; iy < ny; ++iy) {
    for (std::uint32_t ix = 0; ix < nx; ++ix) {
      if (ix + 1 < nx) pairs.push_back({id(ix, iy), id(ix + 1, iy)});
      if (iy + 1 < ny) {
        pairs.push_back({id(ix, iy), id(ix, iy + 1)});
        // Odd rows are shifted +d/2: their upper-right neighbour is ix+1 on even rows.
        const bool odd = iy % 2 == 1;
        if (odd && ix + 1 < nx) pairs.push_back({id(ix, iy), id(ix + 1, iy + 1)});
        if (!odd && ix >= 1) pairs.push_back({id(ix, iy), id(ix - 1, iy + 1)});
      }
    }
  }
  return pairs;
}

TEST(Floes, HexLatticeRandomBreakageMatchesBreadthFirstSearch) {
  const std::uint32_t nx = 60, ny = 40, n = nx * ny;
  const std::vector<Pair> pairs = hexLattice(nx, ny);
  ASSERT_EQ(pairs.size(), std::size_t{3 * nx * ny - 2 * nx - 2 * ny + 1});  // hex-lattice edges
  const double d = 0.6;
  const std::vector<double> cell(n, std::sqrt(3.0) / 2.0 * d * d);
  std::mt19937_64 rng(7);
  // Sweep the break fraction through the bond-percolation threshold of the triangular
  // lattice (p_c ≈ 0.347 intact): from one floe to mostly single spheres.
  for (double keep : {1.0, 0.9, 0.6, 0.4, 0.35, 0.3, 0.1, 0.0}) {
    std::bernoulli_distribution intact_d(keep);
    std::vector<std::uint8_t> intact(pairs.size());
    for (auto& b : intact) b = intact_d(rng) ? 1 : 0;
    SCOPED_TRACE(keep);
    expectMatchesOracle(n, pairs, intact, cell);
  }
}

TEST(Floes, RandomPackingBreakageMatchesBreadthFirstSearch) {
  // The random packing's Delaunay bond graph (ice.packing = "random") with its clipped
  // Voronoi cell areas, swept through random breakage as above.
  IceParams p;
  p.packing = Packing::Random;
  const Scene sheet = smallSheet(p, 24.0, 12.0);
  const std::uint32_t n = sheet.model.size();
  std::mt19937_64 rng(11);
  for (double keep : {1.0, 0.9, 0.6, 0.4, 0.35, 0.3, 0.1, 0.0}) {
    std::bernoulli_distribution intact_d(keep);
    std::vector<std::uint8_t> intact(sheet.bonds.size());
    for (auto& b : intact) b = intact_d(rng) ? 1 : 0;
    SCOPED_TRACE(keep);
    expectMatchesOracle(n, sheet.bonds, intact, sheet.cell_area);
  }
  const FloeStats whole =
      labelFloes(n, sheet.bonds, std::vector<std::uint8_t>(sheet.bonds.size(), 1), sheet.cell_area);
  ASSERT_EQ(whole.floeCount(), 1u);
  EXPECT_NEAR(whole.area[0], 24.0 * 12.0, 1e-9);
}

TEST(Floes, IntactLatticeIsOneFloeWithTheWholeArea) {
  const std::uint32_t nx = 10, ny = 8, n = nx * ny;
  const std::vector<Pair> pairs = hexLattice(nx, ny);
  const std::vector<std::uint8_t> intact(pairs.size(), 1);
  const std::vector<double> cell(n, 0.5);
  const FloeStats f = labelFloes(n, pairs, intact, cell);
  ASSERT_EQ(f.floeCount(), 1u);
  EXPECT_EQ(f.particles[0], n);
  EXPECT_DOUBLE_EQ(f.area[0], 0.5 * n);
}

TEST(Floes, CutAcrossTheSheetGivesTwoFloesNumberedByLowestIndex) {
  // A 1D chain 0-1-2-3-4-5 with bond 2-3 broken: floes {0,1,2} and {3,4,5}; the chain
  // is listed backwards so that the numbering cannot come from bond order.
  const std::vector<Pair> pairs = {{5, 4}, {4, 3}, {3, 2}, {2, 1}, {1, 0}};
  const std::vector<std::uint8_t> intact = {1, 1, 0, 1, 1};
  const std::vector<double> cell = {1, 2, 3, 4, 5, 6};
  const FloeStats f = labelFloes(6, pairs, intact, cell);
  EXPECT_EQ(f.label, (std::vector<std::uint32_t>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(f.particles, (std::vector<std::uint32_t>{3, 3}));
  EXPECT_DOUBLE_EQ(f.area[0], 6.0);
  EXPECT_DOUBLE_EQ(f.area[1], 15.0);
}

TEST(Floes, RejectsInconsistentInput) {
  const std::vector<Pair> pairs = {{0, 1}};
  const std::vector<std::uint8_t> intact = {1};
  EXPECT_THROW(labelFloes(2, pairs, std::vector<std::uint8_t>{}, {}), std::invalid_argument);
  EXPECT_THROW(labelFloes(1, pairs, intact, {}), std::invalid_argument);  // index 1 >= 1
  EXPECT_THROW(labelFloes(2, pairs, intact, std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_NO_THROW(labelFloes(2, pairs, intact, {}));
  EXPECT_EQ(labelFloes(0, {}, {}, {}).floeCount(), 0u);
}

TEST(Floes, ParentSheetIsTheFloeHoldingBoundaryParticles) {
  // Chain 0..7 broken at 1-2 and 4-5: floes A={0,1}, B={2,3,4}, C={5,6,7}.
  // Boundary particle 7 -> C is the sheet even though B is as large.
  std::vector<Pair> pairs;
  for (std::uint32_t i = 0; i + 1 < 8; ++i) pairs.push_back({i, i + 1});
  std::vector<std::uint8_t> intact(pairs.size(), 1);
  intact[1] = 0;
  intact[4] = 0;
  const std::vector<double> cell(8, 2.0);
  const FloeStats f = labelFloes(8, pairs, intact, cell);
  ASSERT_EQ(f.floeCount(), 3u);
  std::vector<std::uint8_t> flags(8, 0);
  flags[7] = kBoundary;
  EXPECT_EQ(attachedFloes(f, flags), (std::vector<std::uint8_t>{0, 0, 1}));
  // No flags: the largest floe (B and C tie on area and count -> lowest id, B).
  EXPECT_EQ(attachedFloes(f, {}), (std::vector<std::uint8_t>{0, 1, 0}));

  const BrokenFloeSummary s = summarizeBrokenFloes(f, flags);
  EXPECT_EQ(s.count, 2u);  // A (4 m²) and B (6 m²)
  EXPECT_EQ(s.particles, 5u);
  EXPECT_DOUBLE_EQ(s.mean_area, 5.0);
  EXPECT_DOUBLE_EQ(s.max_area, 6.0);
  EXPECT_DOUBLE_EQ(s.total_area, 10.0);
  // Σ a² / Σ a = (4² + 6²) / 10 = 5.2 m², by hand.
  EXPECT_DOUBLE_EQ(s.area_weighted_mean_area, 5.2);
  std::uint32_t total = 0;
  double total_area = 0.0;
  for (auto c : s.histogram.counts) total += c;
  for (double a : s.histogram.areas) total_area += a;
  EXPECT_EQ(total, 2u);
  EXPECT_DOUBLE_EQ(total_area, 10.0);
}

TEST(Floes, DiscCutFromTheGeneratedSheetIsTheOnlyBrokenFloe) {
  // The level-ice generator's sheet (docs/model.md#packing, one layer of 0.6 m spheres, boundary on
  // both sides and the far end); break every bond crossing the circle of radius 3 m
  // around (10, 0). Expected: 2 floes, the disc broken off and the rest attached to the
  // held edges; the disc's area = its sphere count × the generator's cell area, and
  // within the lattice discretisation of π R² (hex cells of 0.31 m²: ±10 % at R = 3 m).
  IceParams p;
  const Scene sheet = smallSheet(p, 20.0, 10.0);
  const std::uint32_t n = sheet.model.size();
  const Vec3 c(10.0, 0.0, 0.0);
  const double radius = 3.0;
  auto inside = [&](std::uint32_t i) {
    Vec3 d = sheet.state.position[i] - c;
    d.z() = 0.0;
    return d.norm() < radius;
  };
  std::vector<std::uint8_t> intact(sheet.bonds.size(), 1);
  for (std::size_t b = 0; b < sheet.bonds.size(); ++b) {
    if (inside(sheet.bonds[b][0]) != inside(sheet.bonds[b][1])) intact[b] = 0;
  }
  std::vector<double> cell = sheet.cell_area;
  if (cell.empty()) {
    for (std::uint32_t i = 0; i < n; ++i) {
      cell.push_back(std::sqrt(3.0) / 2.0 * 4.0 * sheet.model.radius[i] * sheet.model.radius[i]);
    }
  }
  const FloeStats f = labelFloes(n, sheet.bonds, intact, cell);
  ASSERT_EQ(f.floeCount(), 2u);
  std::uint32_t n_in = 0;
  double area_in = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (inside(i)) {
      ++n_in;
      area_in += cell[i];
    }
  }
  const BrokenFloeSummary s = summarizeBrokenFloes(f, sheet.model.flags);
  EXPECT_EQ(s.count, 1u);
  EXPECT_EQ(s.particles, n_in);
  EXPECT_NEAR(s.max_area, area_in, 1e-9 * area_in);
  EXPECT_NEAR(s.area_weighted_mean_area, area_in, 1e-9 * area_in);  // one floe: its own area
  EXPECT_NEAR(s.mean_area, std::numbers::pi * radius * radius,
              0.1 * std::numbers::pi * radius * radius);
}

TEST(Floes, HistogramBinsAreDecadeAlignedAndHalfOpen) {
  FloeStats f;
  // Areas chosen on and between the edges 10^(k/2): 1, 3.162, 10, 31.62, 100.
  f.area = {1.0, 2.0, 3.2, 10.0, 99.0, 100.0, 0.0};
  f.particles.assign(f.area.size(), 1);
  f.label = {0, 1, 2, 3, 4, 5, 6};
  const FloeHistogram h = floeSizeHistogram(f, {}, 2);
  ASSERT_EQ(h.edges.size(), 6u);  // 1, 3.16, 10, 31.6, 100, 316
  EXPECT_DOUBLE_EQ(h.edges[0], 1.0);
  EXPECT_NEAR(h.edges[1], std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(h.edges[2], 10.0, 1e-12);
  EXPECT_NEAR(h.edges[4], 100.0, 1e-12);
  // [1,3.16): 1, 2   [3.16,10): 3.2   [10,31.6): 10   [31.6,100): 99   [100,316): 100
  // (the zero-area floe is not counted).
  EXPECT_EQ(h.counts, (std::vector<std::uint32_t>{2, 1, 1, 1, 1}));
  EXPECT_EQ(h.areas, (std::vector<double>{3.0, 3.2, 10.0, 99.0, 100.0}));

  const std::vector<std::uint8_t> exclude = {0, 0, 0, 0, 1, 1, 0};
  const FloeHistogram h2 = floeSizeHistogram(f, exclude, 2);
  EXPECT_EQ(h2.counts, (std::vector<std::uint32_t>{2, 1, 1}));
  EXPECT_EQ(h2.areas, (std::vector<double>{3.0, 3.2, 10.0}));
  EXPECT_TRUE(floeSizeHistogram(f, std::vector<std::uint8_t>(7, 1), 2).counts.empty());
  EXPECT_TRUE(floeSizeHistogram(f, std::vector<std::uint8_t>(7, 1), 2).areas.empty());
  EXPECT_THROW(floeSizeHistogram(f, {}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace icedem::ice
