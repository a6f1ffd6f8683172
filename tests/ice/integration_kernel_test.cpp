// Unit tests of ice/src/integration_kernel.cpp: the packs of integratePacks and
// integrateListPacks (4 lanes, and 8 with AVX-512) against integrateOne, bitwise, on random
// particles that reach every branch of the update (free, held at the boundary, fixed; spinning
// or not; the orientation's series and exact normalisation; above and below the sleep speeds),
// and integrateOne against the leapfrog step of docs/model.md#integration for one particle;
// likewise the prediction at the start of a step (predictPacks, predictListPacks against
// predictOne; predictOne against v̂ = v + F dt/(2m)).
#include "integration_kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

using namespace icedem::ice;
using namespace icedem::ice::detail;

namespace {

constexpr int kParticles = 16 * kIntegrationLanes + 5;  // whole packs and a remainder

/// Particle arrays and the constants of an integration pass.
struct MotionCase {
  std::vector<std::uint8_t> flags, moving;
  std::vector<double> inv_m, inv_i;
  std::vector<Vec3> rest, force, torque, x, v, w;
  std::vector<Quat> q;
  double dt = 1e-3;
  bool sleeping = true;
  double vs2 = 0.25, ws2 = 0.5;

  explicit MotionCase(std::uint64_t seed, int n = kParticles)
      : flags(n),
        moving(n),
        inv_m(n),
        inv_i(n),
        rest(n),
        force(n),
        torque(n),
        x(n),
        v(n),
        w(n),
        q(n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    auto vec = [&](double s) -> Vec3 { return Vec3(gauss(rng), gauss(rng), gauss(rng)) * s; };
    for (int i = 0; i < n; ++i) {
      const int k = i % 13;
      flags[i] = k == 0 ? kFixed : (k == 1 || k == 5) ? kBoundary : 0;
      if (k == 9) flags[i] = kFixed | kBoundary;
      inv_m[i] = 1.0 / (50.0 + 100.0 * u01(rng));
      inv_i[i] = 1.0 / (2.0 + 5.0 * u01(rng));
      rest[i] = vec(10.0);
      x[i] = rest[i] + vec(0.1);
      v[i] = vec(k == 3 ? 0.01 : 1.0);  // k == 3: below v_s and ω_s
      force[i] = vec(k == 3 ? 0.1 : 100.0);
      // ω: zero (k == 4: q unchanged), slow (|ω dt/2|² < 1e-8: the series), fast (exact form).
      const double spin = k == 4 ? 0.0 : (k % 2 == 0 || k == 3 ? 1e-2 : 10.0);
      w[i] = vec(spin);
      torque[i] = vec(k == 4 ? 0.0 : spin);
      q[i] = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
      if (k == 8) q[i].coeffs() *= 1.0 + 1e-6;  // off unit: the exact form with a slow spin
      moving[i] = k == 11 ? 1 : 0;
    }
  }

  IntegrationArrays arrays() {
    return {.flags = flags.data(),
            .inv_mass = inv_m.data(),
            .inv_inertia = inv_i.data(),
            .rest_position = rest.data(),
            .force = force.data(),
            .torque = torque.data(),
            .position = x.data(),
            .velocity = v.data(),
            .angular_velocity = w.data(),
            .orientation = q.data(),
            .moving = moving.data(),
            .dt = dt,
            .sleeping = sleeping,
            .vs2 = vs2,
            .ws2 = ws2};
  }
};

template <class T>
int differing(const std::vector<T>& a, const std::vector<T>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
  return n;
}

void expectSameState(const MotionCase& one, const MotionCase& packs, const char* what) {
  EXPECT_EQ(differing(one.x, packs.x), 0) << what << ": positions differ";
  EXPECT_EQ(differing(one.v, packs.v), 0) << what << ": velocities differ";
  EXPECT_EQ(differing(one.w, packs.w), 0) << what << ": angular velocities differ";
  EXPECT_EQ(differing(one.q, packs.q), 0) << what << ": orientations differ";
  EXPECT_EQ(one.moving, packs.moving) << what << ": moving flags differ";
}

std::vector<int> laneCounts() {
  std::vector<int> l{4};
  MotionCase probe(0, 8);
  try {
    integratePacks(probe.arrays(), 0, 8, 8);
    l.push_back(8);
  } catch (const std::invalid_argument&) {
    std::printf("no 8-lane integration packs on this CPU or build: only 4 lanes tested\n");
  }
  return l;
}

/// integrateOne on one copy, integratePacks(lanes) on the whole packs of another and
/// integrateOne on its remainder; expects the same bits.
void expectPacksAreIntegrateOne(const MotionCase& c, int lanes) {
  MotionCase one = c, packs = c;
  const auto n = static_cast<std::int64_t>(c.x.size());
  const IntegrationArrays a1 = one.arrays();
  for (std::int64_t i = 0; i < n; ++i) integrateOne(a1, i);
  const IntegrationArrays ap = packs.arrays();
  const std::int64_t whole = n / kIntegrationLanes * kIntegrationLanes;
  integratePacks(ap, 0, whole, lanes);
  for (std::int64_t i = whole; i < n; ++i) integrateOne(ap, i);
  expectSameState(one, packs, lanes == 8 ? "8 lanes" : "4 lanes");
}

TEST(IntegrationKernel, PacksGiveIntegrateOnesBits) {
  for (int lanes : laneCounts())
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      MotionCase c(seed);
      expectPacksAreIntegrateOne(c, lanes);
      c.sleeping = false;
      expectPacksAreIntegrateOne(c, lanes);
    }
}

TEST(IntegrationKernel, ListPacksGiveIntegrateOnesBits) {
  // A shuffled subset (an awake list) whose length is no multiple of 4 or 8; the particles
  // outside it must keep their state.
  for (int lanes : laneCounts())
    for (std::uint64_t seed : {7u, 8u}) {
      const MotionCase c(seed);
      std::vector<std::uint32_t> ids;
      std::mt19937_64 rng(seed);
      for (std::uint32_t i = 0; i < c.x.size(); ++i)
        if (rng() % 3 != 0) ids.push_back(i);
      std::shuffle(ids.begin(), ids.end(), rng);
      ids.resize(ids.size() / 8 * 8 + 3);
      MotionCase one = c, packs = c;
      const IntegrationArrays a1 = one.arrays();
      for (auto i : ids) integrateOne(a1, i);
      integrateListPacks(packs.arrays(), ids.data(), static_cast<std::int64_t>(ids.size()), lanes);
      expectSameState(one, packs, lanes == 8 ? "8 lanes, list" : "4 lanes, list");
      EXPECT_GT(differing(c.x, one.x), 0);  // the list moved something
    }
}

TEST(IntegrationKernel, TheCaseReachesEveryBranch) {
  // Guards the tests above: their particles must include each branch of the update.
  MotionCase c(1);
  MotionCase after = c;
  const IntegrationArrays a = after.arrays();
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(c.x.size()); ++i) integrateOne(a, i);
  int fixed = 0, held = 0, free = 0, still_q = 0, series = 0, exact = 0, marked = 0, quiet = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (c.flags[i] & kFixed) {
      ++fixed;
      continue;
    }
    ++((c.flags[i] & kBoundary) ? held : free);
    const Vec3 h = (0.5 * c.dt) * after.w[i];
    if (h.squaredNorm() == 0.0) {
      ++still_q;
    } else {
      const Quat qn = Quat(1.0, h.x(), h.y(), h.z()) * c.q[i];
      ++(std::abs(qn.squaredNorm() - 1.0) < 1e-8 ? series : exact);
    }
    const bool fast = after.v[i].squaredNorm() > c.vs2 || after.w[i].squaredNorm() > c.ws2;
    if (!(c.flags[i] & kBoundary)) (fast ? marked : quiet) += c.moving[i] == 0;
  }
  EXPECT_GT(fixed, 2);
  EXPECT_GT(held, 2);
  EXPECT_GT(free, 2);
  EXPECT_GT(still_q, 2);
  EXPECT_GT(series, 2);
  EXPECT_GT(exact, 2);
  EXPECT_GT(marked, 2);
  EXPECT_GT(quiet, 2);
}

TEST(IntegrationKernel, IntegrateOneIsTheLeapfrogStep) {
  // v_{n+1/2} = v_{n-1/2} + F dt/m, x_{n+1} = x_n + v_{n+1/2} dt (docs/model.md#integration);
  // held: rest x, y and no horizontal velocity; fixed: nothing changes; q turns by |ω| dt about
  // ω and stays a unit quaternion.
  MotionCase c(5, 3);
  c.flags = {0, kBoundary, kFixed};
  const MotionCase before = c;
  const IntegrationArrays a = c.arrays();
  for (int i = 0; i < 3; ++i) integrateOne(a, i);
  const double dt = c.dt;
  const Vec3 v0 = before.v[0] + before.force[0] * before.inv_m[0] * dt;
  EXPECT_LT((c.v[0] - v0).norm(), 1e-12);
  EXPECT_LT((c.x[0] - (before.x[0] + v0 * dt)).norm(), 1e-12);
  const Vec3 w0 = before.w[0] + before.torque[0] * before.inv_i[0] * dt;
  EXPECT_LT((c.w[0] - w0).norm(), 1e-12);
  const Quat turned = Quat(Eigen::AngleAxisd(w0.norm() * dt, w0.normalized())) * before.q[0];
  EXPECT_LT(turned.angularDistance(c.q[0]), 1e-3 * w0.norm() * dt);
  EXPECT_NEAR(c.q[0].norm(), 1.0, 1e-14);
  const Vec3 v1 = before.v[1] + before.force[1] * before.inv_m[1] * dt;
  EXPECT_EQ(c.v[1].x(), 0.0);
  EXPECT_EQ(c.v[1].y(), 0.0);
  EXPECT_NEAR(c.v[1].z(), v1.z(), 1e-12);
  EXPECT_EQ(c.x[1].x(), before.rest[1].x());
  EXPECT_EQ(c.x[1].y(), before.rest[1].y());
  EXPECT_NEAR(c.x[1].z(), before.x[1].z() + v1.z() * dt, 1e-12);
  EXPECT_EQ(c.x[2], before.x[2]);
  EXPECT_EQ(c.v[2], before.v[2]);
  EXPECT_EQ(c.w[2], before.w[2]);
  EXPECT_EQ(c.q[2].coeffs(), before.q[2].coeffs());
}

/// The inputs of a step's start: MotionCase's particles, their last forces, a Verlet list built
/// at positions that some particles have left by more than half the skin.
struct PredictionCase : MotionCase {
  std::vector<Vec3> built, vd, wd;
  double skin = 0.06;
  bool have_list = true;

  explicit PredictionCase(std::uint64_t seed, int n = kParticles)
      : MotionCase(seed, n), built(n), vd(n), wd(n) {
    std::mt19937_64 rng(seed + 100);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      // Every 17th moved farther than skin/2 = 0.03 m; the others by at most 0.02 m.
      const Vec3 dir = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
      built[i] = x[i] - dir * (i % 17 == 5 ? 0.05 : 0.02 * std::abs(std::sin(i + 1.0)));
      vd[i] = Vec3(gauss(rng), gauss(rng), gauss(rng));  // overwritten
      wd[i] = vd[i];
    }
  }

  PredictionArrays prediction() {
    return {.flags = flags.data(),
            .inv_mass = inv_m.data(),
            .inv_inertia = inv_i.data(),
            .velocity = v.data(),
            .angular_velocity = w.data(),
            .position = x.data(),
            .built_at = have_list ? built.data() : nullptr,
            .force = force.data(),
            .torque = torque.data(),
            .damp_velocity = vd.data(),
            .damp_angular_velocity = wd.data(),
            .half_dt = 0.5 * dt,
            .have_list = have_list,
            .limit2 = 0.25 * skin * skin};
  }
};

void expectSamePrediction(const PredictionCase& one, const PredictionCase& packs,
                          const char* what) {
  EXPECT_EQ(differing(one.vd, packs.vd), 0) << what << ": predicted velocities differ";
  EXPECT_EQ(differing(one.wd, packs.wd), 0) << what << ": predicted angular velocities differ";
  EXPECT_EQ(differing(one.force, packs.force), 0) << what << ": forces not zeroed alike";
  EXPECT_EQ(differing(one.torque, packs.torque), 0) << what << ": torques not zeroed alike";
}

TEST(IntegrationKernel, PredictionPacksGivePredictOnesBits) {
  for (int lanes : laneCounts())
    for (std::uint64_t seed : {1u, 2u}) {
      for (bool list : {true, false}) {
        PredictionCase c(seed);
        c.have_list = list;
        PredictionCase one = c, packs = c;
        const auto n = static_cast<std::int64_t>(c.x.size());
        const PredictionArrays a1 = one.prediction();
        std::vector<int> moved_one;
        for (std::int64_t i = 0; i < n; ++i)
          if (predictOne(a1, i)) moved_one.push_back(static_cast<int>(i));
        EXPECT_EQ(moved_one.empty(), !list);
        // Pack by pack: each reports whether one of its own particles moved.
        const PredictionArrays ap = packs.prediction();
        const std::int64_t whole = n / kIntegrationLanes * kIntegrationLanes;
        for (std::int64_t b = 0; b < whole; b += kIntegrationLanes) {
          const bool expected = std::any_of(moved_one.begin(), moved_one.end(), [&](int i) {
            return i >= b && i < b + kIntegrationLanes;
          });
          EXPECT_EQ(predictPacks(ap, b, b + kIntegrationLanes, lanes), expected) << "pack at " << b;
        }
        for (std::int64_t i = whole; i < n; ++i) predictOne(ap, i);
        expectSamePrediction(one, packs, lanes == 8 ? "8 lanes" : "4 lanes");

        // The awake list: a shuffled subset, no multiple of 4 or 8.
        PredictionCase lone = c, lpacks = c;
        std::vector<std::uint32_t> ids;
        std::mt19937_64 rng(seed);
        for (std::uint32_t i = 0; i < c.x.size(); ++i)
          if (rng() % 3 != 0) ids.push_back(i);
        std::shuffle(ids.begin(), ids.end(), rng);
        ids.resize(ids.size() / 8 * 8 + 5);
        const PredictionArrays l1 = lone.prediction();
        bool any = false;
        for (auto i : ids) any |= predictOne(l1, i);
        EXPECT_EQ(predictListPacks(lpacks.prediction(), ids.data(),
                                   static_cast<std::int64_t>(ids.size()), lanes),
                  any);
        expectSamePrediction(lone, lpacks, lanes == 8 ? "8 lanes, list" : "4 lanes, list");
      }
    }
}

TEST(IntegrationKernel, PredictOneIsTheHalfStepPrediction) {
  // v̂_n = v_{n-1/2} + F_{n-1} dt/(2m), likewise ω̂ (docs/model.md#integration); held: v̂_x,y =
  // 0; fixed: its given velocities; then F = T = 0.
  PredictionCase c(6, 3);
  c.flags = {0, kBoundary, kFixed};
  const PredictionCase before = c;
  const PredictionArrays a = c.prediction();
  for (int i = 0; i < 3; ++i) predictOne(a, i);
  const double h = 0.5 * c.dt;
  EXPECT_LT((c.vd[0] - (before.v[0] + before.force[0] * before.inv_m[0] * h)).norm(), 1e-12);
  EXPECT_LT((c.wd[0] - (before.w[0] + before.torque[0] * before.inv_i[0] * h)).norm(), 1e-12);
  EXPECT_EQ(c.vd[1].x(), 0.0);
  EXPECT_EQ(c.vd[1].y(), 0.0);
  EXPECT_NEAR(c.vd[1].z(), before.v[1].z() + before.force[1].z() * before.inv_m[1] * h, 1e-12);
  EXPECT_EQ(c.vd[2], before.v[2]);
  EXPECT_EQ(c.wd[2], before.w[2]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.force[i], Vec3::Zero());
    EXPECT_EQ(c.torque[i], Vec3::Zero());
  }
}

}  // namespace
