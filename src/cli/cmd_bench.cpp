// `icedem bench [CASE.toml | --from DIR] [--steps N] [--warmup N] [--threads N] [--json]`
// (README.md#usage): performance figures of the full time step. From a case (default: the paper's
// assets/cases/snow_dragon.toml) the ship starts with its stem at the ice edge so the hull
// coupling is exercised from the first step; `--from DIR` starts instead from the state in
// DIR/checkpoint.h5 (e.g. a run stopped with Ctrl-C in its steady phase: ship in the ice,
// broken channel behind it), which is the representative state. DIR is not modified. With
// --from, --set takes only the sleeping keys (solver.sleeping, solver.sleep_speed,
// solver.sleep_time, solver.wake_distance): a checkpoint of an all-awake run then resumes
// with sleeping on, every particle awake at the start.
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "case/case_schema.hpp"
#include "cli/cli.hpp"
#include "cli/commands.hpp"
#include "errors.hpp"
#include "icedem/ice/solver.hpp"
#include "io/json_io.hpp"
#include "io/results_writer.hpp"
#include "sim/checkpoint.hpp"
#include "sim/simulation.hpp"
#include "version.hpp"

namespace icedem::app {
namespace {

struct BenchArgs {
  std::string case_file;
  long steps = 200;
  long warmup = 20;
  std::vector<std::string> overrides;
  std::string from_dir;
};

double peakMemoryMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: ru_maxrss in KiB
}

}  // namespace

void registerBenchCommand(CLI::App& app, GlobalOptions& globals) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app.add_subcommand("bench", "Time the simulation step on a case (particle-steps/s)");
  cmd->add_option("case", args->case_file,
                  "Case file (default: assets/cases/snow_dragon.toml of this source tree)");
  cmd->add_option("--steps", args->steps, "Timed steps")->check(integerAtLeast(1));
  cmd->add_option("--warmup", args->warmup, "Untimed steps first")->check(integerAtLeast(0));
  cmd->add_option("--set", args->overrides, "Override a case key")->take_all();
  cmd->add_option("--from", args->from_dir,
                  "Start from the run state in DIR/checkpoint.h5 instead of a case");
  cmd->callback([args, &globals] {
    const auto dir =
        std::filesystem::temp_directory_path() / ("icedem-bench-" + std::to_string(::getpid()));
    // The scratch directory goes on every exit, a refused case or a diverged step too.
    struct RemoveOnExit {
      std::filesystem::path path;
      ~RemoveOnExit() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
      }
    } scratch{dir};
    std::filesystem::path file = args->case_file;
    CaseConfig config;
    RunOptions options;
    if (!args->from_dir.empty()) {
      if (!file.empty()) {
        throw InputError("bench --from DIR takes the case from DIR/checkpoint.h5: give no CASE");
      }
      for (const std::string& o : args->overrides) {
        const std::string key = o.substr(0, o.find('='));
        if (key != "solver.sleeping" && key != "solver.sleep_speed" && key != "solver.sleep_time" &&
            key != "solver.wake_distance") {
          throw InputError("bench --from DIR takes the case from DIR/checkpoint.h5: --set " + o +
                           ": only the sleeping keys (solver.sleeping, solver.sleep_speed, "
                           "solver.sleep_time, solver.wake_distance) may change");
        }
      }
      auto checkpoint = std::make_shared<Checkpoint>(readCheckpoint(args->from_dir));
      config =
          loadCaseFromString(checkpoint->case_toml,
                             std::filesystem::path(args->from_dir) / "case.toml", args->overrides);
      // Resume into a scratch copy so that DIR's results stay untouched.
      const auto results = requireResultsBeside(args->from_dir, "bench --from " + args->from_dir);
      std::filesystem::create_directories(dir);
      // The checkpoint's own copy of results.h5 when it has one (the resume starts from it).
      const auto kept = ResultsWriter::checkpointCopyPath(args->from_dir);
      if (std::filesystem::exists(kept)) {
        std::filesystem::copy_file(kept, ResultsWriter::checkpointCopyPath(dir));
      } else {
        std::filesystem::copy_file(results, dir / "results.h5");
      }
      options.resume = std::move(checkpoint);
      file = checkpointPath(args->from_dir);
    } else {
      if (file.empty())
        file = std::filesystem::path(ICEDEM_SOURCE_DIR) / "assets/cases/snow_dragon.toml";
      std::vector<std::string> overrides = {"ship.start_gap=0", "output.snapshot_interval=1e9"};
      overrides.insert(overrides.end(), args->overrides.begin(), args->overrides.end());
      config = loadCase(file, overrides);
    }
    options.output_dir = dir;
    options.threads = globals.threads;
    options.show_progress = false;
    nlohmann::json out;
    {
      Simulation sim(config, options);
      for (long i = 0; i < args->warmup; ++i) sim.step();
      sim.resetPhaseTimes();
      const std::uint64_t awake_before = sim.awakeParticleSteps();
      const auto start = std::chrono::steady_clock::now();
      for (long i = 0; i < args->steps; ++i) sim.step();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double n = sim.particleCount();
      // Awake particle-steps of the timed steps (the awake count changes with sleeping on).
      const double awake_steps = static_cast<double>(sim.awakeParticleSteps() - awake_before);
      out["case"] = file.string();
      out["start"] = args->from_dir.empty() ? "stem at the ice edge" : "checkpoint";
      out["simulated_time"] = sim.time();
      out["travel"] = sim.travel();
      out["particles"] = sim.particleCount();
      out["awake_particles"] = sim.awakeParticleCount();  // at the end
      out["mean_awake_fraction"] = awake_steps / (n * static_cast<double>(args->steps));
      out["sleeping"] = sim.sleepCounts();  // warm-up and timed steps
      out["steps"] = args->steps;
      out["wall_seconds"] = wall;
      out["steps_per_second"] = args->steps / wall;
      out["particle_steps_per_second"] = n * args->steps / wall;
      out["awake_particle_steps_per_second"] = awake_steps / wall;
      out["threads"] = sim.threads();
      out["time_step"] = sim.timeStep();
      out["phases"] = sim.phaseTimes();
      out["peak_memory_mib"] = peakMemoryMiB();
      const ice::SimdLanes lanes = ice::simdLanes();
      out["simd_lanes"] = {
          {"bonds", lanes.bonds}, {"water", lanes.water}, {"integration", lanes.integration}};
      out["git_commit"] = git_commit;
    }
    if (globals.json) {
      printJson(out);
      return;
    }
    std::cout << fmt::format(
        "{} particles, {} steps on {} threads in {:.3f} s: {:.3g} particle-steps/s "
        "({:.1f} steps/s), peak memory {:.0f} MiB; SIMD packs of {} bonds, {} particles\n",
        out["particles"].get<long>(), args->steps, out["threads"].get<int>(),
        out["wall_seconds"].get<double>(), out["particle_steps_per_second"].get<double>(),
        out["steps_per_second"].get<double>(), out["peak_memory_mib"].get<double>(),
        out["simd_lanes"]["bonds"].get<int>(), out["simd_lanes"]["water"].get<int>());
    std::cout << fmt::format(
        "  awake: {:.3g} awake particle-steps/s (mean awake fraction {:.3f}), all particles: "
        "{:.3g} particle-steps/s\n",
        out["awake_particle_steps_per_second"].get<double>(),
        out["mean_awake_fraction"].get<double>(), out["particle_steps_per_second"].get<double>());
    for (const auto& [phase, seconds] : out["phases"].items()) {
      std::cout << fmt::format("  {:<12} {:8.3f} s  {:5.1f} %\n", phase, seconds.get<double>(),
                               100.0 * seconds.get<double>() / out["wall_seconds"].get<double>());
    }
  });
}

}  // namespace icedem::app
