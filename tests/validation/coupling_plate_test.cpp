// Coupling validation: a sphere pressed by delta into a flat plate (regular and random
// triangulations, plate rotated and moved by the hull pose) and slid along paths crossing
// faces, edges and vertices: normal force = K delta within 0.1 % at every sample, direction =
// plate normal, exactly one contact.
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/coupling/hull_coupling.hpp"
#include "scenes.hpp"

namespace icedem::coupling {
namespace {

using Eigen::Vector3d;

constexpr double kK = 3.8e7;  // N/m, hull contact stiffness (Table 1 K_n)

ice::ContactLaw law(double friction) {
  ice::ContactLaw l;
  l.normal_stiffness = kK;
  l.friction = friction;
  l.restitution = 0.3;
  return l;
}

struct PlateCase {
  const char* name;
  ship::TriangleMesh mesh;
};

std::vector<PlateCase> plates() {
  return {{"regular", scenes::plateRegular(16, 4.0)},
          {"regular-alternating", scenes::plateRegular(16, 4.0, true)},
          {"random-300", scenes::plateRandom(300, 4.0, 1)},
          {"random-1500", scenes::plateRandom(1500, 4.0, 2)}};
}

ship::Pose tiltedPose() {
  ship::Pose pose;
  pose.position = Vector3d(3.0, -2.0, 0.5);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 0.5).normalized()));
  return pose;
}

// Paths in plate coordinates (body frame, z = 0): the diagonal through grid vertices and along
// diagonal edges, a grid line (along edges), and a wavy curve.
Vector3d pathPoint(int path, double s) {
  switch (path) {
    case 0:
      return {0.5 + 3.0 * s, 0.5 + 3.0 * s, 0};
    case 1:
      return {0.5 + 3.0 * s, 1.0, 0};
    default:
      return {0.5 + 3.0 * s, 2.0 + 0.8 * std::sin(9.0 * s), 0};
  }
}

// Quasi-static: the sphere is placed at each sample at rest, depth varying along the path.
TEST(CouplingPlate, NormalForceIsKDeltaAlongPlateNormalEverywhere) {
  const double r = 0.3;
  const ship::Pose pose = tiltedPose();
  const Eigen::Matrix3d R = pose.orientation.toRotationMatrix();
  const Vector3d n = R * Vector3d::UnitZ();
  for (const auto& plate : plates()) {
    HullIceCoupling coupling(plate.mesh, law(0.1), 0.02);
    double worst = 0.0;
    int samples = 0;
    for (int path = 0; path < 3; ++path)
      for (int k = 0; k <= 1200; ++k) {
        const double s = k / 1200.0;
        const double delta = 0.006 + 0.004 * std::sin(23.0 * s);
        const Vector3d body = pathPoint(path, s) + Vector3d(0, 0, r - delta);
        auto sp = scenes::makeSpheres({R * body + pose.position}, r);
        const auto load = coupling.apply(pose, sp.model, sp.state, 1e-5);
        ASSERT_EQ(coupling.contacts().size(), 1u) << plate.name << " path " << path << " s " << s;
        const Vector3d f = sp.state.force[0];
        const double rel = std::abs(f.dot(n) - kK * delta) / (kK * delta);
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 1e-3) << plate.name << " path " << path << " s " << s;
        EXPECT_LT((f - f.dot(n) * n).norm(), 1e-9 * f.norm()) << plate.name;  // along n
        EXPECT_NEAR((load.force + f).norm(), 0.0, 1e-9 * f.norm());
        ++samples;
      }
    EXPECT_EQ(coupling.times().overflows, 0);
    RecordProperty(std::string(plate.name) + "_worst_relative_error", std::to_string(worst));
    std::printf("%-20s %d samples, worst |F_n - K delta| / K delta = %.2e\n", plate.name, samples,
                worst);
  }
}

// Dynamic: the sphere slides at 0.5 m/s along a path over a moving hull (hull speed 1 m/s),
// friction on. Depth constant, so the normal component stays K delta at every step while
// the tangential force sits at the Coulomb limit mu K delta.
TEST(CouplingPlate, SlidingContactKeepsNormalForceAndCoulombFriction) {
  const double r = 0.3, delta = 0.005, mu = 0.1, dt = 1e-4;
  for (const auto& plate : plates()) {
    HullIceCoupling coupling(plate.mesh, law(mu), 0.02);
    ship::Pose pose = tiltedPose();
    pose.velocity = pose.orientation * Vector3d(1.0, 0, 0);  // in the plate plane
    const Eigen::Matrix3d R = pose.orientation.toRotationMatrix();
    const Vector3d n = R * Vector3d::UnitZ();
    const Vector3d dir = R * Vector3d(1, 1, 0).normalized();
    auto sp = scenes::makeSpheres({R * Vector3d(0.5, 0.5, r - delta) + pose.position}, r);
    const int steps = int(3.0 * std::sqrt(2.0) / 0.5 / dt);
    for (int k = 0; k < steps; ++k) {
      scenes::clearForces(sp);
      sp.state.velocity[0] = pose.velocity + 0.5 * dir;
      coupling.apply(pose, sp.model, sp.state, dt);
      ASSERT_EQ(coupling.contacts().size(), 1u) << plate.name << " step " << k;
      const Vector3d f = sp.state.force[0];
      EXPECT_LT(std::abs(f.dot(n) - kK * delta), 1e-3 * kK * delta) << plate.name << " " << k;
      if (k > 30) {  // K_s v dt = 950 N per step: at the Coulomb cap (19 kN) after 20 steps
        EXPECT_NEAR((f - f.dot(n) * n + mu * kK * delta * dir).norm(), 0.0, 1e-6 * kK * delta)
            << plate.name << " " << k;
      }
      sp.state.position[0] += sp.state.velocity[0] * dt;
      pose.position += pose.velocity * dt;
    }
  }
}

}  // namespace
}  // namespace icedem::coupling
