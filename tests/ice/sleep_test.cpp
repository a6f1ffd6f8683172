// Unit tests of sleeping ice (ice/src/solver.cpp, "Sleeping ice" in solver.hpp): the derived
// thresholds, falling asleep, waking by a moving neighbour, by a load change above F_w (and not
// by a static preload or a change below F_w), by the wake region and by a new contact, sleeping
// off (or nothing asleep) = the all-awake results bitwise, and thread-count independence with
// sleeping on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// Runs `steps` steps of the hull-less sequence from time 0.
void run(IceSolver& s, int steps, std::vector<BondBreak>& br) {
  const double dt = s.stableTimeStep().dt;
  for (int k = 0; k < steps; ++k) s.step(dt, k * dt, br);
}

int stepsFor(const IceSolver& s, double seconds) {
  return static_cast<int>(std::ceil(seconds / s.stableTimeStep().dt));
}

bool bitwiseEqual(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

/// Nearest particle to `to` in plan.
std::uint32_t nearest(const Scene& sc, const Vec3& to) {
  std::uint32_t best = 0;
  for (std::uint32_t i = 0; i < sc.model.size(); ++i)
    if ((sc.state.position[i] - to).head<2>().norm() <
        (sc.state.position[best] - to).head<2>().norm())
      best = i;
  return best;
}

/// F_w = 2 v_s √(m K) of sleeper a, evaluated here from the public state (solver.hpp header):
/// K = Σ intact bonds min(k̄_n A, k̄_s A) + Σ touching contacts K_n / ratio.
double wakeLoad(const IceSolver& s, std::uint32_t a) {
  double k = 0.0;
  const BondModel& bm = s.bondModel();
  for (std::uint32_t b = 0; b < bm.size(); ++b)
    if ((bm.pairs[b][0] == a || bm.pairs[b][1] == a) && s.bondState().intact[b])
      k += std::min(bm.normal_stiffness[b], bm.shear_stiffness[b]);
  const ContactState& c = s.contactState();
  for (std::size_t q = 0; q < c.pairs.size(); ++q)
    if ((c.pairs[q][0] == a || c.pairs[q][1] == a) && c.overlap[q] > 0.0)
      k += s.params().contact.normal_stiffness / s.params().contact.stiffness_ratio;
  return 2.0 * s.sleepParams().speed * std::sqrt(s.particles().mass[a] * k);
}

/// Explicit thresholds (the defaults are tested separately): quiet for 20 ms -> asleep.
SleepParams quickSleep() {
  SleepParams sp;
  sp.enabled = true;
  sp.quiet_time = 0.02;
  return sp;
}

}  // namespace

TEST(Sleep, DerivedThresholdsForTableOneIce) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // lattice-specific: the closed forms below take r = 0.3 m
  IceSolver s(p, smallSheet(p, 10.0, 5.0));
  SleepParams sp;
  sp.enabled = true;
  s.setSleeping(sp);
  const SleepParams& r = s.sleepParams();
  // Independent evaluation for the uniform d = 0.6 m lattice (r = 0.3 m, m = 970·4/3·π·0.027).
  const double m = 970.0 * 4.0 / 3.0 * M_PI * 0.027;
  const double vs = 9.81 * std::sqrt(m / 3.8e7);
  EXPECT_NEAR(r.speed, vs, 1e-12);
  EXPECT_NEAR(r.speed, 0.0168, 0.0002);  // 1.7 cm/s (solver.hpp)
  EXPECT_NEAR(r.angular_speed, vs / 0.3, 1e-12);
  const double tq = 2.0 * M_PI * std::sqrt(m / (1025.0 * 9.81 * M_PI * 0.09));
  EXPECT_NEAR(r.quiet_time, tq, 1e-12);
  EXPECT_NEAR(r.quiet_time, 1.24, 0.01);
  // ℓ = (E_b H³ / (12 (1 - ν²) ρ_w g))^¼ with E_b = 6.26e8 Pa, H = 0.6 m, ν = 0.3.
  const double ell = std::pow(6.26e8 * 0.216 / (12.0 * 0.91 * 1025.0 * 9.81), 0.25);
  EXPECT_NEAR(r.wake_distance, M_PI * ell, 1e-6);
  EXPECT_NEAR(r.wake_distance, 18.6, 0.1);
  EXPECT_EQ(s.awakeCount(), s.particles().size());
}

TEST(Sleep, UnderivableOrBadThresholdsAreRejected) {
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  IceSolver s(p, smallSheet(p, 4.0, 2.0));
  SleepParams sp;
  sp.enabled = true;
  EXPECT_THROW(s.setSleeping(sp), std::invalid_argument);  // v_s needs gravity
  sp.speed = 0.01;
  EXPECT_THROW(s.setSleeping(sp), std::invalid_argument);  // T_q needs water
  sp.quiet_time = 0.1;
  EXPECT_NO_THROW(s.setSleeping(sp));
  // Wake distance: never less than the hull coupling's candidate margin 2 r_max + skin.
  EXPECT_NEAR(s.sleepParams().wake_distance, 2.0 * 0.3 + 0.2 * 0.3, 1e-12);
  sp.speed = -1.0;
  EXPECT_THROW(s.setSleeping(sp), std::invalid_argument);
  sp.speed = 0.01;
  sp.check_interval = 0;
  EXPECT_THROW(s.setSleeping(sp), std::invalid_argument);
  IceSolver t(p, smallSheet(p, 4.0, 2.0));
  SleepState bad;
  bad.awake.assign(3, 1);
  EXPECT_THROW(t.restoreSleepState(bad), std::invalid_argument);
}

TEST(Sleep, QuietIsolatedSheetFallsAsleepAndStaysPut) {
  IceParams p;
  p.size_jitter = 0.05;
  IceSolver s(p, smallSheet(p, 8.0, 4.0));
  s.setSleeping(quickSleep());
  const auto n = s.particles().size();
  std::vector<BondBreak> br;
  // Before T_q nobody may sleep.
  run(s, stepsFor(s, 0.5 * 0.02), br);
  EXPECT_EQ(s.awakeCount(), n);
  run(s, stepsFor(s, 0.02) + 2 * s.sleepParams().check_interval, br);
  EXPECT_EQ(s.awakeCount(), 0u);
  EXPECT_EQ(s.sleepState().sleeps, n);
  const auto frozen = s.state().position;
  run(s, 2000, br);
  EXPECT_EQ(s.awakeCount(), 0u);
  EXPECT_TRUE(bitwiseEqual(frozen, s.state().position));
  for (const auto& v : s.state().velocity) EXPECT_EQ(v.squaredNorm(), 0.0);
  EXPECT_TRUE(br.empty());
  EXPECT_LT(s.meanAwakeFraction(), 0.5);
  EXPECT_GT(s.meanAwakeFraction(), 0.0);
}

TEST(Sleep, SleepingParticleWokenByAMovingBondedNeighbour) {
  IceParams p;
  p.packing = Packing::Hexagonal;  // lattice-specific: an interior sphere has exactly 6 bonds
  IceSolver s(p, smallSheet(p, 8.0, 4.0));
  s.setSleeping(quickSleep());
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.02) + 2 * s.sleepParams().check_interval, br);
  ASSERT_EQ(s.awakeCount(), 0u);
  // Wake one interior particle (as a checkpoint restore would) and kick it downwards at
  // 100 v_s (1.7 m/s); its bonded neighbours must wake at the next step's frontier check.
  const auto n = s.particles().size();
  std::uint32_t kicked = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if ((s.state().position[i] - Vec3(4.0, 0.0, 0.0)).head<2>().norm() <
        (s.state().position[kicked] - Vec3(4.0, 0.0, 0.0)).head<2>().norm())
      kicked = i;
  SleepState st = s.sleepState();
  st.awake[kicked] = 1;
  st.quiet_time[kicked] = 0.0;
  s.restoreSleepState(st);
  EXPECT_EQ(s.awakeCount(), 1u);
  s.state().velocity[kicked] = Vec3(0.0, 0.0, -100.0 * s.sleepParams().speed);
  std::vector<std::uint32_t> bonded;
  for (const auto& [i, j] : s.bondModel().pairs) {
    if (i == kicked) bonded.push_back(j);
    if (j == kicked) bonded.push_back(i);
  }
  ASSERT_EQ(bonded.size(), 6u);  // interior of the hexagonal sheet
  const double dt = s.stableTimeStep().dt;
  s.step(dt, 0.0, br);  // the frontier check sees the kick at the start of this step
  for (const std::uint32_t j : bonded) EXPECT_EQ(s.sleepState().awake[j], 1) << j;
  EXPECT_EQ(s.awakeCount(), 7u);  // not further yet: the woken start at rest
  EXPECT_EQ(s.sleepState().wakes_by[static_cast<int>(WakeReason::NeighbourSpeed)], 6u);
  // The disturbance spreads: more wake as the neighbours speed up.
  run(s, 200, br);
  EXPECT_GT(s.awakeCount(), 7u);
  EXPECT_GT(s.sleepState().wakes, 7u);
}

TEST(Sleep, SleepingParticleWokenByABondLoadChange) {
  // A held (kFixed, v = 0: never fast) interior sphere is moved 0.1 mm along x once its
  // neighbours sleep: its bonds then load them with k̄_n A · 0.1 mm · |cos| ≈ 15-30 kN, above
  // their F_w ≈ 10 kN (the incremental shear does not see a jump: only the total normal force
  // does).
  IceParams p;
  Scene sc = smallSheet(p, 8.0, 4.0);
  std::uint32_t held = 0;
  for (std::uint32_t i = 0; i < sc.model.size(); ++i)
    if ((sc.state.position[i] - Vec3(4.0, 0.0, 0.0)).head<2>().norm() <
        (sc.state.position[held] - Vec3(4.0, 0.0, 0.0)).head<2>().norm())
      held = i;
  sc.model.flags[held] = kFixed;
  IceSolver s(p, std::move(sc));
  s.setSleeping(quickSleep());
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.02) + 2 * s.sleepParams().check_interval, br);
  ASSERT_EQ(s.awakeCount(), 1u);  // the held one never sleeps
  std::vector<std::uint32_t> bonded;
  for (const auto& [i, j] : s.bondModel().pairs) {
    if (i == held) bonded.push_back(j);
    if (j == held) bonded.push_back(i);
  }
  ASSERT_EQ(bonded.size(), 6u);
  s.state().position[held].x() += 1e-4;  // normal loads 15-30 kN in all six bonds
  const double dt = s.stableTimeStep().dt;
  s.step(dt, 0.0, br);  // the bond kernel sees the move
  // The three on the +x side are pushed into contact, but bonded pairs are no new contact:
  // all six wake by the load change, at the next frontier check.
  for (const std::uint32_t j : bonded) EXPECT_EQ(s.sleepState().awake[j], 0) << j;
  s.step(dt, dt, br);  // the frontier check sees the loads
  for (const std::uint32_t j : bonded) EXPECT_EQ(s.sleepState().awake[j], 1) << j;
  EXPECT_EQ(s.state().velocity[held].squaredNorm(), 0.0);
  const auto& by = s.sleepState().wakes_by;
  EXPECT_EQ(by[static_cast<int>(WakeReason::Load)], 6u);
  EXPECT_EQ(by[static_cast<int>(WakeReason::NewContact)], 0u);
  EXPECT_EQ(by[0] + by[1] + by[2] + by[3], s.sleepState().wakes);
}

TEST(Sleep, AStaticPreloadDoesNotWakeASleeper) {
  // Two held (kFixed) interior spheres 4 m apart are pulled 1 mm apart before anything
  // sleeps, so the sheet between them settles in tension and their neighbours carry static
  // bond loads of several times m g (an edge-held sheet under the ship's push). They fall
  // asleep under that load and stay asleep: the wake test is on the change since then.
  IceParams p;
  Scene sc = smallSheet(p, 8.0, 4.0);
  const std::uint32_t held[2] = {nearest(sc, Vec3(2.0, 0.0, 0.0)),
                                 nearest(sc, Vec3(6.0, 0.0, 0.0))};
  for (const std::uint32_t h : held) sc.model.flags[h] = kFixed;
  sc.state.position[held[0]].x() -= 5e-4;
  sc.state.position[held[1]].x() += 5e-4;
  IceSolver s(p, std::move(sc));
  s.setSleeping(quickSleep());
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.3), br);
  ASSERT_TRUE(br.empty());
  ASSERT_EQ(s.awakeCount(), 2u);  // all but the held ones, despite the loads below
  const double mg = s.particles().mass[held[1]] * p.gravity;
  double max_load = 0.0;
  for (std::uint32_t b = 0; b < s.bondModel().size(); ++b) {
    const auto [i, j] = s.bondModel().pairs[b];
    if (i == held[1] || j == held[1]) max_load = std::max(max_load, s.lastBondForces()[b].norm());
  }
  EXPECT_GT(max_load, 3.0 * mg);  // the per-pair test (load > m g) would wake them
  const auto wakes = s.sleepState().wakes;
  run(s, 2000, br);
  EXPECT_EQ(s.awakeCount(), 2u);
  EXPECT_EQ(s.sleepState().wakes, wakes);  // no sleep/wake flicker either
}

namespace {

/// A sleeping sheet with one held (kFixed) interior sphere h and its bonded neighbour j on
/// the +x side; h is then moved along the bond axis so that the normal load on j changes by
/// `fraction` × F_w(j) (ΔF = k̄_n A δ). Returns whether j is awake two steps later (the step
/// the bond kernel sees the move, then the frontier check), and the number of load wakes.
std::pair<bool, std::uint64_t> loadChangeWakes(double fraction) {
  IceParams p;
  Scene sc = smallSheet(p, 8.0, 4.0);
  const std::uint32_t h = nearest(sc, Vec3(4.0, 0.0, 0.0));
  sc.model.flags[h] = kFixed;
  IceSolver s(p, std::move(sc));
  s.setSleeping(quickSleep());
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.02) + 2 * s.sleepParams().check_interval, br);
  EXPECT_EQ(s.awakeCount(), 1u);
  std::uint32_t bond = 0, j = 0;
  double best = -2.0;
  for (std::uint32_t b = 0; b < s.bondModel().size(); ++b) {
    const auto [a, c] = s.bondModel().pairs[b];
    if (a != h && c != h) continue;
    const std::uint32_t o = a == h ? c : a;
    const Vec3 d = (s.state().position[o] - s.state().position[h]).normalized();
    if (d.x() > best) best = d.x(), j = o, bond = b;
  }
  const Vec3 n = (s.state().position[j] - s.state().position[h]).normalized();
  const double delta = fraction * wakeLoad(s, j) / s.bondModel().normal_stiffness[bond];
  s.state().position[h] -= delta * n;  // stretches the bond h-j by delta
  const double dt = s.stableTimeStep().dt;
  s.step(dt, 0.0, br);
  s.step(dt, dt, br);
  return {s.sleepState().awake[j] != 0,
          s.sleepState().wakes_by[static_cast<int>(WakeReason::Load)]};
}

}  // namespace

TEST(Sleep, ALoadChangeAboveTheWakeLoadWakesASleeper) {
  const auto [awake, load_wakes] = loadChangeWakes(1.2);
  EXPECT_TRUE(awake);
  EXPECT_GE(load_wakes, 1u);
}

TEST(Sleep, ALoadChangeBelowTheWakeLoadDoesNotWakeASleeper) {
  const auto [awake, load_wakes] = loadChangeWakes(0.8);
  EXPECT_FALSE(awake);
  EXPECT_EQ(load_wakes, 0u);
}

TEST(Sleep, WakeRegionWakesExactlyTheParticlesInsideIt) {
  IceParams p;
  IceSolver s(p, smallSheet(p, 10.0, 5.0));
  SleepParams sp = quickSleep();
  sp.wake_distance = 1.5;
  s.setSleeping(sp);
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.02) + 2 * sp.check_interval, br);
  ASSERT_EQ(s.awakeCount(), 0u);
  Aabb hull;  // a 1 m x 1 m x 2 m box (edges off the lattice lines), grown by 1.5 m
  hull.lo = Vec3(4.65, -0.45, -1.0);
  hull.hi = Vec3(5.65, 0.55, 1.0);
  s.setWakeRegion(hull);
  run(s, sp.check_interval, br);  // one wake-region check
  std::uint32_t inside = 0;
  for (std::uint32_t i = 0; i < s.particles().size(); ++i) {
    const Vec3& x = s.state().position[i];
    const bool in =
        x.x() >= 4.65 - 1.5 && x.x() <= 5.65 + 1.5 && x.y() >= -0.45 - 1.5 && x.y() <= 0.55 + 1.5;
    inside += in;
    EXPECT_EQ(s.sleepState().awake[i], in ? 1 : 0) << i << " at " << x.transpose();
  }
  EXPECT_GT(inside, 10u);
  EXPECT_EQ(s.awakeCount(), inside);
  EXPECT_EQ(s.sleepState().wakes_by[static_cast<int>(WakeReason::WakeRegion)], inside);
  // Inside the region nothing falls asleep, however quiet.
  run(s, stepsFor(s, 0.1), br);
  EXPECT_GE(s.awakeCount(), inside);
  // The region gone, the quiet ones sleep again.
  s.setWakeRegion(Aabb{});
  run(s, stepsFor(s, 0.05), br);
  EXPECT_EQ(s.awakeCount(), 0u);
}

TEST(Sleep, NewContactWakesASleepingSphere) {
  // No gravity, no water: the mover keeps 1.5 v_s (awake, but below the 2 v_s of a wake by
  // speed), so only the new contact can wake the sleeper.
  IceParams p;
  p.gravity = 0.0;
  p.water.enabled = false;
  const double gap = 0.005;
  IceSolver s(p, twoSpheres(p, 0.3, gap, 0.0));
  SleepParams sp;
  sp.enabled = true;
  sp.speed = 0.01;
  sp.angular_speed = 0.1;
  sp.quiet_time = 0.01;
  s.setSleeping(sp);
  std::vector<BondBreak> br;
  run(s, stepsFor(s, 0.02), br);
  ASSERT_EQ(s.awakeCount(), 0u);
  SleepState st = s.sleepState();
  st.awake[0] = 1;
  s.restoreSleepState(st);
  s.state().velocity[0] = Vec3(1.5 * sp.speed, 0.0, 0.0);  // towards sphere 1 (+x)
  const double dt = s.stableTimeStep().dt;
  bool touched = false;
  for (int k = 0; k < stepsFor(s, 1.5 * gap / (1.5 * sp.speed)); ++k) {
    const double dist = (s.state().position[1] - s.state().position[0]).norm();
    if (!touched && dist >= 0.6) {
      EXPECT_EQ(s.sleepState().awake[1], 0) << k;
    } else if (!touched) {
      touched = true;
      // Touching now, apart at the last contact update: wakes at the start of this step.
      s.step(dt, k * dt, br);
      EXPECT_EQ(s.sleepState().awake[1], 1) << k;
      continue;
    }
    s.step(dt, k * dt, br);
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(s.sleepState().awake[1], 1);
  EXPECT_GT(s.state().velocity[1].x(), 0.0);  // pushed away after waking
}

namespace {

/// A sheet whose entry third is thrown down and sideways: contacts, breaks, rebuilds,
/// and with sleeping on the quiet far part sleeps and is woken by the spreading motion.
IceSolver disturbedSheet(int threads, const SleepParams* sp) {
  IceParams p;
  p.size_jitter = 0.02;
  IceSolver s(p, smallSheet(p, 9.0, 4.0));
  s.setThreads(threads);
  s.setParallelThreshold(0);
  if (sp) s.setSleeping(*sp);
  for (uint32_t i = 0; i < s.particles().size(); ++i) {
    const Vec3 x = s.state().position[i];
    if (x.x() < 3.0) {
      s.state().velocity[i] = Vec3(-6.0, 0.3 * std::sin(7 * x.y()), -3.0);
      s.state().angular_velocity[i] = Vec3(0.1 * std::cos(3 * x.x()), 0.2, 0.0);
    }
  }
  return s;
}

}  // namespace

TEST(Sleep, NothingAsleepGivesTheAllAwakeResultsBitwise) {
  // Sleeping on with a quiet time no particle reaches: the kernels run over the compact
  // lists, which must reproduce the full loops exactly.
  SleepParams sp;
  sp.enabled = true;
  sp.quiet_time = 1e9;
  IceSolver a = disturbedSheet(2, nullptr), b = disturbedSheet(2, &sp);
  std::vector<BondBreak> ba, bb;
  run(a, 1500, ba);
  run(b, 1500, bb);
  ASSERT_GT(ba.size(), 0u);
  ASSERT_GT(a.neighbourList().builds(), 1u);
  EXPECT_EQ(b.awakeCount(), b.particles().size());
  EXPECT_EQ(ba.size(), bb.size());
  EXPECT_TRUE(bitwiseEqual(a.state().position, b.state().position));
  EXPECT_TRUE(bitwiseEqual(a.state().velocity, b.state().velocity));
  EXPECT_TRUE(bitwiseEqual(a.state().angular_velocity, b.state().angular_velocity));
  EXPECT_EQ(a.meanAwakeFraction(), 1.0);
}

TEST(Sleep, SleepingOffIsTheDefaultAndChangesNothing) {
  SleepParams off;  // enabled = false
  IceSolver a = disturbedSheet(1, nullptr), b = disturbedSheet(1, &off);
  std::vector<BondBreak> ba, bb;
  run(a, 800, ba);
  run(b, 800, bb);
  EXPECT_EQ(ba.size(), bb.size());
  EXPECT_TRUE(bitwiseEqual(a.state().position, b.state().position));
  EXPECT_TRUE(bitwiseEqual(a.state().velocity, b.state().velocity));
  EXPECT_EQ(b.awakeCount(), b.particles().size());
}

TEST(Sleep, ResultsAreBitwiseIndependentOfTheThreadCountWithSleepingOn) {
  SleepParams sp;
  sp.enabled = true;
  sp.quiet_time = 0.01;
  sp.wake_distance = 0.0;
  IceSolver a = disturbedSheet(1, &sp), b = disturbedSheet(2, &sp);
  std::vector<BondBreak> ba, bb;
  run(a, 4000, ba);
  run(b, 4000, bb);
  // The scene exercised sleeping and waking, breaks and Verlet rebuilds.
  ASSERT_GT(a.sleepState().sleeps, 20u);
  ASSERT_GT(a.sleepState().wakes, 5u);
  ASSERT_GT(ba.size(), 0u);
  ASSERT_GT(a.neighbourList().builds(), 1u);
  EXPECT_LT(a.awakeCount(), a.particles().size());
  EXPECT_EQ(a.awakeCount(), b.awakeCount());
  EXPECT_EQ(a.sleepState().awake, b.sleepState().awake);
  EXPECT_EQ(a.sleepState().quiet_time, b.sleepState().quiet_time);
  EXPECT_EQ(a.sleepState().sleeps, b.sleepState().sleeps);
  EXPECT_EQ(a.sleepState().wakes, b.sleepState().wakes);
  ASSERT_EQ(ba.size(), bb.size());
  for (size_t k = 0; k < ba.size(); ++k) EXPECT_EQ(ba[k].bond, bb[k].bond);
  EXPECT_TRUE(bitwiseEqual(a.state().position, b.state().position));
  EXPECT_TRUE(bitwiseEqual(a.state().velocity, b.state().velocity));
  EXPECT_TRUE(bitwiseEqual(a.state().angular_velocity, b.state().angular_velocity));
  std::printf(
      "[measured] disturbed sheet, sleeping on: %u of %u awake at the end, %llu sleeps, "
      "%llu wakes, mean awake fraction %.3f\n",
      a.awakeCount(), a.particles().size(), static_cast<unsigned long long>(a.sleepState().sleeps),
      static_cast<unsigned long long>(a.sleepState().wakes), a.meanAwakeFraction());
}
