// Hydrostatics and particulars against closed-form values.
#include "icedem/ship/particulars.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/ship/hull_loader.hpp"
#include "test_meshes.hpp"

namespace icedem::ship {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Box barge L x B x D at draught T: V = L B T, A_wp = L B, B = (x_c, y_c, keel + T/2),
// L_wl = L, B_wl = B, no bow (bow length 0, midbody L, blunt entrance 90 deg, vertical
// stem 90 deg). Exact for the polyhedron: 1e-9 relative.
TEST(Particulars, BoxBargeExactAtSeveralDraughts) {
  const double L = 60.0, B = 12.0, D = 5.0, z0 = -1.7, x0 = 3.25, y0 = -0.5;
  const TriangleMesh box = testing::boxBarge(L, B, D, z0, x0, y0, {0.0, 0.5, 1.0});
  for (double T : {0.3 * D, 0.5 * D /* a ring of vertices */, 0.77 * D, D /* deck awash */}) {
    SCOPED_TRACE("draught " + std::to_string(T));
    const Particulars p = computeParticulars(box, T, 1025.0);
    const double tol = 1e-9;
    EXPECT_NEAR(p.displacement_volume, L * B * T, tol * L * B * T);
    EXPECT_NEAR(p.displacement_mass, 1025.0 * L * B * T, tol * 1025.0 * L * B * T);
    EXPECT_NEAR(p.waterplane_area, L * B, tol * L * B);
    EXPECT_NEAR(p.centre_of_buoyancy.x(), x0, tol * L);
    EXPECT_NEAR(p.centre_of_buoyancy.y(), y0, tol * L);
    EXPECT_NEAR(p.centre_of_buoyancy.z(), z0 + T / 2, tol * T);
    EXPECT_NEAR(p.centre_of_flotation.x(), x0, tol * L);
    EXPECT_NEAR(p.length_waterline, L, tol * L);
    EXPECT_NEAR(p.beam_waterline, B, tol * B);
    EXPECT_NEAR(p.depth, D, tol * D);
    EXPECT_EQ(p.draught, T);
    EXPECT_NEAR(p.block_coefficient, 1.0, tol);
    EXPECT_NEAR(p.bow_length, 0.0, tol * L);
    EXPECT_NEAR(p.parallel_midbody_length, L, tol * L);
    EXPECT_NEAR(p.entrance_angle_deg, 90.0, 1e-9);
    EXPECT_NEAR(p.stem_angle_deg, 90.0, 1e-9);
    EXPECT_NEAR(p.flare_angle_deg, 90.0, 1e-9);
    EXPECT_NEAR(p.bow_x, x0 + L / 2, tol * L);
    EXPECT_NEAR(p.stern_x, x0 - L / 2, tol * L);
    EXPECT_TRUE(p.closed);
    EXPECT_EQ(p.triangles, static_cast<int>(box.triangles.size()));
  }
}

// Wedge bow with known angles: phi = 30 deg, alpha = atan(hb / Lb); measured within 0.5 deg
// (the tolerance; for this polyhedron they are exact up to rounding).
TEST(Particulars, WedgeBowAngles) {
  const double hb = 5.0, Lb = 5.0 / std::tan(25.0 / kDeg), T = 4.0;
  const TriangleMesh hull = testing::wedgeBowHull(30.0, hb, Lb, T, 3.0, 30.0);
  const Particulars p = computeParticulars(hull, T);
  EXPECT_NEAR(p.stem_angle_deg, 30.0, 0.5);
  EXPECT_NEAR(p.entrance_angle_deg, 25.0, 0.5);
  EXPECT_NEAR(p.stem_angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(p.entrance_angle_deg, 25.0, 1e-9);
  const double psi = std::atan(std::tan(30.0 / kDeg) / std::sin(25.0 / kDeg)) * kDeg;
  EXPECT_NEAR(p.flare_angle_deg, psi, 1e-9);
  EXPECT_NEAR(p.bow_length, Lb, 1e-9);
  EXPECT_NEAR(p.parallel_midbody_length, 30.0, 1e-9);
  EXPECT_NEAR(p.length_waterline, 30.0 + Lb, 1e-9);
  EXPECT_NEAR(p.beam_waterline, 2 * hb, 1e-9);
  EXPECT_NEAR(p.bow_x, Lb, 1e-9);
  // Waterplane: rectangle + triangle.
  EXPECT_NEAR(p.waterplane_area, 30.0 * 2 * hb + Lb * hb, 1e-9);
}

// A vertical stem: phi = 90 deg, psi = 90 deg whatever alpha.
TEST(Particulars, VerticalStem) {
  const TriangleMesh hull = testing::wedgeBowHull(20.0, 3.0, 6.0, 2.0, 1.0, 90.0);
  const Particulars p = computeParticulars(hull, 2.0);
  EXPECT_NEAR(p.stem_angle_deg, 90.0, 1e-9);
  EXPECT_NEAR(p.entrance_angle_deg, std::atan(3.0 / 6.0) * kDeg, 1e-9);
  EXPECT_NEAR(p.flare_angle_deg, 90.0, 1e-9);
}

// The clipped displacement at draught = depth equals the enclosed volume of the whole mesh.
TEST(Particulars, FullDraughtEqualsEnclosedVolume) {
  const TriangleMesh hull = testing::wedgeBowHull(25.0, 4.0, 9.0, 3.0, 2.0, 35.0);
  const Particulars p = computeParticulars(hull, 5.0);
  EXPECT_NEAR(p.displacement_volume, signedVolume(hull), 1e-9 * signedVolume(hull));
}

TEST(Particulars, NoWaterlineGivesNaN) {
  const Particulars p = computeParticulars(testing::boxBarge(10, 4, 2), 3.0);
  EXPECT_TRUE(std::isnan(p.length_waterline));
  EXPECT_TRUE(std::isnan(p.stem_angle_deg));
}

}  // namespace
}  // namespace icedem::ship

#include <set>

#include "icedem/ship/hull_generator.hpp"

namespace icedem::ship {
namespace {

/// Area of the horizontal section at z0 by Green's theorem over the oriented intersection
/// segments (each directed by z x n of its outward triangle so the interior is on its left).
double sectionArea(const TriangleMesh& m, double z0) {
  double twice = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d& b = m.vertices[t[1]];
    const Eigen::Vector3d& c = m.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    Eigen::Vector3d pts[2];
    int k = 0;
    for (int i = 0; i < 3 && k < 2; ++i) {
      const Eigen::Vector3d& p = m.vertices[t[i]];
      const Eigen::Vector3d& q = m.vertices[t[(i + 1) % 3]];
      if ((p.z() < z0) != (q.z() < z0)) pts[k++] = p + (z0 - p.z()) / (q.z() - p.z()) * (q - p);
    }
    if (k < 2) continue;
    const Eigen::Vector3d d = pts[1] - pts[0];
    if (d.x() * -n.y() + d.y() * n.x() < 0.0) std::swap(pts[0], pts[1]);
    twice += pts[0].x() * pts[1].y() - pts[1].x() * pts[0].y();
  }
  return 0.5 * twice;
}

// An independent route to the hydrostatics of the generated hull: the section area A(z) of a
// polyhedron is quadratic in z between vertex levels, so Simpson's rule per level interval
// gives V = int A dz and V z_B = int z A dz exactly (cubic integrand). The flat bottom makes
// A jump at the keel: its value is taken 1e-9 m above.
TEST(Particulars, GeneratedHullAgreesWithSimpsonOverSections) {
  const IcebreakerDesign d;
  const TriangleMesh m = generateIcebreakerHull(d);
  std::set<double> levels;
  for (const auto& v : m.vertices)
    if (v.z() <= 0.0) levels.insert(v.z());
  double vol = 0.0, mz = 0.0;
  for (auto it = levels.begin(); std::next(it) != levels.end(); ++it) {
    const double z0 = *it, z1 = *std::next(it), zm = 0.5 * (z0 + z1), h = z1 - z0;
    const double a0 = sectionArea(m, it == levels.begin() ? z0 + 1e-9 : z0);
    const double am = sectionArea(m, zm), a1 = sectionArea(m, z1 - 1e-12);
    vol += h / 6.0 * (a0 + 4.0 * am + a1);
    mz += h / 6.0 * (z0 * a0 + 4.0 * zm * am + z1 * a1);
  }
  const Particulars p = computeParticulars(m, d.draught);
  EXPECT_NEAR(p.displacement_volume, vol, 1e-7 * vol);
  EXPECT_NEAR(p.centre_of_buoyancy.z(), mz / vol, 1e-7 * d.draught);
  EXPECT_NEAR(p.waterplane_area, sectionArea(m, -1e-12), 1e-7 * p.waterplane_area);
}

}  // namespace
}  // namespace icedem::ship
