// The parallel loops of the step: one dispatch and one threshold for everything that loops over
// particles or pairs (the ice's stages, the neighbour build; usable from the hull coupling).
//
//   n items ──> n <= min_items or 1 thread ──> inline on the caller
//          └──> else OpenMP, schedule(guided), `threads` threads
//
// Each item is computed by exactly one thread and writes only its own results, so the results
// do not depend on the split or the thread count. A fork/join costs microseconds, more than a
// loop over a few thousand light items: below kParallelMinItems a loop runs inline (tests set 0
// to exercise the threads on small scenes). The schedule is guided (large chunks first, then
// smaller ones to whichever thread is free): cores of unequal speed, as a VM's vCPUs or a
// laptop's performance and efficiency cores, then finish together (docs/performance.md).
// A file compiled without OpenMP gets the inline loops (icedem::ice and the coupling link it).
#pragma once

#include <cstdint>
#include <vector>

namespace icedem::ice {

/// Marks a loop body of the step's per-item passes (written `[&](std::int64_t i) ICEDEM_LOOP_BODY
/// {...}`): the body is inlined into each loop that calls it. GCC otherwise keeps a large lambda
/// that two loops call (inline and OpenMP) out of line and calls it per item, reloading its
/// captures each time (docs/performance.md#inlined-loop-bodies). Inlining changes no result.
#if defined(__GNUC__)
#define ICEDEM_LOOP_BODY __attribute__((always_inline))
#else
#define ICEDEM_LOOP_BODY
#endif

/// Loops over fewer items than this run on the calling thread.
inline constexpr std::int64_t kParallelMinItems = 4096;

/// How a loop is split.
struct Parallel {
  int threads = 1;                             ///< OpenMP threads (1: inline)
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
#ifdef _OPENMP
#pragma omp parallel for schedule(guided) num_threads(par.threads)
#endif
  for (std::int64_t i = 0; i < n; ++i) body(i);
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
  int any = 0;
  if (par.runsInline(n)) {
    for (std::int64_t i = 0; i < n; ++i) any |= body(i);
    return any != 0;
  }
#ifdef _OPENMP
#pragma omp parallel for schedule(guided) num_threads(par.threads) reduction(| : any)
#endif
  for (std::int64_t i = 0; i < n; ++i) any |= body(i);
  return any != 0;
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
  std::int64_t sum = 0;
  if (par.runsInline(n)) {
    for (std::int64_t i = 0; i < n; ++i) sum += body(i);
    return sum;
  }
#ifdef _OPENMP
#pragma omp parallel for schedule(guided) num_threads(par.threads) reduction(+ : sum)
#endif
  for (std::int64_t i = 0; i < n; ++i) sum += body(i);
  return sum;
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
  std::int64_t first = n;
#ifdef _OPENMP
#pragma omp parallel for schedule(guided) num_threads(par.threads) reduction(min : first)
#endif
  for (std::int64_t i = 0; i < n; ++i)
    if (i < first && pred(i)) first = i;
  return first;
}

}  // namespace icedem::ice
