// The bond law of docs/model.md#parallel-bonds on packs of bonds (bond_kernel.hpp for the
// contract): one template on the lane count W, instantiated with W = 4 (the portable and avx2
// builds) and W = 8 (AVX-512, on x86-64 with GCC). The 8-lane instance gathers with masked
// loads and in-register transposes and reads and writes a pack of consecutive bonds as whole
// vectors; the values, and so the bits, are those of the lane-by-lane gather
// (docs/performance.md#bond-kernel-in-packs-of-eight).
// Compiled with -fno-math-errno (ice/CMakeLists.txt) so that sqrt vectorises; the results
// are the same, only errno is not set.
#include "bond_kernel.hpp"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "icedem/ice/laws.hpp"
#include "simd_lanes.hpp"

namespace icedem::ice::detail {

namespace {

using namespace lanes;

/// Motion of j's glue point relative to i's, split along the bond normal n and across it:
/// velocity v_c = v_j - v_i - (l_j ω_j + l_i ω_i) × n, spin ω_r = ω_j - ω_i.
template <class D>
struct Relative {
  D vn;      ///< m/s, v_c · n
  V3<D> vs;  ///< m/s, v_c - (v_c · n) n
  D wn;      ///< rad/s, ω_r · n
  V3<D> ws;  ///< rad/s, ω_r - (ω_r · n) n
};
template <class D>
inline Relative<D> relativeMotion(V3<D> vi, V3<D> vj, V3<D> wi, V3<D> wj, D li, D lj, V3<D> n) {
  const V3<D> vc = (vj - vi) - cross(lj * wj + li * wi, n);
  const D vn = dot(vc, n);
  const V3<D> wr = wj - wi;
  const D wn = dot(wr, n);
  return {vn, vc - vn * n, wn, wr - wn * n};
}

/// A full pack of consecutive bonds ids[l] = ids[0] + l: their per-bond arrays are read and
/// written as whole vectors (the 8-lane kernel; the 4-lane one always goes lane by lane).
template <int W>
inline bool isRun(const std::uint32_t* ids, int count) {
  if (W != 8 || count != W) return false;
  bool run = true;
  for (int l = 1; l < W; ++l) run &= ids[l] == ids[0] + static_cast<std::uint32_t>(l);
  return run;
}

/// A pack's bond constants (BondHot), one lane per bond.
template <class D>
struct HotLanes {
  D kn, rest, cn, cb, rbar, ri, rj, inv_r, inv_area;
};
template <int W>
[[gnu::always_inline]] inline HotLanes<typename Lanes<W>::D> gatherHot(const BondHot* hot,
                                                                       const std::uint32_t* b) {
  using D = typename Lanes<W>::D;
  const auto seq = std::make_index_sequence<W>();
  const auto field = [&](double BondHot::*f) {
    return lanesOf<D>([&](int l) { return hot[b[l]].*f; }, seq);
  };
  return {field(&BondHot::normal_stiffness), field(&BondHot::rest_length),
          field(&BondHot::normal_damping),   field(&BondHot::bend_damping),
          field(&BondHot::radius),           field(&BondHot::radius_i),
          field(&BondHot::radius_j),         field(&BondHot::inv_radius),
          field(&BondHot::inv_area)};
}
#if defined(ICEDEM_SIMD_AVX512)
// The 8-lane version reads the eight doubles from rest_length to inv_area of each record as
// one row and transposes the 8 × 8 block.
static_assert(offsetof(BondHot, normal_damping) == offsetof(BondHot, rest_length) + 8 &&
                  offsetof(BondHot, bend_damping) == offsetof(BondHot, rest_length) + 16 &&
                  offsetof(BondHot, radius) == offsetof(BondHot, rest_length) + 24 &&
                  offsetof(BondHot, radius_i) == offsetof(BondHot, rest_length) + 32 &&
                  offsetof(BondHot, radius_j) == offsetof(BondHot, rest_length) + 40 &&
                  offsetof(BondHot, inv_radius) == offsetof(BondHot, rest_length) + 48 &&
                  offsetof(BondHot, inv_area) == offsetof(BondHot, rest_length) + 56,
              "gatherHot<8> reads rest_length..inv_area as eight consecutive doubles");
template <>
ICEDEM_AVX512 inline HotLanes<D8> gatherHot<8>(const BondHot* hot, const std::uint32_t* b) {
  D8 r[8];
  for (int l = 0; l < 8; ++l) r[l] = reinterpret_cast<D8>(_mm512_loadu_pd(&hot[b[l]].rest_length));
  // Rows (bonds) to columns (fields) in three rounds of shuffles.
  D8 t[8], u[8];
  for (int p = 0; p < 4; ++p) {
    t[2 * p] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[2 * p + 1] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  // u[q]: fields {0,4}, {2,6}, {1,5}, {3,7} of bonds 0..3 (q < 4) or 4..7 (q ≥ 4).
  for (int h = 0; h < 2; ++h) {
    const D8 &e0 = t[4 * h], &o0 = t[4 * h + 1], &e1 = t[4 * h + 2], &o1 = t[4 * h + 3];
    u[4 * h] = __builtin_shufflevector(e0, e1, 0, 1, 8, 9, 4, 5, 12, 13);
    u[4 * h + 1] = __builtin_shufflevector(e0, e1, 2, 3, 10, 11, 6, 7, 14, 15);
    u[4 * h + 2] = __builtin_shufflevector(o0, o1, 0, 1, 8, 9, 4, 5, 12, 13);
    u[4 * h + 3] = __builtin_shufflevector(o0, o1, 2, 3, 10, 11, 6, 7, 14, 15);
  }
  const auto low = [](D8 x, D8 y) {
    return __builtin_shufflevector(x, y, 0, 1, 2, 3, 8, 9, 10, 11);
  };
  const auto high = [](D8 x, D8 y) {
    return __builtin_shufflevector(x, y, 4, 5, 6, 7, 12, 13, 14, 15);
  };
  const auto seq = std::make_index_sequence<8>();
  return {lanesOf<D8>([&](int l) { return hot[b[l]].normal_stiffness; }, seq),
          low(u[0], u[4]),    // rest_length
          low(u[2], u[6]),    // normal_damping
          low(u[1], u[5]),    // bend_damping
          low(u[3], u[7]),    // radius
          high(u[0], u[4]),   // radius_i
          high(u[2], u[6]),   // radius_j
          high(u[1], u[5]),   // inv_radius
          high(u[3], u[7])};  // inv_area
}
#endif

/// The bond law on bonds ids[0..count) in W lanes (lanes past `count` repeat bond ids[0]:
/// computed, never stored). Always inlined into the entry points below, which set the target.
template <int W>
[[gnu::always_inline]] inline void updatePack(const BondArrays& a, const std::uint32_t* ids,
                                              int count) {
  using D = typename Lanes<W>::D;
  using I = typename Lanes<W>::I;
  using V = V3<D>;
  std::uint32_t b[W], i[W], j[W];
  for (int l = 0; l < W; ++l) {
    b[l] = ids[l < count ? l : 0];
    i[l] = a.hot[b[l]].i;
    j[l] = a.hot[b[l]].j;
  }
  const auto lanes = [](auto&& f) -> D { return lanesOf<D>(f, std::make_index_sequence<W>()); };
  const V xi = gather<W>(a.position, i), xj = gather<W>(a.position, j);
  const V vi = gather<W>(a.velocity, i), vj = gather<W>(a.velocity, j);
  const V wi = gather<W>(a.angular_velocity, i), wj = gather<W>(a.angular_velocity, j);
  const V vdi = gather<W>(a.damp_velocity, i), vdj = gather<W>(a.damp_velocity, j);
  const V wdi = gather<W>(a.damp_angular_velocity, i), wdj = gather<W>(a.damp_angular_velocity, j);
  // The bond's own state: whole vectors for a run of consecutive bonds.
  const bool run = isRun<W>(ids, count);
  const std::uint32_t b0 = b[0];
  const V n_old = run ? loadRun<W>(a.normal + b0) : gather<W>(a.normal, b);
  V fs = run ? loadRun<W>(a.shear_force + b0) : gather<W>(a.shear_force, b);
  V ms = run ? loadRun<W>(a.bend_moment + b0) : gather<W>(a.bend_moment, b);
  D twist;
  if (run)
    std::memcpy(&twist, a.twist_moment + b0, sizeof(D));
  else
    twist = lanes([&](int l) { return a.twist_moment[b[l]]; });
  const auto [kn, rest, cn, cb, rbar, ri, rj, inv_r, inv_area] = gatherHot<W>(a.hot, b);
  const double dt = a.dt;

  // Stiffness of shear, twist and bending from k̄_n A, R̄ and the ratio (computeBonds).
  const D r2 = rbar * rbar;
  const D ks = kn * a.inv_ratio;
  const D kt = 0.5 * ks * r2, kb = 0.25 * kn * r2;
  const V d = xj - xi;
  const D dist = norm(d);
  const D inv_dist = 1.0 / dist;
  const V n = {d.x * inv_dist, d.y * inv_dist, d.z * inv_dist};

  // Turn the stored shear force and bending moment with the bond frame: the exact
  // rotation taking n_old to n (Rodrigues with k = n_old × n, sin = |k|, cos = c) ...
  const D c = dot(n_old, n);
  const V k = cross(n_old, n);
  const D inv_1c = 1.0 / (1.0 + c);
  fs = (c * fs + cross(k, fs)) + (dot(k, fs) * inv_1c) * k;
  ms = (c * ms + cross(k, ms)) + (dot(k, ms) * inv_1c) * k;
  // ... then the twist about n by the mean spin θ = ½(ω_i + ω_j)·n dt, as the Cayley
  // rotation (orthogonal: magnitudes kept exactly; angle 2 atan(θ/2), error θ³/12).
  // Lanes with θ = 0 keep their loads as they are.
  const D half = 0.25 * dot(wi + wj, n) * dt;
  const D den = 1.0 / (1.0 + half * half);
  const D cs = (1.0 - half * half) * den, sn = 2.0 * half * den;
  const I turn = half != 0.0;
  fs = select<D, I>(turn, cs * fs + sn * cross(n, fs), fs);
  ms = select<D, I>(turn, cs * ms + sn * cross(n, ms), ms);
  fs = fs - dot(n, fs) * n;  // remove the rounding drift out of the shear plane
  ms = ms - dot(n, ms) * n;

  // Relative motion of j's glue point w.r.t. i's (contact point at l_i from x_i).
  const D li = dist * ri / (ri + rj);
  const D lj = dist - li;
  const auto [vn, vs, wn, ws] = relativeMotion(vi, vj, wi, wj, li, lj, n);

  // Elastic loads (on j): total normal, incremental shear and moments.
  const D fn = kn * (dist - rest);
  fs = fs - (ks * dt) * vs;
  const D mn = twist - kt * wn * dt;
  ms = ms - (kb * dt) * ws;
  // [1], [2] with R̄/I = 4/(π R̄³), R̄/J = 2/(π R̄³).
  const D sigma = (fn + 4.0 * norm(ms) * inv_r) * inv_area;
  const D tau = (norm(fs) + 2.0 * abs<D, I>(mn) * inv_r) * inv_area;

  // With the viscous parts (not stored; predicted full-step rates): force on i =
  // F_n n - F_s, moment on j M.
  const auto [vnd, vsd, wnd, wsd] = relativeMotion(vdi, vdj, wdi, wdj, li, lj, n);
  const D fn_tot = fn + cn * vnd;
  const V fs_tot = fs - (cn * a.cs_factor) * vsd;
  const V m_tot = ((mn - cb * a.ct_factor * wnd) * n + ms) - cb * wsd;
  const V fi = fn_tot * n - fs_tot;
  const V nxf = cross(n, fi);
  const V ti = li * nxf - m_tot, tj = lj * nxf + m_tot;

  // Scatter.
  if (run) {
    storeRun<W>(a.normal + b0, n);
    storeRun<W>(a.shear_force + b0, fs);
    storeRun<W>(a.bend_moment + b0, ms);
    storeRun<W>(a.force + b0, fi);
    storeRun<W>(a.torque_i + b0, ti);
    storeRun<W>(a.torque_j + b0, tj);
    std::memcpy(a.normal_force + b0, &fn, sizeof(D));
    std::memcpy(a.twist_moment + b0, &mn, sizeof(D));
    std::memcpy(a.sigma_max + b0, &sigma, sizeof(D));
    std::memcpy(a.tau_max + b0, &tau, sizeof(D));
    return;
  }
  for (int l = 0; l < count; ++l) {
    const std::uint32_t b = ids[l];
    a.normal[b] = get(n, l);
    a.normal_force[b] = fn[l];
    a.shear_force[b] = get(fs, l);
    a.twist_moment[b] = mn[l];
    a.bend_moment[b] = get(ms, l);
    a.sigma_max[b] = sigma[l];
    a.tau_max[b] = tau[l];
    a.force[b] = get(fi, l);
    a.torque_i[b] = get(ti, l);
    a.torque_j[b] = get(tj, l);
  }
}

#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
// The portable build's SIMD is SSE2 (a lane vector is two registers); on CPUs with AVX2 the
// avx2 clone runs (bonds 1.5x faster than SSE2 on the Snow Dragon bench, docs/performance.md).
// Neither uses FMA (-ffp-contract=off), so both give the same bits.
__attribute__((target_clones("avx2", "default")))
#endif
void updatePack4(const BondArrays& a, const std::uint32_t* ids, int count) {
  updatePack<4>(a, ids, count);
}

#if defined(ICEDEM_SIMD_AVX512)
// flatten: the 8-lane helpers that need AVX-512 (sqrt, gather) are called from the generic
// template; inlining everything here gives them this function's target.
ICEDEM_AVX512 __attribute__((flatten)) void updatePack8(const BondArrays& a,
                                                        const std::uint32_t* ids, int count) {
  updatePack<8>(a, ids, count);
}
#endif

constexpr BondKernel kKernel4{&updatePack4, 4};
#if defined(ICEDEM_SIMD_AVX512)
constexpr BondKernel kKernel8{&updatePack8, 8};
#endif

/// The widest kernel this CPU runs.
const BondKernel* detected() {
#if defined(ICEDEM_SIMD_AVX512)
  if (cpuRunsAvx512()) return &kKernel8;
#endif
  return &kKernel4;
}

std::atomic<const BondKernel*>& chosen() {
  static std::atomic<const BondKernel*> kernel{detected()};
  return kernel;
}

}  // namespace

const BondKernel& bondKernel() {
  return *chosen().load(std::memory_order_relaxed);
}

bool useBondKernel(int lanes) {
  const BondKernel* widest = detected();
  if (lanes == 0) {
    chosen().store(widest, std::memory_order_relaxed);
    return true;
  }
  if (lanes == 4) {
    chosen().store(&kKernel4, std::memory_order_relaxed);
    return true;
  }
  if (lanes == widest->lanes) {
    chosen().store(widest, std::memory_order_relaxed);
    return true;
  }
  return false;
}

}  // namespace icedem::ice::detail
