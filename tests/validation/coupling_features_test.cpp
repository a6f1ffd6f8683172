// Coupling validation: convex edge and vertex of a box, concave 90° crease, Newton's third law
// every step, and a brute-force closest-feature oracle on random sphere/mesh configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "icedem/coupling/hull_coupling.hpp"
#include "scenes.hpp"

namespace icedem::coupling {
namespace {

using Eigen::Vector3d;

constexpr double kK = 3.8e7;  // N/m

ice::ContactLaw law() {
  ice::ContactLaw l;
  l.normal_stiffness = kK;
  l.friction = 0.1;
  l.restitution = 0.3;
  return l;
}

ship::Pose somePose() {
  ship::Pose pose;
  pose.position = Vector3d(-5.0, 1.0, 2.0);
  pose.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Vector3d(0.3, -1, 0.7).normalized()));
  return pose;
}

// Sphere against the convex edge x = 1, z = 1 of the box [-1, 1]^3 (welded and as an STL
// soup): one Edge contact, force K (r - d) along the line from the edge point to the centre.
TEST(CouplingFeatures, ConvexBoxEdge) {
  const double r = 0.3;
  const ship::Pose pose = somePose();
  for (const bool soup : {false, true}) {
    HullIceCoupling coupling(scenes::box(1, 1, 1, soup), law(), 0.0);
    for (int k = 0; k < 200; ++k) {
      const double phi = (k + 0.5) / 200.0 * M_PI / 2;  // open quadrant between the faces
      const double d = 0.05 + 0.2 * (k % 7) / 6.0;
      const double y = -0.8 + 1.6 * ((k * 37) % 200) / 200.0;
      const Vector3d q_body(1, y, 1);
      const Vector3d u_body(std::cos(phi), 0, std::sin(phi));
      const Vector3d c = pose.orientation * (q_body + d * u_body) + pose.position;
      auto s = scenes::makeSpheres({c}, r);
      coupling.apply(pose, s.model, s.state, 1e-5);
      ASSERT_EQ(coupling.contacts().size(), 1u) << "phi " << phi << " soup " << soup;
      EXPECT_EQ(coupling.contacts()[0].feature, Feature::Edge);
      const Vector3d expected = kK * (r - d) * (pose.orientation * u_body);
      EXPECT_NEAR((s.state.force[0] - expected).norm(), 0.0, 1e-9 * expected.norm()) << phi;
      EXPECT_NEAR(
          (coupling.contacts()[0].point - (pose.orientation * q_body + pose.position)).norm(), 0.0,
          1e-12);
    }
  }
}

// Sphere against the convex corner (1, 1, 1): one Vertex contact along the corner->centre line.
TEST(CouplingFeatures, ConvexBoxVertex) {
  const double r = 0.3;
  const ship::Pose pose = somePose();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  for (const bool soup : {false, true}) {
    HullIceCoupling coupling(scenes::box(1, 1, 1, soup), law(), 0.0);
    for (int k = 0; k < 200; ++k) {
      const Vector3d dir_body = Vector3d(u(rng), u(rng), u(rng)).normalized();  // open octant
      const double d = 0.02 + 0.25 * u(rng);
      const Vector3d corner = pose.orientation * Vector3d(1, 1, 1) + pose.position;
      const Vector3d dir = pose.orientation * dir_body;
      auto s = scenes::makeSpheres({corner + d * dir}, r);
      coupling.apply(pose, s.model, s.state, 1e-5);
      ASSERT_EQ(coupling.contacts().size(), 1u) << dir_body.transpose();
      EXPECT_EQ(coupling.contacts()[0].feature, Feature::Vertex);
      EXPECT_NEAR((s.state.force[0] - kK * (r - d) * dir).norm(), 0.0, 1e-9 * kK * (r - d));
    }
  }
}

// Sphere in a concave 90° crease touching both faces: two Face contacts, total force the vector
// sum K (r - b) e_z + K (r - a) e_y of the two analytic plane contacts.
TEST(CouplingFeatures, ConcaveCreaseGivesTwoContacts) {
  const double r = 0.3;
  const ship::Pose pose = somePose();
  HullIceCoupling coupling(scenes::crease(2.0, 2.0, 4), law(), 0.0);
  for (const double x : {0.0, 0.37, -1.0, 1.5}) {  // x = 0, -1: on tessellation vertex lines
    for (const auto& [a, b] : {std::pair{0.25, 0.25}, {0.29, 0.1}, {0.12, 0.2}}) {
      const Vector3d c = pose.orientation * Vector3d(x, a, b) + pose.position;
      auto s = scenes::makeSpheres({c}, r);
      const auto load = coupling.apply(pose, s.model, s.state, 1e-5);
      ASSERT_EQ(coupling.contacts().size(), 2u) << x << " " << a << " " << b;
      // The two analytic foot points; on a tessellation line the same point is an Edge
      // point of the coplanar triangles (still one contact each).
      const Vector3d floor = pose.orientation * Vector3d(x, a, 0) + pose.position;
      const Vector3d wall = pose.orientation * Vector3d(x, 0, b) + pose.position;
      for (const auto& rec : coupling.contacts()) {
        EXPECT_NE(rec.feature, Feature::Vertex);
        EXPECT_LT(std::min((rec.point - floor).norm(), (rec.point - wall).norm()), 1e-9);
      }
      const Vector3d expected = pose.orientation * Vector3d(0, kK * (r - a), kK * (r - b));
      EXPECT_NEAR((s.state.force[0] - expected).norm(), 0.0, 1e-9 * expected.norm());
      EXPECT_NEAR((load.force + expected).norm(), 0.0, 1e-9 * expected.norm());
    }
  }
}

// Newton's third law each step of a dynamic many-sphere run over a moving, turning hull:
// Σ f_i = -F_hull and Σ [(x_i - x_ref) × f_i + τ_i] = -M_hull, to round-off.
TEST(CouplingFeatures, NewtonsThirdLawEveryStep) {
  const auto mesh = scenes::heightField(10, 5.0, 0.3, 9);
  HullIceCoupling coupling(mesh, law(), 0.05);
  coupling.setThreads(2);
  coupling.setParallelThreshold(1);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> c;
  for (int i = 0; i < 600; ++i) c.emplace_back(5 * u(rng), 5 * u(rng), 0.1 + 0.6 * u(rng));
  auto s = scenes::makeSpheres(c, 0.3);
  for (auto& v : s.state.velocity) v = Vector3d(u(rng) - 0.5, u(rng) - 0.5, -0.5 * u(rng));
  for (auto& w : s.state.angular_velocity) w = 2.0 * Vector3d(u(rng), u(rng), u(rng));
  ship::Pose pose;
  pose.velocity = Vector3d(0.5, 0.1, 0.0);
  pose.angular_velocity = Vector3d(0.01, 0.0, 0.05);
  const double dt = 2e-4;
  int touching = 0;
  for (int step = 0; step < 200; ++step) {
    scenes::clearForces(s);
    const auto load = coupling.apply(pose, s.model, s.state, dt);
    Vector3d sum_f = Vector3d::Zero(), sum_m = Vector3d::Zero();
    double scale = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      sum_f += s.state.force[i];
      sum_m += (s.state.position[i] - pose.position).cross(s.state.force[i]) + s.state.torque[i];
      scale = std::max(scale, s.state.force[i].norm());
    }
    touching += load.contacts;
    EXPECT_LE((sum_f + load.force).norm(), 1e-12 * scale * c.size()) << step;
    EXPECT_LE((sum_m + load.moment).norm(), 1e-11 * scale * c.size() * 10.0) << step;
    for (std::size_t i = 0; i < c.size(); ++i) {
      s.state.velocity[i] += s.state.force[i] * s.model.inv_mass[i] * dt;
      s.state.position[i] += s.state.velocity[i] * dt;
    }
    pose.position += pose.velocity * dt;
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(pose.angular_velocity.norm() * dt,
                                                            pose.angular_velocity.normalized())) *
                       pose.orientation;
  }
  EXPECT_GT(touching, 5000);
}

// ---- brute-force oracle ----
// Independent definition of "a touching feature": a local minimum of the distance from the
// centre over the surface, found with directional derivatives over ALL triangles (no BVH, no
// closest-point regions): a face point is the plane projection inside the triangle; an edge
// point q (interior of the segment) is a minimum iff (c - q)·u <= 0 for the in-plane inward
// direction u of every incident triangle; a vertex V iff (c - V)·e <= 0 for both edge
// directions e of every incident triangle at V.
struct OracleContact {
  FeatureKey key;
  double distance;
};

std::vector<OracleContact> oracle(const std::vector<Vector3d>& v,
                                  const std::vector<std::array<std::uint32_t, 3>>& tris,
                                  const Vector3d& c, double r) {
  std::vector<OracleContact> out;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
  std::map<std::uint32_t, std::vector<std::uint32_t>> corners;
  for (std::uint32_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto a = tris[t][k], b = tris[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
      corners[a].push_back(t);
    }
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    const Vector3d &a = v[tris[t][0]], &b = v[tris[t][1]], &cc = v[tris[t][2]];
    const Vector3d n = (b - a).cross(cc - a).normalized();
    const Vector3d p = c - n * n.dot(c - a);
    const bool inside = (b - a).cross(p - a).dot(n) > 0 && (cc - b).cross(p - b).dot(n) > 0 &&
                        (a - cc).cross(p - cc).dot(n) > 0;
    if (inside && (c - p).norm() < r) out.push_back({{Feature::Face, t, 0}, (c - p).norm()});
  }
  for (const auto& [e, inc] : edges) {
    const Vector3d &a = v[e.first], &b = v[e.second];
    const double s = (c - a).dot(b - a) / (b - a).squaredNorm();
    if (s <= 0 || s >= 1) continue;
    const Vector3d q = a + s * (b - a);
    if ((c - q).norm() >= r) continue;
    bool minimum = true;
    for (const auto t : inc) {
      std::uint32_t o = 0;
      for (int k = 0; k < 3; ++k)
        if (tris[t][k] != e.first && tris[t][k] != e.second) o = tris[t][k];
      const Vector3d ab = (b - a).normalized();
      Vector3d u = v[o] - a;
      u -= ab * ab.dot(u);
      if ((c - q).dot(u) > 0) minimum = false;
    }
    if (minimum) out.push_back({{Feature::Edge, e.first, e.second}, (c - q).norm()});
  }
  for (const auto& [i, inc] : corners) {
    if ((c - v[i]).norm() >= r) continue;
    bool minimum = true;
    for (const auto t : inc)
      for (int k = 0; k < 3; ++k)
        if (tris[t][k] != i && (c - v[i]).dot(v[tris[t][k]] - v[i]) > 0) minimum = false;
    if (minimum) out.push_back({{Feature::Vertex, i, 0}, (c - v[i]).norm()});
  }
  return out;
}

void compareWithOracle(const ship::TriangleMesh& mesh, const ship::Pose& pose,
                       const std::vector<Vector3d>& body_centres, std::mt19937_64& rng,
                       int& features) {
  HullIceCoupling coupling(mesh, law(), 0.1);
  std::uniform_real_distribution<double> ur(0.1, 0.8);
  std::vector<Vector3d> world(mesh.vertices.size());
  for (std::size_t i = 0; i < world.size(); ++i)
    world[i] = pose.orientation * mesh.vertices[i] + pose.position;
  for (const auto& cb : body_centres) {
    const double r = ur(rng);
    const Vector3d c = pose.orientation * cb + pose.position;
    auto s = scenes::makeSpheres({c}, r);
    coupling.apply(pose, s.model, s.state, 1e-5);
    auto expected = oracle(world, mesh.triangles, c, r);
    ASSERT_EQ(coupling.contacts().size(), expected.size())
        << "centre " << cb.transpose() << " r " << r;
    for (const auto& rec : coupling.contacts()) {
      bool found = false;
      for (const auto& e : expected)
        if (e.key == rec.key) {
          found = true;
          EXPECT_NEAR((c - rec.point).norm(), e.distance, 1e-9);
        }
      EXPECT_TRUE(found) << "feature " << int(rec.key.kind) << " " << rec.key.a << " " << rec.key.b
                         << " centre " << cb.transpose() << " r " << r;
      ++features;
    }
  }
  EXPECT_EQ(coupling.times().overflows, 0);
}

TEST(CouplingFeatures, MatchesBruteForceOracleOnRandomConfigurations) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int features = 0;
  // Random height fields (convex and concave edges/vertices), centres above the surface band.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto mesh = scenes::heightField(12, 6.0, 0.4, seed);
    std::vector<Vector3d> centres;
    for (int k = 0; k < 700; ++k)
      centres.emplace_back(0.5 + 5 * u(rng), 0.5 + 5 * u(rng), -0.3 + 1.2 * u(rng));
    compareWithOracle(mesh, somePose(), centres, rng, features);
  }
  // Wedge-bow hull: stem, shoulders, keel and deck edges, fans at the bottom and deck.
  const auto hull = scenes::wedgeHull(16.0, 2.7, 0.9, 1.4, 4.0, 0.35);
  std::vector<Vector3d> centres;
  for (int k = 0; k < 1500; ++k)
    centres.emplace_back(-9 + 18 * u(rng), -2.0 + 4.0 * u(rng), -1.5 + 2.5 * u(rng));
  compareWithOracle(hull, somePose(), centres, rng, features);
  EXPECT_GT(features, 1500);
  std::printf("oracle: %d features matched\n", features);
}

}  // namespace
}  // namespace icedem::coupling
