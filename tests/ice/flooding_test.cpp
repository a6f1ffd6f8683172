// Unit tests of the sealed sheet (ice/src/solver.cpp computeWater,
// docs/model.md#sealed-floating-sheet): the buoyancy of a sealed and a flooded particle against the
// closed form, the free edges of the generated sheet, crack faces, the front's rule (it needs a
// flooded neighbour with water over it), sealed_sheet = false, thread-count independence and the
// sleeping path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// Two bonded spheres at x = 0 and x = 2r, centres at z (tops z + r), cell area `area` each; at
/// rest (rest_position) their centres are at the water level z_w = 0, half immersed.
Scene pair(const IceParams& p, double z, double area) {
  Scene s = chain(p, 2, 0.3);
  for (auto& x : s.state.position) x.z() = z;
  s.cell_area.assign(2, area);
  return s;
}

double buoyancyOf(IceSolver& ice, std::uint32_t i) {
  ice.beginStep();
  ice.computeWater();
  const double m = ice.particles().mass[i];
  return ice.state().force[i].z() + m * ice.params().gravity;
}

}  // namespace

// The sealed prism (water.sealed_foundation = "winkler"): ρ_w g max(0, V(s_rest) + A_c (z_rest -
// z)) with the pair at rest half immersed (V(s_rest) = V/2, z_rest = 0), below rest, above it and
// lifted out of the water; flooded, the sphere's ρ_w g V(s).
TEST(Flooding, SealedParticleDisplacesItsCellsPrism) {
  IceParams p;
  p.water.drag_coefficient = p.water.rotational_drag_coefficient = 0.0;
  const double r = 0.3, area = 0.35;
  const double rho_g = p.water.density * p.gravity;
  const double v = 4.0 / 3.0 * M_PI * r * r * r;
  for (const double z : {-1.3, -0.1, 0.0, 0.1, 0.25}) {
    IceSolver ice(p, pair(p, z, area));
    const double prism = std::max(0.0, 0.5 * v + area * (0.0 - z));
    EXPECT_NEAR(buoyancyOf(ice, 0), rho_g * prism, 1e-9) << "z = " << z;
    ice.flood(0);
    EXPECT_NEAR(buoyancyOf(ice, 0), rho_g * law::capVolume(law::immersedDepth(z, r, 0.0), r), 1e-9)
        << "z = " << z;
  }
}

// The column rule (water.sealed_foundation = "column"): ρ_w g (V(s) + A_c max(0, z_w - z_top)).
TEST(Flooding, ColumnRuleDisplacesTheColumnAboveASubmergedTop) {
  IceParams p;
  p.water.drag_coefficient = p.water.rotational_drag_coefficient = 0.0;
  p.water.sealed_foundation = SealedFoundation::Column;
  const double z = -1.3, r = 0.3, area = 0.35;  // top 1.0 m under water
  IceSolver ice(p, pair(p, z, area));
  const double rho_g = p.water.density * p.gravity;
  const double v = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(buoyancyOf(ice, 0), rho_g * (v + area * 1.0), 1e-9);
  ice.flood(0);
  EXPECT_NEAR(buoyancyOf(ice, 0), rho_g * v, 1e-9);
  // Above water the column term is zero, sealed or not: the free sphere's buoyancy.
  IceSolver dry(p, pair(p, 0.1, area));
  const double s = law::immersedDepth(0.1, r, 0.0);
  EXPECT_NEAR(buoyancyOf(dry, 1), rho_g * law::capVolume(s, r), 1e-9);
}

TEST(Flooding, SealedSheetOffFloodsEverythingAndGivesTheSphereBuoyancy) {
  IceParams p;
  p.water.sealed_sheet = false;
  IceSolver ice(p, pair(p, -1.3, 0.35));
  EXPECT_EQ(ice.floodedCount(), 2u);
  p.water.sealed_sheet = true;
  IceSolver sealed(p, pair(p, -1.3, 0.35));
  EXPECT_EQ(sealed.floodedCount(), 0u);
}

TEST(Flooding, GeneratedSheetFloodsItsFreeEdgesOnly) {
  IceParams p;  // entry free, far/port/starboard held
  const Scene s = smallSheet(p, 10.0, 5.0);
  ASSERT_EQ(s.flooded.size(), s.model.size());
  for (std::uint32_t i = 0; i < s.model.size(); ++i)
    EXPECT_EQ(s.flooded[i], s.state.position[i].x() <= 0.6 + 1e-9 ? 1 : 0) << i;
  p.boundary.edges.clear();
  const Scene floe = smallSheet(p, 10.0, 5.0);
  for (std::uint32_t i = 0; i < floe.model.size(); ++i) {
    const Vec3& x = floe.state.position[i];
    const bool edge =
        x.x() <= 0.6 + 1e-9 || x.x() >= 10.0 - 0.6 - 1e-9 || std::abs(x.y()) >= 2.5 - 0.6 - 1e-9;
    EXPECT_EQ(floe.flooded[i], edge ? 1 : 0) << i;
  }
}

TEST(Flooding, FrontNeedsAFloodedNeighbourWithWaterOverItAndTakesTheCellTime) {
  IceParams p;
  const double depth = 0.5, area = 0.36;  // both tops 0.5 m under water
  Scene s = pair(p, -depth - 0.3, area);
  s.model.flags.assign(2, kFixed);  // held in place: only the flood state evolves
  s.flooded = {1, 0};
  IceSolver ice(p, std::move(s));
  const double dt = 1e-4;
  // c = √(g Δz), the cell √A_c = 0.6 m: flooded after 0.6 / c s (+ the first step, which has
  // no last step to advance by, and the step that reaches 1).
  const double t_cross = std::sqrt(area) / std::sqrt(p.gravity * depth);
  const long steps = static_cast<long>(std::ceil(t_cross / dt));
  std::vector<BondBreak> br;
  for (long k = 0; k < steps - 1; ++k) ice.step(dt, k * dt, br);
  EXPECT_EQ(ice.floodState().flooded[1], 0) << "flooded before the front crossed the cell";
  for (long k = 0; k < 3; ++k) ice.step(dt, k * dt, br);
  EXPECT_EQ(ice.floodState().flooded[1], 1);

  // The flooded neighbour's top above water: no water comes over it.
  Scene t = pair(p, -depth - 0.3, area);
  t.model.flags.assign(2, kFixed);
  t.state.position[0].z() = 0.0;  // top at +0.3 m
  t.flooded = {1, 0};
  IceSolver dam(p, std::move(t));
  for (long k = 0; k < 4 * steps; ++k) dam.step(dt, k * dt, br);
  EXPECT_EQ(dam.floodState().flooded[1], 0);
  EXPECT_EQ(dam.floodState().progress[1], 0.0);
}

TEST(Flooding, BrokenBondFloodsBothEnds) {
  IceParams p;
  p.gravity = 0.0;
  IceSolver ice(p, chain(p, 3, 0.3));
  ASSERT_EQ(ice.floodedCount(), 0u);
  ice.state().velocity[2] = Vec3(5.0, 0.0, 0.0);  // tears bond 1 (particles 1, 2)
  std::vector<BondBreak> br;
  const double dt = ice.stableTimeStep().dt;
  for (int k = 0; k < 2000 && br.empty(); ++k) ice.step(dt, k * dt, br);
  ASSERT_FALSE(br.empty());
  const auto [i, j] = ice.bondModel().pairs[br.front().bond];
  EXPECT_EQ(ice.floodState().flooded[i], 1);
  EXPECT_EQ(ice.floodState().flooded[j], 1);
}

TEST(Flooding, SubmergedSheetFloodsBitwiseTheSameOnOneAndTwoThreads) {
  IceParams p;
  p.boundary.edges = {Edge::Far};
  auto run = [&](int threads) {
    Scene s = smallSheet(p, 6.0, 3.0);
    for (std::uint32_t i = 0; i < s.model.size(); ++i)
      s.state.position[i].z() -= 0.5 + 0.2 * s.state.position[i].x() / 6.0;
    IceSolver ice(p, std::move(s));
    ice.setThreads(threads);
    ice.setParallelThreshold(0);
    std::vector<BondBreak> br;
    const double dt = ice.stableTimeStep().dt;
    for (int k = 0; k < 600; ++k) ice.step(dt, k * dt, br);
    return ice;
  };
  const IceSolver a = run(1), b = run(2);
  EXPECT_GT(a.floodedCount(), 0u);
  const auto& fa = a.floodState();
  const auto& fb = b.floodState();
  EXPECT_EQ(fa.flooded, fb.flooded);
  EXPECT_EQ(std::memcmp(fa.progress.data(), fb.progress.data(), fa.progress.size() * 8), 0);
  EXPECT_EQ(std::memcmp(a.state().position.data(), b.state().position.data(),
                        a.state().position.size() * sizeof(Vec3)),
            0);
}

TEST(Flooding, SleepingSealedParticleIsWokenWhenTheWaterReachesIt) {
  IceParams p;
  Scene s = pair(p, -0.8, 0.36);             // tops 0.5 m under water
  s.model.rest_position = s.state.position;  // at rest there: no prism load to lift it
  s.model.flags = {kFixed, 0};
  IceSolver ice(p, std::move(s));
  SleepParams sp;
  sp.enabled = true;
  sp.quiet_time = 1e-3;
  sp.speed = 1e3;  // everything is "quiet": it would fall asleep at the first check
  sp.wake_distance = 0.0;
  ice.setSleeping(sp);
  ice.state().velocity.assign(2, Vec3::Zero());
  std::vector<BondBreak> br;
  const double dt = 1e-4;
  for (int k = 0; k < 64; ++k) ice.step(dt, k * dt, br);
  ASSERT_EQ(ice.sleepState().awake[1], 0) << "the sealed particle fell asleep (nothing floods)";
  ice.flood(0);
  for (int k = 0; k < 32; ++k) ice.step(dt, k * dt, br);
  EXPECT_GE(ice.sleepState().wakes_by[static_cast<int>(WakeReason::Flooding)], 1u);
  // Awake, it does not fall asleep again before it is flooded.
  const double t_cross = 0.6 / std::sqrt(p.gravity * 0.5);
  for (int k = 0; k < static_cast<int>(1.2 * t_cross / dt); ++k) ice.step(dt, k * dt, br);
  EXPECT_EQ(ice.floodState().flooded[1], 1);
}
