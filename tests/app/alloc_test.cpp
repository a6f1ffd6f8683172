// Zero allocations in the time step (docs/performance.md): a counting global operator new (every
// replaceable form) in its own test binary, a small Simulation with a hull (test_util.hpp
// tinyCase()), a warm-up, then Simulation::step() must not allocate over many steps --
// with sleeping off and on. Only operator new is counted (the C++ allocations of std::vector,
// std::string, fmt, spdlog); malloc calls of C libraries (libgomp's thread pool) are not.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "case/case_schema.hpp"
#include "sim/simulation.hpp"
#include "test_util.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};

void* countedAlloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = std::malloc(size);
  if (!p) throw std::bad_alloc();
  return p;
}

void* countedAlignedAlloc(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  void* p = std::aligned_alloc(a, (size + a - 1) / a * a);
  if (!p) throw std::bad_alloc();
  return p;
}

/// Counts the operator new calls made while it lives.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_news = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_news.load(); }
};

}  // namespace

void* operator new(std::size_t size) {
  return countedAlloc(size);
}
void* operator new[](std::size_t size) {
  return countedAlloc(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAlignedAlloc(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAlignedAlloc(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace icedem::app {
namespace {

using testing::ScratchDir;
using testing::tinyCase;

struct StepAllocations {
  long allocations = 0;
  std::uint32_t particles = 0;
  std::uint32_t min_awake = 0;
  double travel = 0.0;
};

/// Builds the tiny case (with `extra` tables and `ship_keys` in its [ship] table), warms up,
/// then counts over `steps` steps.
StepAllocations countStepAllocations(const std::string& extra, int threads, long warmup, long steps,
                                     const std::string& ship_keys = "") {
  ScratchDir dir;
  std::string text = tinyCase(extra);
  text.insert(text.find("[ship]\n") + 7, ship_keys);
  const auto file = dir.write("tiny.toml", text);
  const CaseConfig config = loadCase(file, {});
  RunOptions options;
  options.output_dir = dir / "out";
  options.threads = threads;
  options.show_progress = false;
  Simulation sim(config, options);
  for (long k = 0; k < warmup; ++k) sim.step();
  StepAllocations out;
  out.particles = sim.particleCount();
  out.min_awake = sim.awakeParticleCount();
  {
    AllocationCounter counter;
    for (long k = 0; k < steps; ++k) {
      sim.step();
      out.min_awake = std::min(out.min_awake, sim.awakeParticleCount());
    }
    out.allocations = counter.count();
  }
  out.travel = sim.travel();
  return out;
}

TEST(StepAllocations, CounterSeesAllocations) {
  AllocationCounter counter;
  auto* v = new std::vector<int>(100);
  delete v;
  EXPECT_EQ(counter.count(), 2);  // the vector object and its buffer
}

TEST(StepAllocations, NoneInTheStepWithSleepingOff) {
  // tinyCase at 2 m/s: 1500 warm-up steps, then 10000 counted ones with the bow in the ice (the
  // travel reached is printed).
  for (const int threads : {1, 2}) {
    const StepAllocations r = countStepAllocations("", threads, 1500, 10000);
    std::printf(
        "[measured] sleeping off, %d thread(s): %ld allocations in 10000 steps, travel "
        "%.2f m\n",
        threads, r.allocations, r.travel);
    EXPECT_EQ(r.allocations, 0) << threads << " thread(s)";
    EXPECT_EQ(r.min_awake, r.particles);
  }
}

TEST(StepAllocations, NoneInTheStepWithSleepingOn) {
  // A short quiet time and the smallest wake distance, so that spheres fall asleep and are
  // woken during the counted steps.
  const std::string sleeping =
      "[solver]\nsleeping = true\nsleep_time = 0.01\nwake_distance = 0.0\n";
  for (const int threads : {1, 2}) {
    const StepAllocations r = countStepAllocations(sleeping, threads, 1500, 10000);
    std::printf(
        "[measured] sleeping on, %d thread(s): %ld allocations in 10000 steps, at least "
        "%u of %u awake\n",
        threads, r.allocations, r.min_awake, r.particles);
    EXPECT_EQ(r.allocations, 0) << threads << " thread(s)";
    EXPECT_LT(r.min_awake, r.particles);  // sleeping was exercised
  }
}

TEST(StepAllocations, NoneInTheStepOfAFreeShip) {
  // A free-floating ship (all six DOFs; docs/free-ship.md): its hydrostatics and integrator
  // run in every step.
  const std::string free_ship =
      "motion = \"free\"\nthrust.bollard_pull = 2e4\nthrust.open_water_speed = 2.0\n";
  for (const int threads : {1, 2}) {
    const StepAllocations r =
        countStepAllocations("[time]\nend = 10.0\n", threads, 1500, 3000, free_ship);
    std::printf("[measured] free ship, %d thread(s): %ld allocations in 3000 steps\n", threads,
                r.allocations);
    EXPECT_EQ(r.allocations, 0) << threads << " thread(s)";
  }
}

}  // namespace
}  // namespace icedem::app
