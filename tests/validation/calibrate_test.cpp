// Validation of the virtual strength tests (ice/calibrate.hpp) on the paper's Table 1 ice.
//
// - Proportionality: the lattice is linear elastic up to the first bond failure and the
//   contact law is homogeneous of degree one, so doubling σ_t = τ_s doubles σ_f and σ_c
//   (issue: within 3 %).
// - Quasi-static: halving the loading speed changes σ_f and E by < 2 %.
// - Modulus, layers = 1: the analytic one-layer beam (chainBeamModulus, bending through
//   the bond moments, Timoshenko shear through k̄_s A) is the long-span limit; the short
//   5 h beam is ~9 % softer (load introduction over 2.5 bonds), a 9 h beam within 3 %.
// - Strength, layers = 1: the first bond fails when E_b r κ = σ_t, i.e. at
//   σ_f = (E_bend / E_b) σ_t for a long beam (E_bend without the shear term).
// - Refinement: the same beam (span 5 h, b = 0.87 h: one row per layer) cut from finer
//   lattices, layers 2, 3, 4: the changes of σ_f and E shrink from step to step.
#include "icedem/ice/calibrate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace icedem::ice;

namespace {

IceParams table1(double bond_strength = 1.2e6) {
  IceParams p;  // defaults: the paper's Table 1 ice (H = 0.6 m, one layer, E_b = 6.26e8 Pa)
  p.packing = Packing::Hexagonal;  // lattice-specific: the closed forms are the lattice's
  p.bond.tensile_strength = bond_strength;
  p.bond.shear_strength = bond_strength;
  return p;
}

}  // namespace

TEST(CalibrateFlexural, StrengthIsProportionalToBondStrength) {
  const CalibrationResult a = flexuralTest(table1(1.2e6));
  const CalibrationResult b = flexuralTest(table1(2.4e6));
  ASSERT_GT(a.strength, 0.0);
  EXPECT_NEAR(b.strength / a.strength, 2.0, 0.06) << a.strength << " Pa vs " << b.strength;
  // The modulus does not depend on the strength.
  EXPECT_NEAR(b.effective_modulus / a.effective_modulus, 1.0, 0.01);
  // Geometry of the issue: span ≥ 5 h, width h ... 2 h.
  EXPECT_GE(a.geometry.span, 5.0 * a.geometry.thickness - 1e-12);
  EXPECT_GE(a.geometry.width, a.geometry.thickness);
  EXPECT_LE(a.geometry.width, 2.0 * a.geometry.thickness);
  EXPECT_DOUBLE_EQ(a.bond_tensile_strength, 1.2e6);
  // Quasi-static: the supports carry the load (Σ reactions / F at the peak).
  EXPECT_NEAR(a.support_reaction_ratio, 1.0, 0.02);
}

TEST(CalibrateCompressive, StrengthIsProportionalToBondStrength) {
  const CalibrationResult a = compressiveTest(table1(1.2e6));
  const CalibrationResult b = compressiveTest(table1(2.4e6));
  ASSERT_GT(a.strength, 0.0);
  EXPECT_NEAR(b.strength / a.strength, 2.0, 0.06) << a.strength << " Pa vs " << b.strength;
  EXPECT_NEAR(b.effective_modulus / a.effective_modulus, 1.0, 0.01);
  // A compressive failure needs far more load than a tensile one (bonds fail in shear).
  EXPECT_GT(a.strength, 2.0 * a.bond_tensile_strength);
}

TEST(CalibrateFlexural, HalvingTheLoadingSpeedChangesLittle) {
  CalibrationOptions slow;
  slow.loading_periods = 2.0 * CalibrationOptions{}.loading_periods;
  const CalibrationResult a = flexuralTest(table1());
  const CalibrationResult b = flexuralTest(table1(), slow);
  EXPECT_NEAR(b.geometry.loading_speed / a.geometry.loading_speed, 0.5, 1e-12);
  EXPECT_NEAR(b.strength / a.strength, 1.0, 0.02);
  EXPECT_NEAR(b.effective_modulus / a.effective_modulus, 1.0, 0.02);
}

TEST(CalibrateFlexural, OneLayerModulusAndStrengthMatchTheBondBeam) {
  const IceParams p = table1();
  CalibrationOptions o;
  o.span_over_thickness = 9.0;
  const CalibrationResult r = flexuralTest(p, o);
  const double e_ref = chainBeamModulus(p, r.geometry.rows, r.geometry.span);
  EXPECT_NEAR(r.effective_modulus / e_ref, 1.0, 0.03)
      << "E " << r.effective_modulus << " Pa, analytic " << e_ref << " Pa";
  // σ_f → (E_bend/E_b) σ_t with E_bend the shear-free beam modulus (a very long span).
  const double e_bend = chainBeamModulus(p, r.geometry.rows, 1e9);
  const double sigma_ref = e_bend / bondModulus(p) * p.bond.tensile_strength;
  EXPECT_NEAR(r.strength / sigma_ref, 1.0, 0.05)
      << "sigma_f " << r.strength << " Pa, long-beam limit " << sigma_ref << " Pa";
  EXPECT_GT(r.strength, sigma_ref);  // the short beam's discreteness errs on the strong side
  // The standard 5 h beam: within 12 % of the analytic modulus, softer.
  const CalibrationResult s = flexuralTest(p);
  const double e5 = chainBeamModulus(p, s.geometry.rows, s.geometry.span);
  EXPECT_LT(s.effective_modulus, e5);
  EXPECT_GT(s.effective_modulus, 0.88 * e5);
}

TEST(CalibrateFlexural, RefinementConverges) {
  CalibrationOptions o;
  o.rows_per_layer = 1;      // b = 0.87 h: keeps the finest beam (layers = 4) small
  o.loading_periods = 10.0;  // still quasi-static (HalvingTheLoadingSpeedChangesLittle)
  double sigma[3], e[3];
  for (int k = 0; k < 3; ++k) {
    IceParams p = table1();
    p.layers = 2 + k;
    const CalibrationResult r = flexuralTest(p, o);
    sigma[k] = r.strength;
    e[k] = r.effective_modulus;
    std::printf("layers %d: sigma_f %.4g MPa, E %.4g GPa, %u spheres\n", p.layers, sigma[k] / 1e6,
                e[k] / 1e9, r.geometry.particles);
  }
  // Measure: the step-to-step changes shrink, and the last one is below 10 %.
  EXPECT_LT(std::abs(sigma[2] - sigma[1]), std::abs(sigma[1] - sigma[0]));
  EXPECT_LT(std::abs(e[2] - e[1]), std::abs(e[1] - e[0]));
  EXPECT_LT(std::abs(sigma[2] / sigma[1] - 1.0), 0.10);
  EXPECT_LT(std::abs(e[2] / e[1] - 1.0), 0.10);
}
