// Unit tests of ice/src/water_kernel.cpp: the packs of waterPacks and waterListPacks (4 lanes,
// and 8 with AVX-512) against waterOne, bitwise, on random particles that reach every branch of the
// law (dry, wet, fully under; flooded and sealed, with and without a prism; water over the top or
// not; at rest in the current and moving; spinning or not), and waterOne against the closed forms
// of docs/model.md#buoyancy and #drag for single particles.
#include "water_kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using namespace icedem::ice;
using namespace icedem::ice::detail;

namespace {

constexpr int kParticles = 16 * kWaterLanes;

/// Particle arrays and the constants of a water pass.
struct WaterCase {
  std::vector<Vec3> x, v, w, force, torque;
  std::vector<double> radius, mass, cell, base;
  std::vector<std::uint8_t> flooded;
  double g = 9.81, z_w = 0.0, rho_w = 1025.0, c_d = 0.6, c_m = 0.05;
  Vec3 current{0.1, -0.05, 0.0};
  bool water = true, winkler = true;

  explicit WaterCase(std::uint64_t seed, int n = kParticles)
      : x(n), v(n), w(n), force(n), torque(n), radius(n), mass(n), cell(n), base(n), flooded(n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      const double r = 0.2 + 0.2 * u01(rng);
      radius[i] = r;
      mass[i] = 917.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      cell[i] = 3.4 * r * r;
      // Immersion from dry (s = 0, above the water) to fully under (s = 2r) and below, with
      // the exact ends every few particles.
      const int k = i % 11;
      double z = z_w + r * (2.6 - 5.2 * u01(rng));
      if (k == 0) z = z_w + r;        // s = 0: touches the surface
      if (k == 1) z = z_w - r;        // s = 2r: just under
      if (k == 2) z = z_w;            // s = r: the equator
      if (k == 3) z = z_w - 0.9 * r;  // sealed, water over the top? no: top at +0.1 r
      x[i] = Vec3(gauss(rng), gauss(rng), z);
      v[i] = (k == 4 || k == 7) ? current : Vec3(gauss(rng), gauss(rng), gauss(rng));  // u = 0
      if (k == 5) v[i] = current + Vec3(0.0, 0.0, gauss(rng));         // vertical u only
      if (k == 6) v[i] = current + Vec3(gauss(rng), gauss(rng), 0.0);  // horizontal u only
      w[i] = (k == 4 || k == 8) ? Vec3::Zero() : Vec3(gauss(rng), gauss(rng), gauss(rng));
      flooded[i] = u01(rng) < 0.4 ? 1 : 0;
      base[i] = u01(rng) < 0.3 ? std::numeric_limits<double>::quiet_NaN()
                               : cell[i] * (z_w - 0.8 * r) + 0.5 * u01(rng) * mass[i] / rho_w;
      force[i] = Vec3(gauss(rng), gauss(rng), gauss(rng)) * 100.0;
      torque[i] = Vec3(gauss(rng), gauss(rng), gauss(rng)) * 10.0;
    }
  }

  WaterArrays arrays() {
    return {x.data(),    v.data(),    w.data(),       radius.data(),     mass.data(),
            cell.data(), base.data(), flooded.data(), force.data(),      torque.data(),
            g,           z_w,         rho_w * g,      0.5 * c_d * rho_w, 0.5 * c_m * rho_w,
            current,     water,       winkler};
  }
};

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

/// Runs waterOne on one copy and waterPacks(lanes) on another; expects the same bits and the
/// same front particles.
void expectPacksAreWaterOne(WaterCase c, int lanes) {
  WaterCase one = c;
  const WaterArrays a1 = one.arrays();
  std::vector<std::uint32_t> fronts_one;
  for (int i = 0; i < static_cast<int>(c.x.size()); ++i)
    if (waterOne(a1, i)) fronts_one.push_back(static_cast<std::uint32_t>(i));
  const WaterArrays ap = c.arrays();
  std::vector<std::uint32_t> fronts(c.x.size());
  const int count = waterPacks(ap, 0, static_cast<std::int64_t>(c.x.size()), fronts.data(), lanes);
  fronts.resize(count);
  EXPECT_TRUE(sameBits(one.force, c.force)) << lanes << " lanes: forces differ from waterOne";
  EXPECT_TRUE(sameBits(one.torque, c.torque)) << lanes << " lanes: torques differ from waterOne";
  EXPECT_EQ(fronts, fronts_one) << lanes << " lanes";
  int differ = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    differ += std::memcmp(one.force[i].data(), c.force[i].data(), sizeof(Vec3)) != 0;
  EXPECT_EQ(differ, 0) << lanes << " lanes: particles whose force differs";
}

std::vector<int> laneCounts() {
  std::vector<int> l{4};
  if (widestWaterLanes() == 8)
    l.push_back(8);
  else
    std::printf("no 8-lane water packs on this CPU or build: only 4 lanes tested\n");
  return l;
}

TEST(WaterKernel, PacksGiveWaterOnesBits) {
  for (int lanes : laneCounts())
    for (std::uint64_t seed : {1u, 2u, 3u}) expectPacksAreWaterOne(WaterCase(seed), lanes);
}

/// waterListPacks on a shuffled subset of the particles (an awake list) against waterOne on the
/// same ids; the other particles must keep their forces.
void expectListPacksAreWaterOne(WaterCase c, int lanes, std::uint64_t seed) {
  std::vector<std::uint32_t> ids;
  std::mt19937_64 rng(seed);
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    if (rng() % 3 != 0) ids.push_back(i);  // about two thirds awake
  std::shuffle(ids.begin(), ids.end(), rng);
  ids.resize(ids.size() - 3);  // a count that is not a multiple of 4 or 8: a remainder too
  WaterCase one = c;
  const WaterArrays a1 = one.arrays();
  std::vector<std::uint32_t> fronts_one;
  for (auto i : ids)
    if (waterOne(a1, i)) fronts_one.push_back(i);
  std::vector<std::uint32_t> fronts(ids.size());
  const int count = waterListPacks(c.arrays(), ids.data(), static_cast<std::int64_t>(ids.size()),
                                   fronts.data(), lanes);
  fronts.resize(count);
  EXPECT_TRUE(sameBits(one.force, c.force)) << lanes << " lanes, list: forces differ";
  EXPECT_TRUE(sameBits(one.torque, c.torque)) << lanes << " lanes, list: torques differ";
  EXPECT_EQ(fronts, fronts_one) << lanes << " lanes, list";
}

TEST(WaterKernel, ListPacksGiveWaterOnesBits) {
  for (int lanes : laneCounts())
    for (std::uint64_t seed : {7u, 8u}) {
      expectListPacksAreWaterOne(WaterCase(seed), lanes, seed);
      WaterCase column(seed + 10);
      column.winkler = false;
      expectListPacksAreWaterOne(column, lanes, seed);
    }
}

TEST(WaterKernel, PacksGiveWaterOnesBitsWithTheColumnRuleAndWithoutWater) {
  for (int lanes : laneCounts()) {
    WaterCase column(4);
    column.winkler = false;
    expectPacksAreWaterOne(column, lanes);
    WaterCase dry(5);
    dry.water = false;
    expectPacksAreWaterOne(dry, lanes);
  }
}

TEST(WaterKernel, TheCaseReachesEveryBranch) {
  // Guards the test above: its particles must include each branch of the law.
  WaterCase c(1);
  int dry = 0, under = 0, partly = 0, prism = 0, column_over = 0, at_rest = 0, still = 0;
  for (int i = 0; i < kParticles; ++i) {
    const double r = c.radius[i], s = std::clamp(c.z_w - (c.x[i].z() - r), 0.0, 2.0 * r);
    dry += s == 0.0;
    under += s == 2.0 * r;
    partly += s > 0.0 && s < 2.0 * r;
    const bool sealed = !c.flooded[i] && s > 0.0;
    prism += sealed && !std::isnan(c.base[i]);
    column_over += sealed && std::isnan(c.base[i]) && c.z_w - (c.x[i].z() + r) > 0.0;
    at_rest += s > 0.0 && c.v[i] == c.current;
    still += s > 0.0 && c.w[i].isZero(0.0);
  }
  EXPECT_GT(dry, 4);
  EXPECT_GT(under, 4);
  EXPECT_GT(partly, 20);
  EXPECT_GT(prism, 4);
  EXPECT_GT(column_over, 2);
  EXPECT_GT(at_rest, 2);
  EXPECT_GT(still, 2);
}

TEST(WaterKernel, WaterOneHasTheClosedForms) {
  // A flooded sphere at rest in the current with its centre at the surface (s = r): gravity
  // -m g and buoyancy ρ_w g (2/3 π r³), docs/model.md#buoyancy; no drag.
  WaterCase c(6, 1);
  const double r = 0.3, m = 80.0;
  c.radius[0] = r;
  c.mass[0] = m;
  c.x[0] = Vec3(0.0, 0.0, c.z_w);
  c.v[0] = c.current;
  c.w[0].setZero();
  c.flooded[0] = 1;
  c.force[0].setZero();
  c.torque[0].setZero();
  EXPECT_FALSE(waterOne(c.arrays(), 0));
  const double buoyancy = c.rho_w * c.g * 2.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(c.force[0].z(), -m * c.g + buoyancy, 1e-9 * buoyancy);
  EXPECT_EQ(c.force[0].x(), 0.0);
  // Moving horizontally at u = 2 m/s relative to the current: drag -½ C_d ρ_w A_side |u| u with
  // A_side = π r²/2, the half disc (docs/model.md#drag).
  c.force[0].setZero();
  c.v[0] = c.current + Vec3(2.0, 0.0, 0.0);
  waterOne(c.arrays(), 0);
  const double drag = 0.5 * c.c_d * c.rho_w * (0.5 * std::numbers::pi * r * r) * 2.0 * 2.0;
  EXPECT_NEAR(c.force[0].x(), -drag, 1e-12 * drag);
  // Sealed, its top 0.05 m under water, column rule: buoyancy of the whole sphere plus the
  // column A_c Δz above its top; its flooding front may advance.
  c.force[0].setZero();
  c.v[0] = c.current;
  c.flooded[0] = 0;
  c.winkler = false;
  c.x[0].z() = c.z_w - r - 0.05;
  EXPECT_TRUE(waterOne(c.arrays(), 0));
  const double column =
      c.rho_w * c.g * (4.0 / 3.0 * std::numbers::pi * r * r * r + c.cell[0] * 0.05);
  EXPECT_NEAR(c.force[0].z(), -m * c.g + column, 1e-9 * column);
}

}  // namespace
