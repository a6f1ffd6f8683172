// Chooses, while a run goes, from which loop size each phase of the step uses the threads: the
// libraries' defaults (loops of a few thousand items and more) or a low threshold (64 items), per
// phase ("unit": the ice's phases and the hull coupling). It times a stretch of steps on the
// defaults and one with every unit on the low threshold (cut short once it is the slower as a
// whole), reads each unit's own time per step in both, and picks the units that were clearly
// faster on it (by kMargin). That pick is then timed as well, and held only if the units' total
// per step is below the defaults' (threads busy on one unit can slow the others, as in the
// 2-vCPU VM's slow mode). Measured on that machine for the demo's 612 spheres
// (docs/performance.md#small-sheets): the bond and water phases gain from the threads, the light
// ones (integration, the checks, contacts) can lose, since a fork/join costs 0.4–1.8 us there
// (docs/performance.md#a-thread-team-for-the-step-2026-12-24); and on loaded cores every
// fork/join waits for a scheduler slice, so no fixed split is right everywhere. The results do not
// depend on the split (every item is computed by one thread, sums are in a fixed order:
// docs/architecture.md#one-time-step), so the choice changes only the wall time.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>

namespace icedem::app {

class SplitTuner {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr long kTrialSteps = 256;      ///< steps timed in each trial
  static constexpr long kFirstHold = 4096;      ///< steps on the winner before re-timing
  static constexpr long kLongestHold = 262144;  ///< the hold doubles while the winner stays
  static constexpr std::int64_t kLowThreshold = 64;
  static constexpr int kMaxUnits = 16;
  /// A unit takes the low threshold when its time per step there is below this fraction of
  /// its time on the defaults.
  static constexpr double kMargin = 0.9;
  /// Bit u set: unit u runs on the low threshold.
  using Mask = std::uint32_t;
  /// Each unit's accumulated wall time so far, s (monotone between calls).
  using UnitSeconds = std::array<double, kMaxUnits>;

  /// units: how many units (at most kMaxUnits). apply(mask): the low threshold for the units in
  /// mask, the defaults for the others. unit_seconds(): each unit's time so far. Disabled:
  /// never calls either.
  SplitTuner(bool enabled, int units, std::function<void(Mask)> apply,
             std::function<UnitSeconds()> unit_seconds)
      : enabled_(enabled && units > 0 && units <= kMaxUnits),
        all_(units >= 32 ? ~Mask{0} : (Mask{1} << units) - 1),
        units_(units),
        apply_(std::move(apply)),
        unit_seconds_(std::move(unit_seconds)) {}

  bool enabled() const { return enabled_; }
  /// Steps run so far with some unit on the low threshold.
  long lowSteps() const { return low_steps_; }
  /// The units on the low threshold now.
  Mask mask() const { return mask_; }

  /// Call once before the first step (the first trial starts here). output_seconds: the
  /// run's wall time spent writing output so far, which the trials leave out (a flush or a
  /// snapshot inside a 256-step trial would decide it).
  void begin(double output_seconds) {
    if (!enabled_) return;
    restart(output_seconds);
  }

  /// Call after every step, with the run's output time so far (as for begin).
  void afterStep(double output_seconds) {
    if (!enabled_) return;
    if (mask_ != 0) ++low_steps_;
    ++count_;
    const auto stepSeconds = [&] {
      return std::chrono::duration<double>(Clock::now() - start_).count() -
             (output_seconds - output_at_start_);
    };
    // The low trial ends as soon as it is slower than the defaults' whole trial: on a loaded
    // machine its steps can be 30x dearer, and a full trial would cost more than the hold.
    const bool lost_early =
        phase_ == Phase::TrialLow && count_ < kTrialSteps && stepSeconds() > default_seconds_;
    if (!lost_early && count_ < (phase_ == Phase::Hold ? hold_ : kTrialSteps)) return;
    const double seconds = stepSeconds();
    switch (phase_) {
      case Phase::Hold:  // re-time: the defaults first
        setMask(0);
        phase_ = Phase::TrialDefault;
        break;
      case Phase::TrialDefault:
        default_seconds_ = seconds;
        default_units_ = unitsSinceStart();
        setMask(all_);
        phase_ = Phase::TrialLow;
        break;
      case Phase::TrialLow: {
        // Per step (a trial cut short has fewer), with a margin: a unit within noise of its
        // default time stays on the defaults, so the winner, and with it the hold, is stable.
        Mask winner = 0;
        const UnitSeconds low = unitsSinceStart();
        const double per_low = 1.0 / static_cast<double>(count_);
        for (int u = 0; u < units_; ++u)
          if (low[u] * per_low < kMargin * default_units_[u] * perDefault()) winner |= Mask{1} << u;
        if (winner == 0 || winner == all_) {  // nothing new to time: the two trials decide
          hold(winner == all_ && !lost_early &&
                       total(low) * per_low < total(default_units_) * perDefault()
                   ? winner
                   : 0);
        } else {
          setMask(winner);
          phase_ = Phase::TrialWinner;
        }
        break;
      }
      case Phase::TrialWinner:  // a whole trial: its units were each faster on the low one
        hold(total(unitsSinceStart()) < total(default_units_) ? mask_ : 0);
        break;
    }
    restart(output_seconds);
  }

 private:
  enum class Phase { TrialDefault, TrialLow, TrialWinner, Hold };
  static double perDefault() { return 1.0 / static_cast<double>(kTrialSteps); }
  double total(const UnitSeconds& t) const {
    double sum = 0.0;
    for (int u = 0; u < units_; ++u) sum += t[u];
    return sum;
  }
  /// Holds `mask`; the hold doubles while the same mask wins.
  void hold(Mask mask) {
    hold_ = mask == last_winner_ && held_once_ ? std::min(2 * hold_, kLongestHold) : kFirstHold;
    last_winner_ = mask;
    held_once_ = true;
    setMask(mask);
    phase_ = Phase::Hold;
  }
  void setMask(Mask mask) {
    if (mask != mask_) apply_(mask);
    mask_ = mask;
  }
  void restart(double output_seconds) {
    count_ = 0;
    start_ = Clock::now();
    output_at_start_ = output_seconds;
    units_at_start_ = unit_seconds_();
  }
  UnitSeconds unitsSinceStart() const {
    UnitSeconds now = unit_seconds_();
    for (int u = 0; u < units_; ++u) now[u] -= units_at_start_[u];
    return now;
  }

  bool enabled_;
  Mask all_;
  int units_;
  std::function<void(Mask)> apply_;
  std::function<UnitSeconds()> unit_seconds_;
  Phase phase_ = Phase::TrialDefault;
  long count_ = 0;
  long hold_ = kFirstHold;
  long low_steps_ = 0;
  Mask mask_ = 0;
  Mask last_winner_ = 0;
  bool held_once_ = false;
  double default_seconds_ = 0.0;
  double output_at_start_ = 0.0;
  UnitSeconds units_at_start_{};
  UnitSeconds default_units_{};
  Clock::time_point start_ = Clock::now();
};

}  // namespace icedem::app
