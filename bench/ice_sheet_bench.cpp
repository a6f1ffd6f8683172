// Benchmarks of the ice solver on the intact floating Table 1 sheet (200 m × 80 m × 0.6 m,
// ≈51,000 spheres, ≈152,000 bonds; scenes.hpp levelIceSheet). Each benchmark runs with
// 1 and 2 threads and reports wall-clock time (UseRealTime) and, for the full
// step, particle_steps_per_second = particles × steps / wall (as `icedem bench` reports it).
// The second argument is the packing: 0 the hexagonal lattice (IceParams' default), 1 the
// random packing with the default ice.size_spread (docs/model.md#packing; the default of
// every case), to compare the kernels' cost per bond and per pair (`bonds`, `pairs`: divide
// the CPU column by them). BM_BondKernel/<lanes>/<packing> is BM_Bonds on one thread with
// the 4- or the 8-lane bond kernel (ice/src/bond_kernel.hpp; 8 needs AVX-512), to compare
// the two in one binary. Figures are recorded in docs/performance.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bond_kernel.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

/// A sheet of the given packing, built once (≈0.5 s lattice, ≈3 s random) and shared: every
/// benchmark leaves it at rest.
IceSolver& makeSheet(Packing packing) {
  auto build = [packing] {
    IceParams params;
    params.packing = packing;
    auto p = std::make_unique<IceSolver>(params);
    std::vector<BondBreak> br;
    const double dt = p->stableTimeStep().dt;
    for (int k = 0; k < 5; ++k) p->step(dt, k * dt, br);  // warm-up: all buffers sized
    return p;
  };
  if (packing == Packing::Random) {
    static std::unique_ptr<IceSolver> random = build();
    return *random;
  }
  static std::unique_ptr<IceSolver> lattice = build();
  return *lattice;
}

/// The sheet of a benchmark's second argument (0 lattice, 1 random).
IceSolver& sheet(const benchmark::State& state) {
  return makeSheet(state.range(1) ? Packing::Random : Packing::Hexagonal);
}

void setCounters(benchmark::State& state, const IceSolver& ice) {
  state.counters["particles"] = ice.particles().size();
  state.counters["threads"] = ice.threads();
  state.counters["bonds"] = ice.bondModel().size();
  state.counters["pairs"] = static_cast<double>(ice.contactState().pairs.size());
}

void BM_FullStep(benchmark::State& state) {
  IceSolver& ice = sheet(state);
  ice.setThreads(static_cast<int>(state.range(0)));
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> breaks;
  breaks.reserve(1024);
  ice.resetPhaseTimes();
  double t = 0.0;
  for (auto _ : state) {
    ice.step(dt, t, breaks);
    t += dt;
  }
  setCounters(state, ice);
  state.counters["particle_steps_per_second"] = benchmark::Counter(
      static_cast<double>(ice.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
  const auto& ph = ice.phaseTimes();
  const double it = static_cast<double>(state.iterations());
  state.counters["us_neighbours"] = 1e6 * ph.neighbours / it;
  state.counters["us_contacts"] = 1e6 * ph.contacts / it;
  state.counters["us_bonds"] = 1e6 * ph.bonds / it;
  state.counters["us_water"] = 1e6 * ph.water / it;
  state.counters["us_boundary"] = 1e6 * ph.boundary / it;
  state.counters["us_integrate"] = 1e6 * ph.integrate / it;
  state.counters["us_fracture"] = 1e6 * ph.fracture / it;
}

void BM_Bonds(benchmark::State& state) {
  IceSolver& ice = sheet(state);
  ice.setThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) ice.computeBonds();
  setCounters(state, ice);
  state.counters["bonds_per_second"] = benchmark::Counter(
      static_cast<double>(ice.bondModel().size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BondKernel(benchmark::State& state) {
  IceSolver& ice = sheet(state);
  ice.setThreads(1);
  if (!detail::useBondKernel(static_cast<int>(state.range(0)))) {
    state.SkipWithError("no such bond kernel on this CPU or build");
    return;
  }
  for (auto _ : state) ice.computeBonds();
  detail::useBondKernel(0);
  setCounters(state, ice);
  state.counters["bonds_per_second"] = benchmark::Counter(
      static_cast<double>(ice.bondModel().size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Contacts(benchmark::State& state) {
  IceSolver& ice = sheet(state);
  ice.setThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) ice.computeContacts();
  setCounters(state, ice);
  state.counters["pairs_per_second"] =
      benchmark::Counter(static_cast<double>(ice.contactState().pairs.size()),
                         benchmark::Counter::kIsIterationInvariantRate);
}

void BM_NeighbourRebuild(benchmark::State& state) {
  IceSolver& ice = sheet(state);
  NeighbourList list;
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    list.build(ice.state().position, ice.particles().radius, 0.06, Parallel{threads});
    benchmark::DoNotOptimize(list.pairCount());
  }
  setCounters(state, ice);
  state.counters["threads"] = threads;
  state.counters["list_pairs"] = static_cast<double>(list.pairCount());
}

}  // namespace

// Arguments {threads, packing}: threads 1 and 2, the lattice (0) and the random sheet (1).
BENCHMARK(BM_FullStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_Bonds)->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BondKernel)
    ->ArgsProduct({{4, 8}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Contacts)->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighbourRebuild)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
