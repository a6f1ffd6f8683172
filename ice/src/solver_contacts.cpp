// IceSolver's contact stage (solver.hpp): the Verlet list upkeep with the contact state it
// carries, and computeContacts, the ice-ice spring-dashpot + Coulomb of paper Fig. 2b.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "solver_detail.hpp"

namespace icedem::ice {

using namespace detail;

// ---------------------------------------------------------------------------------------
// Neighbours

void IceSolver::rebuildContacts() {
  // Keep the old list to carry the contact state over to the same pairs: the tangential
  // springs, the last overlaps (a pair touching before the rebuild clears its spring when it
  // separates) and the last forces (the frozen loads between sleepers, read by the wake test).
  old_offsets_.assign(neighbours_.offsets().begin(), neighbours_.offsets().end());
  old_neighbours_.assign(neighbours_.neighbours().begin(), neighbours_.neighbours().end());
  std::swap(old_tangential_, contacts_.tangential);
  std::swap(old_overlap_, contacts_.overlap);
  std::swap(old_contact_force_, contact_force_);
  neighbours_.build(state_.position, model_.radius, skin_, par(Phase::Neighbours));
  installContactPairs(true);
}

void IceSolver::restoreContacts(std::span<const Vec3> built_at,
                                std::span<const std::uint32_t> offsets,
                                std::span<const std::uint32_t> neighbours,
                                std::span<const Vec3> tangential, std::span<const double> overlap) {
  if (built_at.size() != model_.size() || tangential.size() != neighbours.size() ||
      overlap.size() != neighbours.size()) {
    throw std::invalid_argument("contact restore: " + std::to_string(built_at.size()) +
                                " positions for " + std::to_string(model_.size()) + " particles, " +
                                std::to_string(tangential.size()) + " histories and " +
                                std::to_string(overlap.size()) + " overlaps for " +
                                std::to_string(neighbours.size()) + " pairs");
  }
  neighbours_.restore(built_at, offsets, neighbours, skin_);
  installContactPairs(false);
  std::copy(tangential.begin(), tangential.end(), contacts_.tangential.begin());
  std::copy(overlap.begin(), overlap.end(), contacts_.overlap.begin());
}

void IceSolver::installContactPairs(bool carry_history) {
  const std::uint32_t n = model_.size();
  const auto off = neighbours_.offsets();
  const auto nb = neighbours_.neighbours();
  const std::uint32_t count = neighbours_.pairCount();
  reserveFor(old_offsets_, std::size_t(n) + 1);  // copies of this list at the next rebuild
  reserveFor(old_neighbours_, count);
  reserveFor(contacts_.pairs, count);
  reserveFor(contacts_.tangential, count);  // (swapped with old_tangential_ at every rebuild)
  reserveFor(old_tangential_, count);
  reserveFor(old_overlap_, count);
  reserveFor(old_contact_force_, count);
  reserveFor(contacts_.overlap, count);
  reserveFor(contacts_.normal_force, count);
  reserveFor(contact_force_, count);
  reserveFor(contact_torque_i_, count);
  reserveFor(contact_torque_j_, count);
  reserveFor(contact_damping_, count);
  contacts_.pairs.resize(count);
  contacts_.tangential.assign(count, Vec3::Zero());
  contacts_.overlap.assign(count, 0.0);
  contacts_.normal_force.assign(count, 0.0);
  contact_force_.assign(count, Vec3::Zero());
  contact_torque_i_.resize(count);
  contact_torque_j_.resize(count);
  contact_damping_.resize(count);
  const double kn = params_.contact.normal_stiffness;
  const double two_zeta = 2.0 * zeta_contact_;
  const double* inv_m = model_.inv_mass.data();
  const bool carry = carry_history && old_offsets_.size() == static_cast<std::size_t>(n) + 1;
  const auto ni = static_cast<std::int64_t>(n);
  parallelFor(ni, par(Phase::Neighbours), [&](std::int64_t ii) {
    const auto i = static_cast<std::uint32_t>(ii);
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nb[k];
      contacts_.pairs[k] = {i, j};
      const double m_eff = 1.0 / (inv_m[i] + inv_m[j]);
      contact_damping_[k] = two_zeta * std::sqrt(m_eff * kn);  // c_n = 2 ζ √(m* K_n)
      if (!carry) continue;
      const auto first = old_neighbours_.begin() + old_offsets_[i];
      const auto last = old_neighbours_.begin() + old_offsets_[i + 1];
      const auto it = std::lower_bound(first, last, j);
      if (it != last && *it == j) {
        const auto q = it - old_neighbours_.begin();
        contacts_.tangential[k] = old_tangential_[q];
        contacts_.overlap[k] = old_overlap_[q];
        contact_force_[k] = old_contact_force_[q];
      }
    }
  });
  buildIncidence(
      n, count, [&](std::uint32_t k) { return contacts_.pairs[k]; }, contact_inc_offset_,
      contact_inc_, inc_cursor_);
  if (sleep_params_.enabled) lists_dirty_ = true;  // pair ids changed
}

// ---------------------------------------------------------------------------------------
// Contacts (paper Fig. 2b, docs/model.md#contacts).
// Reads: positions, velocities, angular velocities, radii, masses, the tangential history.
// Writes: per-pair overlap, normal force, history, force/torques; then gathers into
// state.force / state.torque. Normal n = (x_j - x_i)/|x_j - x_i|, overlap δ = r_i + r_j - |·|,
// contact point x_c = x_i + (r_i - δ/2) n. Relative velocity of j's surface at x_c w.r.t.
// i's: v_c = v_j - v_i - (r_j - δ/2) ω_j × n - (r_i - δ/2) ω_i × n.
//   F_n = K_n δ + c_n δ̇  (δ̇ = -v_c·n with the predicted full-step velocities, c_n =
//         2ζ√(m* K_n), not clamped: the exact restitution up to O(dt²))
//   ξ  ← ξ turned into the current tangent plane (magnitude kept) + v_t dt_{n-1}
//   F_t = -K_s ξ, capped at μ|F_n| (then ξ = -F_t/K_s: the spring slides)
// Force on j: F_n n + F_t; on i the opposite. No tangential dashpot (docs/model.md#contacts).
void IceSolver::computeContacts() {
  PhaseTimer t{times_.contacts};
  const double kn = params_.contact.normal_stiffness;
  const double ks = kn / params_.contact.stiffness_ratio;
  const double mu = params_.contact.friction;
  const double dt = dt_prev_;
  const Vec3* x = state_.position.data();
  const Vec3* v = state_.velocity.data();
  const Vec3* w = state_.angular_velocity.data();
  const Vec3* vd = damp_velocity_.data();
  const double* rad = model_.radius.data();
  const auto* pairs = contacts_.pairs.data();
  Vec3* xi = contacts_.tangential.data();
  double* overlap = contacts_.overlap.data();
  double* fn_out = contacts_.normal_force.data();
  Vec3* f_out = contact_force_.data();
  Vec3* ti_out = contact_torque_i_.data();
  Vec3* tj_out = contact_torque_j_.data();
  const double* damping = contact_damping_.data();
  const auto count = static_cast<std::int64_t>(contacts_.pairs.size());
  const bool sleeping = sleep_params_.enabled;

  auto pair_kernel = [&](std::int64_t p) ICEDEM_LOOP_BODY {
    const auto [i, j] = pairs[p];
    const Vec3 d = x[j] - x[i];
    const double sum_r = rad[i] + rad[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= sum_r * sum_r) {
      if (overlap[p] != 0.0) {  // contact just ended: clear its state (else already clear)
        overlap[p] = 0.0;
        fn_out[p] = 0.0;
        xi[p].setZero();
      }
      return;
    }
    const double dist = std::sqrt(dist2);
    const Vec3 n = d * (1.0 / dist);
    const double delta = sum_r - dist;
    const double li = rad[i] - 0.5 * delta, lj = rad[j] - 0.5 * delta;
    const Vec3 vc = v[j] - v[i] - (lj * w[j] + li * w[i]).cross(n);
    const double vn = vc.dot(n);
    const Vec3 vt = vc - vn * n;
    const double vn_damp = (vd[j] - vd[i]).dot(n);
    const double fn = law::contactNormalForce(delta, vn_damp, kn, damping[p]);
    Vec3 s = xi[p];
    const Vec3 ft = law::contactTangentialForce(n, vt * dt, fn, ks, mu, s);
    xi[p] = s;
    overlap[p] = delta;
    fn_out[p] = fn;
    const Vec3 fi = -(fn * n + ft);
    const Vec3 nxf = n.cross(fi);
    f_out[p] = fi;
    ti_out[p] = li * nxf;
    tj_out[p] = lj * nxf;
  };
  parallelForSome(sleeping ? &active_contacts_ : nullptr, count, par(Phase::Contacts), pair_kernel);

  // Pairs apart exert nothing.
  const PairResults results{contact_inc_offset_.data(), contact_inc_.data(), f_out, ti_out, tj_out};
  gatherPairs(
      results, [&](std::uint32_t p) { return !(overlap[p] <= 0.0); }, awakeSubset(),
      static_cast<std::int64_t>(model_.size()), par(Phase::Contacts), state_.force.data(),
      state_.torque.data());
}

}  // namespace icedem::ice
