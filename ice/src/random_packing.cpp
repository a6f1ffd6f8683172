// Disordered disc packing and its Delaunay/Voronoi geometry (random_packing.hpp).
#include "random_packing.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "split_mix.hpp"

namespace icedem::ice::detail {

namespace {

using Vec2 = Eigen::Vector2d;

/// Uniform cell grid over the rectangle, rebuilt by counting sort (cells of size h).
struct DiscGrid {
  double x0 = 0, y0 = 0, inv_h = 1;
  std::int64_t nx = 1, ny = 1;
  std::vector<std::uint32_t> start;   ///< [C+1]
  std::vector<std::uint32_t> items;   ///< [N] disc ids by cell
  std::vector<std::uint32_t> cell;    ///< [N]
  std::vector<std::uint32_t> cursor;  ///< [C] scratch

  std::int64_t cx(double x) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((x - x0) * inv_h), 0, nx - 1);
  }
  std::int64_t cy(double y) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((y - y0) * inv_h), 0, ny - 1);
  }
  void build(const std::vector<Vec2>& x) {
    const auto n = static_cast<std::uint32_t>(x.size());
    start.assign(static_cast<std::size_t>(nx * ny) + 1, 0);
    cell.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      cell[i] = static_cast<std::uint32_t>(cy(x[i].y()) * nx + cx(x[i].x()));
      ++start[cell[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
    items.resize(n);
    cursor.assign(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) items[cursor[cell[i]]++] = i;
  }
  /// Calls f(j) for every disc in the 3 x 3 cells around disc i's cell.
  template <class F>
  void around(std::uint32_t i, F&& f) const {
    const std::int64_t c = cell[i], ix = c % nx, iy = c / nx;
    for (std::int64_t y = std::max<std::int64_t>(iy - 1, 0); y <= std::min(iy + 1, ny - 1); ++y)
      for (std::int64_t xx = std::max<std::int64_t>(ix - 1, 0); xx <= std::min(ix + 1, nx - 1);
           ++xx) {
        const auto k = static_cast<std::size_t>(y * nx + xx);
        for (std::uint32_t m = start[k]; m < start[k + 1]; ++m) f(items[m]);
      }
  }
};

}  // namespace

DiscPacking relaxedDiscPacking(double length, double width, std::uint32_t count, double mean_radius,
                               double spread, std::uint64_t seed) {
  DiscPacking out;
  SplitMix rng{seed};
  const double half_b = 0.5 * width;
  auto& r = out.radius;
  auto& x = out.centre;
  r.resize(count);
  x.resize(count);
  double r_max = 0.0;
  for (std::uint32_t i = 0; i < count; ++i) {
    r[i] = mean_radius * (1.0 + spread * (2.0 * rng.uniform() - 1.0));
    r_max = std::max(r_max, r[i]);
  }
  if (2.0 * r_max > std::min(length, width))
    throw std::invalid_argument("ice: the sheet is narrower than its largest particle");
  // Stratified best-candidate start: the rectangle in square blocks about kBlock mean
  // diameters wide, each holding its share of the discs (counts differ by at most one). The
  // equal counts remove the long-wavelength density fluctuations of a Poisson start, which
  // local sweeps could only even out over O(size²) sweeps. The discs go in round by round
  // (round k places the k-th disc of every block, the blocks in a seeded random order), each
  // at the best of kCandidates uniform points in its block: the one farthest, surface to
  // surface, from the discs placed so far (Mitchell's best candidate). A Poisson start leaves
  // holes of a sphere and more that the overlap sweeps below never fill (they only push
  // overlapping pairs apart); the best candidate is isotropic and leaves none of that size
  // (docs/model.md#voids).
  constexpr double kBlock = 3.0;
  constexpr int kCandidates = 16;
  const auto bx = std::max<std::int64_t>(1, std::lround(length / (kBlock * 2.0 * mean_radius)));
  const auto by = std::max<std::int64_t>(1, std::lround(width / (kBlock * 2.0 * mean_radius)));
  const std::int64_t blocks = bx * by;
  // Block b holds discs first[b] .. first[b + 1] − 1 (memory order follows the plane), q or
  // q + 1 of them, the `extra` larger blocks spread evenly.
  const std::int64_t q = static_cast<std::int64_t>(count) / blocks;
  const std::int64_t extra = static_cast<std::int64_t>(count) - q * blocks;
  std::vector<std::int64_t> first(static_cast<std::size_t>(blocks) + 1, 0);
  for (std::int64_t b = 0; b < blocks; ++b)
    first[b + 1] = first[b] + q + ((b + 1) * extra / blocks - b * extra / blocks);
  // The discs placed so far, in cells of hc (a disc's clearance is searched over 5 x 5 cells,
  // at least 2 hc − 2 r_max > r_max away: farther than any hole the start leaves).
  const double hc = 2.2 * r_max;
  const std::int64_t cnx = static_cast<std::int64_t>(length / hc) + 1;
  const std::int64_t cny = static_cast<std::int64_t>(width / hc) + 1;
  std::vector<std::vector<std::uint32_t>> placed(static_cast<std::size_t>(cnx * cny));
  auto cellOf = [&](const Vec2& c) {
    return std::pair{
        std::clamp<std::int64_t>(static_cast<std::int64_t>(c.x() / hc), 0, cnx - 1),
        std::clamp<std::int64_t>(static_cast<std::int64_t>((c.y() + half_b) / hc), 0, cny - 1)};
  };
  std::vector<std::int64_t> block_order(static_cast<std::size_t>(blocks));
  for (std::int64_t round = 0; round <= q; ++round) {
    std::iota(block_order.begin(), block_order.end(), std::int64_t{0});
    for (std::int64_t k = blocks - 1; k > 0; --k)  // Fisher–Yates
      std::swap(block_order[k],
                block_order[static_cast<std::int64_t>(rng.uniform() * static_cast<double>(k + 1))]);
    for (std::int64_t b : block_order) {
      if (first[b] + round >= first[b + 1]) continue;
      const auto i = static_cast<std::uint32_t>(first[b] + round);
      double best = -std::numeric_limits<double>::infinity();
      for (int t = 0; t < kCandidates; ++t) {
        const double u = (static_cast<double>(b % bx) + rng.uniform()) / static_cast<double>(bx);
        const double v = (static_cast<double>(b / bx) + rng.uniform()) / static_cast<double>(by);
        const Vec2 c(std::clamp(u * length, r[i], length - r[i]),
                     std::clamp(-half_b + v * width, -half_b + r[i], half_b - r[i]));
        double clear = 2.0 * hc;
        const auto [ix, iy] = cellOf(c);
        for (std::int64_t y = std::max<std::int64_t>(iy - 2, 0); y <= std::min(iy + 2, cny - 1);
             ++y)
          for (std::int64_t xx = std::max<std::int64_t>(ix - 2, 0); xx <= std::min(ix + 2, cnx - 1);
               ++xx)
            for (std::uint32_t j : placed[static_cast<std::size_t>(y * cnx + xx)])
              clear = std::min(clear, (c - x[j]).norm() - r[i] - r[j]);
        if (clear > best) {
          best = clear;
          x[i] = c;
        }
      }
      const auto [ix, iy] = cellOf(x[i]);
      placed[static_cast<std::size_t>(iy * cnx + ix)].push_back(i);
    }
  }

  // Relaxation with radii inflated by kInflate: once no inflated pair overlaps by more than
  // kInflate r_min, no true pair overlaps at all, and the walls keep every disc inside.
  constexpr double kInflate = 0.01;
  constexpr int kMaxSweeps = 400;
  constexpr double kMaxTrim = 0.05;
  constexpr double kStartFraction = 0.5;  // Poisson centres: overlaps vanish in a few sweeps
  constexpr int kStages = 20;
  constexpr int kStageSweeps = 5;
  constexpr double kStageTolerance = 0.02;  // of r_min, before the next growth step
  constexpr double kOverRelax = 1.0;
  std::vector<double> big(count);
  for (std::uint32_t i = 0; i < count; ++i) big[i] = r[i] * (1.0 + kInflate);
  const double r_min = *std::min_element(r.begin(), r.end());
  DiscGrid g;
  const double h = 2.0 * r_max * (1.0 + kInflate) * 1.05;
  g.x0 = 0.0;
  g.y0 = -half_b;
  g.inv_h = 1.0 / h;
  g.nx = static_cast<std::int64_t>(length / h) + 1;
  g.ny = static_cast<std::int64_t>(width / h) + 1;
  auto clampInside = [&](std::uint32_t i) {
    x[i].x() = std::clamp(x[i].x(), r[i], length - r[i]);
    x[i].y() = std::clamp(x[i].y(), -half_b + r[i], half_b - r[i]);
  };
  // One Gauss–Seidel sweep with the radii big[] × scale: returns the worst overlap.
  auto sweepOnce = [&](double scale) {
    g.build(x);
    double worst = 0.0;
    for (std::uint32_t i = 0; i < count; ++i) {
      g.around(i, [&](std::uint32_t j) {
        if (j <= i) return;
        Vec2 dx = x[j] - x[i];
        const double reach = scale * (big[i] + big[j]);
        const double d2 = dx.squaredNorm();
        if (d2 >= reach * reach) return;
        double dist = std::sqrt(d2);
        if (!(dist > 1e-12 * reach)) {  // coincident: a seeded direction
          const double a = 2.0 * 3.141592653589793 * SplitMix{seed ^ (i * 0x9E37ull + j)}.uniform();
          dx = Vec2(std::cos(a), std::sin(a)) * 1e-12 * reach;
          dist = dx.norm();
        }
        const double overlap = reach - dist;
        worst = std::max(worst, overlap);
        const Vec2 push = (0.5 * kOverRelax * overlap / dist) * dx;
        x[i] -= push;
        x[j] += push;
        clampInside(i);
        clampInside(j);
      });
    }
    return worst;
  };
  // Compression: from the area fraction kStartFraction up to the target in kStages growth
  // steps of the radii, a few sweeps each, then sweeps until no overlap is left.
  const double target = [&] {
    double a = 0.0;
    for (double ri : r) a += 3.141592653589793 * ri * ri;
    return a / (length * width);
  }();
  const double f0 = std::min(1.0, std::sqrt(kStartFraction / target));
  int sweep = 0;
  for (int stage = 0; stage <= kStages; ++stage) {
    const double f = f0 + (1.0 - f0) * stage / kStages;
    for (int k = 0; k < kStageSweeps; ++k, ++sweep)
      if (sweepOnce(f) <= kStageTolerance * r_min) break;
  }
  double residual = 0.0;
  for (; sweep < kMaxSweeps; ++sweep)
    if ((residual = sweepOnce(1.0)) <= kInflate * 2.0 * r_min) break;
  out.residual = residual / r_min;
  out.iterations = sweep + 1;
  // The last residual overlaps (a few pairs, each below kInflate r_min against the true radii
  // at most) go by shrinking both radii of the pair by half their overlap and a hair: the
  // radii of those few spheres fall below their draw by < 1 %; no new overlap can arise.
  g.build(x);
  int shrunk = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    g.around(i, [&](std::uint32_t j) {
      if (j <= i) return;
      const double dist = (x[j] - x[i]).norm();
      const double overlap = r[i] + r[j] - dist;
      if (overlap < 0.0) return;
      const double cut = 0.5 * overlap + 1e-9 * (r[i] + r[j]);
      r[i] -= cut;
      r[j] -= cut;
      ++shrunk;
    });
  }
  out.shrunk = shrunk;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (r[i] < (1.0 - kMaxTrim) * mean_radius * (1.0 - spread)) {
      std::ostringstream os;
      os << "ice: the random packing still has overlapping particles after " << sweep
         << " relaxation sweeps (" << count << " particles of mean radius " << mean_radius
         << " m in " << length << " m x " << width
         << " m): the area fraction is too high (residual " << out.residual << " r_min, " << shrunk
         << " trimmed)";
      throw std::runtime_error(os.str());
    }
  }

  // Index order: strips one mean diameter high, x ascending in each (the lattice's row order:
  // neighbours in memory are neighbours in the sheet).
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  const double strip = 2.0 * mean_radius;
  std::vector<std::int64_t> band(count);
  for (std::uint32_t i = 0; i < count; ++i)
    band[i] = static_cast<std::int64_t>((x[i].y() + half_b) / strip);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (band[a] != band[b]) return band[a] < band[b];
    if (x[a].x() != x[b].x()) return x[a].x() < x[b].x();
    return a < b;
  });
  DiscPacking sorted;
  sorted.iterations = out.iterations;
  sorted.shrunk = out.shrunk;
  sorted.residual = out.residual;
  sorted.centre.reserve(count);
  sorted.radius.reserve(count);
  for (std::uint32_t k : order) {
    sorted.centre.push_back(x[k]);
    sorted.radius.push_back(r[k]);
  }
  return sorted;
}

PlanarCells delaunayCells(const DiscPacking& discs, double length, double width, double max_ratio) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
  using Point = K::Point_2;

  const auto n = static_cast<std::uint32_t>(discs.centre.size());
  const double half_b = 0.5 * width;
  double r_max = 0.0;
  for (double r : discs.radius) r_max = std::max(r_max, r);
  // Mirror band: a cell's vertices lie within its largest empty circle of the centre; four
  // largest diameters is far beyond that for a relaxed packing, and the images past the
  // band can only bound cells of images, never those of the sheet's discs.
  const double band = std::min(8.0 * r_max, std::max(length, width));
  constexpr std::uint32_t kImage = 0xffffffffu;
  std::vector<std::pair<Point, std::uint32_t>> pts;
  pts.reserve(n + n / 4 + 64);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double x = discs.centre[i].x(), y = discs.centre[i].y();
    pts.emplace_back(Point(x, y), i);
    const bool lo_x = x < band, hi_x = length - x < band;
    const bool lo_y = y + half_b < band, hi_y = half_b - y < band;
    const double mx_lo = -x, mx_hi = 2.0 * length - x;
    const double my_lo = -width - y, my_hi = width - y;
    if (lo_x) pts.emplace_back(Point(mx_lo, y), kImage);
    if (hi_x) pts.emplace_back(Point(mx_hi, y), kImage);
    if (lo_y) pts.emplace_back(Point(x, my_lo), kImage);
    if (hi_y) pts.emplace_back(Point(x, my_hi), kImage);
    if (lo_x && lo_y) pts.emplace_back(Point(mx_lo, my_lo), kImage);
    if (lo_x && hi_y) pts.emplace_back(Point(mx_lo, my_hi), kImage);
    if (hi_x && lo_y) pts.emplace_back(Point(mx_hi, my_lo), kImage);
    if (hi_x && hi_y) pts.emplace_back(Point(mx_hi, my_hi), kImage);
  }
  Delaunay dt;
  dt.insert(pts.begin(), pts.end());

  PlanarCells out;
  out.cell_area.assign(n, 0.0);
  out.bonds.reserve(3 * std::size_t(n));
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto va = e->first->vertex(Delaunay::cw(e->second));
    const auto vb = e->first->vertex(Delaunay::ccw(e->second));
    std::uint32_t i = va->info(), j = vb->info();
    if (i == kImage || j == kImage) continue;
    if (i > j) std::swap(i, j);
    const double dist = (discs.centre[j] - discs.centre[i]).norm();
    if (dist > max_ratio * (discs.radius[i] + discs.radius[j])) continue;
    out.bonds.push_back({i, j});
  }
  std::sort(out.bonds.begin(), out.bonds.end());

  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const std::uint32_t i = v->info();
    if (i == kImage) continue;
    // Voronoi cell = polygon of the circumcentres of the incident faces, in ccw order.
    auto f = dt.incident_faces(v), done = f;
    double twice = 0.0;
    bool bounded = true;
    Point first, prev;
    bool have = false;
    do {
      if (dt.is_infinite(f)) {
        bounded = false;
        break;
      }
      const Point c = dt.circumcenter(f);
      if (!have) {
        first = c;
        have = true;
      } else {
        twice += prev.x() * c.y() - c.x() * prev.y();
      }
      prev = c;
    } while (++f != done);
    if (!bounded) throw std::logic_error("ice: a sheet particle's Voronoi cell is unbounded");
    twice += prev.x() * first.y() - first.x() * prev.y();
    out.cell_area[i] = 0.5 * twice;
  }
  return out;
}

}  // namespace icedem::ice::detail
