// The water pass in packs (water_kernel.hpp for the contract): one template on the lane count
// W, instantiated with W = 4 (the portable build and its avx2 clone) and W = 8 (AVX-512, on
// x86-64 with GCC). Each lane does waterOne's operations in waterOne's order; branches become
// per-lane selects, and the arccosine of the immersed side area is taken lane by lane with
// std::acos (libm's, as waterOne's), only in the lanes that use it.
#include "water_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "icedem/ice/laws.hpp"
#include "simd_lanes.hpp"

namespace icedem::ice::detail {

bool waterOne(const WaterArrays& a, std::int64_t i) {
  a.force[i].z() -= a.mass[i] * a.gravity;
  if (!a.water) return false;
  const Vec3& x = a.position[i];
  const double r = a.radius[i];
  const double s = law::immersedDepth(x.z(), r, a.surface_z);
  if (s <= 0.0) return false;
  const double vol = law::capVolume(s, r);
  double displaced = vol;
  bool front = false;
  if (!a.flooded[i]) {
    const double dz = a.surface_z - (x.z() + r);  // still water over the top, m
    const bool prism = a.winkler && !std::isnan(a.sealed_base[i]);
    if (prism) displaced = std::max(0.0, a.sealed_base[i] - a.cell_area[i] * x.z());  // the prism
    if (dz > 0.0) {
      if (!prism) displaced += a.cell_area[i] * dz;  // the column above the top
      front = true;
    }
  }
  a.force[i].z() += a.rho_g * displaced;
  const Vec3 u = a.velocity[i] - a.current;
  const double u2 = u.squaredNorm();
  if (u2 > 0.0) {
    const double uh2 = u.x() * u.x() + u.y() * u.y();
    const double ap = (law::sideArea(s, r) * uh2 + law::bottomArea(s, r) * u.z() * u.z()) / u2;
    a.force[i] -= (a.k_lin * ap * std::sqrt(u2)) * u;
  }
  const Vec3& w = a.angular_velocity[i];
  const double w2 = w.squaredNorm();
  if (w2 > 0.0) {
    const double r2 = r * r;
    const double frac = vol / (4.0 / 3.0 * law::kPi * r2 * r);
    a.torque[i] -= (a.k_rot * r2 * r2 * r * frac * std::sqrt(w2)) * w;
  }
  return front;
}

namespace {

using namespace lanes;

/// waterOne on the W particles of `at`; the particles with a front go to fronts. Returns
/// their count.
template <int W, class At>
[[gnu::always_inline]] inline int waterPack(const WaterArrays& a, const At& at,
                                            std::uint32_t* fronts) {
  using D = typename Lanes<W>::D;
  using I = typename Lanes<W>::I;
  const auto seq = std::make_index_sequence<W>();
  const auto load = [&](const double* p) { return at.scalar(p); };
  const D zero{};
  const V3<D> x = at.vec(a.position);
  const D r = load(a.radius);
  V3<D> f = at.vec(a.force);
  f.z = f.z - load(a.mass) * a.gravity;
  if (!a.water) {
    at.store(a.force, f);
    return 0;
  }
  // s = clamp(z_w - (z - r), 0, 2r), as std::clamp: v < lo ? lo : hi < v ? hi : v.
  const D depth = a.surface_z - (x.z - r);
  const D two_r = 2.0 * r;
  const D s = depth < zero ? zero : (two_r < depth ? two_r : depth);
  const I wet = s > zero;
  if (!anyLane<I, W>(wet)) {
    at.store(a.force, f);
    return 0;
  }
  const D vol = law::kPi * s * s * (3.0 * r - s) / 3.0;
  const I sealed =
      lanesOf<I>([&](int l) { return std::int64_t{a.flooded[at.index(l)] != 0 ? 0 : -1}; }, seq);
  const D base = load(a.sealed_base);
  const D cell = load(a.cell_area);
  const D dz = a.surface_z - (x.z + r);
  const I prism = a.winkler ? sealed & (base == base) : I{};  // base == base: not NaN
  const D pressed = base - cell * x.z;
  D displaced = prism ? (zero < pressed ? pressed : zero) : vol;  // std::max(0.0, pressed)
  const I over = sealed & (dz > zero);
  displaced = (over & ~prism) ? displaced + cell * dz : displaced;
  f.z = wet ? f.z + a.rho_g * displaced : f.z;

  const V3<D> v = at.vec(a.velocity);
  const V3<D> u{v.x - a.current.x(), v.y - a.current.y(), v.z - a.current.z()};
  const D u2 = dot(u, u);
  const I drag = wet & (u2 > zero);
  if (anyLane<I, W>(drag)) {
    const D uh2 = u.x * u.x + u.y * u.y;
    // law::sideArea: r² acos(c) - h √max(0, 2rs - s²), h = r - s, c = clamp(h/r, -1, 1).
    const D h = r - s;
    const D hr = h / r;
    const D one = zero + 1.0;
    const D c = hr < -one ? -one : (one < hr ? one : hr);
    D arc = zero;
    for (int l = 0; l < W; ++l)
      if (drag[l]) arc[l] = std::acos(c[l]);
    const D chord2 = 2.0 * r * s - s * s;
    const D side = r * r * arc - h * sqrt(zero < chord2 ? chord2 : zero);
    // law::bottomArea: π (2rs - s²) below the equator, π r² beyond.
    const D bottom = s < r ? law::kPi * (2.0 * r * s - s * s) : law::kPi * r * r;
    const D ap = (side * uh2 + bottom * u.z * u.z) / u2;
    const D k = a.k_lin * ap * sqrt(u2);
    f = select(drag, f - k * u, f);
  }
  at.store(a.force, f);

  const V3<D> w = at.vec(a.angular_velocity);
  const D w2 = dot(w, w);
  const I spin = wet & (w2 > zero);
  if (anyLane<I, W>(spin)) {
    const D r2 = r * r;
    const D frac = vol / (4.0 / 3.0 * law::kPi * r2 * r);
    const D k = a.k_rot * r2 * r2 * r * frac * sqrt(w2);
    const V3<D> t = at.vec(a.torque);
    at.store(a.torque, select(spin, t - k * w, t));
  }

  const I front = wet & over;
  int count = 0;
  for (int l = 0; l < W; ++l)
    if (front[l]) fronts[count++] = static_cast<std::uint32_t>(at.index(l));
  return count;
}

#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
// As the bond kernel's 4-lane packs: SSE2 in the portable build, the avx2 clone where the CPU
// has it; neither uses FMA, so both give the same bits.
__attribute__((target_clones("avx2", "default")))
#endif
int waterPacks4(const WaterArrays& a, std::int64_t begin, std::int64_t end,
                std::uint32_t* fronts) {
  int count = 0;
  for (std::int64_t i = begin; i < end; i += 4) count += waterPack<4>(a, Run<4>{i}, fronts + count);
  return count;
}
#if defined(ICEDEM_SIMD_AVX512) && !defined(__AVX2__)
__attribute__((target_clones("avx2", "default")))
#endif
int waterListPacks4(const WaterArrays& a, const std::uint32_t* ids, std::int64_t count,
                    std::uint32_t* fronts) {
  int n = 0;
  for (std::int64_t k = 0; k < count; k += 4) n += waterPack<4>(a, List<4>{ids + k}, fronts + n);
  return n;
}

#if defined(ICEDEM_SIMD_AVX512)
// flatten: the 8-lane helpers that need AVX-512 (sqrt, loadRun, storeRun) get this target.
ICEDEM_AVX512 __attribute__((flatten)) int waterPacks8(const WaterArrays& a, std::int64_t begin,
                                                       std::int64_t end, std::uint32_t* fronts) {
  int count = 0;
  for (std::int64_t i = begin; i < end; i += 8) count += waterPack<8>(a, Run<8>{i}, fronts + count);
  return count;
}
ICEDEM_AVX512 __attribute__((flatten)) int waterListPacks8(const WaterArrays& a,
                                                           const std::uint32_t* ids,
                                                           std::int64_t count,
                                                           std::uint32_t* fronts) {
  int n = 0;
  for (std::int64_t k = 0; k < count; k += 8) n += waterPack<8>(a, List<8>{ids + k}, fronts + n);
  return n;
}
#endif

using PacksFn = int (*)(const WaterArrays&, std::int64_t, std::int64_t, std::uint32_t*);
using ListPacksFn = int (*)(const WaterArrays&, const std::uint32_t*, std::int64_t, std::uint32_t*);

}  // namespace

int waterPacks(const WaterArrays& a, std::int64_t begin, std::int64_t end, std::uint32_t* fronts,
               int lanes) {
#if defined(ICEDEM_SIMD_AVX512)
  if (chooseLanes(lanes, "waterPacks") == 8) return waterPacks8(a, begin, end, fronts);
#else
  chooseLanes(lanes, "waterPacks");
#endif
  return waterPacks4(a, begin, end, fronts);
}

int waterListPacks(const WaterArrays& a, const std::uint32_t* ids, std::int64_t count,
                   std::uint32_t* fronts, int lanes) {
  const int w = chooseLanes(lanes, "waterPacks");
  const std::int64_t packed = count / w * w;
  int n = 0;
#if defined(ICEDEM_SIMD_AVX512)
  if (w == 8) n = waterListPacks8(a, ids, packed, fronts);
#endif
  if (w == 4) n = waterListPacks4(a, ids, packed, fronts);
  for (std::int64_t k = packed; k < count; ++k)
    if (waterOne(a, ids[k])) fronts[n++] = ids[k];
  return n;
}

int widestWaterLanes() {
  return widestLanes();
}

}  // namespace icedem::ice::detail
