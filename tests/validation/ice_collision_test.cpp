// Validation: two-sphere head-on and oblique collisions, gravity and water off
// (docs/model.md#contacts, #damping-ratio-from-restitution, [4]).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

IceParams dryParams(double restitution) {
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  p.contact.restitution = restitution;
  return p;
}

}  // namespace

class HeadOn : public ::testing::TestWithParam<double> {};

TEST_P(HeadOn, RestitutionAndContactDuration) {
  const double e = GetParam();
  const IceParams p = dryParams(e);
  IceSolver ice(p, twoSpheres(p, 0.3, 0.01, 1.0));
  ice.setThreads(1);
  const auto lim = ice.stableTimeStep();
  const double dt = lim.dt;
  std::vector<BondBreak> br;
  // Contact start and end: zero crossings of the gap |x_1 - x_0| - 2r, linearly
  // interpolated between steps.
  auto gap = [&] { return (ice.state().position[1] - ice.state().position[0]).norm() - 0.6; };
  double start = -1.0, end = -1.0, prev = gap();
  for (int k = 0; k < 2000 && end < 0.0; ++k) {
    ice.step(dt, k * dt, br);
    const double g = gap();
    if (prev > 0.0 && g <= 0.0) start = (k + prev / (prev - g)) * dt;
    if (prev <= 0.0 && g > 0.0) end = (k + prev / (prev - g)) * dt;
    prev = g;
  }
  ASSERT_GT(start, 0.0);
  ASSERT_GT(end, start);
  const double v_rel = ice.state().velocity[1].x() - ice.state().velocity[0].x();
  std::printf(
      "[measured] e = %.2f: restitution %.5f, contact %.4f ms vs T_bc %.4f ms (dt %.4f ms)\n", e,
      v_rel, 1e3 * (end - start),
      1e3 * law::contactTime(p.contact.normal_stiffness, ice.particles().mass[0], dampingRatio(e)),
      1e3 * dt);
  EXPECT_NEAR(v_rel / 1.0, e, 0.01 * e) << "e = " << e;
  const double m = ice.particles().mass[0];
  const double t_bc = law::contactTime(p.contact.normal_stiffness, m, dampingRatio(e));
  EXPECT_NEAR(lim.t_bc, t_bc, 1e-15);
  EXPECT_LE(std::abs((end - start) - t_bc), dt) << "e = " << e;
  // Momentum of the pair is conserved exactly up to rounding.
  EXPECT_NEAR(ice.state().velocity[0].x() + ice.state().velocity[1].x(), 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(IceCollision, HeadOn, ::testing::Values(0.1, 0.3, 0.4, 0.7, 0.9));

TEST(IceCollision, ObliqueSlidingIsCappedByCoulomb) {
  const IceParams p = dryParams(0.4);
  const double mu = p.contact.friction;
  const double ks = p.contact.normal_stiffness / p.contact.stiffness_ratio;
  // Sphere 1 hits sphere 0 with a large tangential velocity: it slides the whole contact.
  Scene sc = twoSpheres(p, 0.3, 0.01, 0.0);
  sc.state.velocity[1] = Vec3(-0.5, 2.0, 0.0);
  IceSolver ice(p, std::move(sc));
  ice.setThreads(1);
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  int sliding = 0, touching = 0;
  for (int k = 0; k < 2000; ++k) {
    ice.step(dt, k * dt, br);
    const auto& c = ice.contactState();
    if (c.overlap[0] <= 0.0) {
      if (touching) break;
      continue;
    }
    ++touching;
    const double ft = ks * c.tangential[0].norm();
    const double cap = mu * std::abs(c.normal_force[0]);
    EXPECT_LE(ft, cap * (1 + 1e-12) + 1e-9);
    if (ft >= cap * (1 - 1e-12)) ++sliding;
  }
  EXPECT_GT(touching, 10);
  EXPECT_GE(sliding, touching - 1);  // sliding from the first contact step on
  // Friction spun the spheres up: the angular momentum about the pair's centre is zero.
  const Vec3 l = ice.particles().inertia[0] * ice.state().angular_velocity[0] +
                 ice.particles().inertia[1] * ice.state().angular_velocity[1] +
                 ice.particles().mass[0] * ice.state().position[0].cross(ice.state().velocity[0]) +
                 ice.particles().mass[1] * ice.state().position[1].cross(ice.state().velocity[1]);
  const Vec3 l0 = ice.particles().mass[1] * Vec3(0.305, 0, 0).cross(Vec3(-0.5, 2.0, 0.0));
  EXPECT_LT((l - l0).norm(), 1e-9 * l0.norm());
}

TEST(IceCollision, SlowTangentialContactSticksBelowTheCap) {
  IceParams p = dryParams(0.4);
  p.contact.friction = 0.3;
  Scene sc = twoSpheres(p, 0.3, 0.01, 0.0);
  sc.state.velocity[1] = Vec3(-1.0, 0.01, 0.0);
  IceSolver ice(p, std::move(sc));
  ice.setThreads(1);
  const double dt = ice.stableTimeStep().dt;
  const double ks = p.contact.normal_stiffness / p.contact.stiffness_ratio;
  std::vector<BondBreak> br;
  int below = 0, touching = 0;
  for (int k = 0; k < 2000; ++k) {
    ice.step(dt, k * dt, br);
    const auto& c = ice.contactState();
    if (c.overlap[0] <= 0.0) {
      if (touching) break;
      continue;
    }
    ++touching;
    const double ft = ks * c.tangential[0].norm(), cap = 0.3 * std::abs(c.normal_force[0]);
    EXPECT_LE(ft, cap * (1 + 1e-12) + 1e-9);
    below += ft < 0.99 * cap;
  }
  EXPECT_GT(below, touching / 2);  // mostly sticking
}
