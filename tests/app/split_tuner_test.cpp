// Unit tests of src/sim/split_tuner.hpp: the trial schedule (the defaults timed, then every unit
// on the low threshold, then the units that were faster there timed together, then a hold on
// them if their total was below the defaults', which doubles while the same units win), the
// per-unit choice with its margin, and that a disabled tuner never changes the split.
#include "sim/split_tuner.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <utility>
#include <vector>

namespace icedem::app {
namespace {

using Mask = SplitTuner::Mask;

/// Fake unit clocks: each step adds, per unit, its cost on the split the tuner has set; with
/// unit 0 alone on the low threshold, unit 1 costs `penalty` more (threads busy on one unit
/// slowing another).
struct FakeUnits {
  std::vector<double> on_default, on_low;  // s per step
  double penalty = 0.0;
  Mask mask = 0;
  SplitTuner::UnitSeconds total{};
  void step() {
    for (std::size_t u = 0; u < on_default.size(); ++u)
      total[u] += ((mask >> u) & 1u) ? on_low[u] : on_default[u];
    if (mask == 0b001) total[1] += penalty;
  }
};

/// Runs a tuner on `units` fake units for three trials' worth of steps: the masks it applied, in
/// order, and its mask at the end.
std::pair<std::vector<Mask>, Mask> runThreeTrials(FakeUnits& f, int units) {
  std::vector<Mask> applied;
  SplitTuner t(
      true, units,
      [&](Mask m) {
        applied.push_back(m);
        f.mask = m;
      },
      [&] { return f.total; });
  t.begin(0.0);
  for (long step = 0; step < 3 * SplitTuner::kTrialSteps; ++step) {
    f.step();
    t.afterStep(0.0);
  }
  return {applied, t.mask()};
}

TEST(SplitTuner, DisabledNeverChangesTheSplit) {
  int calls = 0;
  SplitTuner t(
      false, 3, [&](Mask) { ++calls; }, [] { return SplitTuner::UnitSeconds{}; });
  t.begin(0.0);
  for (int i = 0; i < 100000; ++i) t.afterStep(0.0);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(t.lowSteps(), 0);
}

// Unit 0 is twice as fast on the low threshold, unit 1 three times slower, unit 2 within the
// margin (5 % faster): only unit 0 is held on the low threshold.
TEST(SplitTuner, HoldsTheUnitsThatWereFasterOnTheLowThreshold) {
  FakeUnits f{{2e-3, 1e-3, 1e-3}, {1e-3, 3e-3, 0.95e-3}};
  std::vector<std::pair<long, Mask>> applied;  // (step, mask)
  long step = 0;
  SplitTuner t(
      true, 3,
      [&](Mask m) {
        applied.emplace_back(step, m);
        f.mask = m;
      },
      [&] { return f.total; });
  t.begin(0.0);
  const long trial = SplitTuner::kTrialSteps;
  const auto run = [&](long until) {
    for (; step < until; t.afterStep(0.0)) ++step, f.step();
  };
  run(trial);
  ASSERT_EQ(applied.size(), 1u) << "after the defaults' trial: every unit on the low one";
  EXPECT_EQ(applied[0], std::make_pair(trial, Mask{0b111}));
  // The low trial (cut short if its wall time, here noise, exceeds the defaults' one: the
  // decision is per step either way).
  while (applied.size() < 2 && step < 2 * trial) run(step + 1);
  ASSERT_EQ(applied.size(), 2u);
  EXPECT_EQ(applied[1].second, Mask{0b001});
  EXPECT_EQ(t.mask(), Mask{0b001});
  // The winner's own trial (faster as a whole: kept), the hold, then the next trial starts on
  // the defaults.
  const long hold_start = applied[1].first + trial;
  run(hold_start);
  EXPECT_EQ(applied.size(), 2u);
  EXPECT_EQ(t.mask(), Mask{0b001});
  run(hold_start + SplitTuner::kFirstHold);
  ASSERT_EQ(applied.size(), 3u);
  EXPECT_EQ(applied[2], std::make_pair(hold_start + SplitTuner::kFirstHold, Mask{0}));
  // The same winner again: the hold doubles.
  while (applied.size() < 5 && step < hold_start + 4 * SplitTuner::kFirstHold) run(step + 1);
  ASSERT_EQ(applied.size(), 5u);
  EXPECT_EQ(applied[4].second, Mask{0b001});
  run(applied[4].first + trial + 2 * SplitTuner::kFirstHold - 1);
  EXPECT_EQ(applied.size(), 5u) << "the second hold is twice the first";
  run(applied[4].first + trial + 2 * SplitTuner::kFirstHold);
  ASSERT_EQ(applied.size(), 6u);
  EXPECT_EQ(applied[5].second, Mask{0});
  EXPECT_LE(t.lowSteps(), step);
  EXPECT_GT(t.lowSteps(), SplitTuner::kFirstHold);
}

// Unit 0 is faster on the low threshold, but with it there unit 1 becomes slower by more than
// unit 0 gains: the winner's own trial loses to the defaults, which are held.
TEST(SplitTuner, DropsAWinnerThatIsSlowerAsAWhole) {
  FakeUnits f{{2e-3, 1e-3, 1e-3}, {1e-3, 3e-3, 3e-3}, 1.5e-3};
  const auto [applied, last] = runThreeTrials(f, 3);
  ASSERT_EQ(applied.size(), 3u);
  EXPECT_EQ(applied[0], Mask{0b111});
  EXPECT_EQ(applied[1], Mask{0b001}) << "unit 0 alone was faster on the low threshold";
  EXPECT_EQ(applied[2], Mask{0}) << "but the step as a whole was slower with it";
  EXPECT_EQ(last, Mask{0});
}

// No unit faster on the low threshold (a loaded machine): the defaults are held.
TEST(SplitTuner, KeepsTheDefaultsWhenNoUnitGains) {
  FakeUnits f{{1e-3, 1e-3}, {30e-3, 2e-3}};
  const auto [applied, last] = runThreeTrials(f, 2);
  ASSERT_EQ(applied.size(), 2u);
  EXPECT_EQ(applied[0], Mask{0b11});
  EXPECT_EQ(applied[1], Mask{0});
  EXPECT_EQ(last, Mask{0});
}

// Output written inside a trial (a flush, a snapshot) does not count against it: a 40 ms
// write in the low trial, reported as output time, does not cut it short.
TEST(SplitTuner, OutputTimeIsLeftOutOfTheTrials) {
  using Clock = std::chrono::steady_clock;
  const auto work = [] {  // a step of 50 us in either split (a 256-step trial: 12.8 ms)
    const auto until = Clock::now() + std::chrono::microseconds(50);
    while (Clock::now() < until) {
    }
  };
  std::vector<std::pair<long, Mask>> applied;
  long step = 0;
  double output = 0.0;
  SplitTuner t(
      true, 1, [&](Mask m) { applied.emplace_back(step, m); },
      [] { return SplitTuner::UnitSeconds{}; });
  t.begin(output);
  const long trial = SplitTuner::kTrialSteps;
  for (; step < trial; t.afterStep(output)) ++step, work();
  ASSERT_EQ(applied.size(), 1u);
  for (; step < trial + 10; t.afterStep(output)) ++step, work();
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // 40 ms of output in the trial
  output += std::chrono::duration<double>(Clock::now() - start).count();
  for (; step < trial + 20; t.afterStep(output)) ++step, work();
  EXPECT_EQ(applied.size(), 1u) << "the low trial was cut short by output time";
}

}  // namespace
}  // namespace icedem::app
