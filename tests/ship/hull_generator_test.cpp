// The parametric icebreaker hull and the committed Snow Dragon asset.
#include "icedem/ship/hull_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>

#include "icedem/ship/hull_loader.hpp"
#include "icedem/ship/particulars.hpp"

namespace icedem::ship {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Paper §2.2: 1430 triangles, 763 nodes. A closed genus-0 mesh has T = 2 V - 4, which the
// paper's pair does not satisfy (its mesh is probably open at the deck), so "near" is
// within 5 % of each.
TEST(HullGenerator, SnowDragonClosedOutwardAndNearThePapersCounts) {
  const IcebreakerDesign d;
  const TriangleMesh m = generateIcebreakerHull(d);
  EXPECT_EQ(m.triangles.size(), 2 * m.vertices.size() - 4);
  EXPECT_NEAR(double(m.triangles.size()), 1430.0, 0.05 * 1430.0);
  EXPECT_NEAR(double(m.vertices.size()), 763.0, 0.05 * 763.0);
  EXPECT_EQ(countBoundaryEdges(m), 0);
  EXPECT_GT(signedVolume(m), 0.0);
  // The loader's checks find nothing to fix and leave it in place.
  MeshOptions opt;
  opt.draught = d.draught;
  const LoadedHull h = prepareHull(m, opt, "generated");
  EXPECT_TRUE(h.report.closed);
  EXPECT_TRUE(h.report.warnings.empty());
  EXPECT_EQ(h.report.flipped_triangles, 0);
  EXPECT_FALSE(h.report.inverted);
  EXPECT_EQ(h.report.components, 1);
  EXPECT_LT(h.report.offset.norm(), 1e-9);
}

// The surface is its own mirror image about y = 0: the side triangles exactly, the flat
// bottom and deck as planar polygons (their strip triangulation is not mirrored), so the
// centre of buoyancy and of flotation lie on the centreline.
TEST(HullGenerator, MirrorSymmetric) {
  const TriangleMesh m = generateIcebreakerHull({});
  auto key = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    std::array<std::array<double, 3>, 3> t = {
        {{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()}}};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::set<std::array<std::array<double, 3>, 3>> tris, mirrored;
  const Eigen::Vector3d flip(1.0, -1.0, 1.0);
  for (const auto& t : m.triangles) {
    const auto& a = m.vertices[t[0]];
    const auto& b = m.vertices[t[1]];
    const auto& c = m.vertices[t[2]];
    if (a.z() == b.z() && b.z() == c.z()) continue;  // bottom or deck
    tris.insert(key(a, b, c));
    mirrored.insert(key(a.cwiseProduct(flip), b.cwiseProduct(flip), c.cwiseProduct(flip)));
  }
  EXPECT_EQ(tris, mirrored);
  const Particulars p = computeParticulars(m, 9.0);
  EXPECT_NEAR(p.centre_of_buoyancy.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.centre_of_flotation.y(), 0.0, 1e-9);
}

// Measured particulars equal the design inputs. Lengths and angles are exact for the
// polyhedron by construction (the waterline is a ring of vertices, the entrance wedge
// reaches past B/4, the stem is straight): tolerance 1e-9 m, 1e-9 deg.
void expectParticularsMatchDesign(const IcebreakerDesign& d) {
  const TriangleMesh m = generateIcebreakerHull(d);
  const Particulars p = computeParticulars(m, d.draught);
  const double tol = 1e-9 * d.length;
  EXPECT_NEAR(p.length_waterline, d.length, tol);
  EXPECT_NEAR(p.beam_waterline, d.beam, tol);
  EXPECT_NEAR(p.depth, d.depth, tol);
  EXPECT_NEAR(p.waterline_z, 0.0, tol);
  EXPECT_NEAR(p.bow_x, 0.5 * d.length, tol);
  EXPECT_NEAR(p.bow_length, d.bow_length, tol);
  EXPECT_NEAR(p.parallel_midbody_length, d.parallel_midbody_length, tol);
  EXPECT_NEAR(p.stem_angle_deg, d.stem_angle_deg, 1e-9);
  EXPECT_NEAR(p.entrance_angle_deg, d.entrance_angle_deg, 1e-9);
  const double psi =
      std::atan(std::tan(d.stem_angle_deg / kDeg) / std::sin(d.entrance_angle_deg / kDeg)) * kDeg;
  EXPECT_NEAR(p.flare_angle_deg, psi, 1e-9);
  // Consistency of the clipping: at draught = depth the displacement is the whole volume.
  const Particulars full = computeParticulars(m, d.depth);
  EXPECT_NEAR(full.displacement_volume, signedVolume(m), 1e-9 * signedVolume(m));
  // The displaced volume lies between the inscribed and circumscribed simple solids:
  // below L B T, above the midbody box plus the two wedge-ish ends' lower bound.
  EXPECT_LT(p.displacement_volume, d.length * d.beam * d.draught);
  EXPECT_GT(p.displacement_volume,
            d.parallel_midbody_length *
                (d.beam * d.draught - (4.0 - std::numbers::pi) * d.bilge_radius * d.bilge_radius));
}

TEST(HullGenerator, SnowDragonParticularsEqualDesign) {
  expectParticularsMatchDesign({});
}

TEST(HullGenerator, OtherDesignsToo) {
  IcebreakerDesign d;
  d.stem_angle_deg = 20.0;
  d.entrance_angle_deg = 40.0;
  d.bow_length = 55.0;
  d.parallel_midbody_length = 60.0;
  expectParticularsMatchDesign(d);
  expectParticularsMatchDesign(scaled(IcebreakerDesign{}, 0.25));
  expectParticularsMatchDesign(refined(IcebreakerDesign{}, 0.5));
}

TEST(HullGenerator, ScaledDemoHull) {
  const IcebreakerDesign d = scaled(IcebreakerDesign{}, 0.25);
  EXPECT_DOUBLE_EQ(d.length, 40.0);
  EXPECT_DOUBLE_EQ(d.beam, 6.75);
  EXPECT_DOUBLE_EQ(d.depth, 3.5);
  EXPECT_DOUBLE_EQ(d.draught, 2.25);
  const double v1 = computeParticulars(generateIcebreakerHull({}), 9.0).displacement_volume;
  const double v4 = computeParticulars(generateIcebreakerHull(d), 2.25).displacement_volume;
  EXPECT_NEAR(v4, v1 / 64.0, 1e-9 * v1);
}

TEST(HullGenerator, InconsistentDesignsRefused) {
  IcebreakerDesign d;
  d.bow_length = 120.0;  // + 50 m midbody > 160 m
  EXPECT_THROW(generateIcebreakerHull(d), std::invalid_argument);
  d = {};
  d.entrance_angle_deg = 8.0;  // cannot reach 13.5 m half-beam in 70 m with a fine wedge
  EXPECT_THROW(generateIcebreakerHull(d), std::invalid_argument);
  d = {};
  d.stem_angle_deg = 5.0;  // stem line would run 100 m aft at the keel
  EXPECT_THROW(generateIcebreakerHull(d), std::invalid_argument);
  d = {};
  d.draught = 15.0;
  EXPECT_THROW(generateIcebreakerHull(d), std::invalid_argument);
}

// The committed assets are the generator's output (regenerate with scripts/hull_assets.sh).
TEST(HullAssets, CommittedSnowDragonMatchesGenerator) {
  const std::filesystem::path dir = std::filesystem::path(ICEDEM_SOURCE_DIR) / "assets/hulls";
  const TriangleMesh gen = generateIcebreakerHull({});
  const Particulars pg = computeParticulars(gen, 9.0);
  MeshOptions opt;
  opt.draught = 9.0;
  for (const char* file : {"snow_dragon.obj", "snow_dragon.stl"}) {
    SCOPED_TRACE(file);
    const LoadedHull h = loadHull(dir / file, opt);
    EXPECT_EQ(h.mesh.triangles.size(), gen.triangles.size());
    EXPECT_EQ(h.mesh.vertices.size(), gen.vertices.size());
    EXPECT_TRUE(h.report.warnings.empty());
    const Particulars p = computeParticulars(h.mesh, 9.0);
    // assimp reads float32 (binary STL is float32 anyway): ~1e-5 m at 160 m, so lengths and
    // volume to 1e-6 relative, angles (from short waterline segments) to 1e-3 deg.
    EXPECT_NEAR(p.length_waterline, pg.length_waterline, 1e-6 * 160);
    EXPECT_NEAR(p.bow_length, pg.bow_length, 1e-6 * 160);
    EXPECT_NEAR(p.displacement_volume, pg.displacement_volume, 1e-6 * pg.displacement_volume);
    EXPECT_NEAR(p.stem_angle_deg, pg.stem_angle_deg, 1e-3);
    EXPECT_NEAR(p.entrance_angle_deg, pg.entrance_angle_deg, 1e-3);
  }
  MeshOptions demo;
  demo.draught = 2.25;
  const LoadedHull h = loadHull(dir / "demo_icebreaker.obj", demo);
  const Particulars p = computeParticulars(h.mesh, 2.25);
  EXPECT_NEAR(p.length_waterline, 40.0, 1e-6 * 40);
  EXPECT_NEAR(p.beam_waterline, 6.75, 1e-6 * 40);
  EXPECT_NEAR(p.bow_length, 17.5, 1e-6 * 40);
  const LoadedHull box = loadHull(dir / "box_barge.obj", demo);
  EXPECT_TRUE(box.report.closed);
}

}  // namespace
}  // namespace icedem::ship
