// The integration pass and the start of a step's prediction in packs (integration_kernel.hpp for
// the contract): one template each on the lane count W, instantiated with W = 4 (the portable build
// and its avx2 clone) and W = 8 (AVX-512, on x86-64 with GCC). Each lane does integrateOne's
// (predictOne's) operations in its order, the quaternion product and norm with the association of
// Eigen's (SSE2) ones; the particle kinds and the normalisation's two forms become per-lane
// selects.
#include "integration_kernel.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "simd_lanes.hpp"

namespace icedem::ice::detail {

void integrateOne(const IntegrationArrays& a, std::int64_t i) {
  const std::uint8_t flags = a.flags[i];
  if (flags & kFixed) return;
  const double dt = a.dt;
  Vec3& v = a.velocity[i];
  Vec3& w = a.angular_velocity[i];
  Vec3& x = a.position[i];
  v += (a.inv_mass[i] * dt) * a.force[i];
  w += (a.inv_inertia[i] * dt) * a.torque[i];
  // Sleep criterion (solver.hpp header): above v_s or ω_s at any step resets the timer.
  if (a.sleeping && (v.squaredNorm() > a.vs2 || w.squaredNorm() > a.ws2)) a.moving[i] = 1;
  if (flags & kBoundary) {
    v.x() = 0.0;
    v.y() = 0.0;
    x.x() = a.rest_position[i].x();
    x.y() = a.rest_position[i].y();
    x.z() += v.z() * dt;
  } else {
    x += v * dt;
  }
  // q ← dq q with dq = (1, ω dt/2), then normalised: a unit quaternion turning by
  // 2 atan(|ω| dt/2) ≈ |ω| dt about ω (second order, no trigonometric call). Nothing in the
  // step reads q (the bond law turns its loads with the bond frame and ω: bonds.hpp); it is
  // state for the checkpoint. Normalising: with e = |dq q|² - 1 (= |ω dt/2|² for a unit q),
  // 1/√(1+e) = 1 - e/2 + 3e²/8 - ...; for |e| < 1e-8 the first two terms leave 4e-17,
  // below the rounding of |q| (no square root and no division per sphere); else exact.
  const Vec3 h = (0.5 * dt) * w;
  if (h.squaredNorm() > 0.0) {
    Quat qn = Quat(1.0, h.x(), h.y(), h.z()) * a.orientation[i];
    const double n2 = qn.squaredNorm();
    const double e = n2 - 1.0;
    qn.coeffs() *= std::abs(e) < 1e-8 ? 1.0 - 0.5 * e : 1.0 / std::sqrt(n2);
    a.orientation[i] = qn;
  }
}

bool predictOne(const PredictionArrays& a, std::int64_t i) {
  const Vec3& v = a.velocity[i];
  const Vec3& w = a.angular_velocity[i];
  Vec3& f = a.force[i];
  Vec3& t = a.torque[i];
  Vec3& vd = a.damp_velocity[i];
  Vec3& wd = a.damp_angular_velocity[i];
  if (a.flags[i] & kFixed) {
    vd = v;
    wd = w;
  } else {
    vd = v + (a.inv_mass[i] * a.half_dt) * f;
    wd = w + (a.inv_inertia[i] * a.half_dt) * t;
    if (a.flags[i] & kBoundary) vd.x() = vd.y() = 0.0;
  }
  f.setZero();
  t.setZero();
  return a.have_list && (a.position[i] - a.built_at[i]).squaredNorm() > a.limit2;
}

namespace {

using namespace lanes;

/// A quaternion of lanes (Eigen's coefficient order x, y, z, w).
template <class D>
struct Q4 {
  D x, y, z, w;
};

template <int W, class At>
inline Q4<typename Lanes<W>::D> loadQuats(const Quat* q, const At& at) {
  using D = typename Lanes<W>::D;
  const auto seq = std::make_index_sequence<W>();
  return {lanesOf<D>([&](int l) { return q[at.index(l)].x(); }, seq),
          lanesOf<D>([&](int l) { return q[at.index(l)].y(); }, seq),
          lanesOf<D>([&](int l) { return q[at.index(l)].z(); }, seq),
          lanesOf<D>([&](int l) { return q[at.index(l)].w(); }, seq)};
}
template <int W, class At>
inline void storeQuats(Quat* q, const At& at, const Q4<typename Lanes<W>::D>& v) {
  for (int l = 0; l < W; ++l) q[at.index(l)].coeffs() << v.x[l], v.y[l], v.z[l], v.w[l];
}
#if defined(ICEDEM_SIMD_AVX512)
// Eight consecutive quaternions: four vector loads and the 8 × 4 transpose in eight two-source
// permutes (and the reverse for the store).
template <>
ICEDEM_AVX512 inline Q4<D8> loadQuats<8, Run<8>>(const Quat* q, const Run<8>& at) {
  D8 in[4];  // quaternions 2k and 2k + 1: x y z w x y z w
  std::memcpy(in, q[at.i0].coeffs().data(), sizeof in);
  const D8 xy01 = __builtin_shufflevector(in[0], in[1], 0, 4, 8, 12, 1, 5, 9, 13);
  const D8 zw01 = __builtin_shufflevector(in[0], in[1], 2, 6, 10, 14, 3, 7, 11, 15);
  const D8 xy23 = __builtin_shufflevector(in[2], in[3], 0, 4, 8, 12, 1, 5, 9, 13);
  const D8 zw23 = __builtin_shufflevector(in[2], in[3], 2, 6, 10, 14, 3, 7, 11, 15);
  return {__builtin_shufflevector(xy01, xy23, 0, 1, 2, 3, 8, 9, 10, 11),
          __builtin_shufflevector(xy01, xy23, 4, 5, 6, 7, 12, 13, 14, 15),
          __builtin_shufflevector(zw01, zw23, 0, 1, 2, 3, 8, 9, 10, 11),
          __builtin_shufflevector(zw01, zw23, 4, 5, 6, 7, 12, 13, 14, 15)};
}
template <>
ICEDEM_AVX512 inline void storeQuats<8, Run<8>>(Quat* q, const Run<8>& at, const Q4<D8>& v) {
  const D8 xy_lo = __builtin_shufflevector(v.x, v.y, 0, 8, 1, 9, 2, 10, 3, 11);  // x0 y0 x1 y1 ..
  const D8 xy_hi = __builtin_shufflevector(v.x, v.y, 4, 12, 5, 13, 6, 14, 7, 15);
  const D8 zw_lo = __builtin_shufflevector(v.z, v.w, 0, 8, 1, 9, 2, 10, 3, 11);
  const D8 zw_hi = __builtin_shufflevector(v.z, v.w, 4, 12, 5, 13, 6, 14, 7, 15);
  const D8 out[4] = {__builtin_shufflevector(xy_lo, zw_lo, 0, 1, 8, 9, 2, 3, 10, 11),
                     __builtin_shufflevector(xy_lo, zw_lo, 4, 5, 12, 13, 6, 7, 14, 15),
                     __builtin_shufflevector(xy_hi, zw_hi, 0, 1, 8, 9, 2, 3, 10, 11),
                     __builtin_shufflevector(xy_hi, zw_hi, 4, 5, 12, 13, 6, 7, 14, 15)};
  std::memcpy(q[at.i0].coeffs().data(), out, sizeof out);
}
#endif

/// A lane mask of the particles whose flags have `bit`.
template <int W, class At>
inline typename Lanes<W>::I flagged(const std::uint8_t* flags, const At& at, std::uint8_t bit) {
  using I = typename Lanes<W>::I;
  return lanesOf<I>([&](int l) { return std::int64_t{(flags[at.index(l)] & bit) != 0 ? -1 : 0}; },
                    std::make_index_sequence<W>());
}

/// integrateOne on the W particles of `at`.
template <int W, class At>
[[gnu::always_inline]] inline void integratePack(const IntegrationArrays& a, const At& at) {
  using D = typename Lanes<W>::D;
  using I = typename Lanes<W>::I;
  const D zero{};
  const double dt = a.dt;
  const D dt_lanes = zero + dt;
  const I fixed = flagged<W>(a.flags, at, kFixed);
  const I held = flagged<W>(a.flags, at, kBoundary);
  const V3<D> v0 = at.vec(a.velocity);
  const V3<D> w0 = at.vec(a.angular_velocity);
  const V3<D> x0 = at.vec(a.position);
  const V3<D> v = v0 + (at.scalar(a.inv_mass) * dt) * at.vec(a.force);
  const V3<D> w = w0 + (at.scalar(a.inv_inertia) * dt) * at.vec(a.torque);
  if (a.sleeping) {
    const I moving = ~fixed & ((dot(v, v) > a.vs2) | (dot(w, w) > a.ws2));
    for (int l = 0; l < W; ++l)
      if (moving[l]) a.moving[at.index(l)] = 1;
  }
  const V3<D> rest = at.vec(a.rest_position);
  const V3<D> v_held{zero, zero, v.z};
  const V3<D> x_held{rest.x, rest.y, x0.z + v.z * dt};
  at.store(a.velocity, select(fixed, v0, select(held, v_held, v)));
  at.store(a.angular_velocity, select(fixed, w0, w));
  at.store(a.position, select(fixed, x0, select(held, x_held, x0 + dt_lanes * v)));

  // The orientation, as integrateOne: dq = (h, 1), h = ω dt/2; qn = dq q in the association of
  // Eigen's SSE2 product (Geometry_SIMD.h), |qn|² as Eigen's packet sum (x² + z²) + (y² + w²).
  const V3<D> h = (zero + 0.5 * dt) * w;
  const I turn = ~fixed & (dot(h, h) > zero);
  if (!anyLane<I, W>(turn)) return;
  const Q4<D> q = loadQuats<W>(a.orientation, at);
  const D one = zero + 1.0;
  Q4<D> qn{(one * q.x + h.y * q.z) - (h.z * q.y - h.x * q.w),
           (one * q.y + h.y * q.w) + (h.z * q.x - h.x * q.z),
           (one * q.z - h.y * q.x) + (h.z * q.w + h.x * q.y),
           (one * q.w - h.y * q.y) - (h.z * q.z + h.x * q.x)};
  const D n2 = (qn.x * qn.x + qn.z * qn.z) + (qn.y * qn.y + qn.w * qn.w);
  const D e = n2 - 1.0;
  const D scale = abs<D, I>(e) < 1e-8 ? 1.0 - 0.5 * e : 1.0 / sqrt(n2);
  qn = {qn.x * scale, qn.y * scale, qn.z * scale, qn.w * scale};
  storeQuats<W>(a.orientation, at,
                {turn ? qn.x : q.x, turn ? qn.y : q.y, turn ? qn.z : q.z, turn ? qn.w : q.w});
}

/// predictOne on the W particles of `at`; true when any of them returned true.
template <int W, class At>
[[gnu::always_inline]] inline bool predictPack(const PredictionArrays& a, const At& at) {
  using D = typename Lanes<W>::D;
  using I = typename Lanes<W>::I;
  const D zero{};
  const D half_dt = zero + a.half_dt;
  const I fixed = flagged<W>(a.flags, at, kFixed);
  const I held = flagged<W>(a.flags, at, kBoundary);  // fixed wins in the selects below
  const V3<D> v = at.vec(a.velocity);
  const V3<D> w = at.vec(a.angular_velocity);
  const V3<D> vd = v + (at.scalar(a.inv_mass) * half_dt) * at.vec(a.force);
  const V3<D> wd = w + (at.scalar(a.inv_inertia) * half_dt) * at.vec(a.torque);
  at.store(a.damp_velocity, select(fixed, v, select(held, V3<D>{zero, zero, vd.z}, vd)));
  at.store(a.damp_angular_velocity, select(fixed, w, wd));
  at.store(a.force, V3<D>{zero, zero, zero});
  at.store(a.torque, V3<D>{zero, zero, zero});
  if (!a.have_list) return false;
  const V3<D> moved = at.vec(a.position) - at.vec(a.built_at);
  return anyLane<I, W>(dot(moved, moved) > a.limit2);
}

#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
// As the bond kernel's 4-lane packs: SSE2 in the portable build, the avx2 clone where the CPU
// has it; neither uses FMA, so both give the same bits.
__attribute__((target_clones("avx2", "default")))
#endif
void integratePacks4(const IntegrationArrays& a, std::int64_t begin, std::int64_t end) {
  for (std::int64_t i = begin; i < end; i += 4) integratePack<4>(a, Run<4>{i});
}
#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
__attribute__((target_clones("avx2", "default")))
#endif
void integrateListPacks4(const IntegrationArrays& a, const std::uint32_t* ids, std::int64_t count) {
  for (std::int64_t k = 0; k < count; k += 4) integratePack<4>(a, List<4>{ids + k});
}

#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
__attribute__((target_clones("avx2", "default")))
#endif
bool predictPacks4(const PredictionArrays& a, std::int64_t begin, std::int64_t end) {
  bool any = false;
  for (std::int64_t i = begin; i < end; i += 4) any |= predictPack<4>(a, Run<4>{i});
  return any;
}
#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
__attribute__((target_clones("avx2", "default")))
#endif
bool predictListPacks4(const PredictionArrays& a, const std::uint32_t* ids, std::int64_t count) {
  bool any = false;
  for (std::int64_t k = 0; k < count; k += 4) any |= predictPack<4>(a, List<4>{ids + k});
  return any;
}

#if defined(ICEDEM_SIMD_AVX512)
// flatten: the 8-lane helpers that need AVX-512 (sqrt, loadRun, storeRun) get this target.
ICEDEM_AVX512 __attribute__((flatten)) void integratePacks8(const IntegrationArrays& a,
                                                            std::int64_t begin, std::int64_t end) {
  for (std::int64_t i = begin; i < end; i += 8) integratePack<8>(a, Run<8>{i});
}
ICEDEM_AVX512 __attribute__((flatten)) void integrateListPacks8(const IntegrationArrays& a,
                                                                const std::uint32_t* ids,
                                                                std::int64_t count) {
  for (std::int64_t k = 0; k < count; k += 8) integratePack<8>(a, List<8>{ids + k});
}
ICEDEM_AVX512 __attribute__((flatten)) bool predictPacks8(const PredictionArrays& a,
                                                          std::int64_t begin, std::int64_t end) {
  bool any = false;
  for (std::int64_t i = begin; i < end; i += 8) any |= predictPack<8>(a, Run<8>{i});
  return any;
}
ICEDEM_AVX512 __attribute__((flatten)) bool predictListPacks8(const PredictionArrays& a,
                                                              const std::uint32_t* ids,
                                                              std::int64_t count) {
  bool any = false;
  for (std::int64_t k = 0; k < count; k += 8) any |= predictPack<8>(a, List<8>{ids + k});
  return any;
}
#endif

}  // namespace

void integratePacks(const IntegrationArrays& a, std::int64_t begin, std::int64_t end, int lanes) {
#if defined(ICEDEM_SIMD_AVX512)
  if (chooseLanes(lanes, "integration packs") == 8) return integratePacks8(a, begin, end);
#else
  chooseLanes(lanes, "integration packs");
#endif
  integratePacks4(a, begin, end);
}

void integrateListPacks(const IntegrationArrays& a, const std::uint32_t* ids, std::int64_t count,
                        int lanes) {
  const int w = chooseLanes(lanes, "integration packs");
  const std::int64_t packed = count / w * w;
#if defined(ICEDEM_SIMD_AVX512)
  if (w == 8) integrateListPacks8(a, ids, packed);
#endif
  if (w == 4) integrateListPacks4(a, ids, packed);
  for (std::int64_t k = packed; k < count; ++k) integrateOne(a, ids[k]);
}

int widestIntegrationLanes() {
  return widestLanes();
}

bool predictPacks(const PredictionArrays& a, std::int64_t begin, std::int64_t end, int lanes) {
#if defined(ICEDEM_SIMD_AVX512)
  if (chooseLanes(lanes, "integration packs") == 8) return predictPacks8(a, begin, end);
#else
  chooseLanes(lanes, "integration packs");
#endif
  return predictPacks4(a, begin, end);
}

bool predictListPacks(const PredictionArrays& a, const std::uint32_t* ids, std::int64_t count,
                      int lanes) {
  const int w = chooseLanes(lanes, "integration packs");
  const std::int64_t packed = count / w * w;
  bool any = false;
#if defined(ICEDEM_SIMD_AVX512)
  if (w == 8) any = predictListPacks8(a, ids, packed);
#endif
  if (w == 4) any = predictListPacks4(a, ids, packed);
  for (std::int64_t k = packed; k < count; ++k) any |= predictOne(a, ids[k]);
  return any;
}

}  // namespace icedem::ice::detail
