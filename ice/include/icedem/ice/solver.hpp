// IceSolver: the bonded-sphere level-ice model of DESIGN §2-4 (paper §2.1, [1]-[5]).
//
// One time step, in this order (the simulation loop calls the phases itself so that it
// can add the hull forces between computeBoundary and integrate; step() is the same
// sequence without a hull):
//
//   beginStep()        zero force/torque; rebuild the Verlet list if some particle moved
//                      more than skin/2 since the last build (tangential histories kept)
//   computeContacts()  ice-ice spring-dashpot + Coulomb, every overlapping pair     [D1]
//   computeBonds()     parallel bonds, incremental, turned with the bond frame (bonds.hpp)
//   computeWater()     gravity, buoyancy [D2], drag [3], rotational drag, current
//   computeBoundary()  vertical spring + damper of the held edges              DESIGN §4
//   (hull)             the caller adds hull forces into state().force / torque
//   integrate(dt)      leapfrog (symplectic Euler kick-drift), see below
//   breakBonds(t, out) failure by [1], [2]; appends BondBreak records
//
// Integration: v_{n+1/2} = v_{n-1/2} + F(x_n, v_{n-1/2}) dt/m, x_{n+1} = x_n + v_{n+1/2} dt,
// likewise ω and the orientation (q ← exp(ω dt/2 as a unit quaternion) q). This is the
// Störmer-Verlet / leapfrog scheme: symplectic and time-reversible for the conservative
// springs (no secular energy drift, bounded energy error O(dt²) when the energy is taken
// at synchronised velocities), second-order in positions, one force evaluation per step.
// state().velocity is the half-step velocity v_{n-1/2}. The incremental laws (contact
// tangential spring, bond shear and moments) use it: v_{n-1/2} dt_{n-1} = x_n - x_{n-1}
// exactly, so the first step after construction has no increment. The dashpots, the
// drag and the boundary damper use the predicted full-step velocity
// v_n ≈ v_{n-1/2} + F_{n-1} dt/(2m) (likewise ω; dampVelocity()), which removes the
// half-step lag of a leapfrog dashpot: the restitution of [D1] is then reproduced to
// O(dt²) at the [5] step (a lagged dashpot misses e = 0.1 by 7 %).
// A sphere's moment of inertia is isotropic, so there is no gyroscopic term.
//
// Parallelism and determinism: pair kernels (contacts, bonds) write per-pair results;
// a per-particle gather over a fixed CSR (particle -> incident pairs, fixed order) sums
// them. No atomics, no order-dependent reductions: results are bitwise independent of
// the thread count. No allocation inside the step except the rare neighbour rebuild
// (amortised: vectors keep their capacity) and BondBreak appends past the reserve.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "icedem/ice/bonds.hpp"
#include "icedem/ice/neighbours.hpp"
#include "icedem/ice/params.hpp"
#include "icedem/ice/particles.hpp"
#include "icedem/ice/scenes.hpp"

namespace icedem::ice {

/// Result of stableTimeStep: Δt = step_fraction · T_bc of [4] for the stiffest spring.
struct TimeStepLimit {
  double dt = 0.0;         ///< s
  double t_bc = 0.0;       ///< s, contact duration [4]
  double stiffness = 0.0;  ///< N/m, the stiffest spring K
  std::string spring;      ///< "bond normal", "contact normal", "boundary vertical", ...
};

/// Status of check(): ok, or the first offending particle and why.
struct StepCheck {
  bool ok = true;
  std::uint32_t particle = 0;
  std::string reason;  ///< empty when ok
};

/// Seconds spent per phase, accumulated since construction (benchmarks, `icedem bench`).
struct PhaseTimes {
  double neighbours = 0.0;  ///< beginStep: zeroing and Verlet-list upkeep
  double contacts = 0.0;
  double bonds = 0.0;
  double water = 0.0;
  double boundary = 0.0;
  double integrate = 0.0;
  double fracture = 0.0;
  double total() const {
    return neighbours + contacts + bonds + water + boundary + integrate + fracture;
  }
};

/// Ice-ice contact candidates (the Verlet list) and their state. P = pair count; pairs
/// are grouped by i ascending, j ascending (NeighbourList order).
struct ContactState {
  std::vector<std::array<std::uint32_t, 2>> pairs;  ///< [P] (i, j), i < j, within r_i+r_j+skin
  std::vector<Vec3>
      tangential;  ///< [P] m, tangential spring elongation ξ (history), F_t = -K_s ξ on j
  std::vector<double> overlap;       ///< [P] m, δ = r_i + r_j - |x_j - x_i| when > 0, else 0
  std::vector<double> normal_force;  ///< [P] N, K_n δ + c_n δ̇ (repulsive positive) when touching
};

class IceSolver {
 public:
  /// Generates the level-ice sheet (scenes.hpp levelIceSheet). Throws std::invalid_argument.
  explicit IceSolver(const IceParams& params);
  /// A custom scene: particles and bond pairs as given (bond rest lengths = the current
  /// distances). Throws std::invalid_argument on inconsistent arrays or bad indices.
  IceSolver(const IceParams& params, ParticleModel model, ParticleState state,
            std::vector<std::array<std::uint32_t, 2>> bond_pairs);
  IceSolver(const IceParams& params, Scene scene);

  // ---- data ----
  const ParticleModel& particles() const { return model_; }
  ParticleState& state() { return state_; }
  const ParticleState& state() const { return state_; }
  const BondModel& bondModel() const { return bond_model_; }
  const BondState& bondState() const { return bond_state_; }
  BondState& bondState() { return bond_state_; }  ///< tests, calibration rigs, checkpoints
  const ContactState& contactState() const { return contacts_; }
  ContactState& contactState() { return contacts_; }
  const IceParams& params() const { return params_; }
  std::span<const double> cellArea() const { return cell_area_; }  ///< [N] m², plan view
  std::uint32_t intactBondCount() const;
  const NeighbourList& neighbourList() const { return neighbours_; }

  /// [4], [5] for the stiffest spring in play: contact normal K_n, bond normal k̄_n A (if
  /// any bond), bond shear, boundary vertical k_v (if any boundary particle); M = the
  /// smallest particle mass, ζ of the contact restitution.
  TimeStepLimit stableTimeStep(double step_fraction = 1.0 / 30) const;

  // ---- the step phases (see the file header) ----
  void beginStep();
  void computeContacts();
  void computeBonds();
  void computeWater();
  void computeBoundary();
  void integrate(double dt);
  void breakBonds(double time, std::vector<BondBreak>& breaks);
  /// All phases without a hull; `time` is the time at the start of the step (breaks are
  /// stamped time + dt, when the loads that broke them act).
  void step(double dt, double time, std::vector<BondBreak>& breaks);

  /// Cheap status (the loop calls it every N steps): NaN/Inf in positions or velocities,
  /// an ice-ice overlap above half the smaller radius, or a particle moving more than a
  /// tenth of its radius per step (the explicit scheme no longer resolves its contacts).
  StepCheck check() const;

  // ---- checkpoints (the rest of the state is state(), bondState() and lastStep()) ----
  /// Restores the Verlet list as saved from neighbourList() (builtAt, offsets, neighbours)
  /// with its contact histories contactState().tangential [P], so that a resumed run rebuilds
  /// at the same steps and carries the same springs as the uninterrupted one.
  /// Throws std::invalid_argument when the arrays do not fit this sheet.
  void restoreContacts(std::span<const Vec3> built_at, std::span<const std::uint32_t> offsets,
                       std::span<const std::uint32_t> neighbours, std::span<const Vec3> tangential);
  /// Sets lastStep() (s): the interval the first incremental update after a restore spans.
  void setLastStep(double dt) { dt_prev_ = dt; }

  void setThreads(int n);  ///< 0: all cores
  /// Loops over fewer items than this run on the calling thread (a fork/join costs more
  /// than the work); default 4096. Tests set 0 to exercise the threads on small scenes.
  void setParallelThreshold(std::int64_t items) { parallel_min_ = items; }
  int threads() const { return threads_; }
  const PhaseTimes& phaseTimes() const { return times_; }
  void resetPhaseTimes() { times_ = {}; }
  /// dt of the last integrate(): the interval the next incremental updates span, s.
  double lastStep() const { return dt_prev_; }
  /// [N] m/s, predicted full-step velocity of this step's dashpots (valid after beginStep).
  std::span<const Vec3> dampVelocity() const { return damp_velocity_; }
  /// [N] rad/s, predicted full-step angular velocity (valid after beginStep).
  std::span<const Vec3> dampAngularVelocity() const { return damp_angular_velocity_; }

 private:
  void initialise(Scene scene);
  void buildBonds(std::vector<std::array<std::uint32_t, 2>> pairs);
  void buildBondIncidence();
  void rebuildContacts();
  void installContactPairs(bool carry_history);  ///< contact arrays for neighbours_

  IceParams params_;
  ParticleModel model_;
  ParticleState state_;
  BondModel bond_model_;
  BondState bond_state_;
  ContactState contacts_;
  NeighbourList neighbours_;
  std::vector<double> cell_area_;            ///< [N] m²
  std::vector<std::uint32_t> boundary_ids_;  ///< [B] particles flagged kBoundary

  // Derived constants (from params_).
  double zeta_contact_ = 0.0;  ///< [D1] of contact.restitution
  double boundary_k_ = 0.0;    ///< N/m
  double skin_ = 0.0;          ///< m, Verlet skin
  double dt_prev_ = 0.0;       ///< s, dt of the last integrate

  std::vector<Vec3> damp_velocity_;          ///< [N] m/s, v_{n-1/2} + F_{n-1} dt/(2m)
  std::vector<Vec3> damp_angular_velocity_;  ///< [N] rad/s, ω_{n-1/2} + T_{n-1} dt/(2I)

  // Per-pair results gathered per particle (scratch, sized at build).
  std::vector<Vec3> contact_force_;                ///< [P] N, force on i (on j: the opposite)
  std::vector<Vec3> contact_torque_i_;             ///< [P] N m
  std::vector<Vec3> contact_torque_j_;             ///< [P] N m
  std::vector<std::uint32_t> contact_inc_offset_;  ///< [N+1] CSR particle -> pairs
  std::vector<std::uint32_t> contact_inc_;  ///< [2P] pair id, top bit set when the particle is j
  /// Hot per-bond constants of the bond kernel (a copy of BondModel's, packed: one stream).
  struct BondHot {
    std::uint32_t i, j;
    double normal_stiffness;  ///< N/m, k̄_n A
    double rest_length;       ///< m
    double normal_damping;    ///< N s/m
    double bend_damping;      ///< N m s/rad
    double radius;            ///< m, R̄
  };
  std::vector<BondHot> bond_hot_;               ///< [M]
  std::vector<Vec3> bond_force_;                ///< [M] N, force on i
  std::vector<Vec3> bond_torque_i_;             ///< [M] N m
  std::vector<Vec3> bond_torque_j_;             ///< [M] N m
  std::vector<std::uint32_t> bond_inc_offset_;  ///< [N+1]
  std::vector<std::uint32_t> bond_inc_;  ///< [2M] bond id, top bit set when the particle is j
  // Old Verlet list kept across a rebuild to carry the tangential histories over.
  std::vector<std::uint32_t> old_offsets_;
  std::vector<std::uint32_t> old_neighbours_;
  std::vector<Vec3> old_tangential_;

  int threads_ = 1;
  std::int64_t parallel_min_ = 4096;
  PhaseTimes times_;
};

}  // namespace icedem::ice
