// Parametric icebreaker hull. See hull_generator.hpp for the shape.
#include "icedem/ship/hull_generator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace icedem::ship {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;
/// Fraction of the half-breadth the straight entrance wedge reaches (must exceed 1/2 so
/// that the B/4 point where alpha is defined lies on the wedge).
constexpr double kWedgeFraction = 0.6;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("icebreaker design: " + what);
}

/// One waterline level of the hull: height and the section half-breadth there.
struct Level {
  double z;  ///< m
  double b;  ///< m, half-breadth of the midship section at z
};

}  // namespace

IcebreakerDesign scaled(const IcebreakerDesign& d, double s) {
  IcebreakerDesign r = d;
  r.length *= s;
  r.beam *= s;
  r.depth *= s;
  r.draught *= s;
  r.bow_length *= s;
  r.parallel_midbody_length *= s;
  r.bilge_radius *= s;
  return r;
}

IcebreakerDesign refined(const IcebreakerDesign& d, double f) {
  IcebreakerDesign r = d;
  for (int* n : {&r.bow_wedge_segments, &r.bow_curve_segments, &r.midbody_segments, &r.run_segments,
                 &r.bilge_segments, &r.below_segments, &r.above_segments})
    *n = std::max(1, static_cast<int>(std::lround(*n * f)));
  return r;
}

TriangleMesh generateIcebreakerHull(const IcebreakerDesign& d) {
  const double L = d.length, hb = 0.5 * d.beam, T = d.draught, R = d.bilge_radius;
  const double freeboard = d.depth - d.draught;
  require(L > 0 && hb > 0 && T > 0 && freeboard > 0,
          "length, beam, draught > 0 and depth > draught");
  require(d.bow_length > 0 && d.parallel_midbody_length >= 0 &&
              d.bow_length + d.parallel_midbody_length < L,
          "bow_length + parallel_midbody_length must be shorter than the length");
  require(R > 0 && R < hb && R < T, "bilge_radius must be below the half-beam and the draught");
  require(d.stem_angle_deg > 0 && d.stem_angle_deg <= 90 && d.stern_angle_deg > 0 &&
              d.stern_angle_deg <= 90,
          "stem and stern angles in (0, 90] deg");
  for (int n : {d.bow_wedge_segments, d.bow_curve_segments, d.midbody_segments, d.run_segments,
                d.bilge_segments, d.below_segments, d.above_segments})
    require(n >= 1, "every segment count must be at least 1");
  // Normalised entrance slope: waterline y / hb against xi = (x_stem - x) / bow_length.
  const double slope = std::tan(d.entrance_angle_deg * kRad) * d.bow_length / hb;
  require(slope > 1.0, "entrance angle " + std::to_string(d.entrance_angle_deg) +
                           " deg is too fine to reach the full beam within the bow length "
                           "(needs tan(alpha) > beam / (2 bow_length))");
  require(d.entrance_angle_deg < 90.0, "entrance angle below 90 deg");
  const double cot_stem = std::cos(d.stem_angle_deg * kRad) / std::sin(d.stem_angle_deg * kRad);
  const double cot_stern = std::cos(d.stern_angle_deg * kRad) / std::sin(d.stern_angle_deg * kRad);
  const double x_shoulder = 0.5 * L - d.bow_length;
  const double x_mid_aft = x_shoulder - d.parallel_midbody_length;
  // Stem x(z) = L/2 + z cot(phi); stern x(z) = -L/2 - z cot(stern angle).
  const auto x_stem = [&](double z) { return 0.5 * L + z * cot_stem; };
  const auto x_stern = [&](double z) { return -0.5 * L - z * cot_stern; };
  require(x_stem(-T) > x_shoulder,
          "the stem line reaches the parallel midbody at the keel "
          "(stem angle too small for the bow length)");
  require(x_stern(-T) < x_mid_aft, "the stern line reaches the parallel midbody at the keel");

  // Levels: bilge arc from the flat bottom, vertical side to the waterline, then to the deck.
  std::vector<Level> levels;
  for (int k = 0; k <= d.bilge_segments; ++k) {
    const double th = 0.5 * std::numbers::pi * k / d.bilge_segments;
    levels.push_back({-T + R * (1.0 - std::cos(th)), hb - R + R * std::sin(th)});
  }
  levels.back() = {-T + R, hb};
  for (int k = 1; k <= d.below_segments; ++k)
    levels.push_back({(-T + R) * (1.0 - double(k) / d.below_segments), hb});
  levels.back().z = 0.0;  // exactly at the waterline
  for (int k = 1; k <= d.above_segments; ++k)
    levels.push_back({freeboard * k / d.above_segments, hb});

  // Normalised plan shape along one side, stern point (0) to stem point (n_pts - 1):
  // u = position along the part, g = half-breadth / section half-breadth.
  enum class Part { Run, Mid, Bow };
  struct Station {
    Part part;
    double u;  ///< run: s in [0,1] from the stern; mid: [0,1]; bow: xi in [0,1] from the stem
    double g;
  };
  std::vector<Station> st;
  for (int i = 0; i < d.run_segments; ++i) {
    const double s = double(i) / d.run_segments;
    st.push_back({Part::Run, s, 1.0 - (1.0 - s) * (1.0 - s)});
  }
  for (int i = 0; i < d.midbody_segments; ++i)
    st.push_back({Part::Mid, double(i) / d.midbody_segments, 1.0});
  // Bow: quadratic Bezier (shoulder -> end of wedge), control point where the wedge line
  // y = slope xi meets y = 1, then the straight wedge to the stem.
  const double xi_w = kWedgeFraction / slope, xi_c = 1.0 / slope;
  for (int i = 0; i < d.bow_curve_segments; ++i) {
    const double t = 1.0 - double(i) / d.bow_curve_segments;
    const double a = (1 - t) * (1 - t), b = 2 * t * (1 - t), c = t * t;
    st.push_back({Part::Bow, a * xi_w + b * xi_c + c, a * kWedgeFraction + b + c});
  }
  for (int i = 0; i <= d.bow_wedge_segments; ++i) {
    const double xi = xi_w * (1.0 - double(i) / d.bow_wedge_segments);
    st.push_back({Part::Bow, xi, slope * xi});
  }
  st.front().g = 0.0;                 // stern point
  st.back() = {Part::Bow, 0.0, 0.0};  // stem point
  const int n_pts = static_cast<int>(st.size());
  const int ring = 2 * (n_pts - 1);

  TriangleMesh mesh;
  mesh.vertices.reserve(levels.size() * ring);
  for (const Level& lv : levels) {
    const double xs = x_stern(lv.z), xb = x_stem(lv.z);
    std::vector<Eigen::Vector3d> side;
    for (const Station& s : st) {
      double x = 0.0;
      switch (s.part) {
        case Part::Run:
          x = xs + s.u * (x_mid_aft - xs);
          break;
        case Part::Mid:
          x = x_mid_aft + s.u * (x_shoulder - x_mid_aft);
          break;
        case Part::Bow:
          x = xb - s.u * (xb - x_shoulder);
          break;
      }
      side.emplace_back(x, lv.b * s.g, lv.z);
    }
    // Ring order: port side (y >= 0) stern -> stem, then starboard stem -> stern (exclusive);
    // clockwise seen from above.
    for (int i = 0; i < n_pts; ++i) mesh.vertices.push_back(side[i]);
    for (int i = n_pts - 2; i >= 1; --i)
      mesh.vertices.emplace_back(side[i].x(), -side[i].y(), side[i].z());
  }
  const auto id = [&](int level, int r) {
    return static_cast<std::uint32_t>(level * ring + (r % ring));
  };
  // Sides: quad (a, b) on level j, (d, c) above; outward triangles (a, d, c), (a, c, b) on
  // the port side (diagonal aft-low to forward-high) and the mirror image (a, d, b),
  // (d, c, b) on starboard, so that the surface is exactly symmetric about y = 0.
  for (int j = 0; j + 1 < static_cast<int>(levels.size()); ++j)
    for (int r = 0; r < ring; ++r) {
      const auto a = id(j, r), b = id(j, r + 1), c = id(j + 1, r + 1), dd = id(j + 1, r);
      if (r < n_pts - 1) {
        mesh.triangles.push_back({a, dd, c});
        mesh.triangles.push_back({a, c, b});
      } else {
        mesh.triangles.push_back({a, dd, b});
        mesh.triangles.push_back({dd, c, b});
      }
    }
  // Flat bottom (normal -z, ring order) and deck (normal +z, reversed): strips across the
  // centreline between port P_i = r_i and starboard S_i = r_(ring - i).
  const int top = static_cast<int>(levels.size()) - 1;
  for (int i = 0; i + 1 < n_pts; ++i) {
    const int p0 = i, p1 = i + 1, s0 = (ring - i) % ring, s1 = ring - (i + 1);
    const bool at_stern = (i == 0), at_stem = (i + 1 == n_pts - 1);
    std::vector<std::array<int, 3>> tris;
    if (at_stem) {
      tris.push_back({p0, p1, s0});
    } else {
      tris.push_back({p0, p1, s1});
      if (!at_stern) tris.push_back({p0, s1, s0});
    }
    for (const auto& t : tris) {
      mesh.triangles.push_back({id(0, t[0]), id(0, t[1]), id(0, t[2])});
      mesh.triangles.push_back({id(top, t[0]), id(top, t[2]), id(top, t[1])});
    }
  }
  return mesh;
}

}  // namespace icedem::ship
