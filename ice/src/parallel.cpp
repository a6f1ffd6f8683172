// The thread team behind parallel.hpp's loops
// (docs/performance.md#a-thread-team-for-the-step-2026-12-24): the caller and threads − 1 standing
// workers share a loop's items in guided chunks. A thread that waits (a worker for the next loop,
// the caller for the workers) spins for a while, then sleeps on a futex; OMP_WAIT_POLICY=passive,
// or a team with more threads than CPUs, makes it sleep at once, as libgomp's threads do. The futex
// is called directly on Linux: std::atomic::wait first calls sched_yield in a loop, and on cores
// busy with other processes each yield hands the core away for a scheduler slice.
#include "icedem/ice/parallel.hpp"

#include <sched.h>
#include <strings.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>
#endif

namespace icedem::ice::detail {

namespace {

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

bool passivePolicy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  return policy && strcasecmp(policy, "passive") == 0;
}

/// The CPUs of the process's affinity mask (as `nproc` counts them; at least 1).
int affinityCpus() {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) > 0)
    return CPU_COUNT(&cpus);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Pauses a waiting thread spins before it sleeps (≈ 37 µs on this x86-64 VM: longer than the
/// serial stretches between the step's loops, far shorter than a scheduler time slice).
constexpr int kSpins = 2048;

using Word = std::atomic<std::uint32_t>;
static_assert(sizeof(Word) == sizeof(std::uint32_t) && Word::is_always_lock_free,
              "the futex calls take the atomic's address as a 32-bit word");

/// Sleeps while `word` holds `old` (may return early: callers re-check).
void sleepOn(Word& word, std::uint32_t old) {
#if defined(__linux__)
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, old, nullptr,
          nullptr, 0);
#else
  word.wait(old);
#endif
}

void wakeAll(Word& word) {
#if defined(__linux__)
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr,
          nullptr, 0);
#else
  word.notify_all();
#endif
}

/// Spins on `value` while it equals `old` (up to `spins` pauses), then sleeps on it; `sleeping`
/// counts the sleepers so that the writer wakes them only when there are any.
std::uint32_t awaitChange(Word& value, std::uint32_t old, std::atomic<int>& sleeping, int spins) {
  std::uint32_t now;
  for (int s = 0; (now = value.load(std::memory_order_acquire)) == old; ++s) {
    if (s < spins) {
      cpuRelax();
      continue;
    }
    sleeping.fetch_add(1);
    sleepOn(value, old);
    sleeping.fetch_sub(1);
  }
  return now;
}

class Team {
 public:
  static Team& instance() {
    static Team team;
    return team;
  }

  /// False when the team is in use (another thread's loop, or a loop inside a loop's body):
  /// the caller then runs the loop itself.
  bool run(int threads, std::int64_t n, RangeFn range, void* ctx) {
    std::unique_lock lock(busy_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    grow(threads - 1);
    // No spinning with the passive policy, or with more team threads than CPUs: a spinning
    // thread would hold a CPU that another thread of the team waits for.
    const int team = static_cast<int>(workers_.size()) + 1;
    spins_.store(passive_ || team > cpus_ ? 0 : kSpins, std::memory_order_relaxed);
    job_ = {range, ctx, n, std::max<std::int64_t>(1, threads)};
    next_.store(0, std::memory_order_relaxed);
    acks_.store(0, std::memory_order_relaxed);
    error_ = nullptr;
    generation_.fetch_add(1);  // seq_cst: publishes the job; pairs with the sleepers' count
    if (workers_sleeping_.load() > 0) wakeAll(generation_);
    std::exception_ptr mine;
    try {
      share();
    } catch (...) {
      mine = std::current_exception();  // the workers still use ctx: wait for them first
    }
    const auto all = static_cast<std::uint32_t>(workers_.size());
    for (std::uint32_t a = acks_.load(std::memory_order_acquire); a != all;)
      a = awaitChange(acks_, a, caller_sleeping_, spins_.load(std::memory_order_relaxed));
    if (mine) std::rethrow_exception(mine);
    if (error_) std::rethrow_exception(error_);
    return true;
  }

  ~Team() {
    quit_.store(true);
    generation_.fetch_add(1);
    wakeAll(generation_);
    for (auto& w : workers_) w.join();
  }

 private:
  struct Job {
    RangeFn range = nullptr;
    void* ctx = nullptr;
    std::int64_t n = 0;
    std::int64_t threads = 1;
  };

  /// Starts workers up to `workers`. Where the system refuses a thread, the team stays as it
  /// is: the loop's items are shared by whoever runs (the caller alone at worst).
  void grow(int workers) {
    while (static_cast<int>(workers_.size()) < workers) {
      const int index = static_cast<int>(workers_.size());
      const std::uint32_t seen = generation_.load();
      try {
        workers_.emplace_back([this, index, seen] { work(index, seen); });
      } catch (const std::system_error&) {
        return;
      }
    }
  }

  /// Guided self-scheduling: each grab takes ⌈remaining / threads⌉ items, at least
  /// ⌈n / (8 threads)⌉, so the chunks shrink toward the end and threads of unequal speed finish
  /// together, in few grabs (each one moves the shared counter between the cores).
  void share() {
    const std::int64_t n = job_.n, threads = job_.threads;
    const std::int64_t least = (n + 8 * threads - 1) / (8 * threads);
    std::int64_t begin = next_.load(std::memory_order_relaxed);
    while (begin < n) {
      const std::int64_t count =
          std::min(n - begin, std::max(least, (n - begin + threads - 1) / threads));
      if (!next_.compare_exchange_weak(begin, begin + count, std::memory_order_relaxed)) continue;
      job_.range(job_.ctx, begin, begin + count);
      begin = next_.load(std::memory_order_relaxed);
    }
  }

  void work(int index, std::uint32_t seen) {
    for (;;) {
      seen =
          awaitChange(generation_, seen, workers_sleeping_, spins_.load(std::memory_order_relaxed));
      if (quit_.load()) return;
      if (index + 1 < job_.threads) {
        try {
          share();
        } catch (...) {
          std::lock_guard g(error_mutex_);
          if (!error_) error_ = std::current_exception();
        }
      }
      acks_.fetch_add(1);  // seq_cst: pairs with the caller's sleeping flag
      if (caller_sleeping_.load() > 0) wakeAll(acks_);
    }
  }

  const bool passive_ = passivePolicy();
  const int cpus_ = affinityCpus();
  std::atomic<int> spins_{kSpins};
  std::mutex busy_;
  std::vector<std::thread> workers_;
  Job job_;
  std::exception_ptr error_;
  std::mutex error_mutex_;
  std::atomic<bool> quit_{false};
  alignas(64) Word generation_{0};
  alignas(64) std::atomic<std::int64_t> next_{0};
  alignas(64) Word acks_{0};
  alignas(64) std::atomic<int> workers_sleeping_{0};
  std::atomic<int> caller_sleeping_{0};
};

}  // namespace

bool runOnTeam(int threads, std::int64_t n, RangeFn range, void* ctx) {
  return Team::instance().run(threads, n, range, ctx);
}

}  // namespace icedem::ice::detail

namespace icedem::ice {

int defaultThreads() {
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && n > 0 && n <= 4096) return static_cast<int>(n);
  }
  return detail::affinityCpus();
}

}  // namespace icedem::ice
