// Validation: the sealed sheet (docs/model.md#sealed-floating-sheet) as a floating elastic plate on
// the Winkler foundation k = ρ_w g -- Hertz's infinite plate under a point load and the
// semi-infinite strip under an edge line load, against their closed forms, with the sheet's
// modulus and strength from the case's own virtual bending test (calibrate.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "icedem/ice/calibrate.hpp"
#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// The test sheets' ice: Table 1 but a bond modulus 1/8 of its default, so that the
/// characteristic length l_c = (D/k)^¼ is about 3 m and a plate several l_c across stays
/// small, and the time step is still set by the contact spring (the closed forms hold for any
/// E: the modulus used is the one the virtual bending test measures on this very lattice).
IceParams plateIce() {
  IceParams p;
  p.bond.young_modulus = 6.26e8 / 8.0;
  return p;
}

struct Calibrated {
  double modulus;   ///< Pa, effective E of the three-point test
  double strength;  ///< Pa, σ_f
};

/// E and σ_f of the virtual three-point bending test (docs/calibration.md); `width` NaN: the
/// default specimen (on the lattice at 0°, the 2-row beam, b = √3 h).
Calibrated calibrate(const IceParams& p, double width = std::numeric_limits<double>::quiet_NaN()) {
  CalibrationOptions o;
  o.threads = 1;
  o.width = width;
  const CalibrationResult r = flexuralTest(p, o);
  return {r.effective_modulus, r.strength};
}

/// Free sphere's freeboard 2r - s_eq, m.
double freeboard(const IceParams& p, double r) {
  return 2.0 * r - law::equilibriumImmersion(r, p.density, p.water.density);
}

}  // namespace

// 4.1 Hertz's infinite floating plate under a point load P (Hertz 1884; Wyman 1950):
// w₀ = P / (8 √(D k)), D = E h³ / (12 (1 - ν²)), k = ρ_w g, ν = 0.3 (stated; ν from 0 to 0.3
// moves w₀ by 2.4 %). E: the calibrated effective modulus of this lattice, from a wide specimen
// (b = 120 d, a plate in cylindrical bending, as for every random-packing specimen): the default
// 2-row lattice beam has the narrow beam's modulus, 0.85 / 1.02 of a wide sheet's by the
// lattice's beam analysis (docs/calibration.md; measured 57 against 76 MPa). The plate: 20 m
// square (≈ 6 l_c), every edge held (no free edge: no flooding), bonds too strong to break.
// Load: a vertical force shared by the centre sphere and its six bonded neighbours (a load
// radius ≈ d, ≈ 0.2 l_c: the small-radius correction is < 2 %), raised in a staircase of ramps
// 1.5 s long, each held 1.5 s; w₀ = mean centre deflection over the last 0.5 s of each hold.
// Levels: w₀ = ½, 1, 2, 4 free-sphere freeboards f = 2r - s by the closed form.
// Asserted, each within 10 %:
//  * the sealed sheet (water.sealed_foundation = "winkler", the default) against Hertz with
//    k = ρ_w g at every level: its particles displace their cell's prism, so the foundation is
//    ρ_w g per area from rest (docs/model.md#sealed-floating-sheet);
//  * the contrasts, which show the check can fail: "column" (the sphere's cap plus the column
//    above its top) misses at ½ f and 1 f by more than 10 %: below one freeboard no top is under
//    water and its foundation is the spheres' own waterplane, k_wp = ρ_w g π (2 r s - s²) / A_c
//    (0.42 ρ_w g at rest for Table 1's densities), shrinking as the sphere sinks past its
//    equator (docs/model.md#limits-of-the-column-rule; Hertz with k_wp at rest is printed);
//    water.sealed_sheet = false misses Hertz at 2 f and 4 f by more than 10 %.
TEST(FloatingPlate, HertzPointLoadOnTheSealedSheet) {
  const IceParams p0 = plateIce();
  const Calibrated cal = calibrate(p0, 120.0 * latticeDiameter(p0));
  const double nu = 0.3;
  const double h = p0.thickness;
  const double k = p0.water.density * p0.gravity;
  const double d_plate = cal.modulus * h * h * h / (12.0 * (1.0 - nu * nu));
  const double l_c = std::pow(d_plate / k, 0.25);
  const double r = 0.5 * latticeDiameter(p0);
  const double f = freeboard(p0, r);
  const std::vector<double> all_levels{0.5, 1.0, 2.0, 4.0};

  enum class Water { Winkler, Column, Unsealed };
  auto measure = [&](Water model, const std::vector<double>& levels) {
    IceParams p = p0;
    p.water.sealed_sheet = model != Water::Unsealed;
    p.water.sealed_foundation =
        model == Water::Column ? SealedFoundation::Column : SealedFoundation::Winkler;
    p.bond.tensile_strength = p.bond.shear_strength = 1e9;
    p.boundary.edges = {Edge::Entry, Edge::Far, Edge::Port, Edge::Starboard};
    IceSolver ice(p, smallSheet(p, 20.0, 20.0));
    ice.setThreads(1);
    const std::uint32_t n = ice.particles().size();
    std::uint32_t centre = 0;
    for (std::uint32_t i = 0; i < n; ++i)
      if ((ice.state().position[i] - Vec3(10, 0, 0)).head<2>().norm() <
          (ice.state().position[centre] - Vec3(10, 0, 0)).head<2>().norm())
        centre = i;
    std::vector<std::uint32_t> loaded{centre};
    for (const auto& [i, j] : ice.bondModel().pairs) {
      if (i == centre) loaded.push_back(j);
      if (j == centre) loaded.push_back(i);
    }
    const double z0 = ice.state().position[centre].z();
    const double dt = ice.stableTimeStep().dt;
    std::vector<BondBreak> br;
    std::vector<double> w;
    double t = 0.0, p_prev = 0.0;
    for (const double level : levels) {
      const double p_goal = 8.0 * std::sqrt(d_plate * k) * level * f;
      double sum = 0.0;
      long count = 0;
      for (double tau = 0.0; tau < 3.0; tau += dt, t += dt) {
        const double ramp = std::min(1.0, tau / 1.5);
        const double load = p_prev + (p_goal - p_prev) * 0.5 * (1.0 - std::cos(M_PI * ramp));
        ice.step(dt, t, br, CallableHooks{[&](IceSolver& s, double) {
                   for (const auto i : loaded) s.state().force[i].z() -= load / loaded.size();
                 }});
        if (tau >= 2.5) {
          sum += z0 - ice.state().position[centre].z();
          ++count;
        }
      }
      w.push_back(sum / count);
      p_prev = p_goal;
    }
    EXPECT_TRUE(br.empty());
    const char* names[] = {"sealed (winkler)", "sealed (column)", "unsealed"};
    std::printf("[measured] %s sheet, %u particles, %u flooded\n", names[static_cast<int>(model)],
                n, ice.floodedCount());
    for (std::size_t q = 0; q < levels.size(); ++q)
      std::printf("[measured] Hertz %s: w0 = %.4f m, closed form %.4f m (%.2f f), ratio %.3f\n",
                  names[static_cast<int>(model)], w[q], levels[q] * f, levels[q],
                  w[q] / (levels[q] * f));
    return w;
  };
  std::printf("[measured] calibrated E = %.4g Pa, l_c = %.3f m, freeboard f = %.4f m\n",
              cal.modulus, l_c, f);
  const auto sealed = measure(Water::Winkler, all_levels);
  for (std::size_t q = 0; q < all_levels.size(); ++q)
    EXPECT_NEAR(sealed[q] / (all_levels[q] * f), 1.0, 0.10) << all_levels[q] << " f";

  const std::vector<double> low_levels{0.5, 1.0};
  const auto column = measure(Water::Column, low_levels);
  // The spheres' waterplane at rest against the cell (A_c = L B / N of the 20 m sheet).
  const double s_eq = law::equilibriumImmersion(r, p0.density, p0.water.density);
  const double n_sheet = static_cast<double>(smallSheet(p0, 20.0, 20.0).model.size());
  const double a_c = 20.0 * 20.0 / n_sheet;
  const double wp_ratio = law::kPi * (2.0 * r * s_eq - s_eq * s_eq) / a_c;
  const double w_wp = 0.5 * f / std::sqrt(wp_ratio);  // Hertz with k_wp at the ½ f load
  std::printf(
      "[measured] waterplane / cell %.3f: Hertz with k_wp at the 0.5 f load %.4f m, "
      "column rule %.4f m, ratio %.3f\n",
      wp_ratio, w_wp, column[0], column[0] / w_wp);
  EXPECT_GT(column[0] / (0.5 * f), 1.10);
  EXPECT_GT(column[1] / (1.0 * f), 1.10);

  const std::vector<double> open_levels{2.0, 4.0};
  const auto open = measure(Water::Unsealed, open_levels);
  EXPECT_GT(open[0] / (2.0 * f), 1.10);
  EXPECT_GT(open[1] / (4.0 * f), 1.10);
}

// 4.2 A semi-infinite floating strip under a vertical line load P (per unit width) at its end:
// the beam on an elastic foundation (Hetényi 1946), β = (k / (4 E I))^¼ per unit width,
// I = h³/12, k = ρ_w g. Edge deflection w(0) = 2 P β / k (within 15 % at half the breaking
// load); the largest bending moment 0.3224 P/β at x = π/(4β), so the first crack at π/(4β)
// (within 25 %) and the breaking load P_b = σ_f h² β / (6 · 0.3224) (within 25 %), E and σ_f
// from the virtual bending test of the same lattice. Strip: 24 m (≈ 5/β) by 3 m (5 rows), free
// sides and end, far end held; bond strengths 1/4 of Table 1's so that the deflection at
// failure stays below a metre. Every particle sealed (Scene::flooded cleared): the closed form
// is for a dry top (the Winkler foundation everywhere); how the water gets onto a free edge
// pushed under is tested in ice_sealed_sheet_test.cpp. Load: on the first sphere of every row,
// raised linearly to 1.5 P_b (closed form) over 12 s, stopped at the first bond failure. The
// same strip with water.sealed_sheet = false must miss the edge deflection (the contrast): it
// bends more than 15 % beyond it at P_b/2, or breaks before.
TEST(FloatingPlate, SemiInfiniteStripUnderAnEdgeLineLoad) {
  IceParams p = plateIce();
  p.bond.tensile_strength = p.bond.shear_strength = 0.3e6;
  const Calibrated cal = calibrate(p);
  const double h = p.thickness;
  const double k = p.water.density * p.gravity;
  const double beta = std::pow(k / (4.0 * cal.modulus * h * h * h / 12.0), 0.25);
  const double p_break = cal.strength * h * h * beta / (6.0 * 0.3224);
  const double x_crack = M_PI / (4.0 * beta);
  p.boundary.edges = {Edge::Far};
  const double width = 3.0;
  struct Outcome {
    double w_half = -1.0, p_first = -1.0, x_first = -1.0;
    bool broke = false;
  };
  // until_break = false: only up to P_b / 2 (the unsealed contrast).
  auto run = [&](bool sealed, bool until_break) {
    IceParams q = p;
    q.water.sealed_sheet = sealed;
    Scene scene = smallSheet(q, 24.0, width);
    scene.flooded.assign(scene.model.size(), 0);
    IceSolver ice(q, std::move(scene));
    ice.setThreads(1);
    const double d = latticeDiameter(q);
    std::vector<std::uint32_t> loaded;
    for (std::uint32_t i = 0; i < ice.particles().size(); ++i)
      if (ice.state().position[i].x() < d) loaded.push_back(i);
    const auto z0 = ice.state().position;
    const double dt = ice.stableTimeStep().dt;
    const double rate = 1.5 * p_break / 12.0;  // N/m per s
    std::vector<BondBreak> br;
    Outcome out;
    for (double t = 0.0; t < 12.0 && br.empty();) {
      const double line = rate * t;
      ice.step(dt, t, br, CallableHooks{[&](IceSolver& s, double) {
                 for (const auto i : loaded) s.state().force[i].z() -= line * width / loaded.size();
               }});
      t += dt;
      if (out.w_half < 0.0 && line >= 0.5 * p_break) {
        double w = 0.0;
        for (const auto i : loaded) w += z0[i].z() - ice.state().position[i].z();
        out.w_half = w / loaded.size();
        if (!until_break) break;
      }
      if (!br.empty()) {
        out.broke = true;
        out.p_first = line;
        out.x_first = br.front().position.x();
      }
    }
    return out;
  };
  const Outcome o = run(true, true);
  const Outcome open = run(false, false);
  const double w_half = o.w_half, p_first = o.p_first, x_first = o.x_first;
  const double w_ref = 2.0 * 0.5 * p_break * beta / k;
  std::printf(
      "[measured] strip: E = %.4g Pa, sigma_f = %.4g Pa, 1/beta = %.3f m, freeboard %.4f m\n",
      cal.modulus, cal.strength, 1.0 / beta, freeboard(p, 0.5 * latticeDiameter(p)));
  std::printf("[measured] strip edge deflection at P_b/2: %.4f m, closed form %.4f m, ratio %.3f\n",
              w_half, w_ref, w_half / w_ref);
  std::printf("[measured] strip first crack at x = %.3f m, closed form %.3f m, ratio %.3f\n",
              x_first, x_crack, x_first / x_crack);
  std::printf("[measured] strip breaking load %.1f N/m, closed form %.1f N/m, ratio %.3f\n",
              p_first, p_break, p_first / p_break);
  std::printf(
      "[measured] strip unsealed: edge deflection at P_b/2 %.4f m (ratio %.3f; -1: broke "
      "first), first break at %.1f N/m (%.3f P_b)\n",
      open.w_half, open.w_half / w_ref, open.p_first, open.p_first / p_break);
  ASSERT_TRUE(o.broke) << "no bond broke up to 1.5 P_b";
  EXPECT_NEAR(w_half / w_ref, 1.0, 0.15);
  EXPECT_NEAR(x_first / x_crack, 1.0, 0.25);
  EXPECT_NEAR(p_first / p_break, 1.0, 0.25);
  // Without the sealed column (sphere buoyancy only) the strip loses its support beyond one
  // freeboard. (It either breaks before P_b/2 or bends more than the closed form allows.)
  EXPECT_TRUE(open.w_half < 0.0 ? open.broke : open.w_half / w_ref > 1.15);
}
