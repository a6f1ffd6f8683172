// IceSolver (solver.hpp): construction from a scene, the time-step limit [4], [5], and the
// step itself: the stages in order with the driver's hooks, and its first stage, beginStep.
#include "icedem/ice/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bond_kernel.hpp"
#include "icedem/ice/laws.hpp"
#include "icedem/ice/parallel.hpp"
#include "integration_kernel.hpp"
#include "solver_detail.hpp"
#include "water_kernel.hpp"

namespace icedem::ice {

using namespace detail;

SimdLanes simdLanes() {
  return {bondKernel().lanes, widestWaterLanes(), widestIntegrationLanes()};
}

IceSolver::IceSolver(const IceParams& params) : params_(params) {
  initialise(levelIceSheet(params));
}

IceSolver::IceSolver(const IceParams& params, ParticleModel model, ParticleState state,
                     std::vector<std::array<std::uint32_t, 2>> bond_pairs)
    : params_(params) {
  Scene s;
  s.model = std::move(model);
  s.state = std::move(state);
  s.bonds = std::move(bond_pairs);
  initialise(std::move(s));
}

IceSolver::IceSolver(const IceParams& params, Scene scene) : params_(params) {
  initialise(std::move(scene));
}

void IceSolver::initialise(Scene scene) {
  validate(params_);
  model_ = std::move(scene.model);
  state_ = std::move(scene.state);
  const std::uint32_t n = model_.size();
  auto check_size = [&](std::size_t size, const char* name) {
    if (size != n) {
      std::ostringstream os;
      os << "ice scene: " << name << " has " << size << " entries, radius has " << n;
      throw std::invalid_argument(os.str());
    }
  };
  check_size(model_.mass.size(), "mass");
  check_size(model_.inv_mass.size(), "inv_mass");
  check_size(model_.inertia.size(), "inertia");
  check_size(model_.inv_inertia.size(), "inv_inertia");
  check_size(model_.flags.size(), "flags");
  check_size(model_.rest_position.size(), "rest_position");
  check_size(state_.position.size(), "position");
  check_size(state_.velocity.size(), "velocity");
  check_size(state_.angular_velocity.size(), "angular_velocity");
  check_size(state_.orientation.size(), "orientation");
  state_.force.assign(n, Vec3::Zero());
  state_.torque.assign(n, Vec3::Zero());
  damp_velocity_ = state_.velocity;
  damp_angular_velocity_ = state_.angular_velocity;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(model_.radius[i] > 0.0) || !(model_.mass[i] > 0.0)) {
      std::ostringstream os;
      os << "ice scene: particle " << i << " has radius " << model_.radius[i] << " m and mass "
         << model_.mass[i] << " kg; both must be positive";
      throw std::invalid_argument(os.str());
    }
  }

  if (scene.cell_area.size() == n) {
    cell_area_ = std::move(scene.cell_area);
  } else {
    cell_area_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i)
      cell_area_[i] = std::sqrt(3.0) / 2.0 * 4.0 * model_.radius[i] * model_.radius[i];
  }
  inv_cell_size_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(cell_area_[i] > 0.0) || !std::isfinite(cell_area_[i])) {
      std::ostringstream os;
      os << "ice scene: particle " << i << " has cell area " << cell_area_[i]
         << " m^2; it must be positive";
      throw std::invalid_argument(os.str());
    }
    inv_cell_size_[i] = 1.0 / std::sqrt(cell_area_[i]);
  }
  // The sealed particle's prism (docs/model.md#sealed-floating-sheet): it floats where the scene
  // put it at rest, and displaces A_c more per metre below that. A particle dry at rest (upper
  // layers of a layered sheet) has no prism (NaN: the column rule applies to it).
  sealed_base_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double z_rest = model_.rest_position[i].z();
    const double s_rest = law::immersedDepth(z_rest, model_.radius[i], params_.water.surface_z);
    sealed_base_[i] = s_rest > 0.0
                          ? law::capVolume(s_rest, model_.radius[i]) + cell_area_[i] * z_rest
                          : std::numeric_limits<double>::quiet_NaN();
  }
  // docs/model.md#sealed-floating-sheet: the scene's free edges are flooded; everything is with the
  // sealed model off.
  if (!params_.water.sealed_sheet) {
    flood_.flooded.assign(n, 1);
  } else if (scene.flooded.size() == n) {
    flood_.flooded = std::move(scene.flooded);
    for (auto& f : flood_.flooded) f = f ? 1 : 0;
  } else if (scene.flooded.empty()) {
    flood_.flooded.assign(n, 0);
  } else {
    check_size(scene.flooded.size(), "flooded");
  }
  flood_.progress.assign(n, 0.0);

  zeta_contact_ = dampingRatio(params_.contact.restitution);
  boundary_k_ = std::isnan(params_.boundary.vertical_stiffness)
                    ? params_.contact.normal_stiffness
                    : params_.boundary.vertical_stiffness;
  r_min_ = n ? *std::min_element(model_.radius.begin(), model_.radius.end()) : 1.0;
  // Skin 0.2 r_min: a rebuild every ~0.1 r_min of travel of the fastest particle; the
  // candidate list of a hexagonal sheet then holds only its touching neighbours.
  skin_ = 0.2 * r_min_;

  boundary_ids_.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (model_.flags[i] & kBoundary) boundary_ids_.push_back(i);
  buildBonds(std::move(scene.bonds));
  // A particle without bonds is no part of a sheet: water reaches its top from every side.
  if (params_.water.sealed_sheet) {
    std::vector<std::uint8_t> bonded(n, 0);
    for (const auto& [i, j] : bond_model_.pairs) bonded[i] = bonded[j] = 1;
    for (std::uint32_t i = 0; i < n; ++i)
      if (!bonded[i]) flood_.flooded[i] = 1;
  }
  setThreads(0);
  sleep_.awake.assign(n, 1);
  sleep_.quiet_time.assign(n, 0.0);
  sleep_.moving.assign(n, 0);
  sleep_.asleep_load.assign(n, Vec3::Zero());
  awake_count_ = n;
  rebuildContacts();
}

std::uint32_t IceSolver::intactBondCount() const {
  std::uint32_t c = 0;
  for (auto f : bond_state_.intact) c += f;
  return c;
}

void IceSolver::setThreads(int n) {
  const int threads = std::max(1, n > 0 ? n : defaultThreads());
  for (auto& p : par_) p.threads = threads;
}

TimeStepLimit IceSolver::stableTimeStep(double step_fraction) const {
  TimeStepLimit out;
  out.stiffness = params_.contact.normal_stiffness;
  out.spring = "contact normal";
  auto consider = [&](double k, const char* name) {
    if (k > out.stiffness) {
      out.stiffness = k;
      out.spring = name;
    }
  };
  consider(params_.contact.normal_stiffness / params_.contact.stiffness_ratio,
           "contact tangential");
  if (bond_model_.size() > 0) {
    consider(
        *std::max_element(bond_model_.normal_stiffness.begin(), bond_model_.normal_stiffness.end()),
        "bond normal");
    consider(
        *std::max_element(bond_model_.shear_stiffness.begin(), bond_model_.shear_stiffness.end()),
        "bond shear");
  }
  if (std::any_of(model_.flags.begin(), model_.flags.end(),
                  [](std::uint8_t f) { return f & kBoundary; }))
    consider(boundary_k_, "boundary vertical");
  const double m_min =
      model_.size() ? *std::min_element(model_.mass.begin(), model_.mass.end()) : 1.0;
  out.t_bc = law::contactTime(out.stiffness, m_min, zeta_contact_);
  out.dt = out.t_bc * step_fraction;

  // The bond dashpots' own limit (docs/model.md#time-step): particle i's translational
  // damping C_t,i = Σ max(c_n, c_s) and rotational C_r,i = Σ (c_s l_i² + max(c_b, c_t)) over
  // its bonds, l_i = L r_i / (r_i + r_j) the arm of the glue point (the kernel's c_s, c_t).
  // On the lattice l_i = r_i; a random sheet's bonds across gaps have l_i up to 2 r_i.
  // The scheme's closed-form limit for one spring and dashpot is γΔt ≤ 1 − (ωΔt/2)²; a
  // sheet's fastest dashpot mode is 1.1–1.2 max γ_i, so random sheets diverge from
  // max γ_i Δt ≈ 0.82–0.90, and κ_d = 0.6 keeps a quarter below (docs/model.md#dashpot-step-limit).
  const std::uint32_t n = model_.size();
  std::vector<double> c_t(n, 0.0), c_r(n, 0.0);
  const double cs_factor = std::sqrt(1.0 / params_.bond.stiffness_ratio);
  const double ct_factor = std::sqrt(2.0 / params_.bond.stiffness_ratio);
  for (std::uint32_t k = 0; k < bond_model_.size(); ++k) {
    const auto [i, j] = bond_model_.pairs[k];
    const double ri = model_.radius[i], rj = model_.radius[j];
    const double li = bond_model_.rest_length[k] * ri / (ri + rj);
    const double lj = bond_model_.rest_length[k] - li;
    const double cn = bond_model_.normal_damping[k], cs = cn * cs_factor;
    const double cb = bond_model_.bend_damping[k], cm = std::max(cb, cb * ct_factor);
    c_t[i] += std::max(cn, cs);
    c_t[j] += std::max(cn, cs);
    c_r[i] += cs * li * li + cm;
    c_r[j] += cs * lj * lj + cm;
  }
  double rate = 0.0;  // 1/s, the largest γ_i
  for (std::uint32_t i = 0; i < n; ++i) {
    if (model_.flags[i] & kFixed) continue;
    rate = std::max({rate, c_t[i] * model_.inv_mass[i], c_r[i] * model_.inv_inertia[i]});
  }
  out.dashpot_dt = rate > 0.0 ? kDashpotStepFactor / rate : std::numeric_limits<double>::infinity();
  if (out.dashpot_dt < out.dt) {
    out.dt = out.dashpot_dt;
    out.spring = "bond dashpot";
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// One time step (solver.hpp header): the only place the stages are listed.

void IceSolver::runForceStages(StepHooks& hooks) {
  beginStep();
  hooks.observe(Stage::Begin, *this);
  computeContacts();
  hooks.observe(Stage::Contacts, *this);
  computeBonds();
  hooks.observe(Stage::Bonds, *this);
  computeWater();
  hooks.observe(Stage::Water, *this);
  computeBoundary();
  hooks.observe(Stage::Boundary, *this);
}

StepCheck IceSolver::step(double dt, double time, std::vector<BondBreak>& breaks,
                          StepHooks& hooks) {
  runForceStages(hooks);
  hooks.externalLoads(*this, dt);
  hooks.observe(Stage::External, *this);
  integrate(dt);
  hooks.afterIntegrate(*this, dt);
  hooks.observe(Stage::Integrate, *this);
  breakBonds(time + dt, breaks);
  hooks.observe(Stage::Fracture, *this);
  // sleep_.steps counts the steps begun: the first step is checked, then every k-th.
  if ((sleep_.steps - 1) % check_interval_ != 0) return {};
  return check();
}

StepCheck IceSolver::step(double dt, double time, std::vector<BondBreak>& breaks) {
  StepHooks none;
  return step(dt, time, breaks, none);
}

void IceSolver::computeForces() {
  StepHooks none;
  runForceStages(none);
}

void IceSolver::beginStep() {
  PhaseTimer t{times_.neighbours};
  const bool sleeping = sleep_params_.enabled;
  if (sleeping) {
    if (lists_dirty_) rebuildActiveLists();  // after setSleeping / restoreSleepState
    updateSleep();
    if (lists_dirty_) rebuildActiveLists();
  }
  ++sleep_.steps;
  sleep_.awake_particle_steps += awake_count_;
  // Predicted full-step velocities for the dashpots and the drag (solver.hpp header):
  // v_n ≈ v_{n-1/2} + F_{n-1} dt/(2m), read from the forces of the last step before
  // they are zeroed. Prescribed (kFixed) particles keep their given velocities; held
  // (kBoundary) ones have no horizontal velocity.
  const bool have_list = neighbours_.builtAt().size() == model_.size();
  const detail::PredictionArrays arrays{.flags = model_.flags.data(),
                                        .inv_mass = model_.inv_mass.data(),
                                        .inv_inertia = model_.inv_inertia.data(),
                                        .velocity = state_.velocity.data(),
                                        .angular_velocity = state_.angular_velocity.data(),
                                        .position = state_.position.data(),
                                        .built_at = neighbours_.builtAt().data(),
                                        .force = state_.force.data(),
                                        .torque = state_.torque.data(),
                                        .damp_velocity = damp_velocity_.data(),
                                        .damp_angular_velocity = damp_angular_velocity_.data(),
                                        .half_dt = 0.5 * dt_prev_,
                                        .have_list = have_list,
                                        // The Verlet-list check rides along: did some particle
                                        // move more than skin/2?
                                        .limit2 = 0.25 * skin_ * skin_};
  // The awake particles only with sleeping on (asleep: v = ω = F = 0, x where it was), in
  // chunks of kChunk particles: whole packs (integration_kernel.hpp), the remainder one by one.
  constexpr std::int64_t kChunk = 4 * detail::kIntegrationLanes;
  const auto* awake = awakeSubset();
  const std::int64_t items =
      awake ? static_cast<std::int64_t>(awake->size()) : static_cast<std::int64_t>(model_.size());
  const bool moved =
      parallelAny((items + kChunk - 1) / kChunk, par(Phase::Neighbours).perChunk(kChunk),
                  [&](std::int64_t c) ICEDEM_LOOP_BODY {
                    const std::int64_t begin = c * kChunk;
                    const std::int64_t end = std::min(items, begin + kChunk);
                    if (awake)
                      return detail::predictListPacks(arrays, awake->data() + begin, end - begin);
                    const std::int64_t packed = begin + (end - begin) / detail::kIntegrationLanes *
                                                            detail::kIntegrationLanes;
                    bool any = detail::predictPacks(arrays, begin, packed);
                    for (std::int64_t i = packed; i < end; ++i)
                      any |= detail::predictOne(arrays, i);
                    return any;
                  });
  if (moved || !have_list) rebuildContacts();
  if (sleeping && lists_dirty_) rebuildActiveLists();
}

}  // namespace icedem::ice
