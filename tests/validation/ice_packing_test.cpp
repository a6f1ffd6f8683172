// Validation of the random packing (ice.packing = "random", docs/model.md#packing): the
// generator's invariants on the paper's 200 m x 80 m x 0.6 m sheet, its determinism, and the
// isotropy of its bond network. What each test establishes is stated with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <vector>

#include "icedem/ice/neighbours.hpp"
#include "icedem/ice/scenes.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// Bond orientations in the plan view, folded to [0°, 180°), in 12 bins of 15°.
std::vector<double> orientationHistogram(const Scene& s) {
  std::vector<double> h(12, 0.0);
  for (auto [i, j] : s.bonds) {
    const Vec3 d = s.state.position[j] - s.state.position[i];
    double a = std::atan2(d.y(), d.x());
    if (a < 0) a += std::numbers::pi;
    if (a >= std::numbers::pi) a -= std::numbers::pi;
    h[std::min<std::size_t>(11, static_cast<std::size_t>(a / (std::numbers::pi / 12)))] += 1.0;
  }
  return h;
}

/// Largest (r_i + r_j − |x_j − x_i|) over all pairs (brute force through a fine grid list).
double worstOverlap(const Scene& s) {
  NeighbourList list;
  list.build(s.state.position, s.model.radius, 1e-9);
  double worst = -1.0;
  const auto off = list.offsets();
  const auto nb = list.neighbours();
  for (std::uint32_t i = 0; i < s.model.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nb[k];
      worst = std::max(worst, s.model.radius[i] + s.model.radius[j] -
                                  (s.state.position[j] - s.state.position[i]).norm());
    }
  return worst;
}

}  // namespace

// The paper's sheet: N equals the hexagonal count (the issue's ±3 %), generated within 5 s
// (measured and printed; the assertion allows 4x for a loaded CI machine), no two spheres
// overlap, every sphere wholly inside, the clipped Voronoi cells tile L·B (to 1e-9), mean
// coordination of interior spheres near 6 (a planar triangulation: 6 − O(1/√N)), and the
// bond-orientation histogram in 12 bins of 15° is flat within ±15 % (the lattice puts all
// bonds into 3 of the 12 bins: it fails this by +300 %).
TEST(RandomPacking, TableOneSheetInvariants) {
  IceParams p;
  p.packing = Packing::Random;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const Scene s = levelIceSheet(p);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::uint32_t n = s.model.size();
  const std::uint32_t n_hex = hexagonalCount(p);
  std::printf(
      "[measured] random sheet 200 m x 80 m x 0.6 m: %u spheres (hexagonal %u), %zu bonds, "
      "generated in %.2f s (CPU %.2f s)\n",
      n, n_hex, s.bonds.size(), wall, cpu);
  EXPECT_NEAR(double(n) / n_hex, 1.0, 0.03);
  EXPECT_LT(wall, 20.0);
  EXPECT_LE(worstOverlap(s), 0.0);
  double area = 0.0, rsum = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3& x = s.state.position[i];
    const double r = s.model.radius[i];
    rsum += r;
    ASSERT_GE(x.x() - r, -1e-12);
    ASSERT_LE(x.x() + r, p.length + 1e-12);
    ASSERT_LE(std::abs(x.y()) + r, 0.5 * p.width + 1e-12);
    ASSERT_GT(s.cell_area[i], 0.0) << i;
    area += s.cell_area[i];
  }
  EXPECT_NEAR(area / (p.length * p.width), 1.0, 1e-9);
  std::printf("[measured] mean diameter %.4f m (H = %.2f m), area fraction %.3f\n", 2 * rsum / n,
              p.thickness, kRandomAreaFraction);
  std::vector<int> degree(n, 0);
  for (auto [i, j] : s.bonds) {
    ASSERT_LT(i, j);
    ++degree[i];
    ++degree[j];
  }
  double interior = 0, bonds = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3& x = s.state.position[i];
    if (x.x() > 3 && x.x() < p.length - 3 && std::abs(x.y()) < 0.5 * p.width - 3) {
      interior += 1;
      bonds += degree[i];
    }
  }
  const double z = bonds / interior;
  std::printf("[measured] mean coordination (interior) %.3f, all %.3f\n", z,
              2.0 * s.bonds.size() / n);
  EXPECT_NEAR(z, 6.0, 0.1);
  const std::vector<double> h = orientationHistogram(s);
  const double mean = double(s.bonds.size()) / 12.0;
  for (int b = 0; b < 12; ++b) {
    std::printf("[measured] bonds at %3d-%3d deg: %.0f (%.3f of the mean)\n", 15 * b, 15 * b + 15,
                h[b], h[b] / mean);
    EXPECT_NEAR(h[b] / mean, 1.0, 0.15) << "bin " << b;
  }
}

namespace {

/// Empty space of a sheet's interior (x, y more than `margin` from the edges), sampled on a
/// square grid of step 0.1 r̄: at each point the clearance min_i (|p − x_i| − r_i), the radius
/// of the largest circle there that no disc enters.
struct EmptySpace {
  double largest = 0.0;  ///< largest clearance / r̄
  int holes = 0;         ///< cells 2 r̄ wide holding a clearance > r̄ (a mean sphere fits)
  int cells = 0;
};

EmptySpace emptySpace(const Scene& s, double length, double width, double margin) {
  const std::uint32_t n = s.model.size();
  double rbar = 0.0;
  for (double r : s.model.radius) rbar += r / n;
  const double cell = 2.0 * rbar, half_b = 0.5 * width;
  const int gx = int(length / cell) + 1, gy = int(width / cell) + 1;
  std::vector<std::vector<std::uint32_t>> grid(std::size_t(gx) * gy);
  for (std::uint32_t i = 0; i < n; ++i) {
    const int cx = std::min(gx - 1, int(s.state.position[i].x() / cell));
    const int cy = std::min(gy - 1, int((s.state.position[i].y() + half_b) / cell));
    grid[std::size_t(cy) * gx + cx].push_back(i);
  }
  EmptySpace out;
  const int lo_x = int(margin / cell), hi_x = int((length - margin) / cell);
  const int lo_y = int(margin / cell), hi_y = int((width - margin) / cell);
  for (int cy = lo_y; cy < hi_y; ++cy)
    for (int cx = lo_x; cx < hi_x; ++cx) {
      double best = 0.0;
      for (int a = 0; a < 20; ++a)
        for (int b = 0; b < 20; ++b) {
          const double px = (cx + (a + 0.5) / 20) * cell,
                       py = (cy + (b + 0.5) / 20) * cell - half_b;
          double clear = 2.0 * cell;  // the 5 x 5 cells reach 4 r̄ > any hole
          for (int y = cy - 2; y <= cy + 2; ++y)
            for (int x = cx - 2; x <= cx + 2; ++x)
              for (std::uint32_t i : grid[std::size_t(y) * gx + x])
                clear = std::min(
                    clear, std::hypot(px - s.state.position[i].x(), py - s.state.position[i].y()) -
                               s.model.radius[i]);
          best = std::max(best, clear);
        }
      out.largest = std::max(out.largest, best / rbar);
      out.holes += best > rbar;
      ++out.cells;
    }
  return out;
}

}  // namespace

// The empty space of Table 1's sheet (docs/model.md#voids): the discs cover 77 % of the plane,
// and the 23 % left must be spread out, not gathered into holes where a sphere would fit.
// Sampled here (step 0.1 r̄, 3 m from the edges): the stratified Poisson start the generator
// had left 163 cells 2 r̄ wide with a hole wider than a mean sphere (clearance > r̄), a
// largest clearance of 1.47 r̄, cells A_c up to 2.04 times the mean and one sphere with 2
// bonds; the best-candidate start leaves 14 such cells, 1.20 r̄, 1.59 times, none. The
// bounds sit between the two (the old generator fails all four).
TEST(RandomPacking, TableOneSheetHasNoSphereSizedHoles) {
  IceParams p;
  p.packing = Packing::Random;
  const Scene s = levelIceSheet(p);
  const std::uint32_t n = s.model.size();
  const EmptySpace e = emptySpace(s, p.length, p.width, 3.0);
  std::vector<int> degree(n, 0);
  for (auto [i, j] : s.bonds) {
    ++degree[i];
    ++degree[j];
  }
  const int below3 = int(std::count_if(degree.begin(), degree.end(), [](int z) { return z < 3; }));
  double cell_max = 0.0, uncovered = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_max = std::max(cell_max, s.cell_area[i] * n / (p.length * p.width));
    uncovered += 1.0 - std::numbers::pi * s.model.radius[i] * s.model.radius[i] / s.cell_area[i];
  }
  std::printf(
      "[measured] empty space: largest clearance %.3f r_mean, %d of %d cells 2 r_mean wide hold "
      "a clearance > r_mean; largest A_c %.3f of L B / N; mean uncovered part of a cell %.3f; "
      "%d spheres with < 3 bonds\n",
      e.largest, e.holes, e.cells, cell_max, uncovered / n, below3);
  EXPECT_LT(e.largest, 1.35);
  EXPECT_LE(e.holes, 50);
  EXPECT_LT(cell_max, 1.8);
  EXPECT_EQ(below3, 0);
}

// The same seed gives the same sheet bit for bit, another seed another sheet (same N).
TEST(RandomPacking, SeededAndDeterministic) {
  IceParams p;
  p.packing = Packing::Random;
  p.seed = 7;
  const Scene a = smallSheet(p, 30.0, 12.0), b = smallSheet(p, 30.0, 12.0);
  ASSERT_EQ(a.model.size(), b.model.size());
  ASSERT_EQ(a.bonds, b.bonds);
  for (std::uint32_t i = 0; i < a.model.size(); ++i) {
    ASSERT_EQ(a.model.radius[i], b.model.radius[i]);
    ASSERT_EQ(a.state.position[i], b.state.position[i]);
    ASSERT_EQ(a.cell_area[i], b.cell_area[i]);
    ASSERT_EQ(a.model.flags[i], b.model.flags[i]);
  }
  p.seed = 8;
  const Scene c = smallSheet(p, 30.0, 12.0);
  EXPECT_EQ(c.model.size(), a.model.size());
  int same = 0;
  for (std::uint32_t i = 0; i < a.model.size(); ++i)
    same += a.state.position[i] == c.state.position[i];
  EXPECT_EQ(same, 0);
}

// Generated at rest: on the first step no bond and no contact carries load, and every
// sphere floats at its own equilibrium (force on each sphere = 0 to rounding).
TEST(RandomPacking, NothingIsPreloaded) {
  IceParams p;
  p.packing = Packing::Random;
  IceSolver ice(p, smallSheet(p, 30.0, 12.0));
  ice.computeForces();
  double worst_bond = 0.0, worst_force = 0.0, weight = 0.0;
  for (const Vec3& f : ice.lastBondForces()) worst_bond = std::max(worst_bond, f.norm());
  for (std::uint32_t i = 0; i < ice.particles().size(); ++i) {
    worst_force = std::max(worst_force, ice.state().force[i].norm());
    weight = std::max(weight, ice.particles().mass[i] * p.gravity);
  }
  for (double o : ice.contactState().overlap) EXPECT_LE(o, 0.0);
  std::printf("[measured] largest bond force %.3e N, net force %.3e N (weight %.3e N)\n",
              worst_bond, worst_force, weight);
  EXPECT_EQ(worst_bond, 0.0);
  EXPECT_LT(worst_force, 1e-9 * weight);
}

// ice.layers > 1 with the random packing is refused, naming the key and the packing that
// supports layers.
TEST(RandomPacking, SeveralLayersAreRefused) {
  IceParams p;
  p.packing = Packing::Random;
  p.layers = 2;
  try {
    (void)smallSheet(p, 10.0, 5.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hexagonal"), std::string::npos) << e.what();
  }
  p.packing = Packing::Hexagonal;
  EXPECT_NO_THROW((void)smallSheet(p, 10.0, 5.0));
}

// The sealed floating sheet (docs/model.md#sealed-floating-sheet) on the random packing: the
// solver's plan-view cell A_c of each sphere is its clipped Voronoi cell (not the lattice's
// L·B/N), the spheres within one nominal diameter of a free edge start flooded (brute force
// over the rectangle's edges), the rest sealed; a sphere added afterwards keeps both arrays
// [N]. The sheet then stays at rest at each sphere's own free floating height (the column
// term is zero while every top is above water): max speed < 1e-9 m/s and |z − z_eq| < 1e-9 m
// after 5000 steps, no particle floods.
TEST(RandomPacking, SealedSheetTakesTheVoronoiCellsAndStaysAtRest) {
  IceParams p;
  p.packing = Packing::Random;
  ASSERT_TRUE(p.water.sealed_sheet);
  p.boundary.edges = {Edge::Far};  // entry, port and starboard free
  const Scene s = smallSheet(p, 20.0, 10.0);
  const std::uint32_t n = s.model.size();
  ASSERT_EQ(s.flooded.size(), n);
  ASSERT_EQ(s.cell_area.size(), n);
  const double d = p.thickness;  // one layer: the nominal diameter
  std::uint32_t expect_flooded = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3& x = s.state.position[i];
    const bool edge = x.x() <= d || 5.0 - x.y() <= d || x.y() + 5.0 <= d;
    EXPECT_EQ(s.flooded[i], edge ? 1 : 0) << i;
    expect_flooded += edge;
  }
  Scene grown = s;
  addSphere(grown, Vec3(30, 0, 0), 0.3, p.density);
  EXPECT_EQ(grown.flooded.size(), n + 1);
  EXPECT_EQ(grown.cell_area.size(), n + 1);

  IceSolver ice(p, Scene(s));
  ice.setThreads(1);
  ASSERT_EQ(ice.cellArea().size(), n);
  double spread = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    ASSERT_EQ(ice.cellArea()[i], s.cell_area[i]) << i;
    spread = std::max(spread, std::abs(s.cell_area[i] / (20.0 * 10.0 / n) - 1.0));
  }
  EXPECT_GT(spread, 0.1);  // the cells differ: not the lattice's uniform L·B/N
  EXPECT_EQ(ice.floodedCount(), expect_flooded);
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  double vmax = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ice.step(dt, k * dt, br);
    for (const auto& v : ice.state().velocity) vmax = std::max(vmax, v.norm());
  }
  double dz_max = 0.0;
  for (std::uint32_t i = 0; i < n; ++i)
    dz_max = std::max(dz_max, std::abs(ice.state().position[i].z() -
                                       floatingCentreHeight(p, ice.particles().radius[i])));
  std::printf(
      "[measured] random sealed sheet: %u of %u flooded, largest |A_c / (L B / N) - 1| %.2f, "
      "max speed %.3e m/s, max |z - z_eq| %.3e m over 5000 steps\n",
      ice.floodedCount(), n, spread, vmax, dz_max);
  EXPECT_LT(vmax, 1e-9);
  EXPECT_LT(dz_max, 1e-9);
  EXPECT_EQ(ice.floodedCount(), expect_flooded);
  EXPECT_TRUE(br.empty());
}
