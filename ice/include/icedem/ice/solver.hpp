// IceSolver: the bonded-sphere level-ice model of docs/model.md#the-ice-sheet (paper §2.1,
// [1]-[5]).
//
// One time step is step(): the stages below, in this order, and nothing else runs the ice.
// Every driver (the simulation with its hull, the calibration rigs with their loaders and
// supports, the tests) calls step() and brings its own loads through one StepHooks object,
// so a new stage reaches all of them (docs/architecture.md#one-time-step).
//
//   Stage::Begin      beginStep(): sleep and wake decisions; predicted full-step velocities
//                     (dampVelocity()); force/torque zeroed; the Verlet list rebuilt when some
//                     particle moved more than skin/2 since the last build (histories kept)
//   Stage::Contacts   computeContacts(): ice-ice spring-dashpot + Coulomb, overlapping pairs
//   Stage::Bonds      computeBonds(): parallel bonds, incremental, turned with the bond frame
//                     (bonds.hpp)
//   Stage::Water      computeWater(): gravity, buoyancy + the sealed column, drag [3],
//                     rotational drag, current; advances the flooding front
//                     (docs/model.md#buoyancy, #sealed-floating-sheet, #drag)
//   Stage::Boundary   computeBoundary(): vertical spring + damper of the held edges
//                     (docs/model.md#boundaries)
//   Stage::External   hooks.externalLoads(): forces from outside the ice added into
//                     state().force / torque (the hull coupling, a rig's loader)
//   Stage::Integrate  integrate(dt): leapfrog (below); then hooks.afterIntegrate(): what is
//                     prescribed or moves beside the ice (a rig's platens, the ship)
//   Stage::Fracture   breakBonds(t + dt): failure by [1], [2]; BondBreak records
//   (check)           check() every checkInterval() steps: the divergence guard; step()
//                     returns its status
// hooks.observe(stage) runs after each stage (audits and tests that read one stage's result).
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
// half-step lag of a leapfrog dashpot: the restitution
// (docs/model.md#damping-ratio-from-restitution) is then reproduced to O(dt²) at the [5] step (a
// lagged dashpot misses e = 0.1 by 7 %). A sphere's moment of inertia is isotropic, so there is no
// gyroscopic term.
//
// Parallelism and determinism: pair kernels (contacts, bonds) write per-pair results;
// a per-particle gather over a fixed CSR (particle -> incident pairs, fixed order) sums
// them. No atomics, no order-dependent reductions: results are bitwise independent of
// the thread count. Every loop goes through parallel.hpp (one threshold, one schedule); a
// stage over particles runs over the awake ones with sleeping on, all of them with it off
// (awakeSubset()). No allocation inside the step except the rare neighbour rebuild
// (amortised: vectors keep their capacity) and BondBreak appends past the reserve.
//
// Files, one per stage (ice/src/): solver.cpp (construction, the time step limit, step() and
// beginStep), solver_contacts.cpp (Verlet upkeep, contacts), solver_bonds.cpp,
// solver_particles.cpp (water and flooding, boundary, integrate), solver_fracture.cpp
// (breakBonds, check), solver_sleep.cpp; solver_detail.hpp holds what they share.
//
// Sleeping ice (optional, setSleeping(); solver.sleeping; docs/model.md#sleeping-ice). Like the
// sleeping islands of Box2D/Jolt, but per particle: the intact sheet is one bonded island that is
// never at rest as a whole while the ship breaks it, so each sphere sleeps on its own and its awake
// neighbours see it as a fixed sphere. A sleeping particle is not integrated (v = ω = 0, x and q
// frozen), gets no gravity/buoyancy/drag/boundary force, and its force gather is skipped; the pair
// kernels (bonds, contacts) run only over the pairs with at least one awake end (compact lists
// rebuilt when the awake set changes or the Verlet list is rebuilt; capacity reserved, so no
// per-step allocation). Pairs with both ends asleep keep their state (loads, tangential history)
// frozen, which is exact because neither end moves.
//   Fall asleep (checked every K = check_interval steps in beginStep): a particle whose speed
//   stayed below v_s and angular speed below ω_s at every step (tested in integrate) for the
//   quiet time T_q, and whose centre is outside the wake region. Never: kFixed particles.
//   Wake (every step, in beginStep, over the frontier pairs with exactly one sleeping end):
//   an awake bonded or Verlet-list neighbour moving faster than 2 v_s (or spinning faster
//   than 2 ω_s; the factor 2 is hysteresis against sleep/wake flicker), a change of its
//   load since it fell asleep above F_w (below), or a new contact (the pair touches now and
//   did not at the last contact update; not between bonded spheres, whose touching is a
//   load change). The load change is ΔF = P - P_0, P = Σ of the last step's bond and
//   contact forces on it (pairs between two sleepers keep their frozen loads), P_0 the same
//   sum at the step it fell asleep (SleepState::asleep_load): a static preload in
//   equilibrium when it fell asleep (the ship's push carried through an edge-held sheet, kN
//   per bond) does not wake it, an imbalance does. F_w = 2 v_s √(m K), K = Σ over its intact
//   bonds of min(k̄_n A, k̄_s A) + Σ over its touching contacts of K_s: released, the sleeper
//   would oscillate about its new equilibrium ΔF/K away with peak speed |ΔF|/√(K m) (its
//   softest direction, no damping), so it wakes when that speed exceeds 2 v_s, the speed at
//   which an awake neighbour wakes it; its frozen position is then wrong by at most
//   2 v_s √(m/K), and each of its pair loads by at most about F_w (derivation and figures:
//   docs/performance.md#the-load-change-wake-test). Every K steps: a sleeping centre
//   inside the wake region = the hull's world AABB (setWakeRegion) grown by the wake
//   distance. A woken particle restarts with v = ω = 0, its timer at 0.
// Derived defaults (resolved by setSleeping; m̄, r̄ the mean particle mass and radius):
//   v_s = g √(m̄ / K_n): a sphere hitting a resting neighbour at v_s compresses the contact
//         by v_s/√(K_n/m̄) = m̄ g / K_n, the overlap its own weight makes -- motion at the
//         level of the static deformation (Table 1: 1.7 cm/s, 1.6 % of the 1.028 m/s ship).
//   ω_s = v_s / r̄ (the same surface speed).
//   T_q = 2π √(m̄ / (ρ_w g π r̄²)), the heave period of a floating sphere (waterplane π r̄²):
//         a heaving sphere passes its fastest point within T_q, so it cannot fall asleep
//         at a turning point (Table 1, r = 0.3 m: 1.24 s).
//   wake distance = π ℓ, ℓ = (E_b H³ / (12 (1 - ν²) ρ_w g))^¼ the characteristic length of
//         a floating elastic plate (ν = 0.3, E_b the bond Young modulus as an estimate of the
//         sheet's, H = ice thickness): the deflection under a load has decayed to e^-π ≈ 4 %
//         at π ℓ (Table 1: ℓ = 5.9 m, π ℓ = 18.6 m); never less than 2 r_max + skin, the hull
//         coupling's candidate margin, so no sleeping sphere can touch the hull.
// Thread-count independence holds with sleeping on: every decision is per particle or per
// pair and applied serially in index order.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "icedem/ice/bonds.hpp"
#include "icedem/ice/neighbours.hpp"
#include "icedem/ice/parallel.hpp"
#include "icedem/ice/params.hpp"
#include "icedem/ice/particles.hpp"
#include "icedem/ice/scenes.hpp"

namespace icedem::ice {

/// Result of stableTimeStep: Δt = min(step_fraction · T_bc of [4] for the stiffest spring,
/// the bond dashpot limit dashpot_dt) (docs/model.md#time-step).
struct TimeStepLimit {
  double dt = 0.0;         ///< s
  double t_bc = 0.0;       ///< s, contact duration [4]
  double stiffness = 0.0;  ///< N/m, the stiffest spring K
  std::string spring;      ///< "bond normal", "contact normal", "boundary vertical", ...
  /// s, κ_d · min over free particles of m_i / C_t,i and I_i / C_r,i, the sums of the bond
  /// dashpots on particle i (C_r,i with each shear dashpot's lever arm l_i²), κ_d =
  /// kDashpotStepFactor; +inf without bonds. dt is below it; when it sets dt, spring names it.
  double dashpot_dt = 0.0;
};

/// κ_d of TimeStepLimit::dashpot_dt: the largest γ_i Δt of a particle's own bond dashpots
/// (γ = C/m, C/I) allowed. The explicit dashpot of a random sheet's long-armed rotation
/// diverges from γ_i Δt ≈ 0.8 (measured, docs/model.md#time-step).
inline constexpr double kDashpotStepFactor = 0.6;

/// Status of check(): ok, or the first offending particle and why.
struct StepCheck {
  bool ok = true;
  std::uint32_t particle = 0;
  std::string reason;  ///< empty when ok
};

/// The timed phases of a step (PhaseTimes has one field each). The loops of each phase have
/// their own split (setParallelThreshold(Phase, items)): a small sheet may gain from the threads
/// in its heavy phases and lose in its light ones (docs/performance.md#small-sheets).
enum class Phase : std::uint8_t {
  Neighbours,  ///< beginStep: zeroing, predicted velocities, Verlet-list upkeep
  Contacts,
  Bonds,
  Water,
  Boundary,
  Integrate,
  Fracture,
  Check
};
inline constexpr int kPhaseCount = 8;

/// SIMD lanes of the step's packed kernels on this CPU and build: 8 with AVX-512, else 4
/// (docs/performance.md). The results do not depend on them; `icedem bench` reports them.
struct SimdLanes {
  int bonds;        ///< bonds per pack of the bond kernel
  int water;        ///< particles per pack of the water pass
  int integration;  ///< particles per pack of the integration and the step's prediction
};
SimdLanes simdLanes();

/// Seconds spent per phase, accumulated since construction (benchmarks, `icedem bench`).
struct PhaseTimes {
  double neighbours = 0.0;  ///< beginStep: zeroing and Verlet-list upkeep
  double contacts = 0.0;
  double bonds = 0.0;
  double water = 0.0;
  double boundary = 0.0;
  double integrate = 0.0;
  double fracture = 0.0;
  double check = 0.0;  ///< check(): the divergence guard
  double total() const {
    return neighbours + contacts + bonds + water + boundary + integrate + fracture + check;
  }
  double of(Phase p) const {
    switch (p) {
      case Phase::Neighbours:
        return neighbours;
      case Phase::Contacts:
        return contacts;
      case Phase::Bonds:
        return bonds;
      case Phase::Water:
        return water;
      case Phase::Boundary:
        return boundary;
      case Phase::Integrate:
        return integrate;
      case Phase::Fracture:
        return fracture;
      case Phase::Check:
        return check;
    }
    return 0.0;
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

/// Sleeping ice (file header). NaN fields take the derived defaults when setSleeping resolves
/// them; sleepParams() returns the resolved values.
struct SleepParams {
  bool enabled = false;
  double speed = kUnset;          ///< v_s, m/s: sleep below this speed (wake: above 2 v_s)
  double angular_speed = kUnset;  ///< ω_s, rad/s: likewise for the angular speed
  double quiet_time = kUnset;     ///< T_q, s: below both for this long -> asleep
  double wake_distance = kUnset;  ///< m: the wake region is the hull AABB grown by this
  int check_interval = 16;        ///< K, steps between the sleep (and wake-region) checks
};

/// Why a sleeper was woken (the tests of the file header, in the order they are tried).
/// Flooding: a sealed sleeper whose top is under water next to a flooded bonded neighbour
/// (the water reaches it; its buoyancy is about to change, so it must move again).
enum class WakeReason { NeighbourSpeed, Load, NewContact, WakeRegion, Flooding };
inline constexpr int kWakeReasons = 5;
/// Names for output (summary.json, icedem bench): "neighbour_speed", "load", ...
inline constexpr const char* kWakeReasonNames[kWakeReasons] = {
    "neighbour_speed", "load", "new_contact", "wake_region", "flooding"};

/// The sealed floating sheet (docs/model.md#sealed-floating-sheet): which particles have water on
/// their top. Mutable state, saved by checkpoints (restoreFloodState). With
/// water.sealed_sheet = false every particle is flooded from the start.
struct FloodState {
  std::vector<std::uint8_t> flooded;  ///< [N] 1 flooded (permanent), 0 sealed
  /// [N] fraction of the particle's cell the flooding front has crossed (sealed particles);
  /// the particle floods when it reaches 1.
  std::vector<double> progress;
};

/// Mutable sleep state: what a checkpoint saves and restoreSleepState() puts back. With
/// sleeping off every particle is awake and only the counters move.
struct SleepState {
  std::vector<std::uint8_t> awake;   ///< [N] 1 awake, 0 asleep
  std::vector<double> quiet_time;    ///< [N] s below v_s and ω_s (at the last check)
  std::vector<std::uint8_t> moving;  ///< [N] 1: above v_s or ω_s at a step since the last check
  std::uint32_t steps_since_check = 0;
  double time_since_check = 0.0;                       ///< s
  std::uint64_t steps = 0;                             ///< beginStep calls
  std::uint64_t awake_particle_steps = 0;              ///< Σ over steps of the awake count
  std::uint64_t sleeps = 0;                            ///< particles put to sleep
  std::uint64_t wakes = 0;                             ///< particles woken
  std::array<std::uint64_t, kWakeReasons> wakes_by{};  ///< wakes per WakeReason
  /// [N] N, P_0: Σ pair loads on the particle at the step it fell asleep (file header).
  /// Empty in restoreSleepState: taken from the restored last loads.
  std::vector<Vec3> asleep_load;
};

/// Axis-aligned box, world frame, m (the wake region before growing). Empty when lo > hi.
struct Aabb {
  Vec3 lo = Vec3::Constant(1.0);
  Vec3 hi = Vec3::Constant(-1.0);
};

namespace detail {
/// Hot per-bond constants of the bond kernel (a copy of BondModel's, packed: one stream).
struct BondHot {
  std::uint32_t i, j;
  double normal_stiffness;  ///< N/m, k̄_n A
  double rest_length;       ///< m
  double normal_damping;    ///< N s/m
  double bend_damping;      ///< N m s/rad
  double radius;            ///< m, R̄
  double radius_i;          ///< m, r_i (the particles' radii: no gather from the particle arrays)
  double radius_j;          ///< m, r_j
  double inv_radius;        ///< 1/m, 1 / R̄
  double inv_area;          ///< 1/m², 1 / A = (1/π) / R̄²
};
}  // namespace detail

class IceSolver;

/// The stages of IceSolver::step, in the order they run (file header).
enum class Stage : std::uint8_t {
  Begin,
  Contacts,
  Bonds,
  Water,
  Boundary,
  External,
  Integrate,
  Fracture
};

/// What a driver brings to IceSolver::step: the one way for loads from outside the ice into a
/// step. The defaults do nothing (the ice alone).
class StepHooks {
 public:
  virtual ~StepHooks() = default;
  /// After the ice's own forces (Stage::Boundary), before integrate: add the external loads
  /// into ice.state().force / torque, N and N m (the hull coupling, a rig's loader), or read
  /// the ice's forces on a platen. dt: this step, s.
  virtual void externalLoads(IceSolver& /*ice*/, double /*dt*/) {}
  /// After integrate, before fracture: what is prescribed or moves beside the ice (a rig's
  /// supports and platens put back, the ship advanced under the load of externalLoads).
  virtual void afterIntegrate(IceSolver& /*ice*/, double /*dt*/) {}
  /// After every stage, `done` the stage just run: read-only observers (an energy audit, a
  /// test reading the forces of one stage). Must not change the ice's state.
  virtual void observe(Stage /*done*/, const IceSolver& /*ice*/) {}
};

/// A hook that does nothing (a placeholder in CallableHooks).
struct NoHook {
  template <class... Args>
  void operator()(Args&&...) const {}
};

/// StepHooks from callables: loads(IceSolver&, double dt) as externalLoads, after(IceSolver&,
/// double dt) as afterIntegrate, observe(Stage, const IceSolver&) as observe; any may be
/// NoHook. A test's loader:
///   auto push = [&](IceSolver& s, double) { s.state().force[k].z() -= f; };
///   ice.step(dt, t, br, CallableHooks{push});
template <class Loads, class After = NoHook, class Observe = NoHook>
class CallableHooks final : public StepHooks {
 public:
  explicit CallableHooks(Loads loads, After after = {}, Observe observe = {})
      : loads_(std::move(loads)), after_(std::move(after)), observe_(std::move(observe)) {}
  void externalLoads(IceSolver& ice, double dt) override { loads_(ice, dt); }
  void afterIntegrate(IceSolver& ice, double dt) override { after_(ice, dt); }
  void observe(Stage done, const IceSolver& ice) override { observe_(done, ice); }

 private:
  Loads loads_;
  After after_;
  Observe observe_;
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
  /// Flooded flags and front progress (docs/model.md#sealed-floating-sheet).
  const FloodState& floodState() const { return flood_; }
  std::uint32_t floodedCount() const;
  /// Floods particle i now (tests, rigs: e.g. an edge a scene cuts open).
  void flood(std::uint32_t i);
  /// Puts a saved flood state back (checkpoints). Throws std::invalid_argument on a size
  /// mismatch.
  void restoreFloodState(const FloodState& s);
  std::uint32_t intactBondCount() const;
  const NeighbourList& neighbourList() const { return neighbours_; }

  /// [4], [5] for the stiffest spring in play: contact normal K_n, bond normal k̄_n A (if
  /// any bond), bond shear, boundary vertical k_v (if any boundary particle); M = the
  /// smallest particle mass, ζ of the contact restitution.
  TimeStepLimit stableTimeStep(double step_fraction = 1.0 / 30) const;

  // ---- one time step (the file header) ----
  /// The step from `time` to time + dt, s: every stage in order, the hooks' loads between the
  /// ice's forces and integrate. Appends the step's breaks to `breaks`, stamped time + dt
  /// (when the loads that broke them act). Returns check() on the steps it runs (every
  /// checkInterval() steps), else ok.
  StepCheck step(double dt, double time, std::vector<BondBreak>& breaks, StepHooks& hooks);
  StepCheck step(double dt, double time, std::vector<BondBreak>& breaks, StepHooks&& hooks) {
    return step(dt, time, breaks, hooks);
  }
  /// The ice alone (no external loads).
  StepCheck step(double dt, double time, std::vector<BondBreak>& breaks);
  /// The first stages of step() alone (Begin to Boundary): the ice's own forces at the current
  /// state in state().force / torque, nothing integrated (probes of the forces at rest).
  void computeForces();
  /// step() runs check() on every k-th step (k >= 1; default 1). A rig whose specimen is
  /// small and steady checks every 1000 steps.
  void setCheckInterval(std::uint32_t k) { check_interval_ = k > 0 ? k : 1; }
  std::uint32_t checkInterval() const { return check_interval_; }

  // ---- single stages (a stage's unit tests and benchmarks; a step is step()) ----
  void beginStep();
  void computeContacts();
  void computeBonds();
  void computeWater();
  void computeBoundary();
  void integrate(double dt);
  void breakBonds(double time, std::vector<BondBreak>& breaks);

  /// Cheap status (the run loop calls it every step, on the solver's threads): NaN/Inf in
  /// positions or velocities, an ice-ice overlap above half the smaller radius, or a
  /// particle moving more than a tenth of its radius per step (the explicit scheme no
  /// longer resolves its contacts). Reports the lowest-numbered offender, as a serial scan
  /// would, whatever the thread count. Timed in phaseTimes().check.
  StepCheck check() const;

  // ---- checkpoints (the rest of the state is state(), bondState() and lastStep()) ----
  /// Restores the Verlet list as saved from neighbourList() (builtAt, offsets, neighbours)
  /// with its contact state: the springs contactState().tangential [P] and the last step's
  /// overlaps contactState().overlap [P] (m; a pair whose overlap was > 0 clears its spring
  /// when it separates), so that a resumed run rebuilds at the same steps and carries the
  /// same springs as the uninterrupted one.
  /// Throws std::invalid_argument when the arrays do not fit this sheet.
  void restoreContacts(std::span<const Vec3> built_at, std::span<const std::uint32_t> offsets,
                       std::span<const std::uint32_t> neighbours, std::span<const Vec3> tangential,
                       std::span<const double> overlap);
  /// Sets lastStep() (s): the interval the first incremental update after a restore spans.
  void setLastStep(double dt) { dt_prev_ = dt; }
  /// The last step's pair loads that the next step's wake checks read (sleeping on): force
  /// on i of each bond [M] and of each Verlet pair [P], N. With sleepState() they complete
  /// a checkpoint of sleeping ice.
  std::span<const Vec3> lastBondForces() const { return bond_force_; }
  std::span<const Vec3> lastContactForces() const { return contact_force_; }
  /// Puts them back (after restoreContacts). Throws std::invalid_argument on a size mismatch.
  void restoreLastLoads(std::span<const Vec3> bond_force, std::span<const Vec3> contact_force);

  void setThreads(int n);  ///< 0: all cores
  /// Loops over fewer items than this run on the calling thread (a fork/join costs more
  /// than the work); default kParallelMinItems (parallel.hpp), in every phase. Tests set 0 to
  /// exercise the threads on small scenes.
  void setParallelThreshold(std::int64_t items) {
    for (auto& p : par_) p.min_items = items;
  }
  /// The same for the loops of one phase only. No result depends on the split.
  void setParallelThreshold(Phase phase, std::int64_t items) { par(phase).min_items = items; }
  int threads() const { return par_[0].threads; }
  /// The split of one phase's loops (parallel.hpp): threads and threshold.
  const Parallel& parallel(Phase phase) const { return par_[static_cast<int>(phase)]; }
  const PhaseTimes& phaseTimes() const { return times_; }
  void resetPhaseTimes() { times_ = {}; }
  // ---- sleeping ice (file header) ----
  /// Resolves the NaN fields (derived defaults) and switches sleeping on or off; every
  /// particle is awake afterwards. Throws std::invalid_argument on a non-positive value or
  /// when a default cannot be derived (no gravity or no water): set it explicitly then.
  void setSleeping(const SleepParams& p);
  const SleepParams& sleepParams() const { return sleep_params_; }  ///< resolved
  /// The hull's world AABB this step (not grown; the solver adds the wake distance).
  void setWakeRegion(const Aabb& hull_box) { wake_box_ = hull_box; }
  const SleepState& sleepState() const { return sleep_; }
  /// Puts a saved sleep state back (checkpoints): sizes must match N; rebuilds the active
  /// lists. Throws std::invalid_argument on a size mismatch.
  void restoreSleepState(const SleepState& s);
  std::uint32_t awakeCount() const { return awake_count_; }
  /// Σ awake particles over the steps / (N × steps) since construction (1 with sleeping off).
  double meanAwakeFraction() const;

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
  void updateSleep();                            ///< beginStep: wake/sleep decisions (sleeping on)
  void rebuildActiveLists();  ///< awake ids, active and frontier bonds and contacts
  /// asleep -> awake (v = ω = 0, timer 0); marks the lists dirty
  void wake(std::uint32_t i, WakeReason why);
  bool inWakeRegion(const Vec3& x) const;
  /// P: Σ of the last step's bond and contact forces on particle a (N), frozen ones included.
  Vec3 pairLoad(std::uint32_t a) const;
  /// The load change since a fell asleep exceeds F_w = 2 v_s √(m_a K_a) (file header).
  bool loadChanged(std::uint32_t a) const;
  bool bonded(std::uint32_t a, std::uint32_t b) const;  ///< an intact bond joins a and b
  /// Flooding: a neighbour through an intact bond is flooded and has water over its top.
  bool floodedNeighbour(std::uint32_t i) const;

  IceParams params_;
  ParticleModel model_;
  ParticleState state_;
  BondModel bond_model_;
  BondState bond_state_;
  ContactState contacts_;
  NeighbourList neighbours_;
  std::vector<double> cell_area_;      ///< [N] m²
  std::vector<double> inv_cell_size_;  ///< [N] 1/m, 1/sqrt(A_c): front crossing rate
  /// [N] m³, V(s_rest) + A_c z_rest: a sealed particle's prism displaces this - A_c z_c
  /// (docs/model.md#sealed-floating-sheet); NaN for a particle dry at rest (no prism)
  std::vector<double> sealed_base_;
  FloodState flood_;
  std::vector<std::uint32_t> boundary_ids_;  ///< [B] particles flagged kBoundary

  // Derived constants (from params_).
  double zeta_contact_ = 0.0;  ///< damping ratio of contact.restitution
  double boundary_k_ = 0.0;    ///< N/m
  double skin_ = 0.0;          ///< m, Verlet skin
  double r_min_ = 1.0;         ///< m, the smallest radius
  double dt_prev_ = 0.0;       ///< s, dt of the last integrate

  std::vector<Vec3> damp_velocity_;          ///< [N] m/s, v_{n-1/2} + F_{n-1} dt/(2m)
  std::vector<Vec3> damp_angular_velocity_;  ///< [N] rad/s, ω_{n-1/2} + T_{n-1} dt/(2I)

  // Per-pair results gathered per particle (scratch, sized at build).
  std::vector<Vec3> contact_force_;      ///< [P] N, force on i (on j: the opposite)
  std::vector<Vec3> contact_torque_i_;   ///< [P] N m
  std::vector<Vec3> contact_torque_j_;   ///< [P] N m
  std::vector<double> contact_damping_;  ///< [P] N s/m, c_n = 2 ζ √(m* K_n) (set with the list)
  std::vector<std::uint32_t> contact_inc_offset_;  ///< [N+1] CSR particle -> pairs
  std::vector<std::uint32_t> contact_inc_;  ///< [2P] pair id, top bit set when the particle is j
  std::vector<detail::BondHot> bond_hot_;   ///< [M]
  std::vector<Vec3> bond_force_;            ///< [M] N, force on i
  std::vector<Vec3> bond_torque_i_;         ///< [M] N m
  std::vector<Vec3> bond_torque_j_;         ///< [M] N m
  std::vector<std::uint32_t> bond_inc_offset_;  ///< [N+1]
  std::vector<std::uint32_t> bond_inc_;  ///< [2M] bond id, top bit set when the particle is j
  static constexpr std::int64_t kBreakChunk = 1024;
  std::vector<std::uint8_t> break_chunks_;  ///< [M/kBreakChunk] 1: holds a bond to break
  // Old Verlet list kept across a rebuild to carry the contact state over.
  std::vector<std::uint32_t> old_offsets_;
  std::vector<std::uint32_t> old_neighbours_;
  std::vector<Vec3> old_tangential_;
  std::vector<double> old_overlap_;
  std::vector<Vec3> old_contact_force_;

  std::vector<std::uint32_t> inc_cursor_;  ///< [N] scratch of buildIncidence

  // Sleeping (file header).
  SleepParams sleep_params_;
  SleepState sleep_;
  Aabb wake_box_;
  std::uint32_t awake_count_ = 0;
  bool lists_dirty_ = true;                       ///< the active lists need a rebuild
  std::vector<std::uint32_t> awake_ids_;          ///< [A] awake particles, ascending
  std::vector<std::uint32_t> active_bonds_;       ///< intact bonds with >= 1 awake end, ascending
  std::vector<std::uint32_t> frontier_bonds_;     ///< intact bonds with exactly one awake end
  std::vector<std::uint32_t> active_contacts_;    ///< Verlet pairs with >= 1 awake end
  std::vector<std::uint32_t> frontier_contacts_;  ///< Verlet pairs with exactly one awake end
  /// updateSleep scratch: the pass (sleep_pass_) in which a sleeper's loads were last found
  /// unchanged, so that a sleeper with several frontier pairs is tested once per step.
  std::vector<std::uint32_t> load_unchanged_pass_;
  std::uint32_t sleep_pass_ = 0;

  /// Begin to Boundary, each followed by hooks.observe (step, computeForces).
  void runForceStages(StepHooks& hooks);

  /// The awake particles with sleeping on, else nullptr (all): the one awake/all dispatch of
  /// the stages (parallel.hpp parallelForSome).
  const std::vector<std::uint32_t>* awakeSubset() const {
    return sleep_params_.enabled ? &awake_ids_ : nullptr;
  }

  std::uint32_t check_interval_ = 1;       ///< step() runs check() every this many steps
  std::array<Parallel, kPhaseCount> par_;  ///< threads and threshold of each phase's loops
  Parallel& par(Phase phase) { return par_[static_cast<int>(phase)]; }
  const Parallel& par(Phase phase) const { return par_[static_cast<int>(phase)]; }
  mutable PhaseTimes times_;  ///< check() is const but timed too
};

}  // namespace icedem::ice
