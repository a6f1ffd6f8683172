// Mesh loading, unit/axis conversion and checks.
#include "icedem/ship/hull_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "icedem/ship/mesh_io.hpp"
#include "icedem/ship/particulars.hpp"
#include "test_meshes.hpp"

namespace icedem::ship {
namespace {

namespace fs = std::filesystem;

/// Wedge-bow hull with dyadic coordinates (cot phi = 2), exact in float32 and in mm.
TriangleMesh dyadicHull() {
  std::vector<std::vector<Eigen::Vector3d>> rings;
  for (double z : {-4.0, 0.0, 2.0})
    rings.push_back({{-24.0, -3.5, z},
                     {0.0, -3.5, z},
                     {8.0 + 2.0 * z, 0.0, z},
                     {0.0, 3.5, z},
                     {-24.0, 3.5, z}});
  return testing::fromRings(rings);
}

/// File coordinates of a body-frame mesh for the given up / forward axes, times `scale`.
TriangleMesh transformed(TriangleMesh m, double scale, const std::string& up,
                         const std::string& forward) {
  for (auto& v : m.vertices) {
    if (up == "y" && forward == "x") v = Eigen::Vector3d(v.x(), v.z(), -v.y());
    // forward = -y, up = z: body y = z x (-y) = +x, so file = (y, -x, z).
    if (up == "z" && forward == "-y") v = Eigen::Vector3d(v.y(), -v.x(), v.z());
    v *= scale;
  }
  return m;
}

std::vector<Eigen::Vector3d> sortedVertices(const TriangleMesh& m) {
  auto v = m.vertices;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return v;
}

/// Triangles as sorted triples of positions, sorted: compares connectivity across formats.
std::vector<std::array<double, 9>> sortedTriangles(const TriangleMesh& m) {
  std::vector<std::array<double, 9>> out;
  for (const auto& t : m.triangles) {
    std::array<Eigen::Vector3d, 3> p = {m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
    // Rotate so the smallest vertex is first, keeping the winding.
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::lexicographical_compare(p[i].data(), p[i].data() + 3, p[k].data(), p[k].data() + 3))
        k = i;
    std::array<double, 9> a{};
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c) a[3 * i + c] = p[(k + i) % 3][c];
    out.push_back(a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(HullLoader, FormatsUnitsAndAxesGiveTheSameBodyGeometry) {
  const auto dir = testing::tempDir("variants");
  const TriangleMesh body = dyadicHull();
  struct Variant {
    std::string file, units, up, forward;
    double scale;
    int format;  // 0 OBJ, 1 binary STL, 2 ASCII STL
  };
  // Coordinates are dyadic: exact in assimp's float32 (ai_real) and in binary STL.
  const std::vector<Variant> variants = {
      {"m_zup.obj", "m", "z", "x", 1.0, 0},           {"m_zup_bin.stl", "m", "z", "x", 1.0, 1},
      {"m_zup_asc.stl", "m", "z", "x", 1.0, 2},       {"mm_zup.obj", "mm", "z", "x", 1000.0, 0},
      {"m_yup.obj", "m", "y", "x", 1.0, 0},           {"mm_yup_bin.stl", "mm", "y", "x", 1000.0, 1},
      {"cm_zup_fwd-y.obj", "cm", "z", "-y", 100.0, 0}};
  std::vector<LoadedHull> loaded;
  for (const auto& v : variants) {
    const TriangleMesh file_mesh = transformed(body, v.scale, v.up, v.forward);
    const fs::path path = dir / v.file;
    if (v.format == 0) writeObj(file_mesh, path);
    if (v.format == 1) writeStlBinary(file_mesh, path);
    if (v.format == 2) writeStlAscii(file_mesh, path);
    MeshOptions opt;
    opt.units = v.units;
    opt.up_axis = v.up;
    opt.forward_axis = v.forward;
    opt.draught = 4.0;
    loaded.push_back(loadHull(path, opt));
    EXPECT_TRUE(loaded.back().report.warnings.empty()) << v.file;
  }
  const auto ref_v = sortedVertices(loaded[0].mesh);
  const auto ref_t = sortedTriangles(loaded[0].mesh);
  ASSERT_EQ(ref_v.size(), body.vertices.size());
  // Placed body frame: waterline length 32 from -24 to 8 -> midship at x = -8.
  EXPECT_NEAR(loaded[0].report.offset.x(), 8.0, 1e-12);
  for (std::size_t k = 1; k < loaded.size(); ++k) {
    SCOPED_TRACE(variants[k].file);
    const auto v = sortedVertices(loaded[k].mesh);
    const auto t = sortedTriangles(loaded[k].mesh);
    ASSERT_EQ(v.size(), ref_v.size());
    ASSERT_EQ(t.size(), ref_t.size());
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LT((v[i] - ref_v[i]).norm(), 1e-9);
    for (std::size_t i = 0; i < t.size(); ++i)
      for (int c = 0; c < 9; ++c) EXPECT_NEAR(t[i][c], ref_t[i][c], 1e-9);
  }
}

// assimp 5.2 (Debian) reads coordinates as float32: non-dyadic values (here feet and inches)
// come back within float rounding, 1e-7 relative; tolerance 1e-6 of the hull size.
TEST(HullLoader, FeetAndInchesWithinFloat32Rounding) {
  const auto dir = testing::tempDir("imperial");
  const TriangleMesh body = dyadicHull();
  MeshOptions opt;
  opt.draught = 4.0;
  const auto ref = sortedVertices(prepareHull(body, opt, "ref").mesh);
  for (const std::string units : {"ft", "in"}) {
    writeObj(transformed(body, 1.0 / unitScale(units), "z", "x"), dir / (units + ".obj"));
    opt.units = units;
    const auto v = sortedVertices(loadHull(dir / (units + ".obj"), opt).mesh);
    ASSERT_EQ(v.size(), ref.size());
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LT((v[i] - ref[i]).norm(), 1e-6 * 32.0);
  }
}

TEST(HullLoader, PlacesKeelMidshipAndCentreline) {
  const TriangleMesh box = testing::boxBarge(40.0, 10.0, 6.0, 2.0, 100.0, -7.0);
  MeshOptions opt;
  opt.draught = 2.5;
  const LoadedHull h = prepareHull(box, opt, "box");
  const Particulars p = computeParticulars(h.mesh, opt.draught);
  EXPECT_NEAR(p.waterline_z, 0.0, 1e-12);
  EXPECT_NEAR(p.bow_x, 20.0, 1e-12);
  EXPECT_NEAR(p.stern_x, -20.0, 1e-12);
  EXPECT_NEAR(p.centre_of_buoyancy.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.centre_of_buoyancy.z(), -1.25, 1e-12);
  EXPECT_TRUE(h.report.closed);
  EXPECT_EQ(h.report.boundary_edges, 0);
}

TEST(HullLoader, OpenMeshRefusedWithBoundaryEdgeCount) {
  TriangleMesh box = testing::boxBarge(10.0, 4.0, 2.0);
  // The last two triangles are one deck triangle each of the fan; removing one deck fan
  // triangle opens a 3-edge hole; removing a whole side quad (2 triangles) a 4-edge hole.
  TriangleMesh one = box;
  one.triangles.pop_back();
  try {
    prepareHull(one, {}, "open.obj");
    FAIL() << "open mesh accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.report().boundary_edges, 3);
    EXPECT_EQ(e.report().holes, 1);
    EXPECT_NE(std::string(e.what()).find("open.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("3 boundary edges"), std::string::npos) << e.what();
  }
  TriangleMesh two = box;
  two.triangles.erase(two.triangles.begin(), two.triangles.begin() + 2);  // one side quad
  two.triangles.pop_back();                                               // and a deck triangle
  try {
    prepareHull(two, {}, "open2.obj");
    FAIL() << "open mesh accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.report().boundary_edges, 4 + 3);
    EXPECT_EQ(e.report().holes, 2);
  }
}

TEST(HullLoader, FlippedWindingFixed) {
  const TriangleMesh ref = testing::wedgeBowHull(20.0, 3.0, 6.0, 2.0, 1.0, 30.0);
  TriangleMesh bad = ref;
  for (int k : {0, 5, 11}) std::swap(bad.triangles[k][1], bad.triangles[k][2]);
  MeshOptions opt;
  opt.draught = 2.0;
  const LoadedHull h = prepareHull(bad, opt, "flipped");
  EXPECT_EQ(h.report.flipped_triangles, 3);
  EXPECT_FALSE(h.report.inverted);
  EXPECT_EQ(h.report.warnings.size(), 1u);
  EXPECT_NEAR(signedVolume(h.mesh), signedVolume(ref), 1e-9 * signedVolume(ref));
  EXPECT_EQ(countBoundaryEdges(h.mesh), 0);
}

TEST(HullLoader, InvertedNormalsFlipped) {
  TriangleMesh bad = testing::wedgeBowHull(20.0, 3.0, 6.0, 2.0, 1.0, 30.0);
  const double v = signedVolume(bad);
  for (auto& t : bad.triangles) std::swap(t[1], t[2]);
  ASSERT_LT(signedVolume(bad), 0.0);
  MeshOptions opt;
  opt.draught = 2.0;
  const LoadedHull h = prepareHull(bad, opt, "inverted");
  EXPECT_TRUE(h.report.inverted);
  EXPECT_EQ(h.report.flipped_triangles, 0);
  EXPECT_NEAR(signedVolume(h.mesh), v, 1e-9 * v);
}

TEST(HullLoader, DegenerateAndDuplicateTrianglesRemoved) {
  TriangleMesh m = testing::boxBarge(10.0, 4.0, 2.0);
  const auto n = static_cast<std::uint32_t>(m.vertices.size());
  const auto original = m.triangles.size();
  m.vertices.push_back(m.vertices[0]);    // same position as vertex 0: welded
  m.triangles.push_back({0, 0, 1});       // repeated index
  m.triangles.push_back({n, 0, 1});       // repeated after welding
  m.triangles.push_back(m.triangles[3]);  // duplicate
  m.triangles.push_back({m.triangles[4][1], m.triangles[4][2], m.triangles[4][0]});  // rotated dup
  MeshOptions opt;
  opt.draught = 1.0;
  const LoadedHull h = prepareHull(m, opt, "dirty");
  EXPECT_EQ(h.report.degenerate_removed, 2);
  EXPECT_EQ(h.report.duplicates_removed, 2);
  EXPECT_EQ(h.report.welded_vertices, 1);
  EXPECT_EQ(h.mesh.triangles.size(), original);
  EXPECT_EQ(h.mesh.vertices.size(), static_cast<std::size_t>(n));
  EXPECT_TRUE(h.report.closed);
  EXPECT_EQ(h.report.warnings.size(), 2u);
}

TEST(HullLoader, NaNCoordinatesRefused) {
  TriangleMesh m = testing::boxBarge(10.0, 4.0, 2.0);
  m.vertices[2].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    prepareHull(m, {}, "nan.obj");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
  m.vertices[2].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(prepareHull(m, {}, "inf.obj"), MeshError);
}

TEST(HullLoader, NaNInObjFileRefused) {
  const auto dir = testing::tempDir("nanobj");
  std::ofstream(dir / "nan.obj") << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\n"
                                    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  EXPECT_THROW(loadHull(dir / "nan.obj", {}), MeshError);
}

TEST(HullLoader, TruncatedBinaryStlRefusedWithoutCrash) {
  const auto dir = testing::tempDir("truncated");
  const TriangleMesh box = testing::boxBarge(10.0, 4.0, 2.0);
  writeStlBinary(box, dir / "full.stl");
  const auto size = fs::file_size(dir / "full.stl");
  for (std::uintmax_t keep : {size - 30, size / 2, std::uintmax_t{84}, std::uintmax_t{60}}) {
    SCOPED_TRACE(keep);
    fs::copy_file(dir / "full.stl", dir / "cut.stl", fs::copy_options::overwrite_existing);
    fs::resize_file(dir / "cut.stl", keep);
    EXPECT_THROW(loadHull(dir / "cut.stl", {}), MeshError);
  }
}

TEST(HullLoader, UnreadableFilesRefused) {
  const auto dir = testing::tempDir("unreadable");
  EXPECT_THROW(loadHull(dir / "missing.obj", {}), MeshError);
  std::ofstream(dir / "empty.obj").close();
  EXPECT_THROW(loadHull(dir / "empty.obj", {}), MeshError);
  std::ofstream(dir / "text.obj") << "this is not a mesh\n";
  EXPECT_THROW(loadHull(dir / "text.obj", {}), MeshError);
  std::ofstream(dir / "lines.obj") << "v 0 0 0\nv 1 0 0\nl 1 2\n";
  EXPECT_THROW(loadHull(dir / "lines.obj", {}), MeshError);
}

TEST(HullLoader, ImplausibleSizeSuggestsUnits) {
  // A 160 m hull written in millimetres but declared as metres.
  const TriangleMesh mm = testing::boxBarge(160000.0, 27000.0, 14000.0);
  try {
    prepareHull(mm, {}, "snow_dragon_mm.obj");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh_units = \"mm\""), std::string::npos) << e.what();
  }
  MeshOptions opt;
  opt.units = "mm";
  EXPECT_NO_THROW(prepareHull(mm, opt, "snow_dragon_mm.obj"));
}

TEST(HullLoader, BadOptionsRefused) {
  const TriangleMesh box = testing::boxBarge(10.0, 4.0, 2.0);
  MeshOptions deep;
  deep.draught = 2.5;  // hull depth 2
  try {
    prepareHull(box, deep, "box");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("above the hull depth"), std::string::npos) << e.what();
  }
  MeshOptions units;
  units.units = "furlong";
  EXPECT_THROW(prepareHull(box, units, "box"), MeshError);
  MeshOptions axes;
  axes.up_axis = "x";
  EXPECT_THROW(prepareHull(box, axes, "box"), MeshError);
  MeshOptions axis_name;
  axis_name.up_axis = "up";
  EXPECT_THROW(prepareHull(box, axis_name, "box"), MeshError);
  MeshOptions negative;
  negative.draught = -1.0;
  EXPECT_THROW(prepareHull(box, negative, "box"), MeshError);
}

TEST(HullLoader, ForwardAxisNegativeTurnsTheHull) {
  // A hull modelled with the bow toward -x: forward_axis = "-x" puts the stem at +x.
  TriangleMesh m = testing::wedgeBowHull(20.0, 3.0, 6.0, 2.0, 1.0, 30.0);
  for (auto& v : m.vertices) v = Eigen::Vector3d(-v.x(), -v.y(), v.z());
  MeshOptions opt;
  opt.forward_axis = "-x";
  opt.draught = 2.0;
  const LoadedHull h = prepareHull(m, opt, "reversed");
  const Particulars p = computeParticulars(h.mesh, opt.draught);
  EXPECT_NEAR(p.stem_angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(p.bow_length, 6.0, 1e-9);
  EXPECT_FALSE(h.report.inverted);
}

// A closed but flat (zero-volume) surface is refused instead of giving NaN particulars; a
// thin but solid box is kept (kFlatThickness = 1e-6 of the diagonal, fuzz/fuzz_mesh.cpp).
TEST(HullLoader, FlatClosedSurfaceRefused) {
  TriangleMesh flat;  // a tetrahedron squashed into the plane x = 0: closed, volume 0
  flat.vertices = {{0, 0, 0}, {0, 4, 0}, {0, 0, 3}, {0, 1, 1}};
  flat.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  MeshOptions opt;
  opt.draught = 1.0;
  try {
    prepareHull(flat, opt, "flat.obj");
    FAIL() << "flat surface accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("flat.obj: closed piece 1 (4 triangles, 12 m^2) "
                                         "encloses no volume"),
              std::string::npos)
        << e.what();
  }
  opt.draught = 5e-10;
  EXPECT_THROW(prepareHull(testing::boxBarge(10.0, 4.0, 1e-9), opt, "sheet"), MeshError);
  opt.draught = 0.005;
  const LoadedHull thin = prepareHull(testing::boxBarge(10.0, 4.0, 0.01), opt, "plate");
  EXPECT_NEAR(signedVolume(thin.mesh), 10.0 * 4.0 * 0.01, 1e-12);
}

}  // namespace
}  // namespace icedem::ship

namespace icedem::ship {
namespace {

TriangleMesh twoBoxes(double gap_x, double gap_z) {
  TriangleMesh a = testing::boxBarge(10.0, 4.0, 2.0);
  const TriangleMesh b = testing::boxBarge(10.0, 4.0, 2.0, gap_z, gap_x);
  const auto n = static_cast<std::uint32_t>(a.vertices.size());
  for (const auto& v : b.vertices) a.vertices.push_back(v);
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return a;
}

// Two boxes touching along one edge: after welding that edge has four triangles.
TEST(HullLoader, NonManifoldEdgeRefused) {
  try {
    prepareHull(twoBoxes(10.0, 2.0), {}, "touching");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_EQ(e.report().non_manifold_edges, 1);
    EXPECT_NE(std::string(e.what()).find("non-manifold"), std::string::npos);
  }
}

// Two separate closed pieces are accepted as one rigid hull with a warning; volumes add.
TEST(HullLoader, SeparateClosedPiecesWarned) {
  MeshOptions opt;
  opt.draught = 1.0;
  const LoadedHull h = prepareHull(twoBoxes(12.0, 0.0), opt, "pair");
  EXPECT_EQ(h.report.components, 2);
  EXPECT_EQ(h.report.warnings.size(), 1u);
  EXPECT_NEAR(computeParticulars(h.mesh, 1.0).displacement_volume, 2 * 40.0, 1e-9);
}

// One piece inverted, the other not: each component is oriented on its own.
TEST(HullLoader, InvertedPieceFlippedOnItsOwn) {
  TriangleMesh m = twoBoxes(12.0, 0.0);
  for (std::size_t k = m.triangles.size() / 2; k < m.triangles.size(); ++k)
    std::swap(m.triangles[k][1], m.triangles[k][2]);
  MeshOptions opt;
  opt.draught = 1.0;
  const LoadedHull h = prepareHull(m, opt, "pair");
  EXPECT_TRUE(h.report.inverted);
  EXPECT_NEAR(signedVolume(h.mesh), 2 * 80.0, 1e-9);
}

}  // namespace
}  // namespace icedem::ship
