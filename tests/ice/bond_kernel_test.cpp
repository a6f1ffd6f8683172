// Unit tests of ice/src/bond_kernel.cpp (through IceSolver::computeBonds): the 4-lane and the
// 8-lane (AVX-512) bond kernels against the scalar reference law of bond_law_reference.hpp,
// which is written from docs/model.md#parallel-bonds, on random bonds with random stored loads,
// frame turns, velocities, spins and predicted velocities; and against each other bitwise.
// Each test runs on every kernel this CPU has (useBondKernel); without AVX-512 the 8-lane
// runs are skipped with a message.
//
// Tolerance: every output within 1e-13 of the bond's own scale (the largest magnitude among
// its forces, moments × 1/R̄ and stresses × A). The two implementations turn the bond frame by
// different formulas of the same rotation (Rodrigues by hand against Eigen's FromTwoVectors;
// the Cayley twist against an AngleAxis of 2 atan(θ/2)), so they agree to rounding, not
// bitwise: the largest difference measured is printed. Bitwise is checked where it is
// claimed: a bond's result does not depend on which other bonds share its pack, nor on the
// kernel's width.
#include "bond_kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bond_law_reference.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

constexpr std::uint32_t kBonds = 999;  // not a multiple of four or eight: partial packs too
constexpr double kDt = 2.0e-5;         // s

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

Vec3 perpendicular(const Vec3& v, const Vec3& n) {
  return v - n.dot(v) * n;
}

/// kBonds isolated bonded pairs (particles 2k, 2k+1), 5 m apart so no contact acts, with random
/// radii, directions, gaps, stored loads, an old normal turned from the current one, random
/// half-step and predicted velocities. Gravity, water and boundaries off, so that after
/// computeBonds the force and torque on each particle are its bond's alone.
struct RandomBonds {
  IceSolver ice;
  std::vector<Vec3> last_force, last_torque;  // [N] set before beginStep: v̂ = v + F dt/(2m)

  static IceParams params() {
    IceParams p;
    p.gravity = 0.0;
    p.water.enabled = false;
    p.boundary.edges.clear();
    p.bond.stiffness_ratio = 2.6;  // not the default 2: the ratio's use is checked
    p.bond.radius_ratio = 0.8;
    p.bond.damping_ratio = 0.3;
    return p;
  }

  static Scene scene(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Scene s;
    const IceParams p = params();
    for (std::uint32_t k = 0; k < kBonds; ++k) {
      const Vec3 origin(5.0 * (k % 32), 5.0 * (k / 32), 0.0);
      const double ri = 0.1 + 0.3 * u(rng), rj = 0.1 + 0.3 * u(rng);
      const Vec3 n = randomUnit(rng);
      // Gap >= 0.3 % of r_i + r_j: the perturbation below (<= 0.16 %) never makes them touch.
      const double gap = (0.003 + 0.01 * u(rng)) * (ri + rj);
      const auto i = addSphere(s, origin, ri, p.density);
      const auto j = addSphere(s, origin + (ri + rj + gap) * n, rj, p.density);
      s.bonds.push_back({i, j});
    }
    return s;
  }

  explicit RandomBonds(std::uint64_t seed) : RandomBonds(seed, std::mt19937_64(seed)) {}

 private:
  RandomBonds(std::uint64_t, std::mt19937_64 rng) : ice(params(), scene(rng)) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](double scale) { return Vec3(scale * u(rng), scale * u(rng), scale * u(rng)); };
    ice.setThreads(1);
    ParticleState& st = ice.state();
    const BondModel& bm = ice.bondModel();
    BondState& bs = ice.bondState();
    const std::uint32_t n = ice.particles().size();
    for (std::uint32_t k = 0; k < kBonds; ++k) {
      const auto [i, j] = bm.pairs[k];
      // Stretch or compress by up to 1e-3 of the rest length and move j sideways a little.
      const Vec3 nn = (st.position[j] - st.position[i]).normalized();
      st.position[j] += 1e-3 * bm.rest_length[k] * (u(rng) * nn + 0.3 * vec(1.0));
      const Vec3 now = (st.position[j] - st.position[i]).normalized();
      // The old normal: the current one turned by up to 0.02 rad.
      const Vec3 axis = randomUnit(rng);
      bs.normal[k] = Eigen::AngleAxisd(0.02 * u(rng), axis) * now;
      const Vec3& old = bs.normal[k];
      const double kn = bm.normal_stiffness[k];
      bs.shear_force[k] = perpendicular(vec(1e-4 * kn * bm.radius[k]), old);
      bs.bend_moment[k] = perpendicular(vec(1e-4 * kn * bm.radius[k] * bm.radius[k]), old);
      bs.twist_moment[k] = 1e-4 * kn * bm.radius[k] * bm.radius[k] * u(rng);
      // Spins up to 50 rad/s make the twist θ up to 1e-3 rad per step.
      for (const auto a : {i, j}) {
        st.velocity[a] = vec(0.5);
        st.angular_velocity[a] = vec(50.0);
      }
    }
    last_force.resize(n);
    last_torque.resize(n);
    // Predicted velocities up to 0.1 m/s and 10 rad/s away from the half-step ones, so that
    // a dashpot fed the wrong velocity shows.
    const auto& pm = ice.particles();
    for (std::uint32_t a = 0; a < n; ++a) {
      last_force[a] = vec(0.2 * pm.mass[a] / kDt);
      last_torque[a] = vec(20.0 * pm.inertia[a] / kDt);
    }
  }

 public:
  /// beginStep (predicted velocities from last_force/torque) and computeBonds.
  void update() {
    ice.setLastStep(kDt);
    std::copy(last_force.begin(), last_force.end(), ice.state().force.begin());
    std::copy(last_torque.begin(), last_torque.end(), ice.state().torque.begin());
    ice.beginStep();
    ice.computeContacts();
    ice.computeBonds();
    // No pair touches: the gathered force and torque are the bonds' alone.
    for (const double d : ice.contactState().overlap) EXPECT_EQ(d, 0.0);
  }
};

double maxNorm(std::initializer_list<double> v) {
  return *std::max_element(v.begin(), v.end());
}

/// Makes computeBonds use the kernel of `lanes` lanes while in scope (the detected one after).
struct UseKernel {
  explicit UseKernel(int lanes) : available(detail::useBondKernel(lanes)) {}
  ~UseKernel() { detail::useBondKernel(0); }
  UseKernel(const UseKernel&) = delete;
  UseKernel& operator=(const UseKernel&) = delete;
  bool available;
};

/// The kernels to test: 4 lanes always, 8 where this CPU and build have AVX-512.
std::vector<int> kernelLanes() {
  std::vector<int> lanes{4};
  if (UseKernel(8).available)
    lanes.push_back(8);
  else
    std::printf("[skipped] no 8-lane (AVX-512) bond kernel on this CPU or build\n");
  return lanes;
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool sameBits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

/// Expects every output of the bonds with keep(b) and the gathered force and torque of every
/// particle bitwise equal in the two solvers.
template <class Keep>
void expectSameBits(const IceSolver& x, const IceSolver& y, Keep keep, const char* what) {
  const BondState& a = x.bondState();
  const BondState& s = y.bondState();
  int differ = 0;
  for (std::uint32_t b = 0; b < kBonds; ++b) {
    if (!keep(b)) continue;
    const bool same =
        sameBits(a.normal[b], s.normal[b]) && sameBits(a.normal_force[b], s.normal_force[b]) &&
        sameBits(a.shear_force[b], s.shear_force[b]) &&
        sameBits(a.twist_moment[b], s.twist_moment[b]) &&
        sameBits(a.bend_moment[b], s.bend_moment[b]) && sameBits(a.sigma_max[b], s.sigma_max[b]) &&
        sameBits(a.tau_max[b], s.tau_max[b]);
    if (!same && ++differ <= 5) ADD_FAILURE() << what << ": bond " << b << " differs";
  }
  for (std::uint32_t p = 0; p < x.particles().size(); ++p) {
    const bool same = sameBits(x.state().force[p], y.state().force[p]) &&
                      sameBits(x.state().torque[p], y.state().torque[p]);
    if (!same && ++differ <= 10) ADD_FAILURE() << what << ": particle " << p << " differs";
  }
  EXPECT_EQ(differ, 0) << what;
}

}  // namespace

TEST(BondKernel, MatchesTheScalarReferenceLawOnRandomBonds) {
  for (const int lanes : kernelLanes())
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const UseKernel kernel(lanes);
      RandomBonds rb(seed);
      IceSolver& ice = rb.ice;
      const BondModel& bm = ice.bondModel();
      // The reference reads the state before the update.
      ice.setLastStep(kDt);
      std::vector<reference::BondInput> inputs(kBonds);
      {
        // v̂ as beginStep predicts it: v + F dt/(2m) (no particle is fixed or held).
        const auto& pm = ice.particles();
        const auto& st = ice.state();
        std::vector<Vec3> vd(pm.size()), wd(pm.size());
        for (std::uint32_t a = 0; a < pm.size(); ++a) {
          vd[a] = st.velocity[a] + (pm.inv_mass[a] * 0.5 * kDt) * rb.last_force[a];
          wd[a] = st.angular_velocity[a] + (pm.inv_inertia[a] * 0.5 * kDt) * rb.last_torque[a];
        }
        for (std::uint32_t b = 0; b < kBonds; ++b)
          inputs[b] =
              reference::bondInput(pm, st, vd.data(), wd.data(), bm, ice.bondState(), b, kDt);
      }
      rb.update();
      const BondState& bs = ice.bondState();
      const ParticleState& st = ice.state();
      double worst = 0.0;  // largest difference relative to the bond's scale
      for (std::uint32_t b = 0; b < kBonds; ++b) {
        const reference::BondOutput ref = reference::updateBond(inputs[b]);
        const auto [i, j] = bm.pairs[b];
        const double rbar = bm.radius[b], area = bm.area[b];
        const double scale =
            maxNorm({std::abs(ref.fn), ref.fs.norm(), std::abs(ref.mn) / rbar, ref.ms.norm() / rbar,
                     std::abs(ref.sigma) * area, ref.tau * area, ref.force_i.norm(),
                     ref.torque_i.norm() / rbar, ref.torque_j.norm() / rbar});
        const double tol = 1e-13 * scale;
        auto check = [&](double got, double want, const char* what) {
          worst = std::max(worst, std::abs(got - want) / scale);
          EXPECT_NEAR(got, want, tol)
              << what << ", bond " << b << ", seed " << seed << ", " << lanes << " lanes";
        };
        auto check3 = [&](const Vec3& got, const Vec3& want, const char* what) {
          worst = std::max(worst, (got - want).norm() / scale);
          EXPECT_LE((got - want).norm(), tol)
              << what << ", bond " << b << ", seed " << seed << ", " << lanes
              << " lanes: " << got.transpose() << " vs " << want.transpose();
        };
        check3(bs.normal[b] * scale, ref.normal * scale, "normal");
        check(bs.normal_force[b], ref.fn, "F_n");
        check3(bs.shear_force[b], ref.fs, "F_s");
        check(bs.twist_moment[b] / rbar, ref.mn / rbar, "M_n / R");
        check3(bs.bend_moment[b] / rbar, ref.ms / rbar, "M_s / R");
        check(bs.sigma_max[b] * area, ref.sigma * area, "sigma_max A");
        check(bs.tau_max[b] * area, ref.tau * area, "tau_max A");
        // One bond per particle: the gathered force and torque are this bond's.
        check3(st.force[i], ref.force_i, "force on i");
        check3(st.force[j], -ref.force_i, "force on j");
        check3(st.torque[i] / rbar, ref.torque_i / rbar, "torque on i / R");
        check3(st.torque[j] / rbar, ref.torque_j / rbar, "torque on j / R");
      }
      std::printf(
          "[measured] %d lanes, seed %llu: largest kernel-reference difference %.2e of the bond "
          "scale\n",
          lanes, static_cast<unsigned long long>(seed), worst);
    }
}

TEST(BondKernel, ABondsResultDoesNotDependOnItsPack) {
  // All bonds intact, then every third bond broken: the remaining bonds fall into other packs
  // (and other partial packs) and must give the same bits.
  for (const int lanes : kernelLanes()) {
    const UseKernel kernel(lanes);
    RandomBonds all(7), some(7);
    for (std::uint32_t b = 0; b < kBonds; b += 3) some.ice.bondState().intact[b] = 0;
    all.update();
    some.update();
    // Every particle of an intact bond: its one bond's force and torque.
    const auto& pairs = all.ice.bondModel().pairs;
    const auto intact = [](std::uint32_t b) { return b % 3 != 0; };
    const BondState& a = all.ice.bondState();
    const BondState& s = some.ice.bondState();
    int differ = 0;
    for (std::uint32_t b = 0; b < kBonds; ++b) {
      if (!intact(b)) continue;
      const auto [i, j] = pairs[b];
      const bool same = sameBits(a.normal_force[b], s.normal_force[b]) &&
                        sameBits(a.shear_force[b], s.shear_force[b]) &&
                        sameBits(a.twist_moment[b], s.twist_moment[b]) &&
                        sameBits(a.bend_moment[b], s.bend_moment[b]) &&
                        sameBits(a.sigma_max[b], s.sigma_max[b]) &&
                        sameBits(a.tau_max[b], s.tau_max[b]) &&
                        sameBits(all.ice.state().force[i], some.ice.state().force[i]) &&
                        sameBits(all.ice.state().torque[i], some.ice.state().torque[i]) &&
                        sameBits(all.ice.state().force[j], some.ice.state().force[j]) &&
                        sameBits(all.ice.state().torque[j], some.ice.state().torque[j]);
      if (!same && ++differ <= 5) ADD_FAILURE() << lanes << " lanes: bond " << b << " differs";
    }
    EXPECT_EQ(differ, 0) << lanes << " lanes";
    // A broken bond exerts nothing.
    const auto [i0, j0] = pairs[0];
    EXPECT_EQ(some.ice.state().force[i0], Vec3::Zero());
    EXPECT_EQ(some.ice.state().torque[j0], Vec3::Zero());
  }
}

TEST(BondKernel, TheEightLaneKernelGivesTheFourLaneBits) {
  if (!UseKernel(8).available) GTEST_SKIP() << "no 8-lane (AVX-512) bond kernel here";
  // The same bonds on both kernels, with these sets of intact bonds: all (full packs of
  // consecutive bonds, the last pack partial); every third broken (packs of scattered bonds);
  // and, for k = 1..7, a pack of k bonds after 0, 1, 2, 3 full packs of eight in each chunk of
  // 256 bonds that computeBonds splits the list into (solver_bonds.cpp): partial packs of
  // every size.
  struct Pattern {
    const char* name;
    int k;  // 0: all or every third
    bool every_third;
  };
  std::vector<Pattern> patterns{{"all intact", 0, false}, {"every third broken", 0, true}};
  for (int k = 1; k < 8; ++k) patterns.push_back({"a partial pack per chunk", k, false});
  for (const Pattern& pat : patterns) {
    const auto intact = [&](std::uint32_t b) {
      if (pat.every_third) return b % 3 != 0;
      if (pat.k == 0) return true;
      return b % 256 < 8 * (b / 256) + static_cast<std::uint32_t>(pat.k);
    };
    RandomBonds four(11), eight(11);
    for (std::uint32_t b = 0; b < kBonds; ++b) {
      four.ice.bondState().intact[b] = intact(b);
      eight.ice.bondState().intact[b] = intact(b);
    }
    {
      const UseKernel kernel(4);
      ASSERT_EQ(detail::bondKernel().lanes, 4);
      four.update();
    }
    {
      const UseKernel kernel(8);
      ASSERT_EQ(detail::bondKernel().lanes, 8);
      eight.update();
    }
    std::string what = std::string(pat.name) + " (k = " + std::to_string(pat.k) + ")";
    expectSameBits(four.ice, eight.ice, intact, what.c_str());
    // Broken bonds were not touched.
    for (std::uint32_t b = 0; b < kBonds; ++b) {
      if (!intact(b)) {
        EXPECT_EQ(eight.ice.bondState().sigma_max[b], 0.0) << b;
      }
    }
  }
}
