// Validation of the sealed floating sheet (docs/model.md#sealed-floating-sheet): an unloaded sealed
// sheet at rest, the flooding front under a rigid plate, a pushed-down patch that stays dry.
// The floating-plate closed forms (Hertz, the semi-infinite strip) are in
// ice_floating_plate_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// A rigid horizontal plate (or a disc pad of radius `radius` about `centre`, when radius > 0)
/// whose underside is at z = `z`: a one-sided penalty on the top of every sphere under it,
/// F_z = -K (z_c + r - z) - c v_z while z_c + r > z, c = 2 ζ √(m K), ζ = 0.5.
/// Returns the total reaction on the plate (the force the spheres exert on it, up positive).
double pressPlate(IceSolver& ice, double z, double k, double radius = 0.0,
                  const Vec3& centre = Vec3::Zero()) {
  const auto& md = ice.particles();
  auto& st = ice.state();
  double reaction = 0.0;
  for (std::uint32_t i = 0; i < md.size(); ++i) {
    const Vec3& x = st.position[i];
    if (radius > 0.0 && (x - centre).head<2>().norm() > radius) continue;
    const double pen = x.z() + md.radius[i] - z;
    if (pen <= 0.0) continue;
    const double f = k * pen + std::sqrt(md.mass[i] * k) * ice.dampVelocity()[i].z();
    st.force[i].z() -= f;
    reaction += f;
  }
  return reaction;
}

/// One step with `external` adding its forces where the run loop adds the hull's.
template <class External>
void stepWith(IceSolver& ice, double dt, double t, std::vector<BondBreak>& br,
              External&& external) {
  ice.step(dt, t, br, CallableHooks{[&](IceSolver&, double) { external(); }});
}

/// Hops over bonds from the flooded particles (breadth-first), -1 when unreachable.
std::vector<int> hopsFromFlooded(const IceSolver& ice) {
  const std::uint32_t n = ice.particles().size();
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const auto& [i, j] : ice.bondModel().pairs) {
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  std::vector<int> hops(n, -1);
  std::deque<std::uint32_t> queue;
  for (std::uint32_t i = 0; i < n; ++i)
    if (ice.floodState().flooded[i]) {
      hops[i] = 0;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const std::uint32_t i = queue.front();
    queue.pop_front();
    for (const std::uint32_t j : adj[i])
      if (hops[j] < 0) {
        hops[j] = hops[i] + 1;
        queue.push_back(j);
      }
  }
  return hops;
}

}  // namespace

// 4.4 At rest. Closed form: a sealed particle whose top is above the water gets the free
// sphere's buoyancy (the column term is zero), so the generated sheet, each sphere at the
// free sphere's floating height z_eq = z_w - s + r (law::equilibriumImmersion), is in
// equilibrium. Tolerance: max speed < 1e-6 m/s and every centre within 1e-7 m of z_eq after 1e4
// steps; no particle floods. Establishes that the sealed model adds nothing at rest (a column
// term that did not vanish above water, max(0, ·) dropped, would sink the sheet at once).
TEST(SealedSheet, UnloadedSheetStaysAtTheFreeSphereHeightAndAtRest) {
  IceParams p;
  ASSERT_TRUE(p.water.sealed_sheet);  // the default
  p.boundary.edges = {Edge::Far};     // three free edges: their rows are flooded
  p.size_jitter = 0.05;
  IceSolver ice(p, smallSheet(p, 20.0, 10.0));
  ice.setThreads(1);
  const std::uint32_t n = ice.particles().size();
  const std::uint32_t flooded0 = ice.floodedCount();
  ASSERT_GT(flooded0, 0u);
  ASSERT_LT(flooded0, n);
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  double vmax = 0.0;
  for (int k = 0; k < 10000; ++k) {
    ice.step(dt, k * dt, br);
    for (const auto& v : ice.state().velocity) vmax = std::max(vmax, v.norm());
  }
  double dz_max = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double z_eq = floatingCentreHeight(p, ice.particles().radius[i]);
    dz_max = std::max(dz_max, std::abs(ice.state().position[i].z() - z_eq));
  }
  std::printf(
      "[measured] sealed sheet at rest: max speed %.3e m/s over 1e4 steps, max |z - z_eq| %.3e m, "
      "%u of %u flooded (free edges)\n",
      vmax, dz_max, ice.floodedCount(), n);
  EXPECT_LT(vmax, 1e-6);
  EXPECT_LT(dz_max, 1e-7);
  EXPECT_EQ(ice.floodedCount(), flooded0);
  EXPECT_TRUE(br.empty());
}

// 4.3a A floe held 2 m under water by a rigid plate floods from its free edges. Closed form:
// the front crosses a cell of plan area A_c at c = C √(g Δz) (Δz = 2 m, C = 1), so a particle k
// bond hops from the flooded edge floods at t_k = k √A_c / c; the whole floe by
// t* = k_max √A_c / c. Tolerance: the deepest particle is still sealed at 0.95 t* and every
// particle is flooded at 1.05 t* (the steps quantise each hop by one Δt). Before, the plate
// carries the sealed prisms Σ ρ_w g A_c (z_rest - z) (sealed: ρ_w g V(s_rest) = m g) plus
// Σ (ρ_w g V - m g) (flooded);
// after, only the spheres' net buoyancy Σ (ρ_w g V - m g): both within 1e-3. Establishes the
// flooding speed and that a flooded floe is never a dry box.
TEST(SealedSheet, FloeHeldUnderWaterFloodsAtTheFrontSpeed) {
  IceParams p;
  p.boundary.edges.clear();                               // a floe: every edge free
  p.bond.tensile_strength = p.bond.shear_strength = 1e9;  // flooding, not fracture, is tested
  Scene scene = smallSheet(p, 12.0, 12.0);
  const double r = 0.5 * latticeDiameter(p);
  const double depth = 2.0;                               // tops 2 m under water
  for (std::uint32_t i = 0; i < scene.model.size(); ++i)  // rest: the generated floating height
    scene.state.position[i].z() = p.water.surface_z - depth - scene.model.radius[i];
  IceSolver ice(p, std::move(scene));
  ice.setThreads(1);
  const std::uint32_t n = ice.particles().size();
  const auto hops = hopsFromFlooded(ice);
  const int k_max = *std::max_element(hops.begin(), hops.end());
  ASSERT_GE(k_max, 5);
  const double a_c = ice.cellArea()[0];
  const double c = p.water.flooding_speed_factor * std::sqrt(p.gravity * depth);
  const double t_star = k_max * std::sqrt(a_c) / c;

  const double rho_g = p.water.density * p.gravity;
  const double v_sphere = 4.0 / 3.0 * law::kPi * r * r * r;
  double sealed_load = 0.0, sphere_load = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double net = rho_g * v_sphere - ice.particles().mass[i] * p.gravity;
    sphere_load += net;
    const double below_rest = ice.particles().rest_position[i].z() - ice.state().position[i].z();
    sealed_load += ice.floodState().flooded[i] ? net : rho_g * ice.cellArea()[i] * below_rest;
  }

  const double k_plate = 1e8;
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  double t = 0.0, reaction = 0.0, first_reaction = 0.0;
  bool sealed_at_095 = false, flooded_at_105 = false;
  const double z_plate = p.water.surface_z - depth;
  for (long k = 0; t < 1.05 * t_star + 0.5; ++k) {
    stepWith(ice, dt, t, br, [&] { reaction = pressPlate(ice, z_plate, k_plate); });
    t += dt;
    if (k == 1000) first_reaction = reaction;  // 47 ms: the plate's own transient has decayed
    if (t <= 0.95 * t_star) {
      std::uint32_t deepest_sealed = 0;
      for (std::uint32_t i = 0; i < n; ++i)
        if (hops[i] == k_max && !ice.floodState().flooded[i]) ++deepest_sealed;
      sealed_at_095 = deepest_sealed > 0;
    }
    if (!flooded_at_105 && t >= 1.05 * t_star) flooded_at_105 = ice.floodedCount() == n;
  }
  std::printf(
      "[measured] floe 2 m under: %u particles, %d hops, front %.3f m/s, t* = %.3f s; deepest "
      "sealed at 0.95 t*: %d, all flooded at 1.05 t*: %d\n",
      n, k_max, c, t_star, sealed_at_095, flooded_at_105);
  std::printf(
      "[measured] plate load sealed %.1f N (closed form %.1f), flooded %.1f N (closed form %.1f)\n",
      first_reaction, sealed_load, reaction, sphere_load);
  EXPECT_TRUE(sealed_at_095);
  EXPECT_TRUE(flooded_at_105);
  EXPECT_NEAR(first_reaction / sealed_load, 1.0, 1e-3);
  EXPECT_NEAR(reaction / sphere_load, 1.0, 1e-3);
  EXPECT_TRUE(br.empty());
}

// 4.3b A sheet pushed down over a patch away from its free edge stays dry: water reaches a top
// only over a flooded neighbour that has water over it, and the basin under a pad in the middle
// of the sheet is ringed by tops above water. The same pad next to the free edge floods the
// basin (the control: the test can fail). Pad: a rigid disc of radius 1.5 m lowered at
// 0.4 m/s until its underside is 0.3 m under water, then held 1.5 s (the front crosses the
// 1.5 m of the pad at c = √(g Δz) ≥ 1.7 m/s in < 1 s). Counted: the particles under the pad
// (centre within its radius), all with their top under water by then. Establishes the
// "sealed" half of the model: no water gets onto an intact sheet except over a free edge or a
// crack.
TEST(SealedSheet, PatchPushedDownAwayFromTheFreeEdgeStaysDry) {
  IceParams p;  // entry edge x = 0 free (flooded), the other three held
  p.bond.tensile_strength = p.bond.shear_strength = 1e9;
  auto run = [&](double x_pad, std::uint32_t& under, std::uint32_t& submerged,
                 std::uint32_t& flooded) {
    IceSolver ice(p, smallSheet(p, 16.0, 8.0));
    ice.setThreads(1);
    const double dt = ice.stableTimeStep().dt;
    const double r = 0.5 * latticeDiameter(p);
    const double z_top0 = floatingCentreHeight(p, r) + r;
    const double z_goal = p.water.surface_z - 0.3;
    const Vec3 centre(x_pad, 0.0, 0.0);
    std::vector<BondBreak> br;
    double t = 0.0;
    const double t_press = (z_top0 - z_goal) / 0.4;
    for (; t < t_press + 1.5; t += dt) {
      const double z_pad = std::max(z_goal, z_top0 - 0.4 * t);
      stepWith(ice, dt, t, br, [&] { pressPlate(ice, z_pad, 1e8, 1.5, centre); });
    }
    under = submerged = flooded = 0;
    for (std::uint32_t i = 0; i < ice.particles().size(); ++i) {
      const Vec3& x = ice.state().position[i];
      if ((x - centre).head<2>().norm() > 1.5) continue;
      ++under;
      submerged += x.z() + ice.particles().radius[i] < p.water.surface_z;
      flooded += ice.floodState().flooded[i];
    }
    EXPECT_TRUE(br.empty());
  };
  std::uint32_t mid_under = 0, mid_sub = 0, mid_flooded = 0;
  std::uint32_t edge_under = 0, edge_sub = 0, edge_flooded = 0;
  run(10.0, mid_under, mid_sub, mid_flooded);
  run(1.0, edge_under, edge_sub, edge_flooded);
  std::printf(
      "[measured] pad in the middle: %u under the pad, %u with the top under water, %u flooded; "
      "pad at the free edge: %u, %u, %u\n",
      mid_under, mid_sub, mid_flooded, edge_under, edge_sub, edge_flooded);
  EXPECT_GT(mid_under, 10u);
  EXPECT_EQ(mid_sub, mid_under);
  EXPECT_EQ(mid_flooded, 0u);
  EXPECT_GT(edge_under, 10u);
  EXPECT_EQ(edge_sub, edge_under);
  EXPECT_EQ(edge_flooded, edge_under);
}
