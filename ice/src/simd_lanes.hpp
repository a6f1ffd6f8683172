// Lane vectors for the SIMD kernels of ice/ (bond_kernel.cpp, water_kernel.cpp,
// integration_kernel.cpp; internal), and the packs of particles they take.
//
// A lane vector holds W doubles, one per item (bond or particle) of a pack. Every operation on
// it is the IEEE operation of each lane, in the order written, so a kernel built on these gives
// each item the bits of the item-at-a-time computation with the same expression, whatever the
// width and the instruction set. The files that include this are compiled with
// -ffp-contract=off (no FMA contraction) and -fno-math-errno (ice/CMakeLists.txt).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "icedem/ice/particles.hpp"

namespace icedem::ice::detail::lanes {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
// The AVX-512 instances (8 lanes, zmm registers) and the avx2 clones of the 4-lane ones need
// GCC's target attributes; clang (the fuzz build) refuses the wide arguments of the inline
// helpers in such a function, so it builds the portable 4-lane kernels only.
#define ICEDEM_SIMD_AVX512 1
#define ICEDEM_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl")))
#endif

#if defined(ICEDEM_SIMD_AVX512)
/// This CPU runs the ICEDEM_AVX512 functions (AVX-512 F, DQ and VL).
inline bool cpuRunsAvx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}
#endif

/// W doubles, one per lane (GCC/Clang vector extension: the compiler emits SSE2 pairs in the
/// portable build, AVX registers in the avx2 clone and one zmm register in the AVX-512
/// instance; every operation is the IEEE operation of each lane, so any width gives the same
/// bits).
template <int W>
struct Lanes {
  typedef double D __attribute__((vector_size(W * sizeof(double))));
  typedef std::int64_t I __attribute__((vector_size(W * sizeof(double))));
  static_assert(sizeof(D) == W * sizeof(double));
};
using D4 = Lanes<4>::D;
using D8 = Lanes<8>::D;

// A 3-vector of lanes, with Eigen's association: a·b = (a_x b_x + a_y b_y) + a_z b_z and
// Eigen's cross product (the association of an Eigen one-bond-at-a-time version of the law).
template <class D>
struct V3 {
  D x, y, z;
};
template <class D>
inline V3<D> operator+(V3<D> a, V3<D> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class D>
inline V3<D> operator-(V3<D> a, V3<D> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class D>
inline V3<D> operator*(D s, V3<D> a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class D>
inline D dot(V3<D> a, V3<D> b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
template <class D>
inline V3<D> cross(V3<D> a, V3<D> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// √ per lane (correctly rounded, as std::sqrt). On x86-64 two packed SSE2 square roots
/// (baseline, so in every clone; VEX-encoded in the avx2 one): GCC does not vectorise the
/// per-lane loop and emitted four scalar roots with their shuffles.
inline D4 sqrt(D4 v) {
#if defined(__SSE2__)
  const __m128d lo = _mm_sqrt_pd(_mm_set_pd(v[1], v[0]));
  const __m128d hi = _mm_sqrt_pd(_mm_set_pd(v[3], v[2]));
  return D4{lo[0], lo[1], hi[0], hi[1]};
#else
  D4 r;
  for (int l = 0; l < 4; ++l) r[l] = std::sqrt(v[l]);
  return r;
#endif
}
#if defined(ICEDEM_SIMD_AVX512)
/// √ per lane, one vsqrtpd zmm (the masked form: GCC 12's unmasked intrinsic warns of its own
/// undefined pass-through operand).
ICEDEM_AVX512 inline D8 sqrt(D8 v) {
  return reinterpret_cast<D8>(_mm512_maskz_sqrt_pd(0xff, reinterpret_cast<__m512d>(v)));
}
#endif
template <class D>
inline D norm(V3<D> a) {
  return sqrt(dot(a, a));
}
/// |v| per lane: the sign bit cleared, as std::abs.
template <class D, class I>
inline D abs(D v) {
  return reinterpret_cast<D>(reinterpret_cast<I>(v) & std::numeric_limits<std::int64_t>::max());
}
/// v where keep, else u, per lane.
template <class D, class I>
inline V3<D> select(I keep, V3<D> v, V3<D> u) {
  return {keep ? v.x : u.x, keep ? v.y : u.y, keep ? v.z : u.z};
}

/// Lane l of a 3-vector of lanes.
template <class D>
inline Vec3 get(const V3<D>& from, int l) {
  return {from.x[l], from.y[l], from.z[l]};
}

/// The lane vector {f(0), ..., f(W-1)}, built from its scalars in registers, not lane by lane
/// through memory (a wide load of narrow stores still in flight stalls on store forwarding).
template <class D, class F, std::size_t... L>
inline D lanesOf(F&& f, std::index_sequence<L...>) {
  return D{f(static_cast<int>(L))...};
}

/// field[b0 + l] of lanes l = 0..W-1 (consecutive items): lane by lane, or for 8 lanes three
/// vector loads and the stride-3 deinterleave in six two-source permutes.
template <int W>
inline V3<typename Lanes<W>::D> loadRun(const Vec3* field) {
  using D = typename Lanes<W>::D;
  const auto seq = std::make_index_sequence<W>();
  return {lanesOf<D>([&](int l) { return field[l].x(); }, seq),
          lanesOf<D>([&](int l) { return field[l].y(); }, seq),
          lanesOf<D>([&](int l) { return field[l].z(); }, seq)};
}
/// field[b0 + l] = v lane by lane, or for 8 lanes the interleave and three vector stores.
template <int W>
inline void storeRun(Vec3* field, const V3<typename Lanes<W>::D>& v) {
  for (int l = 0; l < W; ++l) field[l] = get(v, l);
}
#if defined(ICEDEM_SIMD_AVX512)
template <>
ICEDEM_AVX512 inline V3<D8> loadRun<8>(const Vec3* field) {
  // in0 = x0 y0 z0 x1 y1 z1 x2 y2, in1 = z2 x3 y3 z3 x4 y4 z4 x5, in2 = y5 z5 x6 y6 z6 x7 y7 z7
  D8 in0, in1, in2;
  std::memcpy(&in0, field[0].data(), sizeof(D8));
  std::memcpy(&in1, field[0].data() + 8, sizeof(D8));
  std::memcpy(&in2, field[0].data() + 16, sizeof(D8));
  const D8 x = __builtin_shufflevector(in0, in1, 0, 3, 6, 9, 12, 15, 0, 0);
  const D8 y = __builtin_shufflevector(in0, in1, 1, 4, 7, 10, 13, 0, 0, 0);
  const D8 z = __builtin_shufflevector(in0, in1, 2, 5, 8, 11, 14, 0, 0, 0);
  return {__builtin_shufflevector(x, in2, 0, 1, 2, 3, 4, 5, 10, 13),
          __builtin_shufflevector(y, in2, 0, 1, 2, 3, 4, 8, 11, 14),
          __builtin_shufflevector(z, in2, 0, 1, 2, 3, 4, 9, 12, 15)};
}
template <>
ICEDEM_AVX512 inline void storeRun<8>(Vec3* field, const V3<D8>& v) {
  const D8 xy0 = __builtin_shufflevector(v.x, v.y, 0, 8, 0, 1, 9, 0, 2, 10);
  const D8 xy1 = __builtin_shufflevector(v.x, v.y, 0, 3, 11, 0, 4, 12, 0, 5);
  const D8 xy2 = __builtin_shufflevector(v.x, v.y, 13, 0, 6, 14, 0, 7, 15, 0);
  const D8 out0 = __builtin_shufflevector(xy0, v.z, 0, 1, 8, 3, 4, 9, 6, 7);
  const D8 out1 = __builtin_shufflevector(xy1, v.z, 10, 1, 2, 11, 4, 5, 12, 7);
  const D8 out2 = __builtin_shufflevector(xy2, v.z, 0, 13, 2, 3, 14, 5, 6, 15);
  std::memcpy(field[0].data(), &out0, sizeof(D8));
  std::memcpy(field[0].data() + 8, &out1, sizeof(D8));
  std::memcpy(field[0].data() + 16, &out2, sizeof(D8));
}
#endif

/// field[at[l]] of every lane as a 3-vector of W lanes.
template <int W>
inline V3<typename Lanes<W>::D> gather(const Vec3* field, const std::uint32_t* at) {
  using D = typename Lanes<W>::D;
  const auto seq = std::make_index_sequence<W>();
  return {lanesOf<D>([&](int l) { return field[at[l]].x(); }, seq),
          lanesOf<D>([&](int l) { return field[at[l]].y(); }, seq),
          lanesOf<D>([&](int l) { return field[at[l]].z(); }, seq)};
}
#if defined(ICEDEM_SIMD_AVX512)
/// Rows l and l + 4 of an 8-lane gather, [x y z 0 | x y z 0]: each Vec3 one masked 3-double
/// load (nothing read past it), the second into elements 4..6 (its address taken 4 doubles
/// early: the masked-off elements are never accessed).
ICEDEM_AVX512 inline __m512d rowPair(const Vec3* field, const std::uint32_t* at, int l) {
  const __m512d lo = _mm512_maskz_loadu_pd(0x07, field[at[l]].data());
  const auto hi = reinterpret_cast<std::uintptr_t>(field[at[l + 4]].data()) - 4 * sizeof(double);
  return _mm512_mask_loadu_pd(lo, 0x70, reinterpret_cast<const void*>(hi));
}
/// field[at[l]] of every lane, 8 lanes: eight masked loads, then the 8 × 3 transpose in four
/// unpacks and three two-source permutes (__builtin_shufflevector: GCC 12's intrinsics for
/// them warn of their own undefined pass-through operand).
template <>
ICEDEM_AVX512 inline V3<D8> gather<8>(const Vec3* field, const std::uint32_t* at) {
  const D8 a0 = reinterpret_cast<D8>(rowPair(field, at, 0));
  const D8 a1 = reinterpret_cast<D8>(rowPair(field, at, 1));
  const D8 a2 = reinterpret_cast<D8>(rowPair(field, at, 2));
  const D8 a3 = reinterpret_cast<D8>(rowPair(field, at, 3));
  const D8 lo01 =
      __builtin_shufflevector(a0, a1, 0, 8, 2, 10, 4, 12, 6, 14);  // x0 x1 z0 z1 x4 x5 z4 z5
  const D8 hi01 =
      __builtin_shufflevector(a0, a1, 1, 9, 3, 11, 5, 13, 7, 15);  // y0 y1 0 0 y4 y5 0 0
  const D8 lo23 = __builtin_shufflevector(a2, a3, 0, 8, 2, 10, 4, 12, 6, 14);  // x2 x3 z2 z3 ...
  const D8 hi23 = __builtin_shufflevector(a2, a3, 1, 9, 3, 11, 5, 13, 7, 15);
  return {__builtin_shufflevector(lo01, lo23, 0, 1, 8, 9, 4, 5, 12, 13),
          __builtin_shufflevector(hi01, hi23, 0, 1, 8, 9, 4, 5, 12, 13),
          __builtin_shufflevector(lo01, lo23, 2, 3, 10, 11, 6, 7, 14, 15)};
}
#endif

/// Any lane of m set.
template <class I, int W>
inline bool anyLane(I m) {
  bool any = false;
  for (int l = 0; l < W; ++l) any |= m[l] != 0;
  return any;
}

/// The particles of a pack: i0 + l (a run of consecutive particles, whole vectors) or ids[l]
/// (a list, lane by lane, the 8-lane gather of the bond kernel). The members are always inlined:
/// out of line they have no AVX-512 target, so the 8-lane loads and stores they call could not
/// be inlined into them, and GCC called those per field, passing three zmm registers through
/// memory (docs/performance.md#the-particle-passes-in-packs-2026-12-24).
template <int W>
struct Run {
  using D = typename Lanes<W>::D;
  std::int64_t i0;
  [[gnu::always_inline]] std::int64_t index(int l) const { return i0 + l; }
  [[gnu::always_inline]] V3<D> vec(const Vec3* field) const { return loadRun<W>(field + i0); }
  [[gnu::always_inline]] D scalar(const double* p) const {
    D v;
    std::memcpy(&v, p + i0, sizeof(D));
    return v;
  }
  [[gnu::always_inline]] void store(Vec3* field, const V3<D>& v) const {
    storeRun<W>(field + i0, v);
  }
};
template <int W>
struct List {
  using D = typename Lanes<W>::D;
  const std::uint32_t* ids;
  [[gnu::always_inline]] std::int64_t index(int l) const { return ids[l]; }
  [[gnu::always_inline]] V3<D> vec(const Vec3* field) const { return gather<W>(field, ids); }
  [[gnu::always_inline]] D scalar(const double* p) const {
    return lanesOf<D>([&](int l) { return p[ids[l]]; }, std::make_index_sequence<W>());
  }
  [[gnu::always_inline]] void store(Vec3* field, const V3<D>& v) const {
    for (int l = 0; l < W; ++l) field[ids[l]] = get(v, l);
  }
};

/// This CPU and build run the 8-lane (AVX-512) instances.
inline bool runsEightLanes() {
#if defined(ICEDEM_SIMD_AVX512)
  static const bool runs = cpuRunsAvx512();
  return runs;
#else
  return false;
#endif
}

/// The widest packs this CPU and build run: 8 or 4.
inline int widestLanes() {
  return runsEightLanes() ? 8 : 4;
}

/// The lane count a kernel's `lanes` argument asks for (0: the widest); `who` names the kernel in
/// the error for a count that is not 0, 4 or 8, or 8 where this CPU or build has no 8 lanes.
inline int chooseLanes(int lanes, const char* who) {
  if (lanes == 0) return widestLanes();
  if (lanes == 8 && !runsEightLanes())
    throw std::invalid_argument(std::string(who) + ": no 8-lane packs on this CPU or build");
  if (lanes != 4 && lanes != 8)
    throw std::invalid_argument(std::string(who) + ": lanes must be 0, 4 or 8");
  return lanes;
}

}  // namespace icedem::ice::detail::lanes
