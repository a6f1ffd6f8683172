// Unit tests of ice/include/icedem/ice/parallel.hpp and its thread team (ice/src/parallel.cpp):
// every loop gives the serial scan's result on two threads with the threshold at 0, over all
// items and over a subset; the team waits for all its threads, passes exceptions on, and runs
// a loop inline when it is busy (nested loops, two callers at once); what 0 threads means.
#include "icedem/ice/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace icedem::ice;

namespace {

const Parallel kSerial{1};
const Parallel kThreads{2, 0};  // threshold 0: every loop forks

}  // namespace

TEST(Parallel, ForVisitsEveryItemOnce) {
  for (const std::int64_t n : {0, 1, 7, 10000}) {
    for (const Parallel& par : {kSerial, kThreads}) {
      std::vector<int> visits(n, 0);
      parallelFor(n, par, [&](std::int64_t i) { ++visits[i]; });
      EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), n) << n;
    }
  }
}

TEST(Parallel, SomeRunsOverTheSubsetOrAll) {
  const std::vector<std::uint32_t> subset = {2, 3, 5, 7, 11};
  for (const Parallel& par : {kSerial, kThreads}) {
    std::vector<int> visits(12, 0);
    parallelForSome(&subset, 12, par, [&](std::int64_t i) { ++visits[i]; });
    for (int i = 0; i < 12; ++i)
      EXPECT_EQ(visits[i], std::count(subset.begin(), subset.end(), i)) << i;
    parallelForSome(nullptr, 12, par, [&](std::int64_t i) { ++visits[i]; });
    EXPECT_EQ(std::accumulate(visits.begin(), visits.end(), 0), 17);
  }
}

TEST(Parallel, AnyRunsEveryBodyAndOrsTheResults) {
  for (const Parallel& par : {kSerial, kThreads}) {
    std::vector<int> visits(5000, 0);
    EXPECT_TRUE(parallelAny(5000, par, [&](std::int64_t i) { return ++visits[i], i == 4321; }));
    EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), 5000);  // no early exit
    EXPECT_FALSE(parallelAny(5000, par, [](std::int64_t) { return false; }));
    const std::vector<std::uint32_t> subset = {1, 4, 9};
    EXPECT_TRUE(parallelAnySome(&subset, 5000, par, [](std::int64_t i) { return i == 9; }));
    EXPECT_FALSE(parallelAnySome(&subset, 5000, par, [](std::int64_t i) { return i == 8; }));
  }
}

TEST(Parallel, FirstWhereFindsTheLowestIndexAndCountSums) {
  for (const Parallel& par : {kSerial, kThreads}) {
    EXPECT_EQ(firstWhere(10000, par, [](std::int64_t i) { return i % 997 == 996; }), 996);
    EXPECT_EQ(firstWhere(10000, par, [](std::int64_t) { return false; }), 10000);
    EXPECT_EQ(parallelCount(10000, par, [](std::int64_t i) { return i % 3 == 0 ? 2 : 0; }),
              2 * 3334);
  }
}

TEST(Parallel, PerChunkCountsTheThresholdInItems) {
  const Parallel par{4, 4096};
  EXPECT_EQ(par.perChunk(256).min_items, 16);
  EXPECT_EQ(par.perChunk(256).threads, 4);
  EXPECT_TRUE(par.runsInline(4096));
  EXPECT_FALSE(par.runsInline(4097));
  EXPECT_TRUE((Parallel{1, 0}.runsInline(1000000)));
}

TEST(ParallelTeam, ALoopReturnsOnlyWhenEveryThreadIsDone) {
  // Slow items at both ends: whichever thread takes them, the loop must wait for it.
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<int> visits(2000, 0);
    parallelFor(2000, kThreads, [&](std::int64_t i) {
      if (i < 4 || i >= 1996) std::this_thread::sleep_for(std::chrono::microseconds(200));
      ++visits[i];
    });
    ASSERT_EQ(std::count(visits.begin(), visits.end(), 1), 2000) << rep;
  }
}

TEST(ParallelTeam, MoreThreadsThanCoresAndChangingCountsVisitEveryItemOnce) {
  for (const int threads : {4, 2, 3, 1, 2}) {
    std::vector<int> visits(5003, 0);
    parallelFor(5003, Parallel{threads, 0}, [&](std::int64_t i) { ++visits[i]; });
    EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), 5003) << threads;
    EXPECT_EQ(parallelCount(5003, Parallel{threads, 0}, [](std::int64_t) { return 1; }), 5003);
  }
}

TEST(ParallelTeam, ALoopInsideALoopRunsInline) {
  std::vector<int> visits(64 * 64, 0);
  parallelFor(64, kThreads, [&](std::int64_t i) {
    parallelFor(64, kThreads, [&](std::int64_t j) { ++visits[i * 64 + j]; });
  });
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), 64 * 64);
}

TEST(ParallelTeam, TwoCallersAtOnceBothGetTheirResults) {
  std::vector<std::int64_t> sums(2, 0);
  std::vector<std::thread> callers;
  for (int c = 0; c < 2; ++c)
    callers.emplace_back([&sums, c] {
      for (int rep = 0; rep < 200; ++rep)
        sums[c] += parallelCount(3000, kThreads, [c](std::int64_t i) { return i % 2 == c; });
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(sums[0], 200 * 1500);
  EXPECT_EQ(sums[1], 200 * 1500);
}

TEST(ParallelTeam, AnExceptionInABodyReachesTheCallerAndTheTeamGoesOn) {
  // Thrown on the caller's thread, and on the others only: 200 items of 50 µs each, so that
  // every thread takes some.
  const auto caller = std::this_thread::get_id();
  for (const bool on_caller : {true, false}) {
    EXPECT_THROW(parallelFor(200, kThreads,
                             [&](std::int64_t) {
                               std::this_thread::sleep_for(std::chrono::microseconds(50));
                               if ((std::this_thread::get_id() == caller) == on_caller)
                                 throw std::runtime_error("bad item");
                             }),
                 std::runtime_error)
        << on_caller;
  }
  std::vector<int> visits(10000, 0);
  parallelFor(10000, kThreads, [&](std::int64_t i) { ++visits[i]; });
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), 10000);
}

TEST(ParallelTeam, DefaultThreadsFollowOmpNumThreadsElseTheAffinityMask) {
  const char* saved = std::getenv("OMP_NUM_THREADS");
  const std::string keep = saved ? saved : "";
  unsetenv("OMP_NUM_THREADS");
  const int cpus = defaultThreads();
  EXPECT_GE(cpus, 1);
  setenv("OMP_NUM_THREADS", "3", 1);
  EXPECT_EQ(defaultThreads(), 3);
  for (const char* bad : {"0", "-2", "many", ""}) {
    setenv("OMP_NUM_THREADS", bad, 1);
    EXPECT_EQ(defaultThreads(), cpus) << "'" << bad << "'";
  }
  if (saved)
    setenv("OMP_NUM_THREADS", keep.c_str(), 1);
  else
    unsetenv("OMP_NUM_THREADS");
}
