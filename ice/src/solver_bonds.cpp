// IceSolver's bond stage (solver.hpp): the bond constants from the scene, and computeBonds,
// the parallel bonds of paper Fig. 2a in packs of 4 or 8 (bond_kernel.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bond_kernel.hpp"
#include "icedem/ice/laws.hpp"
#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "solver_detail.hpp"

namespace icedem::ice {

using namespace detail;

void IceSolver::buildBonds(std::vector<std::array<std::uint32_t, 2>> pairs) {
  const std::uint32_t n = model_.size();
  const auto m = static_cast<std::uint32_t>(pairs.size());
  auto& b = bond_model_;
  b.pairs = std::move(pairs);
  for (auto* v : {&b.radius, &b.area, &b.inertia, &b.polar, &b.normal_stiffness, &b.shear_stiffness,
                  &b.twist_stiffness, &b.bend_stiffness, &b.rest_length, &b.normal_damping,
                  &b.shear_damping, &b.twist_damping, &b.bend_damping})
    v->resize(m);
  const double zeta_b = bondDampingRatio(params_);
  const auto& law = params_.bond;
  for (std::uint32_t k = 0; k < m; ++k) {
    const auto [i, j] = b.pairs[k];
    if (i >= n || j >= n || i == j) {
      std::ostringstream os;
      os << "ice scene: bond " << k << " joins particles " << i << " and " << j << " (of " << n
         << ")";
      throw std::invalid_argument(os.str());
    }
    const double ri = model_.radius[i], rj = model_.radius[j];
    const double rb = law.radius_ratio * std::min(ri, rj);
    const double area = law::kPi * rb * rb;
    const double inertia = 0.25 * law::kPi * rb * rb * rb * rb;
    // k̄_n per area: E_b/(r_i + r_j), or the given k̄_n A in N/m (docs/model.md#parallel-bonds).
    const double kn_area = std::isnan(law.normal_stiffness) ? law.young_modulus / (ri + rj)
                                                            : law.normal_stiffness / area;
    const double ks_area = kn_area / law.stiffness_ratio;
    b.radius[k] = rb;
    b.area[k] = area;
    b.inertia[k] = inertia;
    b.polar[k] = 2.0 * inertia;
    b.normal_stiffness[k] = kn_area * area;
    b.shear_stiffness[k] = ks_area * area;
    b.twist_stiffness[k] = ks_area * 2.0 * inertia;
    b.bend_stiffness[k] = kn_area * inertia;
    b.rest_length[k] = (state_.position[j] - state_.position[i]).norm();
    const double m_eff = model_.mass[i] * model_.mass[j] / (model_.mass[i] + model_.mass[j]);
    const double i_eff =
        model_.inertia[i] * model_.inertia[j] / (model_.inertia[i] + model_.inertia[j]);
    b.normal_damping[k] = 2.0 * zeta_b * std::sqrt(m_eff * b.normal_stiffness[k]);
    b.shear_damping[k] = 2.0 * zeta_b * std::sqrt(m_eff * b.shear_stiffness[k]);
    b.twist_damping[k] = 2.0 * zeta_b * std::sqrt(i_eff * b.twist_stiffness[k]);
    b.bend_damping[k] = 2.0 * zeta_b * std::sqrt(i_eff * b.bend_stiffness[k]);
    if (!(b.rest_length[k] > 0.0)) {
      std::ostringstream os;
      os << "ice scene: bond " << k << " joins coincident particles " << i << " and " << j;
      throw std::invalid_argument(os.str());
    }
  }
  bond_hot_.resize(m);
  constexpr double kInvPi = 1.0 / law::kPi;
  for (std::uint32_t k = 0; k < m; ++k) {
    const auto [i, j] = b.pairs[k];
    const double rb = b.radius[k];
    bond_hot_[k] = {i,
                    j,
                    b.normal_stiffness[k],
                    b.rest_length[k],
                    b.normal_damping[k],
                    b.bend_damping[k],
                    rb,
                    model_.radius[i],
                    model_.radius[j],
                    1.0 / rb,
                    kInvPi / (rb * rb)};
  }
  auto& s = bond_state_;
  s.intact.assign(m, 1);
  s.normal_force.assign(m, 0.0);
  s.shear_force.assign(m, Vec3::Zero());
  s.twist_moment.assign(m, 0.0);
  s.bend_moment.assign(m, Vec3::Zero());
  s.normal.resize(m);
  for (std::uint32_t k = 0; k < m; ++k) {
    const auto [i, j] = b.pairs[k];
    s.normal[k] = (state_.position[j] - state_.position[i]) / b.rest_length[k];
  }
  s.sigma_max.assign(m, 0.0);
  s.tau_max.assign(m, 0.0);
  bond_force_.assign(m, Vec3::Zero());
  bond_torque_i_.assign(m, Vec3::Zero());
  bond_torque_j_.assign(m, Vec3::Zero());
  break_chunks_.assign((m + kBreakChunk - 1) / kBreakChunk, 0);
  buildIncidence(
      n, m, [&](std::uint32_t k) { return b.pairs[k]; }, bond_inc_offset_, bond_inc_, inc_cursor_);
}

// ---------------------------------------------------------------------------------------
// Bonds (paper Fig. 2a, [1], [2]; bonds.hpp for the law and sign conventions).
// Reads: positions, velocities, angular velocities, radii, bond model and loads.
// Writes: bond loads, normals, σ_max, τ_max, per-bond force/torques; gathers into
// state.force / state.torque. Broken bonds are skipped (they exert nothing).
void IceSolver::computeBonds() {
  PhaseTimer t{times_.bonds};
  BondState& bs = bond_state_;
  // Stiffness and damping of shear, twist and bending follow from k̄_n A, R̄ and the
  // ratios (they equal the BondModel arrays): k̄_s A = k̄_n A / ratio, k̄_s J = k̄_s A R̄²/2,
  // k̄_n I = k̄_n A R̄²/4, c_s = c_n / √ratio, c_t = c_b √(2/ratio) (same m*, I*).
  const double inv_ratio = 1.0 / params_.bond.stiffness_ratio;
  const detail::BondArrays arrays{.position = state_.position.data(),
                                  .velocity = state_.velocity.data(),
                                  .angular_velocity = state_.angular_velocity.data(),
                                  .damp_velocity = damp_velocity_.data(),
                                  .damp_angular_velocity = damp_angular_velocity_.data(),
                                  .hot = bond_hot_.data(),
                                  .normal_force = bs.normal_force.data(),
                                  .shear_force = bs.shear_force.data(),
                                  .twist_moment = bs.twist_moment.data(),
                                  .bend_moment = bs.bend_moment.data(),
                                  .normal = bs.normal.data(),
                                  .sigma_max = bs.sigma_max.data(),
                                  .tau_max = bs.tau_max.data(),
                                  .force = bond_force_.data(),
                                  .torque_i = bond_torque_i_.data(),
                                  .torque_j = bond_torque_j_.data(),
                                  .dt = dt_prev_,
                                  .inv_ratio = inv_ratio,
                                  .cs_factor = std::sqrt(inv_ratio),
                                  .ct_factor = std::sqrt(2.0 * inv_ratio)};
  const std::uint8_t* intact = bs.intact.data();

  // Chunks of kBondChunk bonds (of all bonds, or of the active list with sleeping), each
  // updated in packs of its intact bonds, as many as the kernel has lanes; broken bonds
  // exert nothing and are skipped. A bond's result does not depend on its pack
  // (bond_kernel.hpp), so any split is bitwise the same.
  const bool sleeping = sleep_params_.enabled;
  const std::uint32_t* list = sleeping ? active_bonds_.data() : nullptr;
  const std::int64_t items =
      sleeping ? static_cast<std::int64_t>(active_bonds_.size()) : std::int64_t(bond_hot_.size());
  // 128 bonds (16 packs of eight) per chunk: the demo's 1,734 bonds make 14 chunks, which the
  // guided schedule shares evenly between two threads (256 left 4 against 3 of 7:
  // docs/performance.md#the-split-per-phase-2026-12-24).
  constexpr std::int64_t kBondChunk = 128;
  const detail::BondKernel kernel = detail::bondKernel();
  auto chunk = [&](std::int64_t c) {
    std::uint32_t ids[detail::kMaxBondLanes];
    int k = 0;
    const std::int64_t end = std::min(items, (c + 1) * kBondChunk);
    for (std::int64_t p = c * kBondChunk; p < end; ++p) {
      const auto b = list ? list[p] : static_cast<std::uint32_t>(p);
      if (!intact[b]) continue;
      ids[k++] = b;
      if (k == kernel.lanes) {
        kernel.update(arrays, ids, k);
        k = 0;
      }
    }
    if (k > 0) kernel.update(arrays, ids, k);
  };
  parallelFor((items + kBondChunk - 1) / kBondChunk, par(Phase::Bonds).perChunk(kBondChunk), chunk);

  // Broken bonds exert nothing.
  const PairResults results{bond_inc_offset_.data(), bond_inc_.data(), bond_force_.data(),
                            bond_torque_i_.data(), bond_torque_j_.data()};
  gatherPairs(
      results, [&](std::uint32_t b) { return intact[b] != 0; }, awakeSubset(),
      static_cast<std::int64_t>(model_.size()), par(Phase::Bonds), state_.force.data(),
      state_.torque.data());
}

}  // namespace icedem::ice
