// Coupling validation: a sphere dropped onto an inclined hull face under gravity (water off),
// integrated here with symplectic Euler. Restitution e_wp within 2 %; on a slope steeper than
// atan(mu) it slides with tangential force mu F_n; shallower it sticks; with free rotation it
// rolls without slipping at a = 5/7 g sin(theta).
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/coupling/hull_coupling.hpp"
#include "scenes.hpp"

namespace icedem::coupling {
namespace {

using Eigen::Vector3d;

constexpr double kG = 9.81;

ice::ContactLaw hullLaw(double mu, double e) {
  ice::ContactLaw l;
  l.normal_stiffness = 3.8e7;  // Table 1 K_n
  l.stiffness_ratio = 2.0;
  l.friction = mu;
  l.restitution = e;
  return l;
}

/// Plate tilted by theta about the world x axis (a random triangulation, so contacts cross
/// edges and vertices); returns the pose, the outward normal n and the downhill direction.
struct Incline {
  ship::Pose pose;
  Vector3d n, down;
};
Incline incline(double theta) {
  Incline s;
  s.pose.position = Vector3d(-4.0, -4.0 * std::cos(theta), 4.0 * std::sin(theta));
  s.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Vector3d::UnitX()));
  s.n = s.pose.orientation * Vector3d::UnitZ();
  s.down = s.pose.orientation * Vector3d(0, -1, 0);
  return s;
}

struct Integrator {
  scenes::Spheres s;
  bool rotate = true;
  double g = kG;
  void step(HullIceCoupling& coupling, const ship::Pose& pose, double dt) {
    scenes::clearForces(s);
    s.state.force[0] += Vector3d(0, 0, -g * s.model.mass[0]);
    coupling.apply(pose, s.model, s.state, dt);
    s.state.velocity[0] += s.state.force[0] * s.model.inv_mass[0] * dt;
    if (rotate) s.state.angular_velocity[0] += s.state.torque[0] * s.model.inv_inertia[0] * dt;
    s.state.position[0] += s.state.velocity[0] * dt;
  }
};

// Gravity acting during the 5.7 ms contact lowers the measured ratio by up to ~2 % for
// e = 0.3 at 3.1 m/s; with gravity switched off (the sphere launched at the same speed) the
// undamped-end dashpot gives the restitution exactly, up to the time step.
TEST(CouplingDynamics, DropOntoInclinedFaceGivesRestitution) {
  const double r = 0.3, dt = 1e-5;
  for (const double g : {kG, 0.0})
    for (const double e : {0.3, 0.6, 0.9}) {
      for (const double theta_deg : {0.0, 20.0, 40.0}) {
        const Incline inc = incline(theta_deg * M_PI / 180.0);
        HullIceCoupling coupling(scenes::plateRandom(400, 8.0, 3), hullLaw(0.1, e), 0.02);
        // Centre 0.5 m above the plate (along n), above its middle (4, 4) in plate coordinates.
        Integrator it{scenes::makeSpheres(
            {inc.pose.orientation * Vector3d(4, 4, r + 0.5) + inc.pose.position}, r)};
        it.g = g;
        if (g == 0.0) it.s.state.velocity[0] = Vector3d(0, 0, -std::sqrt(2.0 * kG * 0.5));
        double v_in = 0, v_out = 0;
        bool in_contact = false, done = false;
        double v_prev = 0;
        for (int k = 0; k < 200000 && !done; ++k) {
          it.step(coupling, inc.pose, dt);
          const double vn = it.s.state.velocity[0].dot(inc.n);
          const bool touching = !coupling.contacts().empty();
          if (touching && !in_contact) v_in = v_prev;  // normal velocity just before the impact
          if (!touching && in_contact) {
            v_out = vn;
            done = true;
          }
          in_contact = touching;
          v_prev = vn;
        }
        ASSERT_TRUE(done);
        const double measured = -v_out / v_in;
        std::printf("g %.2f e_wp %.2f theta %4.1f deg: measured %.4f\n", g, e, theta_deg, measured);
        EXPECT_NEAR(measured, e, (g > 0 ? 0.02 : 0.002) * e) << "theta " << theta_deg;
      }
    }
}

// At the simulation's step (Table 1: dt = 47.029 us) with the ice solver's leapfrog
// scheme, the dashpot fed with the predicted full-step velocity v + F_prev dt/(2m) (the
// damp_velocity overload of apply) reproduces the restitution; the half-step (lagged) velocity does
// not.
TEST(CouplingDynamics, RestitutionAtThePaperStepWithPredictedDashpotVelocity) {
  const double r = 0.3, dt = 47.029e-6;
  for (const double e : {0.1, 0.3, 0.6}) {
    double measured[2] = {0.0, 0.0};
    for (const bool predict : {true, false}) {
      HullIceCoupling coupling(scenes::plateRegular(8, 8.0), hullLaw(0.1, e), 0.02);
      auto s = scenes::makeSpheres({{4.1, 3.9, r + 0.01}}, r);
      s.state.velocity[0] = Vector3d(0, 0, -2.0);
      std::vector<Vector3d> vd(1), wd(1, Vector3d::Zero());
      Vector3d f_prev = Vector3d::Zero();
      bool in_contact = false;
      double v_in = -2.0, v_out = 0.0;
      for (int k = 0; k < 20000; ++k) {
        vd[0] = s.state.velocity[0] + f_prev * s.model.inv_mass[0] * 0.5 * dt;
        scenes::clearForces(s);
        if (predict)
          coupling.apply(ship::Pose{}, s.model, s.state, dt, vd, wd);
        else
          coupling.apply(ship::Pose{}, s.model, s.state, dt);
        const bool touching = !coupling.contacts().empty();
        f_prev = s.state.force[0];
        s.state.velocity[0] += s.state.force[0] * s.model.inv_mass[0] * dt;
        s.state.position[0] += s.state.velocity[0] * dt;
        if (in_contact && !touching) {
          v_out = s.state.velocity[0].z();
          break;
        }
        in_contact = touching;
      }
      measured[predict ? 0 : 1] = v_out / -v_in;
    }
    std::printf("dt %.3f us e_wp %.2f: predicted dashpot %.4f, lagged %.4f\n", dt * 1e6, e,
                measured[0], measured[1]);
    // The impact phase within a step shifts the ratio by O(omega dt) ~ 1 % at this step.
    EXPECT_NEAR(measured[0], e, 0.02 * e);
  }
}

/// Sphere resting on the incline (rotation locked) from the normal equilibrium depth.
struct SlopeResult {
  double travel;     // m along `down` after the run
  double max_ratio;  // max |f_t| / (mu |F_n|) after the transient
  double min_ratio;
};
SlopeResult slope(double theta, double mu, double seconds, bool rotate, double spring0 = 0) {
  const double r = 0.3, dt = 2e-5;
  const Incline inc = incline(theta);
  HullIceCoupling coupling(scenes::plateRandom(400, 8.0, 4), hullLaw(mu, 0.3), 0.02);
  Integrator it{scenes::makeSpheres({}, r)};
  const double m = 970.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double delta0 = m * kG * std::cos(theta) / 3.8e7;
  it.s = scenes::makeSpheres(
      {inc.pose.orientation * Vector3d(4, 6, r - delta0) + inc.pose.position}, r);
  it.rotate = rotate;
  if (spring0 != 0) {
    // Start in static equilibrium: a spring already holding m g sin(theta) up the slope.
    ship::Pose p = inc.pose;
    coupling.apply(p, it.s.model, it.s.state, 0.0);
    auto h = coupling.tangentialHistory();
    for (auto& e : h) e.spring = spring0 * inc.down;
    coupling.setTangentialHistory(h);
  }
  const Vector3d x0 = it.s.state.position[0];
  SlopeResult res{0, 0, 1e300};
  const int steps = int(seconds / dt);
  for (int k = 0; k < steps; ++k) {
    it.step(coupling, inc.pose, dt);
    EXPECT_EQ(coupling.contacts().size(), 1u);
    if (coupling.contacts().empty()) break;
    const Vector3d f = coupling.contacts()[0].force;
    const double fn = f.dot(inc.n);
    const double ratio = (f - fn * inc.n).norm() / (mu * std::abs(fn));
    if (k > steps / 10) {
      res.max_ratio = std::max(res.max_ratio, ratio);
      res.min_ratio = std::min(res.min_ratio, ratio);
    }
  }
  res.travel = (it.s.state.position[0] - x0).dot(inc.down);
  return res;
}

TEST(CouplingDynamics, SlidesAtCoulombLimitWhenSteeperThanAtanMu) {
  const double mu = 0.1, theta = 1.5 * std::atan(mu), t = 1.0;
  const SlopeResult res = slope(theta, mu, t, /*rotate=*/false);
  EXPECT_NEAR(res.min_ratio, 1.0, 1e-9);
  EXPECT_NEAR(res.max_ratio, 1.0, 1e-9);
  const double a = kG * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(res.travel, 0.5 * a * t * t, 0.01 * 0.5 * a * t * t);
}

TEST(CouplingDynamics, SticksWhenShallowerThanAtanMu) {
  const double mu = 0.1, r = 0.3;
  const double m = 970.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double ks = 3.8e7 / 2.0;
  // From a relaxed spring the undamped tangential spring overshoots to 2 m g sin(theta), so it
  // stays stuck only if that is below mu m g cos(theta): tan(theta) < mu / 2.
  {
    const double theta = std::atan(0.4 * mu);
    const SlopeResult res = slope(theta, mu, 0.5, false);
    EXPECT_LT(res.max_ratio, 1.0);
    EXPECT_LT(std::abs(res.travel), 2.0 * m * kG * std::sin(theta) / ks * 1.01);
  }
  // Starting in static equilibrium it sticks right up to the friction angle.
  {
    const double theta = 0.95 * std::atan(mu);
    const SlopeResult res = slope(theta, mu, 0.5, false, m * kG * std::sin(theta) / ks);
    EXPECT_LT(res.max_ratio, 1.0);
    EXPECT_LT(std::abs(res.travel), 1e-6);
  }
}

TEST(CouplingDynamics, RollsWithoutSlippingWithFreeRotation) {
  // A free sphere on a slope with tan(theta) < 7/2 mu rolls: a = 5/7 g sin(theta), friction
  // 2/7 m g sin(theta) < mu F_n. The torque (x_c - x_i) × f drives the rotation.
  const double mu = 0.1, theta = std::atan(mu), t = 1.0;
  const SlopeResult res = slope(theta, mu, t, /*rotate=*/true);
  EXPECT_LT(res.max_ratio, 1.0);
  const double a = 5.0 / 7.0 * kG * std::sin(theta);
  EXPECT_NEAR(res.travel, 0.5 * a * t * t, 0.01 * 0.5 * a * t * t);
}

}  // namespace
}  // namespace icedem::coupling
