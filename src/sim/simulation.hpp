// One ship-in-level-ice simulation (docs/model.md#one-time-step): builds the ice sheet, loads and
// places the hull, runs the transit (prescribed or free ship motion) and writes results.h5 and
// summary.json.
//
//   Simulation sim(case, options);      // builds everything; throws InputError on bad input
//   RunOutcome outcome = sim.run();     // the time loop; DivergenceError when it diverges
//
// The time step (Simulation::step) is the one place where the phases of the physics are
// called in order; src/ owns the loop, output and analysis, the physics lives in ice/,
// ship/ and coupling/.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case/case.hpp"

namespace icedem::ice {
class IceSolver;
struct Aabb;
}  // namespace icedem::ice

namespace icedem::app {

struct Checkpoint;

struct RunOptions {
  std::filesystem::path output_dir;         ///< DIR; default runs/<case name>
  int threads = 0;                          ///< 0: solver.threads, then all cores
  bool show_progress = true;                ///< progress line on stderr
  const std::atomic<bool>* stop = nullptr;  ///< set by SIGINT/SIGTERM: checkpoint, then stop
  /// Resume (icedem run --resume): the state to continue from; output_dir must be the run's
  /// directory and the case the checkpoint's own (readCheckpoint, checkpoint.hpp).
  std::shared_ptr<const Checkpoint> resume;
  /// Stop as if signalled once this many steps (counted from t = 0) are done; 0: never.
  /// For tests and for splitting a run into pieces of a known length.
  long stop_after_steps = 0;
  /// Loops over fewer items than this run serially (IceSolver/HullIceCoupling
  /// setParallelThreshold); negative: the libraries' defaults. Tests set 0 so that a tiny
  /// case exercises every thread.
  std::int64_t parallel_threshold = -1;
  /// With parallel_threshold < 0 and more than one thread: time the libraries' default loop
  /// threshold against a low one during the run and keep, per phase, the faster
  /// (split_tuner.hpp). Off
  /// by default so that tests and `icedem bench` time one fixed split; `icedem run` sets it.
  bool tune_split = false;
};

/// The run's time step (docs/model.md#time-step, eqs. [4], [5]): the stiffest spring in play
/// (ice contact, bonds, held-edge springs, hull contact) with the smallest sphere mass, or
/// time.step when the case sets one.
struct CaseTimeStep {
  double dt = 0.0;     ///< s, the step the run takes
  double limit = 0.0;  ///< s, step_fraction · T_bc of the stiffest spring
  std::string spring;  ///< the spring that sets the limit, e.g. "bond normal"
  bool fixed = false;  ///< time.step given
};
/// Throws InputError when time.step is above the limit without time.allow_unstable.
CaseTimeStep caseTimeStep(const CaseConfig& config, const ice::IceSolver& ice);

/// The share of the ice field [0, L] × [−B/2, B/2] (plan view) that lies outside the wake region
/// of sleeping ice, the hull's world box `hull` grown by `wake_distance` in x and y
/// (docs/model.md#sleeping-ice): the most of the field that can sleep with the hull there.
/// 0 when the region covers the field, 1 when it misses it.
double fieldShareOutsideWakeRegion(double length, double width, const ice::Aabb& hull,
                                   double wake_distance);

struct RunOutcome {
  bool complete = false;   ///< false: stopped early (signal) — summary marked incomplete
  nlohmann::json summary;  ///< what summary.json holds
};

class Simulation {
 public:
  Simulation(const CaseConfig& config, const RunOptions& options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Runs until the ship has travelled ship.travel, or a stop is requested.
  RunOutcome run();

  /// Writes DIR/checkpoint.h5 now (after flushing results.h5): the state between two steps.
  void writeCheckpoint();

  /// Advances the whole system by one time step (all phases, in order) and runs the
  /// divergence guard as the run loop does (throws DivergenceError).
  void step();

  double timeStep() const;
  std::uint32_t particleCount() const;
  std::uint32_t awakeParticleCount() const;  ///< particles awake now (all with sleeping off)
  /// Σ over the steps since construction of the awake particle count (particle-steps).
  std::uint64_t awakeParticleSteps() const;
  /// Since construction: {"sleeps", "wakes", "wakes_by": {reason: count}} (solver.hpp).
  nlohmann::json sleepCounts() const;
  int threads() const;
  /// Seconds per phase since construction or resetPhaseTimes(): the ice phases, the hull
  /// coupling (query, narrow, force) and the ship motion.
  nlohmann::json phaseTimes() const;
  void resetPhaseTimes();
  double time() const;
  double travel() const;  ///< ship travel since the start, m

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace icedem::app
