// IceSolver's per-particle stages (solver.hpp): water (gravity, buoyancy, the sealed sheet and
// its flooding, drag), the held edges, and the leapfrog integration.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "integration_kernel.hpp"
#include "solver_detail.hpp"
#include "water_kernel.hpp"

namespace icedem::ice {

using namespace detail;

std::uint32_t IceSolver::floodedCount() const {
  std::uint32_t c = 0;
  for (auto f : flood_.flooded) c += f;
  return c;
}

void IceSolver::flood(std::uint32_t i) {
  if (i >= model_.size()) throw std::invalid_argument("flood: particle index out of range");
  flood_.flooded[i] = 1;
}

void IceSolver::restoreFloodState(const FloodState& s) {
  const std::uint32_t n = model_.size();
  if (s.flooded.size() != n || s.progress.size() != n) {
    std::ostringstream os;
    os << "flood state: flooded/progress have " << s.flooded.size() << "/" << s.progress.size()
       << " entries, the sheet has " << n << " particles";
    throw std::invalid_argument(os.str());
  }
  flood_ = s;
}

bool IceSolver::floodedNeighbour(std::uint32_t i) const {
  const std::uint8_t* flooded = flood_.flooded.data();
  const std::uint8_t* intact = bond_state_.intact.data();
  const auto* pairs = bond_model_.pairs.data();
  const Vec3* x = state_.position.data();
  const double* rad = model_.radius.data();
  const double z_w = params_.water.surface_z;
  for (std::uint32_t k = bond_inc_offset_[i]; k < bond_inc_offset_[i + 1]; ++k) {
    const std::uint32_t e = bond_inc_[k];
    const std::uint32_t b = e & kIdMask;
    const std::uint32_t j = pairs[b][(e & kSideJ) ? 0 : 1];
    // The water reaches i over j's top: j flooded and its top under water.
    if (intact[b] && flooded[j] && x[j].z() + rad[j] < z_w) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------
// Water and gravity (docs/model.md#buoyancy, #sealed-floating-sheet, #drag).
// Reads: positions, velocities, angular velocities, radii, masses, cell areas, flood flags.
// Adds into force/torque:
//   gravity -m g ẑ; buoyancy ρ_w g V(s) ẑ through the centre (flooded particles); a sealed
//   particle in the water (s > 0) displaces its cell's prism instead,
//   ρ_w g max(0, V(s_rest) + A_c (z_rest - z_c)) ẑ (water.sealed_foundation = "winkler"), or the
//   column above its top, ρ_w g (V(s) + A_c max(0, Δz)) ẑ with Δz = z_w - (z_c + r) ("column");
//   drag -½ C_d ρ_w A_p |u| u, u = v - v_w, A_p = law::projectedArea [3];
//   rotational drag -½ C_m ρ_w r⁵ |ω| ω scaled by the immersed volume fraction V/V_sphere
//   (a dry sphere feels no water; docs/model.md#drag).
// Flooding front: a sealed particle with Δz > 0 and a neighbour through an intact bond
// that is flooded and has water over its top is being flooded; the front crosses its cell at c = C
// √(g Δz), progress += c Δt_{n-1} / √A_c (Δt_{n-1} = lastStep()), and it floods (permanently) once
// progress reaches 1. The pass reads the flags as they were at the start of the phase and a second
// pass sets them, so the result does not depend on the thread count or the particle order.
// The per-particle law is water_kernel.hpp's, in packs of consecutive particles, or gathered
// from the awake list with sleeping on; the same bits either way.
void IceSolver::computeWater() {
  PhaseTimer t{times_.water};
  const double g = params_.gravity;
  const WaterParams& wp = params_.water;
  const WaterArrays arrays{state_.position.data(),
                           damp_velocity_.data(),
                           damp_angular_velocity_.data(),
                           model_.radius.data(),
                           model_.mass.data(),
                           cell_area_.data(),
                           sealed_base_.data(),
                           flood_.flooded.data(),
                           state_.force.data(),
                           state_.torque.data(),
                           g,
                           wp.surface_z,
                           wp.density * g,
                           0.5 * wp.drag_coefficient * wp.density,
                           0.5 * wp.rotational_drag_coefficient * wp.density,
                           wp.current,
                           wp.enabled,
                           wp.sealed_foundation == SealedFoundation::Winkler};
  const Vec3* x = state_.position.data();
  const double* rad = model_.radius.data();
  const double* inv_size = inv_cell_size_.data();
  double* progress = flood_.progress.data();
  const double front = wp.flooding_speed_factor * dt_prev_;  // C Δt: c Δt = C Δt √(g Δz)
  const auto n = static_cast<std::int64_t>(model_.size());
  std::atomic<bool> any_front{false};  // some front reached 1 (rare; relaxed stores)
  // The flooding front of a sealed particle with water over its top (waterOne returned true).
  const auto advanceFront = [&](std::int64_t i) {
    if (!floodedNeighbour(static_cast<std::uint32_t>(i))) return;
    const double dz = wp.surface_z - (x[i].z() + rad[i]);
    progress[i] += front * std::sqrt(g * dz) * inv_size[i];
    if (progress[i] >= 1.0) any_front.store(true, std::memory_order_relaxed);
  };
  // Chunks of kChunk particles (of the awake list with sleeping on, else of all): whole packs
  // (waterPacks, waterListPacks), the remainder one by one.
  constexpr std::int64_t kChunk = 4 * kWaterLanes;  // the demo's 612 particles: 20 chunks
  const auto* awake = awakeSubset();
  const std::int64_t items = awake ? static_cast<std::int64_t>(awake->size()) : n;
  parallelFor((items + kChunk - 1) / kChunk, par(Phase::Water).perChunk(kChunk),
              [&](std::int64_t c) ICEDEM_LOOP_BODY {
                const std::int64_t begin = c * kChunk;
                const std::int64_t end = std::min(items, begin + kChunk);
                std::uint32_t fronts[kChunk];
                int count = 0;
                if (awake) {
                  count = waterListPacks(arrays, awake->data() + begin, end - begin, fronts);
                } else {
                  const std::int64_t packed = begin + (end - begin) / kWaterLanes * kWaterLanes;
                  count = waterPacks(arrays, begin, packed, fronts);
                  for (std::int64_t i = packed; i < end; ++i)
                    if (waterOne(arrays, i)) fronts[count++] = static_cast<std::uint32_t>(i);
                }
                for (int k = 0; k < count; ++k) advanceFront(fronts[k]);
              });
  if (!any_front.load(std::memory_order_relaxed)) return;
  std::uint8_t* set = flood_.flooded.data();
  parallelFor(n, par(Phase::Water), [&](std::int64_t i) {
    if (progress[i] >= 1.0) set[i] = 1;
  });
}

// ---------------------------------------------------------------------------------------
// Boundary (docs/model.md#boundaries): kBoundary particles get a vertical spring k_v to their rest
// height and a damper c_v = 2 ζ √(m k_v) (ζ of the contact restitution), on top of gravity and
// buoyancy; their horizontal motion is held in integrate().
void IceSolver::computeBoundary() {
  PhaseTimer t{times_.boundary};
  const double kv = boundary_k_;
  const double two_zeta = 2.0 * zeta_contact_;
  const double* mass = model_.mass.data();
  const Vec3* rest = model_.rest_position.data();
  const Vec3* x = state_.position.data();
  const Vec3* v = damp_velocity_.data();
  Vec3* F = state_.force.data();
  const bool sleeping = sleep_params_.enabled;
  const std::uint8_t* awake = sleep_.awake.data();
  // Serial over the (few) held particles: cheaper than a fork/join.
  for (const std::uint32_t i : boundary_ids_) {
    if (sleeping && !awake[i]) continue;
    F[i].z() += -kv * (x[i].z() - rest[i].z()) - two_zeta * std::sqrt(mass[i] * kv) * v[i].z();
  }
}

// ---------------------------------------------------------------------------------------
// Integration: leapfrog (file header). kFixed particles are left alone; kBoundary ones
// keep their rest x, y and zero horizontal velocity. The per-particle update is
// integration_kernel.hpp's, in packs of consecutive particles, or gathered from the awake list
// with sleeping on; the same bits either way.
void IceSolver::integrate(double dt) {
  PhaseTimer t{times_.integrate};
  const IntegrationArrays arrays{.flags = model_.flags.data(),
                                 .inv_mass = model_.inv_mass.data(),
                                 .inv_inertia = model_.inv_inertia.data(),
                                 .rest_position = model_.rest_position.data(),
                                 .force = state_.force.data(),
                                 .torque = state_.torque.data(),
                                 .position = state_.position.data(),
                                 .velocity = state_.velocity.data(),
                                 .angular_velocity = state_.angular_velocity.data(),
                                 .orientation = state_.orientation.data(),
                                 .moving = sleep_.moving.data(),
                                 .dt = dt,
                                 .sleeping = sleep_params_.enabled,
                                 .vs2 = sleep_params_.speed * sleep_params_.speed,
                                 .ws2 = sleep_params_.angular_speed * sleep_params_.angular_speed};
  // Chunks of kChunk particles (of the awake list with sleeping on, else of all): whole packs,
  // the remainder one by one.
  constexpr std::int64_t kChunk = 4 * kIntegrationLanes;
  const auto* awake = awakeSubset();
  const std::int64_t items =
      awake ? static_cast<std::int64_t>(awake->size()) : static_cast<std::int64_t>(model_.size());
  parallelFor((items + kChunk - 1) / kChunk, par(Phase::Integrate).perChunk(kChunk),
              [&](std::int64_t c) ICEDEM_LOOP_BODY {
                const std::int64_t begin = c * kChunk;
                const std::int64_t end = std::min(items, begin + kChunk);
                if (awake) {
                  integrateListPacks(arrays, awake->data() + begin, end - begin);
                  return;
                }
                const std::int64_t packed =
                    begin + (end - begin) / kIntegrationLanes * kIntegrationLanes;
                integratePacks(arrays, begin, packed);
                for (std::int64_t i = packed; i < end; ++i) integrateOne(arrays, i);
              });
  dt_prev_ = dt;
}

}  // namespace icedem::ice
