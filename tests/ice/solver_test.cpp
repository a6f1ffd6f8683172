// Unit tests of ice/src/solver.cpp: time step [4], [5], determinism across thread counts,
// internal-force balance, contact-history carry-over, checkpoint restore, check(), input errors.
#include "icedem/ice/solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/scenes.hpp"

using namespace icedem::ice;

TEST(Solver, TableOneTimeStepIsSetByTheBondNormalSpring) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // lattice-specific: equal 0.3 m spheres give Table 1's Δt
  const IceSolver s(p, smallSheet(p, 10.0, 5.0));
  const auto lim = s.stableTimeStep();
  EXPECT_EQ(lim.spring, "bond normal");
  EXPECT_NEAR(lim.stiffness, 6.26e8 / 0.6 * M_PI * 0.09, 1.0);  // k̄_n A = 2.95e8 N/m
  EXPECT_NEAR(lim.dt * 1e6, 47.03, 0.01);                       // Table 1: 47.029 µs
  EXPECT_NEAR(lim.t_bc / 30.0, lim.dt, 1e-18);
}

TEST(Solver, ContactAloneGivesTheLongerStep) {
  IceParams p;
  const IceSolver s(p, twoSpheres(p, 0.3, 0.1, 1.0));
  const auto lim = s.stableTimeStep();
  EXPECT_EQ(lim.spring, "contact normal");
  EXPECT_NEAR(lim.dt * 1e6, 131.0, 0.5);  // docs/model.md#time-step: the contact spring alone
}

namespace {

/// A small sheet hit hard so that contacts, bonds, breaks and rebuilds all happen.
IceSolver violentSheet(int threads) {
  IceParams p;
  p.size_jitter = 0.02;
  IceSolver s(p, smallSheet(p, 8.0, 4.0));
  s.setThreads(threads);
  s.setParallelThreshold(0);
  for (uint32_t i = 0; i < s.particles().size(); ++i) {
    const Vec3 x = s.state().position[i];
    s.state().velocity[i] = Vec3(x.x() < 4.0 ? -4.0 : 4.0, 0.3 * std::sin(7 * x.y()), -0.5);
    s.state().angular_velocity[i] = Vec3(0.1 * std::cos(3 * x.x()), 0.2, 0.0);
  }
  return s;
}

/// Positions, velocities and angular velocities bitwise equal.
void expectSameState(const IceSolver& a, const IceSolver& b) {
  const auto n = a.particles().size();
  ASSERT_EQ(n, b.particles().size());
  EXPECT_EQ(0, std::memcmp(a.state().position.data(), b.state().position.data(), n * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(a.state().velocity.data(), b.state().velocity.data(), n * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(a.state().angular_velocity.data(), b.state().angular_velocity.data(),
                           n * sizeof(Vec3)));
}

}  // namespace

TEST(Solver, ResultsAreBitwiseIndependentOfTheThreadCount) {
  IceSolver a = violentSheet(1), b = violentSheet(2);
  std::vector<BondBreak> ba, bb;
  const double dt = a.stableTimeStep().dt;
  for (int k = 0; k < 1500; ++k) {
    a.step(dt, k * dt, ba);
    b.step(dt, k * dt, bb);
  }
  ASSERT_GT(ba.size(), 0u);
  ASSERT_GT(a.neighbourList().builds(), 1u);
  ASSERT_EQ(ba.size(), bb.size());
  expectSameState(a, b);
  for (size_t k = 0; k < ba.size(); ++k) {
    EXPECT_EQ(ba[k].bond, bb[k].bond);
    EXPECT_EQ(ba[k].time, bb[k].time);
  }
}

// The split is chosen per phase (icedem run's tuner puts the heavy phases of a small sheet on
// the threads and leaves the light ones inline): each phase keeps its own threshold, and any
// mixture gives the one-thread results bitwise.
TEST(Solver, PerPhaseSplitGivesTheOneThreadResults) {
  IceSolver a = violentSheet(1), b = violentSheet(2);
  b.setParallelThreshold(kParallelMinItems);
  b.setParallelThreshold(Phase::Bonds, 0);
  b.setParallelThreshold(Phase::Water, 0);
  b.setParallelThreshold(Phase::Check, 0);
  EXPECT_EQ(b.parallel(Phase::Bonds).min_items, 0);
  EXPECT_EQ(b.parallel(Phase::Integrate).min_items, kParallelMinItems);
  EXPECT_EQ(b.parallel(Phase::Bonds).threads, 2);
  std::vector<BondBreak> ba, bb;
  const double dt = a.stableTimeStep().dt;
  for (int k = 0; k < 1000; ++k) {
    a.step(dt, k * dt, ba);
    b.step(dt, k * dt, bb);
    if (k == 500) {  // switch mid-run, as the tuner does
      b.setParallelThreshold(Phase::Bonds, kParallelMinItems);
      b.setParallelThreshold(Phase::Contacts, 0);
      b.setParallelThreshold(Phase::Integrate, 0);
      b.setParallelThreshold(Phase::Fracture, 0);
    }
  }
  ASSERT_GT(ba.size(), 0u);
  ASSERT_EQ(ba.size(), bb.size());
  expectSameState(a, b);
}

TEST(Solver, InternalForcesBalance) {
  // Gravity and water off: the ice-ice and bond forces alone must sum to zero.
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  p.boundary.edges.clear();
  IceSolver s(p, smallSheet(p, 6.0, 3.0));
  for (uint32_t i = 0; i < s.particles().size(); ++i) {
    s.state().velocity[i] = Vec3(std::sin(5.0 * i), std::cos(3.0 * i), std::sin(i * 1.7));
    s.state().angular_velocity[i] = Vec3(std::cos(2.0 * i), 0.5, std::sin(i * 0.3));
  }
  std::vector<BondBreak> br;
  const double dt = s.stableTimeStep().dt;
  for (int k = 0; k < 200; ++k) {
    // After the bonds: the ice-ice and bond forces alone are in state().force.
    auto balance = [&](Stage done, const IceSolver& ice) {
      if (done != Stage::Bonds) return;
      Vec3 f = Vec3::Zero(), l = Vec3::Zero();
      double scale = 0.0;
      for (uint32_t i = 0; i < ice.particles().size(); ++i) {
        f += ice.state().force[i];
        l += ice.state().position[i].cross(ice.state().force[i]) + ice.state().torque[i];
        scale += ice.state().force[i].norm();
      }
      ASSERT_GT(scale, 0.0);
      EXPECT_LT(f.norm(), 1e-12 * scale) << k;
      EXPECT_LT(l.norm(), 1e-12 * scale * 10.0) << k;  // lever arms up to ~6 m
    };
    s.step(dt, k * dt, br, CallableHooks{NoHook{}, NoHook{}, balance});
  }
}

// IceSolver::step runs the stages in the documented order with the hooks between them: the
// external loads after the ice's own forces, afterIntegrate after the leapfrog; breaks are
// stamped t + dt, and the divergence check runs every checkInterval() steps from the first.
TEST(Solver, StepRunsTheStagesInOrderWithTheHooks) {
  IceParams p;
  IceSolver s(p, smallSheet(p, 4.0, 2.0));
  std::vector<int> order;  // Stage values; 100: externalLoads, 101: afterIntegrate
  Vec3 before_loads = Vec3::Zero();
  auto loads = [&](IceSolver& ice, double) {
    order.push_back(100);
    before_loads = ice.state().force[0];
    ice.state().force[0].z() += 1.0;  // N
  };
  auto after = [&](IceSolver&, double) { order.push_back(101); };
  auto observe = [&](Stage done, const IceSolver&) { order.push_back(static_cast<int>(done)); };
  CallableHooks hooks{loads, after, observe};
  std::vector<BondBreak> br;
  const double dt = s.stableTimeStep().dt;
  EXPECT_TRUE(s.step(dt, 0.0, br, hooks).ok);
  auto at = [](Stage st) { return static_cast<int>(st); };
  const std::vector<int> expected = {at(Stage::Begin),     at(Stage::Contacts),
                                     at(Stage::Bonds),     at(Stage::Water),
                                     at(Stage::Boundary),  100,
                                     at(Stage::External),  101,
                                     at(Stage::Integrate), at(Stage::Fracture)};
  EXPECT_EQ(order, expected);
  EXPECT_NE(before_loads.z(), 0.0);  // the ice's own forces (gravity, buoyancy) are in

  // A kick that the check flags, checked only on the steps it is due.
  s.setCheckInterval(3);
  s.state().velocity[1] = Vec3(1e6, 0, 0);
  EXPECT_TRUE(s.step(dt, dt, br).ok);       // step 2: not due
  EXPECT_TRUE(s.step(dt, 2 * dt, br).ok);   // step 3: not due
  EXPECT_FALSE(s.step(dt, 3 * dt, br).ok);  // step 4 = 1 + 3: due
}

TEST(Solver, TangentialHistorySurvivesARebuild) {
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  p.contact.friction = 1e9;                   // stick
  Scene sc = twoSpheres(p, 0.3, -0.01, 0.0);  // overlapping by 1 cm
  sc.state.velocity[1] = Vec3(0.0, 0.05, 0.0);
  sc.model.flags = {kFixed, kFixed};
  IceSolver s(p, std::move(sc));
  const double dt = 1e-4;
  std::vector<BondBreak> br;
  s.step(dt, 0.0, br);
  for (int k = 0; k < 20; ++k) {
    s.state().position[1] += s.state().velocity[1] * dt;
    s.step(dt, 0.0, br);
  }
  const double xi_before = s.contactState().tangential[0].norm();
  EXPECT_NEAR(xi_before, 20 * 0.05 * dt, 1e-9);
  const auto builds = s.neighbourList().builds();
  s.state().position[0] += Vec3(0.0, 0.0, 0.05);  // beyond skin/2 = 0.03 m: forces a rebuild
  s.state().position[1] += Vec3(0.0, 0.0, 0.05);
  s.beginStep();
  EXPECT_EQ(s.neighbourList().builds(), builds + 1);
  EXPECT_DOUBLE_EQ(s.contactState().tangential[0].norm(), xi_before);
}

// A checkpoint restore (the state, bond state, last step and restoreContacts) continues
// bitwise at every step, including the step at which a contact ends: its spring is cleared
// only if the restored overlap says it was touching (without the overlaps, a contact ending
// at the first resumed step kept a stale spring for its next touch).
TEST(Solver, RestoredStateContinuesBitwiseThroughTheEndOfAContact) {
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  const auto scene = [&] {
    Scene sc = twoSpheres(p, 0.3, -0.01, 0.0);    // overlapping by 1 cm: they push apart
    sc.state.velocity[1] = Vec3(0.0, 0.05, 0.0);  // sliding: a tangential spring builds
    return sc;
  };
  IceSolver a(p, scene());
  const double dt = 1e-4;
  std::vector<BondBreak> br;
  int ended = 0;
  for (int k = 0; k < 400; ++k) {
    IceSolver b(p, scene());
    b.state() = a.state();
    b.bondState() = a.bondState();
    b.setLastStep(a.lastStep());
    const auto& nl = a.neighbourList();
    b.restoreContacts(nl.builtAt(), nl.offsets(), nl.neighbours(), a.contactState().tangential,
                      a.contactState().overlap);
    const bool touching = !a.contactState().overlap.empty() && a.contactState().overlap[0] > 0.0;
    a.step(dt, k * dt, br);
    b.step(dt, k * dt, br);
    const bool now = !a.contactState().overlap.empty() && a.contactState().overlap[0] > 0.0;
    if (touching && !now) ++ended;
    ASSERT_EQ(a.contactState().tangential.size(), b.contactState().tangential.size()) << k;
    for (std::size_t q = 0; q < a.contactState().tangential.size(); ++q)
      ASSERT_EQ(a.contactState().tangential[q], b.contactState().tangential[q]) << k;
    for (std::uint32_t i = 0; i < 2; ++i) {
      ASSERT_EQ(a.state().position[i], b.state().position[i]) << k;
      ASSERT_EQ(a.state().velocity[i], b.state().velocity[i]) << k;
    }
  }
  EXPECT_EQ(ended, 1);  // the step that matters was covered
}

TEST(Solver, CheckReportsNaNAndDeepOverlap) {
  IceParams p;
  IceSolver s(p, twoSpheres(p, 0.3, 0.1, 0.0));
  EXPECT_TRUE(s.check().ok);
  s.state().velocity[1].x() = std::nan("");
  auto c = s.check();
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.particle, 1u);
  // Infinite, not NaN: a position, then an angular velocity.
  s.state().velocity[1].x() = 0.0;
  ASSERT_TRUE(s.check().ok);
  s.state().position[1].y() = std::numeric_limits<double>::infinity();
  c = s.check();
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.particle, 1u);
  EXPECT_NE(c.reason.find("NaN or infinite"), std::string::npos) << c.reason;
  s.state().position[1].y() = 0.0;
  s.state().angular_velocity[0].z() = -std::numeric_limits<double>::infinity();
  c = s.check();
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.particle, 0u);
  IceSolver t(p, twoSpheres(p, 0.3, -0.2, 0.0));
  t.beginStep();
  t.computeContacts();
  c = t.check();
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.reason.find("overlaps"), std::string::npos);
}

TEST(Solver, CheckReportsTheLowestNumberedOffenderOnAnyThreadCount) {
  IceParams p;
  for (const int threads : {1, 2}) {
    IceSolver s(p, smallSheet(p, 40.0, 20.0));
    ASSERT_GT(s.particles().size(), 2000u);
    s.setThreads(threads);
    s.setParallelThreshold(0);
    s.beginStep();
    s.computeContacts();
    EXPECT_TRUE(s.check().ok) << threads;
    s.setLastStep(1e-4);
    s.state().velocity[1500].x() = 1e4;  // 1 m per step, more than r/10
    auto c = s.check();
    EXPECT_FALSE(c.ok);
    EXPECT_EQ(c.particle, 1500u) << threads;
    // The second half of the particles goes to the second thread; a serial scan finds 1500.
    s.state().velocity[s.particles().size() - 3].z() = std::nan("");
    c = s.check();
    EXPECT_FALSE(c.ok);
    EXPECT_EQ(c.particle, 1500u) << threads;
    EXPECT_NE(c.reason.find("kinetic energy runaway"), std::string::npos) << c.reason;
  }
}

TEST(Solver, BreaksAreRecordedInBondOrderOnAnyThreadCount) {
  IceParams p;
  for (const int threads : {1, 2}) {
    IceSolver s(p, smallSheet(p, 40.0, 20.0));
    s.setThreads(threads);
    s.setParallelThreshold(0);
    auto& bs = s.bondState();
    const std::uint32_t m = s.bondModel().size();
    ASSERT_GT(m, 5000u);
    // In different chunks of the parallel search, at the edges of one, and a broken bond.
    const std::vector<std::uint32_t> over = {3, 1023, 1024, 3000, 4000, m - 1};
    for (const auto b : over) bs.sigma_max[b] = 2.0 * p.bond.tensile_strength;
    bs.sigma_max[3000] = std::nan("");               // a NaN load is not below the strength
    bs.tau_max[4000] = 5.0 * p.bond.shear_strength;  // shear dominates: mode 1
    bs.intact[2500] = 0;
    bs.sigma_max[2500] = 2.0 * p.bond.tensile_strength;
    std::vector<BondBreak> breaks;
    s.breakBonds(1.0, breaks);
    ASSERT_EQ(breaks.size(), over.size()) << threads;
    for (std::size_t k = 0; k < over.size(); ++k) {
      EXPECT_EQ(breaks[k].bond, over[k]) << threads;
      if (over[k] != 3000) {
        EXPECT_EQ(breaks[k].mode, over[k] == 4000 ? 1 : 0) << over[k];
      }
      EXPECT_FALSE(bs.intact[over[k]]);
    }
  }
}

TEST(Solver, RejectsBadBondIndices) {
  IceParams p;
  Scene sc = twoSpheres(p, 0.3, 0.0, 0.0);
  EXPECT_THROW(IceSolver(p, sc.model, sc.state, {{0, 2}}), std::invalid_argument);
  EXPECT_THROW(IceSolver(p, sc.model, sc.state, {{1, 1}}), std::invalid_argument);
  IceSolver ok(p, sc.model, sc.state, {{0, 1}});
  EXPECT_EQ(ok.intactBondCount(), 1u);
}

// The orientation (solver.hpp header): q ← dq q, dq = (1, ω dt/2) normalised, turns a sphere
// spinning at a constant ω about z by 2 atan(|ω| dt/2) per step. Closed form after N steps:
// the rotation by N · 2 atan(|ω| dt/2) about z; q is a unit quaternion at every step (to
// rounding). Both normalisations of integrate(): the two-term series (|ω dt/2|² < 1e-8) and
// the exact one (a fast spin).
TEST(Solver, OrientationFollowsAConstantSpinAndStaysUnit) {
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  for (const double omega : {2.0, 500.0}) {  // rad/s: |ω dt/2|² = 2.6e-10 and 1.6e-5 at dt 16 µs
    IceSolver s(p, twoSpheres(p, 0.3, 10.0, 0.0));
    const double dt = 1.6e-5;
    s.state().angular_velocity[0] = Vec3(0.0, 0.0, omega);
    std::vector<BondBreak> breaks;
    const int steps = 20000;
    double worst = 0.0;  // max over the steps of ||q| - 1|
    for (int k = 0; k < steps; ++k) {
      s.step(dt, k * dt, breaks);
      worst = std::max(worst, std::abs(s.state().orientation[0].norm() - 1.0));
    }
    const double angle = steps * 2.0 * std::atan(0.5 * omega * dt);
    const Quat expect(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
    EXPECT_LT(worst, 1e-14) << omega;
    EXPECT_NEAR(s.state().orientation[0].angularDistance(expect), 0.0, 1e-9) << omega;
    EXPECT_EQ(s.state().orientation[1].coeffs(), Quat::Identity().coeffs());  // not spinning
  }
}

namespace {

/// Largest |x − x_rest| over the last 100 of `steps` steps of the free sphere of a bonded pair
/// (sphere 0 kFixed, a gap of 0.1 r so that no contact forms; no gravity, no water), started
/// `amplitude` m out along the bond axis with v = 0. The motion stays on the axis exactly
/// (every transverse load is 0 · something), so it is the one-DOF damped spring of the bond's
/// normal spring k̄_n A and dashpot c_n on the sphere's mass, integrated by the solver's own
/// scheme (leapfrog with the predicted full-step dashpot velocity, solver.hpp header).
struct AxialPair {
  IceParams p;
  Scene scene;
  explicit AxialPair(double zeta_b) {
    p.gravity = 0.0;
    p.water.enabled = false;
    p.bond.damping_ratio = zeta_b;
    p.bond.tensile_strength = p.bond.shear_strength = 1e30;  // never breaks
    const double r = 0.3;
    addSphere(scene, Vec3(0, 0, 0), r, p.density, kFixed);
    addSphere(scene, Vec3(2.1 * r, 0, 0), r, p.density);
    scene.bonds.push_back({0, 1});
  }
  /// The largest |x − x_rest| over the last 100 steps; +inf once it passes 1 m (the scheme
  /// diverged; the run stops there, before the overflow).
  double amplitudeAfter(double dt, int steps, double amplitude) const {
    IceSolver s(p, Scene(scene));
    const double rest = s.state().position[1].x();
    s.state().position[1].x() += amplitude;
    std::vector<BondBreak> br;
    double worst = 0.0;
    for (int k = 0; k < steps; ++k) {
      s.step(dt, k * dt, br);
      const double off = std::abs(s.state().position[1].x() - rest);
      if (!(off < 1.0)) return std::numeric_limits<double>::infinity();
      if (k >= steps - 100) worst = std::max(worst, off);
    }
    EXPECT_EQ(s.state().position[1].y(), 0.0);
    EXPECT_EQ(s.state().position[1].z(), 0.0);
    return worst;
  }
};

}  // namespace

// The closed-form step limit of the scheme for a damped spring (docs/model.md#time-step): with
// ω² = k/m and γ = c/m, one step of (x_n, v_{n−1/2}, v_{n−3/2}) has the characteristic
// polynomial z³ − (2 − ω²h² − 3γh/2) z² + (1 − 2γh) z + γh/2; its roots leave the unit disc
// through z = −1 when ω²h² + 4γh = 4, i.e. h* = 2 / (γ + √(γ² + ω²)) (2/ω for leapfrog
// without damping, 1/γ for a dashpot alone). The solver's own integration of the pair's
// axial mode must stay bounded at 0.98 h* and grow at 1.02 h*, for ζ_b from 0 (the spring
// limit) to 10 (the dashpot limit). A lagged dashpot (v_{n−1/2}: limit 2/γ for a dashpot
// alone) or another prediction of v_n fails at the large ζ_b; a wrong h* fails both ways.
TEST(Solver, BondDashpotStepLimitIsTheClosedFormOfTheScheme) {
  for (double zeta : {0.0, 0.3, 1.0, 3.0, 10.0}) {
    const AxialPair pair(zeta);
    const IceSolver probe(pair.p, Scene(pair.scene));
    const double m = probe.particles().mass[1];
    const double omega2 = probe.bondModel().normal_stiffness[0] / m;
    const double gamma = probe.bondModel().normal_damping[0] / m;
    const double h_star = 2.0 / (gamma + std::sqrt(gamma * gamma + omega2));
    const double a0 = 1e-9;
    const double below = pair.amplitudeAfter(0.98 * h_star, 3000, a0);
    const double above = pair.amplitudeAfter(1.02 * h_star, 3000, a0);
    std::printf(
        "[measured] zeta_b %.1f: gamma h* %.4f, omega h* %.4f; amplitude / start after "
        "3000 steps: %.3e at 0.98 h*, %.3e at 1.02 h*\n",
        zeta, gamma * h_star, std::sqrt(omega2) * h_star, below / a0, above / a0);
    EXPECT_LT(below, 10.0 * a0) << "zeta_b " << zeta;
    EXPECT_GT(above, 1e3 * a0) << "zeta_b " << zeta;
  }
}
