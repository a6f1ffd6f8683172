// The parallel loops of the step: one dispatch and one threshold for everything that loops over
// particles or pairs (the ice's stages, the neighbour build; usable from the hull coupling).
//
//   n items ──> n <= min_items or 1 thread ──> inline on the caller
//          └──> else the thread team (src/parallel.cpp): the caller and threads − 1 standing
//               workers, guided chunks
//
// Each item is computed by exactly one thread and writes only its own results, so the results
// do not depend on the split or the thread count. A fork/join costs ≈ 0.4 µs on the team (2.3 µs
// for an OpenMP parallel loop: docs/performance.md#a-thread-team-for-the-step-2026-12-24), more
// than a loop over a few hundred light items: below min_items a loop runs inline (tests set 0
// to exercise the threads on small scenes). The schedule is guided (large chunks first, then
// smaller ones to whichever thread is free): cores of unequal speed, as a VM's vCPUs or a
// laptop's performance and efficiency cores, then finish together (docs/performance.md). One
// loop runs on the team at a time: a loop started while it is busy (from another thread, or
// inside a loop's body) runs inline on its caller, with the same results. An exception thrown
// by a body reaches the loop's caller once every thread has left the loop. As with OpenMP, a
// child of fork() must exec before it runs a parallel loop (the workers are not forked).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

namespace icedem::ice {

namespace detail {
/// range(ctx, begin, end) runs the loop body over items [begin, end).
using RangeFn = void (*)(void* ctx, std::int64_t begin, std::int64_t end);
/// Runs range over [0, n) on the caller and threads − 1 team workers (src/parallel.cpp); false
/// (nothing run) when the team is busy.
bool runOnTeam(int threads, std::int64_t n, RangeFn range, void* ctx);

/// Runs f(begin, end) over [0, n) split across par.threads threads, or on the caller alone.
template <class Range>
void splitRange(std::int64_t n, int threads, Range& f) {
  const RangeFn call = [](void* ctx, std::int64_t b, std::int64_t e) {
    (*static_cast<Range*>(ctx))(b, e);
  };
  if (!runOnTeam(threads, n, call, &f)) f(std::int64_t{0}, n);
}
}  // namespace detail

/// Marks a loop body of the step's per-item passes (written `[&](std::int64_t i) ICEDEM_LOOP_BODY
/// {...}`): the body is inlined into each loop that calls it. GCC otherwise keeps a large lambda
/// that two loops call (inline and on the team) out of line and calls it per item, reloading its
/// captures each time (docs/performance.md#inlined-loop-bodies). Inlining changes no result.
#if defined(__GNUC__)
#define ICEDEM_LOOP_BODY __attribute__((always_inline))
#else
#define ICEDEM_LOOP_BODY
#endif

/// The thread count that "0 threads" means: OMP_NUM_THREADS when it is a positive integer (the
/// variable that OpenMP programs honour, so job scripts that set it keep working), else the CPUs
/// this process may run on (its affinity mask, as `nproc` counts them; never less than 1).
int defaultThreads();

/// Loops over fewer items than this run on the calling thread.
inline constexpr std::int64_t kParallelMinItems = 4096;

/// How a loop is split.
struct Parallel {
  int threads = 1;                             ///< threads (1: inline)
  std::int64_t min_items = kParallelMinItems;  ///< loops over at most this many run inline

  bool runsInline(std::int64_t n) const { return threads <= 1 || n <= min_items; }
  /// The same split for a loop over chunks of `chunk` items (the threshold counted in items).
  Parallel perChunk(std::int64_t chunk) const { return {threads, min_items / chunk}; }
};

/// body(i) for i in [0, n).
template <class Body>
void parallelFor(std::int64_t n, const Parallel& par, Body&& body) {
  if (par.runsInline(n)) {
    for (std::int64_t i = 0; i < n; ++i) body(i);
    return;
  }
  auto range = [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t i = b; i < e; ++i) body(i);
  };
  detail::splitRange(n, par.threads, range);
}

/// body(list[k]) for k in [0, list.size()): the compact lists of sleeping ice (awake particles,
/// active pairs). The body is the one written for all items, so an item's result does not
/// depend on whether it is reached through a list.
template <class Body>
void parallelForList(const std::vector<std::uint32_t>& list, const Parallel& par, Body&& body) {
  const std::uint32_t* ids = list.data();
  parallelFor(static_cast<std::int64_t>(list.size()), par,
              [&](std::int64_t k) { body(static_cast<std::int64_t>(ids[k])); });
}

/// body(i) over the items of `subset` when it is given, else over all i in [0, n): the awake/all
/// dispatch of sleeping ice (subset = the compact list with sleeping on, nullptr with it off).
template <class Body>
void parallelForSome(const std::vector<std::uint32_t>* subset, std::int64_t n, const Parallel& par,
                     Body&& body) {
  if (subset) {
    parallelForList(*subset, par, body);
  } else {
    parallelFor(n, par, body);
  }
}

/// body(i) -> bool for every i in [0, n) (no early exit: the bodies' side effects all happen);
/// true when any returned true.
template <class Body>
bool parallelAny(std::int64_t n, const Parallel& par, Body&& body) {
  if (par.runsInline(n)) {
    int any = 0;
    for (std::int64_t i = 0; i < n; ++i) any |= body(i);
    return any != 0;
  }
  std::atomic<int> any{0};
  auto range = [&](std::int64_t b, std::int64_t e) {
    int mine = 0;
    for (std::int64_t i = b; i < e; ++i) mine |= body(i);
    if (mine) any.fetch_or(mine, std::memory_order_relaxed);
  };
  detail::splitRange(n, par.threads, range);
  return any.load() != 0;
}

/// parallelAny over the items of `subset` when it is given, else over all i in [0, n).
template <class Body>
bool parallelAnySome(const std::vector<std::uint32_t>* subset, std::int64_t n, const Parallel& par,
                     Body&& body) {
  if (!subset) return parallelAny(n, par, body);
  const std::uint32_t* ids = subset->data();
  return parallelAny(static_cast<std::int64_t>(subset->size()), par,
                     [&](std::int64_t k) { return body(static_cast<std::int64_t>(ids[k])); });
}

/// Σ body(i) over i in [0, n) of integer counts (e.g. queries made, contacts dropped): an
/// integer sum does not depend on the order, so it is the same for any split.
template <class Body>
std::int64_t parallelCount(std::int64_t n, const Parallel& par, Body&& body) {
  if (par.runsInline(n)) {
    std::int64_t sum = 0;
    for (std::int64_t i = 0; i < n; ++i) sum += body(i);
    return sum;
  }
  std::atomic<std::int64_t> sum{0};
  auto range = [&](std::int64_t b, std::int64_t e) {
    std::int64_t mine = 0;
    for (std::int64_t i = b; i < e; ++i) mine += body(i);
    sum.fetch_add(mine, std::memory_order_relaxed);
  };
  detail::splitRange(n, par.threads, range);
  return sum.load();
}

/// The smallest i in [0, n) with pred(i) true, else n: the first offender, as a serial scan
/// finds it, whatever the threads (the serial path stops at it).
template <class Pred>
std::int64_t firstWhere(std::int64_t n, const Parallel& par, Pred&& pred) {
  if (par.runsInline(n)) {
    for (std::int64_t i = 0; i < n; ++i)
      if (pred(i)) return i;
    return n;
  }
  // Each chunk scans from its start up to its end or the lowest offender found so far.
  std::atomic<std::int64_t> first{n};
  auto range = [&](std::int64_t b, std::int64_t e) {
    const std::int64_t end = std::min(e, first.load(std::memory_order_relaxed));
    for (std::int64_t i = b; i < end; ++i) {
      if (!pred(i)) continue;
      std::int64_t f = first.load(std::memory_order_relaxed);
      while (i < f && !first.compare_exchange_weak(f, i, std::memory_order_relaxed)) {
      }
      return;
    }
  };
  detail::splitRange(n, par.threads, range);
  return first.load();
}

}  // namespace icedem::ice
