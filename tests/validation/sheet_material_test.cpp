// Validation of the modulus and strength inverse (ice/sheet_material.hpp; docs/calibration.md
// "The modulus and strength inverse").
//
// Reference: the case's own virtual three-point bending test (calibrate.hpp flexuralTest, the
// rig's default specimen: span 5 h, b = √3 h, 20 loading periods), whose E and σ_f are
// linear in E_b and σ_t up to the first bond failure. For targets E ∈ {1, 3, 5} GPa and
// σ_f ∈ {0.5, 1.0} MPa on the Table 1 lattice (b = √3 h) the bonds the inverse derives must give,
// in an independent run of that test, E and σ_f within 2 % of the targets (tolerance of the issue).
// Establishes: the rescale has the right direction and exponent (one rescale suffices on the
// one-layer lattice: exactly two tests), the reported achieved values are those of the derived
// bonds, and a target left unset leaves its bond values alone. One two-layer point checks the
// iteration where the contact springs (not scaled with E_b) make the test only nearly linear. The
// random packing (its default specimen is a cut beam b = 120 d wide, calibrate.hpp): the same grid
// on a narrower cut, and the derived bonds checked on specimens of other seeds and another angle.
#include "icedem/ice/sheet_material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace icedem::ice;

namespace {

constexpr double kTolerance = 0.02;  // |achieved / target - 1|

struct Point {
  double young_modulus;
  double flexural_strength;
};

/// The lattice's analytic and inverse tests run on the hexagonal packing explicitly.
IceParams lattice() {
  IceParams p;  // Table 1 ice: H = 0.6 m, one layer
  p.packing = Packing::Hexagonal;
  return p;
}

/// `rerun`: check the verification against an independent run of the same test (else the
/// verification itself, a run with the derived bonds, is checked against the targets).
SheetInverse expectInverse(const IceParams& p, const Point& t, int expected_tests,
                           const CalibrationOptions& o = {}, bool rerun = true) {
  SheetTargets targets;
  targets.young_modulus = t.young_modulus;
  targets.flexural_strength = t.flexural_strength;
  const SheetInverse v = invertSheetMaterial(p, targets, o);
  // An independent run of the same test with the derived bonds.
  const CalibrationResult check = rerun ? flexuralTest(v.params, o) : v.verification;
  std::printf(
      "%s, layers %d, width %.3g m, target E %.3g GPa sigma_f %.3g MPa: E_b %.5g GPa, sigma_t %.5g "
      "MPa -> E %.5g "
      "GPa (%+.3f %%), sigma_f %.5g MPa (%+.3f %%), %d tests\n",
      p.packing == Packing::Random ? "random" : "hexagonal", p.layers, check.geometry.width,
      t.young_modulus / 1e9, t.flexural_strength / 1e6, v.bond_young_modulus / 1e9,
      v.bond_tensile_strength / 1e6, check.effective_modulus / 1e9,
      100.0 * (check.effective_modulus / t.young_modulus - 1.0), check.strength / 1e6,
      100.0 * (check.strength / t.flexural_strength - 1.0), v.tests);
  EXPECT_NEAR(check.effective_modulus / t.young_modulus, 1.0, kTolerance);
  EXPECT_NEAR(check.strength / t.flexural_strength, 1.0, kTolerance);
  // The reported values are those of the derived bonds (the test is deterministic).
  EXPECT_DOUBLE_EQ(v.achieved_young_modulus, check.effective_modulus);
  EXPECT_DOUBLE_EQ(v.achieved_flexural_strength, check.strength);
  EXPECT_DOUBLE_EQ(v.bond_young_modulus, v.params.bond.young_modulus);
  EXPECT_DOUBLE_EQ(v.bond_tensile_strength, v.params.bond.tensile_strength);
  EXPECT_DOUBLE_EQ(v.params.bond.shear_strength, v.params.bond.tensile_strength);  // σ_t = τ_s
  EXPECT_TRUE(std::isnan(v.params.bond.normal_stiffness));
  if (expected_tests > 0) {
    EXPECT_EQ(v.tests, expected_tests);
  }
  return v;
}

}  // namespace

TEST(SheetMaterialInverse, AchievesTheTargetsOnTheTable1Lattice) {
  const IceParams p = lattice();
  for (const double e : {1e9, 3e9, 5e9})
    for (const double s : {0.5e6, 1.0e6}) expectInverse(p, {e, s}, 2);
}

// The random packing (docs/model.md#packing): the same grid, the rescale's linearity on a
// disordered specimen. On a 12 m wide cut of Table 1's sheet (about 130 spheres; a sixth
// of the default 72 m, so that twelve tests stay within seconds): one rescale suffices (one
// layer: every centre on the mid-plane), the targets within 2 % in the verification run
// (a run with the derived bonds; the lattice grid above also re-runs it independently).
TEST(SheetMaterialInverse, AchievesTheTargetsOnTheRandomPacking) {
  IceParams p;
  p.packing = Packing::Random;
  CalibrationOptions o;
  o.width = 12.0;
  for (const double e : {1e9, 3e9, 5e9})
    for (const double s : {0.5e6, 1.0e6}) expectInverse(p, {e, s}, 2, o, false);
}

// The random sheet's E and σ_f are those of its packing, not of the one specimen the bonds
// were derived from: the default 72 m specimen (calibrate.hpp kBendingCutWidthOverDiameter)
// of seed 1 at 0° derives them; the same bonds in specimens of seed 2 at 0° and seed 3 at
// 90° give E and σ_f within 10 % of the targets (the isotropy tolerance; the measured scatter
// of this specimen over seeds and angles: docs/model.md#random-packing-isotropy).
TEST(SheetMaterialInverse, RandomSheetBondsHoldOnOtherSpecimens) {
  IceParams p;
  p.packing = Packing::Random;
  p.seed = 1;
  const Point target{3e9, 1.0e6};
  CalibrationOptions rig;      // the default 72 m specimen, loaded in 10 lowest periods
  rig.loading_periods = 10.0;  // instead of 20 (≤ 0.3 % on σ_f and E; halves the time)
  const SheetInverse v = expectInverse(p, target, 2, rig, false);
  EXPECT_GT(v.verification.geometry.particles, 700u);
  struct Other {
    std::uint64_t seed;
    double angle_deg;
  };
  for (const Other other : {Other{2, 0.0}, Other{3, 90.0}}) {
    IceParams q = v.params;
    q.seed = other.seed;
    CalibrationOptions o = rig;
    o.angle_deg = other.angle_deg;
    const CalibrationResult r = flexuralTest(q, o);
    std::printf(
        "seed %llu at %.0f deg with seed 1's bonds: E %.4g GPa (%+.2f %%), sigma_f %.4g "
        "MPa (%+.2f %%)\n",
        static_cast<unsigned long long>(other.seed), other.angle_deg, r.effective_modulus / 1e9,
        100.0 * (r.effective_modulus / target.young_modulus - 1.0), r.strength / 1e6,
        100.0 * (r.strength / target.flexural_strength - 1.0));
    EXPECT_NEAR(r.effective_modulus / target.young_modulus, 1.0, 0.10);
    EXPECT_NEAR(r.strength / target.flexural_strength, 1.0, 0.10);
  }
}

TEST(SheetMaterialInverse, AchievesTheTargetsOnATwoLayerLattice) {
  IceParams p = lattice();
  p.layers = 2;
  expectInverse(p, {3e9, 1.0e6}, 0);
}

TEST(SheetMaterialInverse, AnUnsetTargetKeepsItsBondValues) {
  IceParams p = lattice();
  p.bond.tensile_strength = 0.9e6;
  p.bond.shear_strength = 1.1e6;
  SheetTargets only_e;
  only_e.young_modulus = 3e9;
  const SheetInverse a = invertSheetMaterial(p, only_e);
  EXPECT_NEAR(a.achieved_young_modulus / 3e9, 1.0, kTolerance);
  EXPECT_EQ(a.params.bond.tensile_strength, 0.9e6);
  EXPECT_EQ(a.params.bond.shear_strength, 1.1e6);

  p.bond.normal_stiffness = 2.95e8;  // N/m: a bond spring instead of a modulus
  SheetTargets only_sigma;
  only_sigma.flexural_strength = 0.7e6;
  const SheetInverse b = invertSheetMaterial(p, only_sigma);
  EXPECT_NEAR(b.achieved_flexural_strength / 0.7e6, 1.0, kTolerance);
  EXPECT_EQ(b.params.bond.normal_stiffness, 2.95e8);
  EXPECT_DOUBLE_EQ(b.bond_young_modulus, bondModulus(p));

  const SheetInverse none = invertSheetMaterial(p, SheetTargets{});  // no target: one test
  EXPECT_EQ(none.tests, 1);
  EXPECT_EQ(none.params.bond.normal_stiffness, 2.95e8);
  EXPECT_EQ(none.params.bond.tensile_strength, 0.9e6);

  // A modulus target together with a bond spring is an input error.
  EXPECT_THROW(invertSheetMaterial(p, only_e), std::invalid_argument);
  SheetTargets bad;
  bad.young_modulus = -1.0;
  EXPECT_THROW(invertSheetMaterial(lattice(), bad), std::invalid_argument);
}
