// IceSolver's fracture stage and divergence guard (solver.hpp): breakBonds by [1], [2], and
// check(), the first offending particle as a serial scan finds it.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "solver_detail.hpp"

namespace icedem::ice {

using namespace detail;

// ---------------------------------------------------------------------------------------
// Failure [1], [2]: the chunks of kBreakChunk bonds that hold a bond over a strength are
// found in parallel, then scanned in order, so the record order is the bond order.
void IceSolver::breakBonds(double time, std::vector<BondBreak>& breaks) {
  PhaseTimer t{times_.fracture};
  if (breaks.capacity() < 256) breaks.reserve(256);
  const double st = params_.bond.tensile_strength;
  const double ss = params_.bond.shear_strength;
  BondState& bs = bond_state_;
  const std::uint8_t* intact = bs.intact.data();
  const double* sigma = bs.sigma_max.data();
  const double* tau = bs.tau_max.data();
  const auto count = static_cast<std::int64_t>(bond_model_.size());
  // Not "below both strengths" (a NaN load counts as over, as in the serial scan before).
  auto over = [&](std::int64_t b) { return intact[b] && !(sigma[b] < st && tau[b] < ss); };
  std::uint8_t* flagged = break_chunks_.data();
  const auto chunks = static_cast<std::int64_t>(break_chunks_.size());
  parallelFor(chunks, par(Phase::Fracture).perChunk(kBreakChunk), [&](std::int64_t c) {
    // over(b) without its branches (& and | of the comparisons: the same flags), so that the
    // scan vectorises (docs/performance.md#the-particle-passes-in-packs-2026-12-24).
    int any = 0;
    const std::int64_t end = std::min(count, (c + 1) * kBreakChunk);
    for (std::int64_t b = c * kBreakChunk; b < end; ++b)
      any |= (intact[b] != 0) & !((sigma[b] < st) & (tau[b] < ss));
    flagged[c] = static_cast<std::uint8_t>(any);
  });
  for (std::int64_t c = 0; c < chunks; ++c) {
    if (!flagged[c]) continue;
    const std::int64_t end = std::min(count, (c + 1) * kBreakChunk);
    for (std::int64_t b = c * kBreakChunk; b < end; ++b) {
      if (!over(b)) continue;
      const double rt = sigma[b] / st, rs = tau[b] / ss;
      bs.intact[b] = 0;
      const auto [i, j] = bond_model_.pairs[b];
      flood_.flooded[i] = flood_.flooded[j] = 1;  // a crack face lets the water in
      const Vec3 d = state_.position[j] - state_.position[i];
      const double ri = model_.radius[i], rj = model_.radius[j];
      breaks.push_back({time, static_cast<std::uint32_t>(b),
                        static_cast<std::uint8_t>(rt >= rs ? 0 : 1),
                        state_.position[i] + d * (ri / (ri + rj))});
    }
  }
}

StepCheck IceSolver::check() const {
  PhaseTimer t{times_.check};
  StepCheck out;
  const Vec3* x = state_.position.data();
  const Vec3* v = state_.velocity.data();
  const Vec3* w = state_.angular_velocity.data();
  const double* rad = model_.radius.data();
  const double dt = dt_prev_;
  // A step longer than a tenth of the radius: the explicit scheme no longer resolves it.
  // The cheap tests first: a finite sum means every component is finite (NaN and ±Inf
  // propagate), and |v|² dt² > 0.0099 r² is implied by |v| dt > 0.1 r (1 % margin for
  // rounding); only the rare particles past them take the exact tests.
  const double dt2 = dt * dt;
  auto bad = [&](std::int64_t i) {
    const bool finite = std::isfinite(x[i].sum() + v[i].sum() + w[i].sum());
    if (finite && !(v[i].squaredNorm() * dt2 > 0.0099 * rad[i] * rad[i])) return false;
    return !(x[i].allFinite() && v[i].allFinite() && w[i].allFinite()) ||
           v[i].norm() * dt > 0.1 * rad[i];
  };
  const auto n = static_cast<std::int64_t>(model_.size());
  const std::int64_t i = firstWhere(n, par(Phase::Check), bad);
  if (i < n) {
    out.ok = false;
    out.particle = static_cast<std::uint32_t>(i);
    if (!(x[i].allFinite() && v[i].allFinite() && w[i].allFinite())) {
      out.reason = "position or velocity is NaN or infinite";
      return out;
    }
    std::ostringstream os;
    os << "moves " << v[i].norm() * dt << " m per step, more than a tenth of its radius (" << rad[i]
       << " m): kinetic energy runaway";
    out.reason = os.str();
    return out;
  }
  const auto* pairs = contacts_.pairs.data();
  const double* overlap = contacts_.overlap.data();
  // overlap > r_min/2 is necessary (r_min <= either radius) and streams one array; only
  // such rare pairs gather their radii.
  const double half_r_min = 0.5 * r_min_;
  auto deep = [&](std::int64_t p) {
    if (!(overlap[p] > half_r_min)) return false;
    const auto [a, b] = pairs[p];
    return overlap[p] > 0.5 * std::min(rad[a], rad[b]);
  };
  const auto count = static_cast<std::int64_t>(contacts_.pairs.size());
  const std::int64_t p = firstWhere(count, par(Phase::Check), deep);
  if (p < count) {
    const auto [a, b] = pairs[p];
    const double limit = 0.5 * std::min(rad[a], rad[b]);
    std::ostringstream os;
    os << "overlaps particle " << b << " by " << overlap[p]
       << " m, more than half the smaller radius (" << limit << " m)";
    out.ok = false;
    out.particle = a;
    out.reason = os.str();
  }
  return out;
}

}  // namespace icedem::ice
