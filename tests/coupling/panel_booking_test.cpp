// Hull contact forces booked on hull panels (HullIceCoupling::setPanels; panel rule in
// hull_coupling.hpp, docs/local-pressure.md#assignment-of-a-contact-to-a-panel).
#include <gtest/gtest.h>

#include <random>

#include "icedem/coupling/hull_coupling.hpp"
#include "icedem/ship/panels.hpp"
#include "scenes.hpp"

namespace icedem::coupling {
namespace {

using Eigen::Vector3d;
using scenes::makeSpheres;

ice::ContactLaw law() {
  ice::ContactLaw l;
  l.normal_stiffness = 3.8e7;
  l.friction = 0.1;
  l.restitution = 0.3;
  return l;
}

/// The one panel with a force, checking every other one is exactly 0.
std::uint32_t loadedPanel(const HullIceCoupling& c) {
  std::uint32_t found = ship::HullPanels::kNoPanel;
  for (std::uint32_t p = 0; p < c.panelForce().size(); ++p) {
    if (c.panelForce()[p].isZero(0.0)) continue;
    EXPECT_EQ(found, ship::HullPanels::kNoPanel) << "second loaded panel " << p;
    found = p;
  }
  return found;
}

// Box hull 10 x 4 x 2 m (scenes::box half-sizes 5, 2, 1) on a 0.5 m grid.
struct BoxScene {
  ship::TriangleMesh mesh = scenes::box(5, 2, 1);
  std::shared_ptr<const ship::HullPanels> panels =
      std::make_shared<ship::HullPanels>(mesh, 0.5, ship::PanelRegionBounds{});
  HullIceCoupling coupling{mesh, law(), 0.0};
  BoxScene() { coupling.setPanels(panels); }
  /// One sphere of radius r with centre c: the loaded panel's centroid.
  Vector3d press(const Vector3d& c, double r = 0.3) {
    auto s = makeSpheres({c}, r);
    const auto load = coupling.apply(ship::Pose{}, s.model, s.state, 1e-5);
    EXPECT_EQ(load.contacts, 1);
    const std::uint32_t p = loadedPanel(coupling);
    EXPECT_NE(p, ship::HullPanels::kNoPanel);
    if (p == ship::HullPanels::kNoPanel) return Vector3d::Constant(NAN);
    EXPECT_EQ(coupling.contacts()[0].panel, p);
    EXPECT_EQ(coupling.panelForce()[p], load.force);
    return panels->centroid()[p];
  }
};

// A sphere pressed 0.01 m into the bottom under (1.2, 0.3) loads the panel of the cell
// [1.0, 1.5) x [0, 0.5) with its whole force K_n delta, normal, pressing.
TEST(PanelBooking, SpherePressedAtAKnownPointLoadsThePanelUnderIt) {
  BoxScene b;
  const double r = 0.3, delta = 0.01;
  EXPECT_LT((b.press({1.2, 0.3, -1 - r + delta}) - Vector3d(1.25, 0.25, -1)).norm(), 1e-12);
  const std::uint32_t p = loadedPanel(b.coupling);
  EXPECT_NEAR(b.coupling.panelNormalForce()[p], 3.8e7 * delta, 1e-9 * 3.8e7 * delta);
  // Port side (y = +2) at x = -3.7, z = 0.2: cell [-4, -3.5) x [0, 0.5).
  EXPECT_LT((b.press({-3.7, 2 + r - delta, 0.2}) - Vector3d(-3.75, 2, 0.25)).norm(), 1e-12);
}

// Boundaries: a contact point on a grid line goes to the cell on its positive side; an edge
// contact on the bilge (bottom / starboard side, different panels and faces) goes to the face
// the sphere leans on most, and on the exact bisector (a tie) to the lower triangle index,
// here the bottom's.
TEST(PanelBooking, BoundaryContactsFollowTheDocumentedRule) {
  BoxScene b;
  const double r = 0.3, delta = 0.01;
  EXPECT_LT((b.press({1.0, 0.3, -1 - r + delta}) - Vector3d(1.25, 0.25, -1)).norm(), 1e-12);
  EXPECT_LT((b.press({1.2, 0.5, -1 - r + delta}) - Vector3d(1.25, 0.75, -1)).norm(), 1e-12);
  const double d = r - delta;  // distance of the centre from the bilge edge y = -2, z = -1
  const Vector3d bottom(1.25, -1.75, -1), side(1.25, -2, -0.75);
  EXPECT_LT((b.press({1.2, -2 - d * std::sqrt(0.5), -1 - d * std::sqrt(0.5)}) - bottom).norm(),
            1e-12);
  EXPECT_EQ(b.coupling.contacts()[0].feature, Feature::Edge);
  const double a = 0.3;  // leaning on the side (normal mostly -y)
  EXPECT_LT((b.press({1.2, -2 - d * std::cos(a), -1 - d * std::sin(a)}) - side).norm(), 1e-12);
  EXPECT_LT((b.press({1.2, -2 - d * std::sin(a), -1 - d * std::cos(a)}) - bottom).norm(), 1e-12);
}

// Many spheres around a turned, moving wedge hull: the panel forces of every step sum to the
// global hull load within 1e-9 relative, and are bitwise the same on 1 and 2 threads.
TEST(PanelBooking, PanelForcesSumToTheHullLoadAndIgnoreThreads) {
  const ship::TriangleMesh mesh = scenes::wedgeHull(20.0, 4.0, 1.2, 2.0, 6.0, 0.7);
  auto panels = std::make_shared<ship::HullPanels>(mesh, 0.5, ship::PanelRegionBounds{});
  std::vector<std::vector<Vector3d>> first;
  for (const int threads : {1, 2}) {
    HullIceCoupling coupling(mesh, law(), 0.05);
    coupling.setPanels(panels);
    coupling.setThreads(threads);
    coupling.setParallelThreshold(0);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vector3d> c;
    for (int i = 0; i < 3000; ++i)
      c.emplace_back(-10 + 20 * u(rng), -2.6 + 5.2 * u(rng), -1.5 + 2.5 * u(rng));
    auto s = makeSpheres(c, 0.3);
    for (auto& v : s.state.velocity) v = Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    ship::Pose pose;
    pose.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Vector3d(0.2, 0.3, 1).normalized()));
    pose.velocity = Vector3d(1.0, 0.0, 0.0);
    int contacts = 0;
    for (int step = 0; step < 20; ++step) {
      scenes::clearForces(s);
      const auto load = coupling.apply(pose, s.model, s.state, 1e-4);
      contacts += load.contacts;
      Vector3d sum = Vector3d::Zero();
      for (const auto& f : coupling.panelForce()) sum += f;
      ASSERT_LE((sum - load.force).norm(), 1e-9 * load.force.norm()) << "step " << step;
      // Untouched panels are exactly zero.
      std::vector<char> touched(panels->size(), 0);
      for (std::uint32_t p : coupling.touchedPanels()) touched[p] = 1;
      for (std::uint32_t p = 0; p < panels->size(); ++p) {
        if (touched[p]) continue;
        ASSERT_EQ(coupling.panelNormalForce()[p], 0.0);
        ASSERT_TRUE(coupling.panelForce()[p].isZero(0.0));
      }
      std::vector<Vector3d> f(coupling.panelForce().begin(), coupling.panelForce().end());
      if (threads == 1)
        first.push_back(f);
      else
        EXPECT_EQ(f, first[step]) << "step " << step;
      pose.position += pose.velocity * 1e-4;
    }
    EXPECT_GT(contacts, 2000);
  }
}

// Uniform pressure: four spheres settle under gravity on one 0.5 m x 0.5 m deck panel (flat
// plating, normal +z); at rest the panel carries their weight, pressure 4 m g / A.
TEST(PanelBooking, SpheresRestingOnAFlatPanelGiveTheirWeightOverItsArea) {
  BoxScene b;
  const double r = 0.1, g = 9.81;
  std::vector<Vector3d> c;
  for (const double dx : {-0.12, 0.12})
    for (const double dy : {-0.12, 0.12}) c.emplace_back(1.25 + dx, 0.25 + dy, 1 + r + 1e-3);
  auto s = makeSpheres(c, r);
  const double dt = 1e-5;
  for (int step = 0; step < 30000; ++step) {
    scenes::clearForces(s);
    b.coupling.apply(ship::Pose{}, s.model, s.state, dt);
    for (std::size_t i = 0; i < c.size(); ++i) {
      s.state.velocity[i] += (s.state.force[i] / s.model.mass[i] - Vector3d(0, 0, g)) * dt;
      s.state.position[i] += s.state.velocity[i] * dt;
    }
  }
  const std::uint32_t p = loadedPanel(b.coupling);
  ASSERT_NE(p, ship::HullPanels::kNoPanel);
  EXPECT_NEAR(b.panels->area()[p], 0.25, 1e-12);
  const double weight = 4 * s.model.mass[0] * g;
  const double pressure = b.coupling.panelNormalForce()[p] / b.panels->area()[p];
  EXPECT_NEAR(pressure, weight / 0.25, 1e-6 * weight / 0.25);
}

}  // namespace
}  // namespace icedem::coupling
