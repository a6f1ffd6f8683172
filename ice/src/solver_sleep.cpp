// IceSolver's sleeping ice (solver.hpp header, docs/model.md#sleeping-ice): the derived
// thresholds, the wake and sleep decisions of beginStep, the compact lists of awake items.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "solver_detail.hpp"

namespace icedem::ice {

using namespace detail;

void IceSolver::restoreLastLoads(std::span<const Vec3> bond_force,
                                 std::span<const Vec3> contact_force) {
  if (bond_force.size() != bond_force_.size() || contact_force.size() != contact_force_.size()) {
    throw std::invalid_argument("last loads restore: " + std::to_string(bond_force.size()) + "/" +
                                std::to_string(contact_force.size()) +
                                " bond forces/contact forces for " +
                                std::to_string(bond_force_.size()) + " bonds and " +
                                std::to_string(contact_force_.size()) + " pairs");
  }
  std::copy(bond_force.begin(), bond_force.end(), bond_force_.begin());
  std::copy(contact_force.begin(), contact_force.end(), contact_force_.begin());
}

// ---------------------------------------------------------------------------------------
// Sleeping ice (solver.hpp header).

void IceSolver::setSleeping(const SleepParams& p) {
  const std::uint32_t n = model_.size();
  SleepParams r = p;
  sleep_.awake.assign(n, 1);
  sleep_.quiet_time.assign(n, 0.0);
  sleep_.moving.assign(n, 0);
  sleep_.asleep_load.assign(n, Vec3::Zero());
  load_unchanged_pass_.assign(n, 0);
  sleep_pass_ = 0;
  awake_count_ = n;
  lists_dirty_ = true;
  if (!p.enabled || n == 0) {
    sleep_params_ = r;
    return;
  }
  auto fail = [](const char* field, double value, const char* why) {
    std::ostringstream os;
    os << "sleeping ice: " << field << " = " << value << ": " << why;
    throw std::invalid_argument(os.str());
  };
  double m_mean = 0.0, r_mean = 0.0, r_max = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    m_mean += model_.mass[i];
    r_mean += model_.radius[i];
    r_max = std::max(r_max, model_.radius[i]);
  }
  m_mean /= n;
  r_mean /= n;
  const double g = params_.gravity;
  const bool floating = params_.water.enabled && g > 0.0;
  const double rho_w = params_.water.density;
  if (std::isnan(r.speed)) {
    if (!(g > 0.0)) fail("speed", r.speed, "cannot be derived without gravity; set it");
    r.speed = g * std::sqrt(m_mean / params_.contact.normal_stiffness);  // v_s = g √(m̄/K_n)
  }
  if (!(r.speed > 0.0)) fail("speed", r.speed, "must be > 0 m/s");
  if (std::isnan(r.angular_speed)) r.angular_speed = r.speed / r_mean;  // ω_s = v_s / r̄
  if (!(r.angular_speed > 0.0)) fail("angular_speed", r.angular_speed, "must be > 0 rad/s");
  if (std::isnan(r.quiet_time)) {
    if (!floating)
      fail("quiet_time", r.quiet_time, "cannot be derived without water and gravity; set it");
    // Heave period of a floating sphere: 2π √(m̄ / (ρ_w g π r̄²)).
    r.quiet_time = 2.0 * law::kPi * std::sqrt(m_mean / (rho_w * g * law::kPi * r_mean * r_mean));
  }
  if (!(r.quiet_time > 0.0)) fail("quiet_time", r.quiet_time, "must be > 0 s");
  if (std::isnan(r.wake_distance)) {
    r.wake_distance = 0.0;
    const std::uint32_t m = bond_model_.size();
    if (floating && m > 0) {
      // E_b = k̄_n (r_i + r_j), averaged; ℓ = (E_b H³ / (12 (1 - ν²) ρ_w g))^¼, ν = 0.3.
      double e_b = 0.0;
      for (std::uint32_t k = 0; k < m; ++k) {
        const auto [i, j] = bond_model_.pairs[k];
        e_b += bond_model_.normal_stiffness[k] / bond_model_.area[k] *
               (model_.radius[i] + model_.radius[j]);
      }
      e_b /= m;
      const double h = params_.thickness;
      const double ell = std::pow(e_b * h * h * h / (12.0 * (1.0 - 0.09) * rho_w * g), 0.25);
      r.wake_distance = law::kPi * ell;
    }
  }
  if (!(r.wake_distance >= 0.0)) fail("wake_distance", r.wake_distance, "must be >= 0 m");
  r.wake_distance = std::max(r.wake_distance, 2.0 * r_max + skin_);  // hull candidate margin
  if (r.check_interval < 1) fail("check_interval", r.check_interval, "must be >= 1 step");
  sleep_params_ = r;
  // Capacity for the compact lists: no allocation in the step (the contact lists grow only
  // when the Verlet list exceeds every earlier size, in rebuildActiveLists).
  awake_ids_.reserve(n);
  active_bonds_.reserve(bond_model_.size());
  frontier_bonds_.reserve(bond_model_.size());
  active_contacts_.reserve(contacts_.pairs.capacity());
  frontier_contacts_.reserve(contacts_.pairs.capacity());
}

void IceSolver::restoreSleepState(const SleepState& s) {
  const std::uint32_t n = model_.size();
  if (s.awake.size() != n || s.quiet_time.size() != n || s.moving.size() != n) {
    std::ostringstream os;
    os << "sleep state: awake/quiet_time/moving have " << s.awake.size() << "/"
       << s.quiet_time.size() << "/" << s.moving.size() << " entries, the sheet has " << n
       << " particles";
    throw std::invalid_argument(os.str());
  }
  if (!s.asleep_load.empty() && s.asleep_load.size() != n) {
    std::ostringstream os;
    os << "sleep state: asleep_load has " << s.asleep_load.size() << " entries, the sheet has " << n
       << " particles";
    throw std::invalid_argument(os.str());
  }
  sleep_ = s;
  if (sleep_.asleep_load.empty()) {  // (a checkpoint without it: the restored last loads)
    sleep_.asleep_load.assign(n, Vec3::Zero());
    for (std::uint32_t i = 0; i < n; ++i)
      if (!sleep_.awake[i]) sleep_.asleep_load[i] = pairLoad(i);
  }
  awake_count_ = 0;
  for (const std::uint8_t a : sleep_.awake) awake_count_ += a ? 1 : 0;
  lists_dirty_ = true;
}

double IceSolver::meanAwakeFraction() const {
  if (sleep_.steps == 0 || model_.size() == 0) return 1.0;
  return static_cast<double>(sleep_.awake_particle_steps) /
         (static_cast<double>(sleep_.steps) * model_.size());
}

bool IceSolver::inWakeRegion(const Vec3& x) const {
  const double d = sleep_params_.wake_distance;
  return (wake_box_.lo.array() <= wake_box_.hi.array()).all() &&
         (x.array() >= wake_box_.lo.array() - d).all() &&
         (x.array() <= wake_box_.hi.array() + d).all();
}

void IceSolver::wake(std::uint32_t i, WakeReason why) {
  std::uint8_t& a = sleep_.awake[i];
  if (a) return;
  a = 1;
  sleep_.quiet_time[i] = 0.0;
  sleep_.moving[i] = 0;
  // Asleep: v, ω and the predicted velocities are zero; forces were never gathered. Clear
  // anything an external module may have added meanwhile.
  state_.force[i].setZero();
  state_.torque[i].setZero();
  ++sleep_.wakes;
  ++sleep_.wakes_by[static_cast<int>(why)];
  ++awake_count_;
  lists_dirty_ = true;
}

Vec3 IceSolver::pairLoad(std::uint32_t a) const {
  Vec3 f = Vec3::Zero();
  const std::uint8_t* intact = bond_state_.intact.data();
  for (std::uint32_t k = bond_inc_offset_[a]; k < bond_inc_offset_[a + 1]; ++k) {
    const std::uint32_t b = bond_inc_[k] & kIdMask;
    if (!intact[b]) continue;
    if (bond_inc_[k] & kSideJ) {
      f -= bond_force_[b];
    } else {
      f += bond_force_[b];
    }
  }
  const double* overlap = contacts_.overlap.data();
  for (std::uint32_t k = contact_inc_offset_[a]; k < contact_inc_offset_[a + 1]; ++k) {
    const std::uint32_t p = contact_inc_[k] & kIdMask;
    if (!(overlap[p] > 0.0)) continue;  // apart: no force (a frozen pair keeps a stale one)
    if (contact_inc_[k] & kSideJ) {
      f -= contact_force_[p];
    } else {
      f += contact_force_[p];
    }
  }
  return f;
}

bool IceSolver::loadChanged(std::uint32_t a) const {
  // K: the sphere's stiffness in its softest direction, bounded below by the springs of its
  // intact bonds (normal or shear, whichever is softer) and touching contacts (K_s).
  double k = 0.0;
  const std::uint8_t* intact = bond_state_.intact.data();
  for (std::uint32_t e = bond_inc_offset_[a]; e < bond_inc_offset_[a + 1]; ++e) {
    const std::uint32_t b = bond_inc_[e] & kIdMask;
    if (intact[b]) k += std::min(bond_model_.normal_stiffness[b], bond_model_.shear_stiffness[b]);
  }
  const double k_s = params_.contact.normal_stiffness / params_.contact.stiffness_ratio;
  const double* overlap = contacts_.overlap.data();
  for (std::uint32_t e = contact_inc_offset_[a]; e < contact_inc_offset_[a + 1]; ++e)
    if (overlap[contact_inc_[e] & kIdMask] > 0.0) k += k_s;
  // |ΔF| > F_w = 2 v_s √(m K), squared.
  const double f_w2 = 4.0 * sleep_params_.speed * sleep_params_.speed * model_.mass[a] * k;
  return (pairLoad(a) - sleep_.asleep_load[a]).squaredNorm() > f_w2;
}

bool IceSolver::bonded(std::uint32_t a, std::uint32_t b) const {
  for (std::uint32_t k = bond_inc_offset_[a]; k < bond_inc_offset_[a + 1]; ++k) {
    const std::uint32_t id = bond_inc_[k] & kIdMask;
    const auto [i, j] = bond_model_.pairs[id];
    if ((i == b || j == b) && bond_state_.intact[id]) return true;
  }
  return false;
}

// Wake/sleep decisions at the start of a step (positions x_n, half-step velocities
// v_{n-1/2}), serial in index order: deterministic and independent of the thread count.
void IceSolver::updateSleep() {
  const SleepParams& sp = sleep_params_;
  const Vec3* x = state_.position.data();
  Vec3* v = state_.velocity.data();
  Vec3* w = state_.angular_velocity.data();
  const double* rad = model_.radius.data();
  std::uint8_t* awake = sleep_.awake.data();
  const double vw2 = 4.0 * sp.speed * sp.speed;  // wake above 2 v_s, 2 ω_s (hysteresis)
  const double ww2 = 4.0 * sp.angular_speed * sp.angular_speed;
  auto fast = [&](std::uint32_t a) { return v[a].squaredNorm() > vw2 || w[a].squaredNorm() > ww2; };
  // The loads are last step's for the whole scan, so one test per sleeper and pass suffices.
  if (++sleep_pass_ == 0) {
    std::fill(load_unchanged_pass_.begin(), load_unchanged_pass_.end(), 0u);
    sleep_pass_ = 1;
  }
  auto loadChangedOnce = [&](std::uint32_t a) {
    if (load_unchanged_pass_[a] == sleep_pass_) return false;
    if (loadChanged(a)) return true;
    load_unchanged_pass_[a] = sleep_pass_;
    return false;
  };

  // 1. Every step: the frontier (pairs with exactly one awake end at the last list build;
  //    the awake set has not changed since). Waking is idempotent, a woken sphere has
  //    v = ω = 0, so waking during the scan is the same as waking after it.
  const std::uint8_t* intact = bond_state_.intact.data();
  for (const std::uint32_t b : frontier_bonds_) {
    if (!intact[b]) continue;
    const auto [i, j] = bond_model_.pairs[b];
    if (awake[i] && awake[j]) continue;
    const std::uint32_t sleeper = awake[i] ? j : i, other = awake[i] ? i : j;
    if (fast(other)) {
      wake(sleeper, WakeReason::NeighbourSpeed);
    } else if (loadChangedOnce(sleeper)) {
      wake(sleeper, WakeReason::Load);
    }
  }
  const double* overlap = contacts_.overlap.data();
  for (const std::uint32_t p : frontier_contacts_) {
    const auto [i, j] = contacts_.pairs[p];
    if (awake[i] && awake[j]) continue;
    const std::uint32_t sleeper = awake[i] ? j : i, other = awake[i] ? i : j;
    if (fast(other)) {
      wake(sleeper, WakeReason::NeighbourSpeed);
      continue;
    }
    if (loadChangedOnce(sleeper)) {
      wake(sleeper, WakeReason::Load);
      continue;
    }
    // A new contact: touching now, apart at the last contact update (overlap of step n-1);
    // not between bonded spheres (their touching is a load change, for loadChanged).
    const double sum_r = rad[i] + rad[j];
    if (overlap[p] == 0.0 && (x[j] - x[i]).squaredNorm() < sum_r * sum_r && !bonded(i, j))
      wake(sleeper, WakeReason::NewContact);
  }

  // 2. Every K steps: quiet timers, falling asleep, the wake region.
  sleep_.time_since_check += dt_prev_;
  if (++sleep_.steps_since_check < static_cast<std::uint32_t>(sp.check_interval)) return;
  const double elapsed = sleep_.time_since_check;
  sleep_.steps_since_check = 0;
  sleep_.time_since_check = 0.0;
  const std::uint32_t n = model_.size();
  const std::uint8_t* flags = model_.flags.data();
  double* quiet = sleep_.quiet_time.data();
  std::uint8_t* moving = sleep_.moving.data();
  const double z_w = params_.water.surface_z;
  const bool water = params_.water.enabled;
  const std::uint8_t* flooded = flood_.flooded.data();
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool near_ship = inWakeRegion(x[i]);
    // Being flooded: sealed, top under water, a flooded neighbour. Its buoyancy is about
    // to drop, so it may not sleep through it (the front needs its step-by-step progress).
    const bool flooding = water && !flooded[i] && x[i].z() + rad[i] < z_w && floodedNeighbour(i);
    if (!awake[i]) {
      if (near_ship) {
        wake(i, WakeReason::WakeRegion);
      } else if (flooding) {
        wake(i, WakeReason::Flooding);
      }
      continue;
    }
    if (moving[i] || near_ship || flooding || (flags[i] & kFixed)) {
      quiet[i] = 0.0;
    } else {
      quiet[i] += elapsed;
    }
    moving[i] = 0;
    if (quiet[i] < sp.quiet_time) continue;
    awake[i] = 0;                         // asleep: frozen where it is
    sleep_.asleep_load[i] = pairLoad(i);  // P_0 (the last step's loads)
    v[i].setZero();
    w[i].setZero();
    damp_velocity_[i].setZero();
    damp_angular_velocity_[i].setZero();
    state_.force[i].setZero();
    state_.torque[i].setZero();
    ++sleep_.sleeps;
    --awake_count_;
    lists_dirty_ = true;
  }
}

void IceSolver::rebuildActiveLists() {
  const std::uint8_t* awake = sleep_.awake.data();
  const std::uint32_t n = model_.size();
  awake_ids_.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (awake[i]) awake_ids_.push_back(i);
  active_bonds_.clear();
  frontier_bonds_.clear();
  const std::uint8_t* intact = bond_state_.intact.data();
  const std::uint32_t m = bond_model_.size();
  for (std::uint32_t b = 0; b < m; ++b) {
    if (!intact[b]) continue;
    const auto [i, j] = bond_model_.pairs[b];
    const int ends = awake[i] + awake[j];
    if (ends > 0) active_bonds_.push_back(b);
    if (ends == 1) frontier_bonds_.push_back(b);
  }
  active_contacts_.clear();
  frontier_contacts_.clear();
  const auto count = static_cast<std::uint32_t>(contacts_.pairs.size());
  reserveFor(active_contacts_, count);  // the Verlet list grew past every earlier size
  reserveFor(frontier_contacts_, count);
  for (std::uint32_t p = 0; p < count; ++p) {
    const auto [i, j] = contacts_.pairs[p];
    const int ends = awake[i] + awake[j];
    if (ends > 0) active_contacts_.push_back(p);
    if (ends == 1) frontier_contacts_.push_back(p);
  }
  lists_dirty_ = false;
}

}  // namespace icedem::ice
