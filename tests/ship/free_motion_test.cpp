// The free-floating ship against closed forms (docs/free-ship.md): exact
// hydrostatics in a heeled pose, GM of a box by hand, settling at the draught whose
// displacement equals the mass, heave and roll natural periods, the decay rate of a damped
// heave, the open-water terminal speed under thrust, and a bitwise save/restore.
#include "icedem/ship/free_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "icedem/ship/hull_loader.hpp"
#include "test_meshes.hpp"

namespace icedem::ship {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1025.0, kG = 9.81;

// Box barge 40 m x 10 m x 5 m, keel at z = -T (body frame of hull_loader.hpp).
constexpr double kL = 40.0, kB = 10.0, kD = 5.0, kT = 2.5;
TriangleMesh box() {
  return testing::boxBarge(kL, kB, kD, -kT);
}

Quaterniond heelTrim(double heel_deg, double trim_deg) {
  return Quaterniond(Eigen::AngleAxisd(trim_deg * kPi / 180.0, Vector3d::UnitY()) *
                     Eigen::AngleAxisd(heel_deg * kPi / 180.0, Vector3d::UnitX()));
}

/// Heel (about x) and trim (about y) angles of an orientation, deg.
Vector3d angles(const Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return Vector3d(std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)), std::atan2(R(1, 0), R(0, 0))) *
         180.0 / kPi;
}

FreeShipParams boxParams(std::array<bool, 6> free, Vector3d damping = Vector3d::Zero()) {
  FreeShipParams base;
  base.free = free;
  base.damping = damping;
  base.water_density = kRho;
  base.gravity = kG;
  return defaultFreeShipParams(computeParticulars(box(), kT, kRho), base);
}

Pose startPose(double lift, double heel_deg = 0.0, double trim_deg = 0.0, double speed = 0.0) {
  Pose p;
  p.position = Vector3d(0.0, 0.0, lift);
  p.orientation = heelTrim(heel_deg, trim_deg);
  p.velocity = Vector3d(speed, 0.0, 0.0);
  return p;
}

/// Mean period of the upward zero crossings of x(t) - x_eq.
double period(const std::vector<double>& x, double x_eq, double dt) {
  std::vector<double> up;
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double a = x[k - 1] - x_eq, b = x[k] - x_eq;
    if (a < 0.0 && b >= 0.0) up.push_back((k - 1 + a / (a - b)) * dt);
  }
  if (up.size() < 2) return NAN;
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

TEST(Hydrostatics, BoxUprightAndHeeledExact) {
  const HullHydrostatics h(box());
  const Submerged s = h.submerged(Vector3d::Zero(), Quaterniond::Identity(), 0.0);
  EXPECT_NEAR(s.volume, kL * kB * kT, 1e-9 * kL * kB * kT);
  EXPECT_NEAR(s.centroid.z(), -kT / 2, 1e-12);
  EXPECT_NEAR(s.waterplane_area, kL * kB, 1e-9);
  EXPECT_NEAR(s.waterplane_inertia(0, 0), kL * kB * kB * kB / 12.0, 1e-9 * kL * kB * kB * kB);
  EXPECT_NEAR(s.waterplane_inertia(1, 1), kB * kL * kL * kL / 12.0, 1e-9 * kB * kL * kL * kL);
  EXPECT_NEAR(s.wetted_area, kL * kB + 2 * (kL + kB) * kT, 1e-9 * kL * kB);
  // Heeled by phi about the waterline centreline (+x rotation: port up): a wall-sided box keeps
  // its volume, and the centre of buoyancy moves to starboard, y_B = -(B^2 / (12 T)) tan(phi),
  // z_B = -T/2 + (B^2 / (24 T)) tan^2(phi) in the heeled body's frame (wedge transfer).
  const double phi = 5.0 * kPi / 180.0;
  const Quaterniond q = heelTrim(5.0, 0.0);
  const Submerged t = h.submerged(Vector3d::Zero(), q, 0.0);
  EXPECT_NEAR(t.volume, kL * kB * kT, 1e-9 * kL * kB * kT);
  const Vector3d b_body = q.conjugate() * t.centroid;
  EXPECT_NEAR(b_body.y(), -kB * kB / (12.0 * kT) * std::tan(phi), 1e-9);
  EXPECT_NEAR(b_body.z(), -kT / 2 + kB * kB / (24.0 * kT) * std::tan(phi) * std::tan(phi), 1e-9);
}

/// Largest |fast - clip| / max(|clip|, scale) of the Submerged fields, scale the field's size
/// for the whole hull; the centroids as first moments V (c - p) and A_wp (f - p): the division
/// by a small V or A_wp amplifies the rounding of both paths alike.
struct FastPathError {
  double volume = 0.0, moment = 0.0, waterplane = 0.0, waterplane_moment = 0.0, inertia = 0.0,
         wetted = 0.0;
};

double relativeError(double fast, double clip, double scale) {
  return std::abs(fast - clip) / std::max(std::abs(clip), scale);
}

// The fast path of HullHydrostatics::submerged (body-frame sums of the triangles wholly below
// the plane, docs/free-ship.md#cost-of-the-hydrostatics) against clipping every triangle, over
// random poses of the box and the demo hull: any heel (to 100 deg), trim (to 30 deg), yaw,
// heave from dry to wholly submerged, so that the keel and the deck cross the waterline.
TEST(Hydrostatics, FastPathEqualsClippingEveryTriangle) {
  MeshOptions o;
  o.units = "ft";
  o.draught = 0.7;
  const std::vector<std::pair<const char*, TriangleMesh>> hulls = {
      {"box", box()},
      {"demo",
       loadHull(std::filesystem::path(ICEDEM_SOURCE_DIR) / "assets/hulls/demo_icebreaker.obj", o)
           .mesh}};
  for (const auto& [name, mesh] : hulls) {
    const HullHydrostatics h(mesh);
    double zmin = INFINITY, zmax = -INFINITY, extent = 0.0;
    for (const auto& v : mesh.vertices) {
      zmin = std::min(zmin, v.z());
      zmax = std::max(zmax, v.z());
      extent = std::max(extent, v.norm());
    }
    const Submerged all =
        h.submergedByClipping(Vector3d(0.0, 0.0, -2.0 * extent), Quaterniond::Identity(), 0.0);
    const double area = extent * extent;  // scale of A_wp
    std::mt19937_64 rng(25);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    FastPathError e;
    int deck_crossing = 0, keel_crossing = 0, dry = 0, sunk = 0;
    std::size_t clipped = 0;
    const int poses = 2000;
    for (int k = 0; k < poses; ++k) {
      const Quaterniond q(Eigen::AngleAxisd(kPi * u(rng), Vector3d::UnitZ()) *
                          heelTrim(100.0 * u(rng), 30.0 * u(rng)));
      const Vector3d p(extent * u(rng), extent * u(rng), 1.2 * extent * u(rng));
      const double water_z = 0.1 * extent * u(rng);
      const Submerged f = h.submerged(p, q, water_z);
      clipped += h.lastClippedTriangles();
      const Submerged c = h.submergedByClipping(p, q, water_z);
      // Which of the deck (z = zmax) and the keel (z = zmin) cross the waterline.
      int deck[2] = {0, 0}, keel[2] = {0, 0};
      for (const auto& v : mesh.vertices) {
        const bool wet = (q * v + p).z() < water_z;
        if (v.z() == zmax) ++deck[wet];
        if (v.z() == zmin) ++keel[wet];
      }
      deck_crossing += deck[0] > 0 && deck[1] > 0;
      keel_crossing += keel[0] > 0 && keel[1] > 0;
      dry += c.volume == 0.0;
      sunk += c.volume > (1.0 - 1e-12) * all.volume;

      e.volume = std::max(e.volume, relativeError(f.volume, c.volume, all.volume));
      e.wetted = std::max(e.wetted, relativeError(f.wetted_area, c.wetted_area, all.wetted_area));
      e.waterplane =
          std::max(e.waterplane, relativeError(f.waterplane_area, c.waterplane_area, area));
      for (int i = 0; i < 3; ++i)
        e.moment = std::max(e.moment,
                            relativeError(f.volume * (f.centroid[i] - p[i]),
                                          c.volume * (c.centroid[i] - p[i]), all.volume * extent));
      if (c.waterplane_area > 1e-6 * area)  // else no waterplane: flotation and inertia unset
        for (int i = 0; i < 2; ++i) {
          e.waterplane_moment =
              std::max(e.waterplane_moment,
                       relativeError(f.waterplane_area * (f.flotation[i] - p[i]),
                                     c.waterplane_area * (c.flotation[i] - p[i]), area * extent));
          for (int j = 0; j < 2; ++j)
            e.inertia = std::max(e.inertia, relativeError(f.waterplane_inertia(i, j),
                                                          c.waterplane_inertia(i, j), area * area));
        }
    }
    std::printf(
        "[measured] %s (%zu triangles): %d poses, deck crossing %d, keel crossing %d, dry %d, "
        "sunk %d; %.1f triangles clipped per pose; largest relative differences: volume %.1e, "
        "moment %.1e, waterplane %.1e, its moment %.1e, inertia %.1e, wetted %.1e\n",
        name, mesh.triangles.size(), poses, deck_crossing, keel_crossing, dry, sunk,
        static_cast<double>(clipped) / poses, e.volume, e.moment, e.waterplane, e.waterplane_moment,
        e.inertia, e.wetted);
    EXPECT_GT(deck_crossing, poses / 20) << name;
    EXPECT_GT(keel_crossing, poses / 20) << name;
    EXPECT_GT(dry, 0) << name;
    EXPECT_GT(sunk, 0) << name;
    for (const double err :
         {e.volume, e.moment, e.waterplane, e.waterplane_moment, e.inertia, e.wetted})
      EXPECT_LT(err, 1e-12) << name;
  }
}

// At the draught, upright, the fast path moves and clips only the triangles near the waterline.
TEST(Hydrostatics, FastPathClipsOnlyNearTheWaterline) {
  MeshOptions o;
  o.units = "ft";
  o.draught = 0.7;
  const TriangleMesh mesh =
      loadHull(std::filesystem::path(ICEDEM_SOURCE_DIR) / "assets/hulls/demo_icebreaker.obj", o)
          .mesh;
  const HullHydrostatics h(mesh);
  const Submerged s = h.submerged(Vector3d::Zero(), heelTrim(1.0, 0.5), 0.0);
  std::printf("[measured] demo hull at its draught: %zu of %zu triangles clipped\n",
              h.lastClippedTriangles(), mesh.triangles.size());
  EXPECT_GT(s.volume, 0.0);
  EXPECT_LT(h.lastClippedTriangles(), mesh.triangles.size() / 4);
}

// GM of the box by hand: KB + BM - KG = T/2 + B^2 / (12 T) - 0.6 D; from the mesh twice: the
// waterplane's second moment (metacentricHeight) and the righting arm at 1 deg of heel,
// GM = GZ / sin(phi) (exact for the wall-sided box up to BM tan^2(phi)/2 = 5e-4 m).
TEST(FreeShip, BoxMetacentricHeightByHand) {
  const FreeShipParams p = boxParams({true, true, true, true, true, true});
  const FreeShipMotion ship(box(), p, startPose(0.0));
  const double gm = kT / 2 + kB * kB / (12.0 * kT) - kDefaultKgOverDepth * kD;
  EXPECT_NEAR(ship.metacentricHeight().x(), gm, 0.01 * gm);
  const double gml = kT / 2 + kL * kL / (12.0 * kT) - kDefaultKgOverDepth * kD;
  EXPECT_NEAR(ship.metacentricHeight().y(), gml, 0.01 * gml);

  const HullHydrostatics h(box());
  const double phi = 1.0 * kPi / 180.0;
  const Quaterniond q = heelTrim(1.0, 0.0);
  const Submerged s = h.submerged(Vector3d::Zero(), q, 0.0);
  const Vector3d g = q * p.centre_of_gravity;
  const double gz = g.y() - s.centroid.y();  // righting arm: B to starboard of G
  EXPECT_NEAR(gz / std::sin(phi), gm, 0.01 * gm);
}

/// Runs `steps` steps of dt in open water, calling f(ship) after each.
template <class F>
void run(FreeShipMotion& ship, double dt, long steps, F&& f) {
  for (long k = 0; k < steps; ++k) {
    ship.advance(dt, HullLoad{});
    f(ship);
  }
}

// Released 0.3 m high, heeled 3 deg and trimmed 1 deg, damped (zeta = 0.3): the box comes to
// rest where rho V = m, upright.
TEST(FreeShip, BoxSettlesAtItsDraughtUpright) {
  const FreeShipParams p =
      boxParams({false, false, true, true, true, false}, Vector3d(0.3, 0.3, 0.3));
  FreeShipMotion ship(box(), p, startPose(0.3, 3.0, 1.0));
  run(ship, 0.01, 30000, [](const FreeShipMotion&) {});
  EXPECT_NEAR(kRho * ship.submerged().volume, p.mass, 0.005 * p.mass);
  EXPECT_NEAR(ship.pose().position.z(), 0.0, 1e-3 * kT);
  const Vector3d a = angles(ship.pose().orientation);
  EXPECT_NEAR(a.x(), 0.0, 0.01);
  EXPECT_NEAR(a.y(), 0.0, 0.01);
}

// The Snow Dragon hull with the mass of its 8.5 m displacement and G above that draught's
// centre of buoyancy, released at 9 m draught, heeled 2 deg: it rises to 8.5 m, upright.
TEST(FreeShip, SnowDragonSettlesAtTheDraughtOfItsMass) {
  MeshOptions o;
  o.draught = 9.0;
  const LoadedHull hull =
      loadHull(std::filesystem::path(ICEDEM_SOURCE_DIR) / "assets/hulls/snow_dragon.obj", o);
  FreeShipParams base;
  base.free = {false, false, true, true, true, false};
  base.damping = Vector3d(0.5, 0.5, 0.5);
  const Particulars at = computeParticulars(hull.mesh, 8.5, kRho);
  const FreeShipParams p = defaultFreeShipParams(at, base);
  FreeShipMotion ship(hull.mesh, p, startPose(0.0, 2.0, 0.0));
  ASSERT_GT(ship.metacentricHeight().x(), 0.0);
  run(ship, 0.05, 6000, [](const FreeShipMotion&) {});
  EXPECT_NEAR(kRho * ship.submerged().volume, p.mass, 0.005 * p.mass);
  EXPECT_NEAR(ship.pose().position.z(), 0.5, 0.01);  // keel at -8.5 m
  const Vector3d a = angles(ship.pose().orientation);
  EXPECT_NEAR(a.x(), 0.0, 0.01);
  EXPECT_NEAR(a.y(), 0.0, 0.01);
}

// Undamped heave and roll: T = 2 pi sqrt((m + a) / c), c from the mesh (stiffness()), 3 %.
TEST(FreeShip, BoxHeaveAndRollNaturalPeriods) {
  {
    const FreeShipParams p = boxParams({false, false, true, false, false, false});
    FreeShipMotion ship(box(), p, startPose(0.1));
    const double dt = 0.005;
    std::vector<double> z;
    run(ship, dt, 12000, [&](const FreeShipMotion& s) { z.push_back(s.pose().position.z()); });
    // By hand: m = rho L B T, a = rho pi B^2 L / 8 (the default), c = rho g L B.
    const double m = kRho * kL * kB * kT, a = kRho * kPi * kB * kB * kL / 8.0;
    const double expected = 2 * kPi * std::sqrt((m + a) / (kRho * kG * kL * kB));
    EXPECT_NEAR(period(z, 0.0, dt), expected, 0.03 * expected);
    EXPECT_NEAR(ship.stiffness().x(), kRho * kG * kL * kB, 1e-9 * kRho * kG * kL * kB);
  }
  {
    const FreeShipParams p = boxParams({false, false, true, true, false, false});
    FreeShipMotion ship(box(), p, startPose(0.0, 2.0));
    const double dt = 0.005;
    std::vector<double> roll;
    run(ship, dt, 12000,
        [&](const FreeShipMotion& s) { roll.push_back(angles(s.pose().orientation).x()); });
    // By hand: I = m (0.35 B)^2 + rho pi T^4 L / 16, c = rho g V GM, GM = T/2 + B^2/(12 T) - KG.
    const double m = kRho * kL * kB * kT;
    const double inertia = m * 0.35 * kB * 0.35 * kB + kRho * kPi * std::pow(kT, 4) * kL / 16.0;
    const double gm = kT / 2 + kB * kB / (12.0 * kT) - kDefaultKgOverDepth * kD;
    const double expected = 2 * kPi * std::sqrt(inertia / (kRho * kG * kL * kB * kT * gm));
    EXPECT_NEAR(period(roll, 0.0, dt), expected, 0.03 * expected);
    EXPECT_NEAR(ship.stiffness().y(), kRho * kG * kL * kB * kT * gm, 0.01 * m * kG * gm);
  }
}

// Damped heave, zeta = 0.1: successive peaks fall by exp(-2 pi zeta / sqrt(1 - zeta^2)); the
// zeta measured from the logarithmic decrement agrees within 5 %.
TEST(FreeShip, DampedHeaveDecaysAtTheAnalyticRate) {
  const double zeta = 0.1;
  const FreeShipParams p =
      boxParams({false, false, true, false, false, false}, Vector3d(zeta, 0.0, 0.0));
  FreeShipMotion ship(box(), p, startPose(0.2));
  const double dt = 0.002;
  std::vector<double> z;
  run(ship, dt, 10000, [&](const FreeShipMotion& s) { z.push_back(s.pose().position.z()); });
  std::vector<double> peaks;
  for (std::size_t k = 1; k + 1 < z.size(); ++k)
    if (z[k] > z[k - 1] && z[k] >= z[k + 1] && z[k] > 0.0) peaks.push_back(z[k]);
  ASSERT_GE(peaks.size(), 3u);
  const double delta = std::log(peaks[0] / peaks[2]) / 2.0;
  const double measured = delta / std::sqrt(4 * kPi * kPi + delta * delta);
  EXPECT_NEAR(measured, zeta, 0.05 * zeta);
}

// Surge only, open water. (a) A thrust table: the ship reaches the speed where T(u) = R_ow(u)
// (ITTC-1957 on the box's wetted surface, form factor 0.2) within 0.5 %. (b) Bollard pull and
// open-water speed: T = T_net + R_ow, so the ship reaches v_ow within 0.5 %.
TEST(FreeShip, OpenWaterTerminalSpeedUnderThrust) {
  FreeShipParams p = boxParams({true, false, false, false, false, false});
  p.resistance.wetted_area = kL * kB + 2 * (kL + kB) * kT;
  p.resistance.length = kL;
  p.resistance.form_factor = 0.2;
  p.resistance.water_density = kRho;
  const double v_target = 2.0;
  const double t0 = p.resistance(v_target);
  {
    FreeShipParams q = p;
    q.propulsion.curve = SpeedTable{{{0.0, t0}, {10.0, t0}}};
    FreeShipMotion ship(box(), q, startPose(0.0));
    run(ship, 0.05, 80000, [](const FreeShipMotion&) {});
    EXPECT_NEAR(ship.surgeSpeed(), v_target, 0.005 * v_target);
    EXPECT_NEAR(ship.thrust(), ship.resistance(), 0.01 * t0);
  }
  {
    FreeShipParams q = p;
    q.propulsion.bollard_pull = 2e5;
    q.propulsion.open_water_speed = 3.0;
    FreeShipMotion ship(box(), q, startPose(0.0, 0.0, 0.0, 0.5));
    run(ship, 0.05, 8000, [](const FreeShipMotion&) {});
    EXPECT_NEAR(ship.surgeSpeed(), 3.0, 0.005 * 3.0);
  }
}

TEST(FreeShip, ThrustAndResistanceLaws) {
  Propulsion t;
  t.bollard_pull = 1e6;
  t.open_water_speed = 9.0;
  EXPECT_DOUBLE_EQ(t.netThrust(0.0), 1e6);
  EXPECT_NEAR(t.netThrust(9.0), 0.0, 1e-6);
  EXPECT_NEAR(t.netThrust(4.5), 1e6 * (1 - 1.0 / 6 - 1.0 / 6), 1e-6);
  EXPECT_NEAR(ittc1957Friction(1e9 * kSeaWaterViscosity / 100.0, 100.0), 0.075 / 49.0, 1e-12);
  const SpeedTable s{{{0.0, 0.0}, {1.0, 10.0}, {3.0, 50.0}}};
  EXPECT_DOUBLE_EQ(s(0.5), 5.0);
  EXPECT_DOUBLE_EQ(s(2.0), 30.0);
  EXPECT_DOUBLE_EQ(s(4.0), 70.0);  // extended linearly
  OpenWaterResistance r;
  r.table = s;
  EXPECT_DOUBLE_EQ(r(-2.0), -30.0);
}

// save() / restore() continue bitwise.
TEST(FreeShip, SaveRestoreContinuesBitwise) {
  FreeShipParams p = boxParams({true, true, true, true, true, true}, Vector3d(0.1, 0.1, 0.1));
  p.propulsion.bollard_pull = 1e5;
  p.propulsion.open_water_speed = 3.0;
  p.resistance.wetted_area = 650.0;
  p.resistance.length = kL;
  p.heading_control = true;
  FreeShipMotion a(box(), p, startPose(0.2, 2.0, 1.0, 1.0));
  HullLoad ice;
  ice.force = Vector3d(-1e4, 2e3, 5e3);
  ice.moment = Vector3d(1e4, -2e4, 3e4);
  for (int k = 0; k < 500; ++k) a.advance(0.01, ice);
  FreeShipMotion b(box(), p, startPose(0.2, 2.0, 1.0, 1.0));  // the same case
  b.restore(a.save());
  for (int k = 0; k < 500; ++k) {
    a.advance(0.01, ice);
    b.advance(0.01, ice);
  }
  EXPECT_EQ(a.pose().position, b.pose().position);
  EXPECT_EQ(a.pose().orientation.coeffs(), b.pose().orientation.coeffs());
  EXPECT_EQ(a.pose().velocity, b.pose().velocity);
  EXPECT_EQ(a.pose().angular_velocity, b.pose().angular_velocity);
  MotionState bad = a.save();
  bad.pop_back();
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
}

}  // namespace
}  // namespace icedem::ship
