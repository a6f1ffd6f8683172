// The sphere-hull contact law (docs/model.md#hull-ice-coupling) against closed-form values.
#include "icedem/coupling/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace icedem::coupling {
namespace {

using Eigen::Vector3d;

ice::ContactLaw hullLaw() {
  ice::ContactLaw law;
  law.normal_stiffness = 3.8e7;
  law.stiffness_ratio = 2.0;
  law.friction = 0.1;     // mu_wp, Table 1
  law.restitution = 0.3;  // e_wp, Table 1
  return law;
}

TEST(HullContactLaw, DampingRatioD1) {
  const double l = std::log(0.3);
  EXPECT_NEAR(hullDampingRatio(0.3), -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l),
              1e-15);
  EXPECT_NEAR(hullDampingRatio(0.3), 0.35786, 1e-5);
  EXPECT_EQ(hullDampingRatio(1.0), 0.0);
}

TEST(HullContactLaw, SpringAndDashpotNormalForce) {
  const auto k = HullContactCoefficients::from(hullLaw());
  const double m = 110.0, delta = 0.004;
  const Vector3d n = Vector3d(1, 2, 2) / 3.0;
  // At rest: K_n delta along n.
  auto f = hullContactForce(k, m, delta, n, Vector3d::Zero(), Vector3d::Zero(), 1e-5);
  EXPECT_NEAR((f.force - 3.8e7 * delta * n).norm(), 0.0, 1e-7);
  // Approaching at 1 m/s: + c_n * 1 with c_n = 2 zeta sqrt(m K_n), m* = m (rigid hull).
  const double c_n = 2.0 * hullDampingRatio(0.3) * std::sqrt(m * 3.8e7);
  f = hullContactForce(k, m, delta, n, -1.0 * n, Vector3d::Zero(), 1e-5);
  EXPECT_NEAR(f.normal_force, 3.8e7 * delta + c_n, 1e-6);
  // Separating fast: the unclamped dashpot pulls (docs/model.md#contacts accepts this).
  f = hullContactForce(k, m, 1e-6, n, 10.0 * n, Vector3d::Zero(), 1e-5);
  EXPECT_LT(f.normal_force, 0.0);
}

TEST(HullContactLaw, TangentialSpringSticksThenSlidesAtCoulomb) {
  const auto k = HullContactCoefficients::from(hullLaw());
  const Vector3d n(0, 0, 1), vt(0.01, 0, 0);
  const double dt = 1e-5, delta = 0.001;
  // Stick: s = v_t dt, f_t = -K_s s (well below mu K_n delta = 3800 N).
  auto f = hullContactForce(k, 100.0, delta, n, vt, Vector3d::Zero(), dt);
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR((f.spring - vt * dt).norm(), 0.0, 1e-18);
  EXPECT_NEAR(f.force.x(), -1.9e7 * 1e-7, 1e-9);
  // Slide: a large stored spring is capped at mu |F_n| and reset to the cap.
  f = hullContactForce(k, 100.0, delta, n, vt, Vector3d(1.0, 0, 0), dt);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(f.force.x(), -0.1 * 3.8e7 * delta, 1e-6);
  EXPECT_NEAR(f.spring.x(), 0.1 * 3.8e7 * delta / 1.9e7, 1e-15);
}

TEST(HullContactLaw, ProjectSpringKeepsLengthInTangentPlane) {
  const Vector3d s(0.3, 0.0, 0.4);
  const Vector3d n = Vector3d(0, 1, 1).normalized();
  const Vector3d p = projectSpring(s, n);
  EXPECT_NEAR(p.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(p.norm(), s.norm(), 1e-15);
  EXPECT_EQ(projectSpring(Vector3d::Zero(), n), Vector3d::Zero());
}

}  // namespace
}  // namespace icedem::coupling
