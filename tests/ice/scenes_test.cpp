// Unit tests of ice/src/scenes.cpp: the level-ice generator (docs/model.md#packing) and the rigs.
#include "icedem/ice/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "icedem/ice/laws.hpp"

using namespace icedem::ice;

TEST(Scenes, TableOneSheetHasAboutFiftyOneThousandSpheres) {
  IceParams p;
  const Scene s = levelIceSheet(p);
  // Rows of 333 and 332 spheres (d = 0.6 m in 200 m), 153 rows (0.52 m apart in 80 m).
  EXPECT_EQ(s.model.size(), 77u * 333u + 76u * 332u);
  double area = 0.0;
  for (double a : s.cell_area) area += a;
  EXPECT_NEAR(area, p.length * p.width, 1e-6 * p.length * p.width);
  for (uint32_t i = 0; i < s.model.size(); i += 997) {
    const Vec3& x = s.state.position[i];
    EXPECT_GE(x.x() - 0.3, -1e-9);
    EXPECT_LE(x.x() + 0.3, 200.0 + 1e-9);
    EXPECT_LE(std::abs(x.y()) + 0.3, 40.0 + 1e-9);
  }
}

TEST(Scenes, InteriorSpheresHaveSixBondsAndFloatAtEquilibrium) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // lattice-specific: six bonds of exactly d
  const Scene s = smallSheet(p, 12.0, 6.0);
  std::vector<int> degree(s.model.size(), 0);
  for (auto [i, j] : s.bonds) {
    ++degree[i];
    ++degree[j];
    EXPECT_NEAR((s.state.position[j] - s.state.position[i]).norm(), 0.6, 1e-12);
  }
  int six = 0;
  for (uint32_t i = 0; i < s.model.size(); ++i) {
    const Vec3& x = s.state.position[i];
    const bool interior = x.x() > 1.0 && x.x() < 11.0 && std::abs(x.y()) < 2.4;
    if (interior) {
      EXPECT_EQ(degree[i], 6) << i;
      ++six;
    }
    // Free-sphere equilibrium (docs/model.md#buoyancy): buoyancy = weight.
    const double sub = law::immersedDepth(x.z(), 0.3, 0.0);
    EXPECT_NEAR(p.water.density * law::capVolume(sub, 0.3) / s.model.mass[i], 1.0, 1e-12);
  }
  EXPECT_GT(six, 50);
}

TEST(Scenes, BoundaryFlagsFollowTheEdges) {
  IceParams p;
  const Scene s = smallSheet(p, 12.0, 6.0);
  for (uint32_t i = 0; i < s.model.size(); ++i) {
    const Vec3& x = s.state.position[i];
    const bool held =
        3.0 - x.y() <= 0.6 + 1e-9 || x.y() + 3.0 <= 0.6 + 1e-9 || 12.0 - x.x() <= 0.6 + 1e-9;
    EXPECT_EQ(bool(s.model.flags[i] & kBoundary), held) << i;
  }
}

TEST(Scenes, JitterIsSeededAndBounded) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // lattice-specific: every radius starts at d/2
  p.size_jitter = 0.1;
  p.seed = 5;
  const Scene a = smallSheet(p, 6.0, 3.0), b = smallSheet(p, 6.0, 3.0);
  ASSERT_EQ(a.model.size(), b.model.size());
  bool differs = false;
  for (uint32_t i = 0; i < a.model.size(); ++i) {
    EXPECT_EQ(a.model.radius[i], b.model.radius[i]);
    EXPECT_LE(a.model.radius[i], 0.3);
    EXPECT_GE(a.model.radius[i], 0.27 - 1e-15);
    differs |= a.model.radius[i] != 0.3;
  }
  EXPECT_TRUE(differs);
  p.seed = 6;
  const Scene c = smallSheet(p, 6.0, 3.0);
  EXPECT_NE(a.model.radius[3], c.model.radius[3]);
}

TEST(Scenes, SeveralLayersFloatAsAWhole) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // layers > 1: the lattice only (docs/model.md#packing)
  p.layers = 2;
  const Scene s = smallSheet(p, 6.0, 3.0);
  double weight = 0.0, buoyancy = 0.0;
  for (uint32_t i = 0; i < s.model.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.model.radius[i], 0.15);
    weight += s.model.mass[i];
    buoyancy += p.water.density *
                law::capVolume(law::immersedDepth(s.state.position[i].z(), 0.15, 0.0), 0.15);
  }
  EXPECT_NEAR(buoyancy / weight, 1.0, 1e-9);
  double area = 0.0;  // plan view: the layers share the sheet's area
  for (double a : s.cell_area) area += a;
  EXPECT_NEAR(area, 6.0 * 3.0, 1e-9);
  // Close packed: 12 neighbours inside, so well over 6 bonds per sphere on average.
  EXPECT_GT(2.0 * s.bonds.size() / s.model.size(), 6.0);
}

TEST(Scenes, RejectsImpossibleSheets) {
  IceParams p;
  p.length = 0.2;
  EXPECT_THROW(levelIceSheet(p), std::invalid_argument);
  p = IceParams{};
  p.density = 1100.0;
  try {
    levelIceSheet(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ice.density"), std::string::npos);
  }
}

TEST(Scenes, ChainAndTwoSpheres) {
  IceParams p;
  const Scene c = chain(p, 5, 0.3, true);
  ASSERT_EQ(c.model.size(), 5u);
  ASSERT_EQ(c.bonds.size(), 4u);
  EXPECT_TRUE(c.model.flags[0] & kFixed);
  EXPECT_DOUBLE_EQ(c.state.position[4].x(), 2.4);
  const Scene t = twoSpheres(p, 0.3, 0.1, 2.0);
  EXPECT_DOUBLE_EQ(t.state.position[1].x() - t.state.position[0].x(), 0.7);
  EXPECT_DOUBLE_EQ(t.state.velocity[0].x() - t.state.velocity[1].x(), 2.0);
  EXPECT_NEAR(t.model.mass[0], 970.0 * 4.0 / 3.0 * M_PI * 0.027, 1e-12);
  EXPECT_NEAR(t.model.inertia[0], 0.4 * t.model.mass[0] * 0.09, 1e-12);
}

TEST(Scenes, AddedSphereKeepsThePerParticleArraysOfASheet) {
  // A rig that adds loose spheres (the compressive test's platens) to a generated sheet: the
  // flooded and cell-area arrays must stay [N], or the solver refuses the scene.
  IceParams p;
  Scene s = smallSheet(p, 6.0, 3.0);
  const auto n = s.model.size();
  ASSERT_EQ(s.flooded.size(), n);
  const bool had_cells = !s.cell_area.empty();
  const auto i = addSphere(s, Vec3(-1.0, 0.0, 0.0), 0.3, p.density, kFixed);
  EXPECT_EQ(i, n);
  ASSERT_EQ(s.flooded.size(), n + 1);
  EXPECT_EQ(s.flooded[n], 1) << "a loose sphere's top is reachable by water";
  if (had_cells) {
    ASSERT_EQ(s.cell_area.size(), n + 1);
    EXPECT_NEAR(s.cell_area[n], M_PI * 0.09, 1e-12);
  }
}
