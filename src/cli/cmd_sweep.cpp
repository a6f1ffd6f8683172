// `icedem sweep CASE.toml --vary KEY=V1,V2,... [--vary ...] [-j N] [-o DIR]` (docs/sweeps.md):
// runs every point of the cross product as a child `icedem run` process, N at a
// time, with the threads split between them. `icedem sweep SWEEP.toml` takes the case, the
// --set and the --vary values from a sweep file instead (sweep.hpp, SweepFile, e.g.
// assets/cases/sweeps/thickness_demo.toml). `--emit slurm` writes a job-array script
// instead, `--run-point DIR INDEX` runs one point (a Slurm array task), `--collect DIR`
// builds the table and plots from whatever has finished. Manifest and table: sweep/sweep.hpp;
// the child processes: sweep/runner.hpp.
//
// Exit codes: 0 every point done (or --emit/--collect succeeded); 2 bad input (any point's
// overrides invalid — checked before anything runs); 1 some point failed or the sweep was
// interrupted (everything finished is kept; re-run the same command to resume).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "case/case_schema.hpp"
#include "cli/cli.hpp"
#include "cli/commands.hpp"
#include "errors.hpp"
#include "icedem/ice/parallel.hpp"
#include "io/json_io.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep.hpp"

namespace icedem::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct SweepArgs {
  std::string case_file;
  std::vector<std::string> vary;
  std::vector<std::string> overrides;  ///< --set: applied to every point, before --vary
  int jobs = 0;                        ///< -j; 0: not given (the sweep file's `jobs`, else 1)
  std::string output_dir;
  std::string emit;
  std::string collect_dir;
  std::vector<std::string> run_point;  ///< DIR INDEX
  int max_parallel = 0;
  int cpus_per_task = 0;
  bool no_plot = false;
};

/// sweep.csv, then scripts/plot_sweep.py DIR when /usr/bin/python3 and the script exist.
void writeResults(const fs::path& dir, const json& manifest, bool plot) {
  {
    const fs::path tmp = dir / ".sweep.csv.tmp";
    std::ofstream(tmp, std::ios::binary) << sweepCsv(dir, manifest);
    fs::rename(tmp, dir / "sweep.csv");
  }
  spdlog::info("table: {}", (dir / "sweep.csv").string());
  if (!plot) return;
  const fs::path script = fs::path(ICEDEM_SOURCE_DIR) / "scripts" / "plot_sweep.py";
  const fs::path python = "/usr/bin/python3";
  if (!fs::exists(python) || !fs::exists(script)) {
    spdlog::info("plots: run  /usr/bin/python3 {} {}", script.string(), dir.string());
    return;
  }
  try {
    if (runToEnd({python.string(), script.string(), dir.string()}, dir / "plot.log")) {
      spdlog::info("plots: {}", (dir / "plots").string());
    } else {
      spdlog::warn("plot_sweep.py failed (see {})", (dir / "plot.log").string());
    }
  } catch (const std::exception& e) {
    spdlog::warn("plots not made: {}", e.what());
  }
}

json resultJson(const fs::path& dir, const json& manifest) {
  const SweepCounts c = countPoints(manifest);
  return {{"sweep_dir", dir.string()},
          {"points", c.total},
          {"done", c.done},
          {"failed", c.failed},
          {"running", c.running},
          {"pending", c.pending},
          {"csv", (dir / "sweep.csv").string()},
          {"manifest", (dir / "sweep.json").string()}};
}

/// `--run-point DIR INDEX`: one point in the foreground (a Slurm array task). The exit
/// code is the run's, so the scheduler sees failures.
void runPoint(const SweepArgs& a, const GlobalOptions& g) {
  const fs::path dir = fs::absolute(a.run_point.at(0));
  json manifest = loadManifest(dir);
  int index = -1;
  try {
    std::size_t used = 0;
    index = std::stoi(a.run_point.at(1), &used);
    if (used != a.run_point.at(1).size()) index = -1;
  } catch (const std::exception&) {
    index = -1;
  }
  const auto n = static_cast<int>(manifest["points"].size());
  if (index < 0 || index >= n) {
    throw InputError(fmt::format("--run-point {} {}: index must be an integer in [0, {}]",
                                 dir.string(), a.run_point.at(1), n - 1));
  }
  json& p = manifest["points"][static_cast<std::size_t>(index)];
  if (p.value("status", "") == "done") {
    spdlog::info("point {} ({}) is already done", index, p["name"].get<std::string>());
    return;
  }
  int threads = g.threads;
  if (threads <= 0) {
    const char* env = std::getenv("SLURM_CPUS_PER_TASK");
    threads = env ? std::max(1, std::atoi(env)) : ice::defaultThreads();
  }
  const std::string status = runOnePoint(dir, manifest, static_cast<std::size_t>(index), threads);
  if (status == "failed") {
    throw std::runtime_error(
        fmt::format("point {} failed: {}", index, p["error"].get<std::string>()));
  }
  if (status != "done") throw std::runtime_error(fmt::format("point {} was stopped", index));
}

void collect(const SweepArgs& a, const GlobalOptions& g) {
  const fs::path dir = fs::absolute(a.collect_dir);
  json manifest = loadManifest(dir);
  saveManifest(dir, manifest);
  writeResults(dir, manifest, !a.no_plot);
  const SweepCounts c = countPoints(manifest);
  spdlog::info("{}/{} done, {} failed, {} running, {} pending", c.done, c.total, c.failed,
               c.running, c.pending);
  if (g.json) printJson(resultJson(dir, manifest));
}

/// The study a sweep command describes: from a sweep file, or from the case file, --vary
/// and --set.
struct Study {
  fs::path case_file;
  std::vector<std::string> overrides;  ///< applied to every point, before the point's own
  std::vector<SweepAxis> axes;
  int jobs = 1;
  bool from_file = false;  ///< read from a sweep file
};

Study readStudy(const SweepArgs& a) {
  Study s;
  s.case_file = a.case_file;
  s.overrides = a.overrides;
  s.jobs = a.jobs;
  s.from_file = isSweepFile(a.case_file);
  if (s.from_file) {
    if (!a.vary.empty()) {
      throw InputError(fmt::format(
          "--vary {}: {} is a sweep file, whose [vary] table gives the varied keys; use either "
          "the sweep file or a case file with --vary",
          a.vary.front(), a.case_file));
    }
    SweepFile sf = loadSweepFile(a.case_file);
    s.case_file = sf.case_file;
    s.overrides = sf.overrides;  // the file's [set], then the command line's --set (later wins)
    s.overrides.insert(s.overrides.end(), a.overrides.begin(), a.overrides.end());
    s.axes = std::move(sf.axes);
    if (s.jobs <= 0) s.jobs = sf.jobs;
  } else {
    if (a.vary.empty()) {
      (void)loadCase(a.case_file, a.overrides);  // a broken file: its own error (file:line)
      throw InputError(fmt::format(
          "sweep {}: at least one --vary KEY=V1,V2,... is required (or give a sweep file: "
          "case = \"...\" and a [vary] table, see docs/sweeps.md)",
          a.case_file));
    }
    s.axes = parseVarySpecs(a.vary);
  }
  s.jobs = std::max(1, s.jobs);
  return s;
}

/// The manifest to use in DIR: `fresh` when DIR holds no sweep yet, else the earlier one of
/// the same sweep with its failed and orphaned running points pending again (a different
/// sweep in DIR is an input error). Saved before it is returned.
json openManifest(const fs::path& dir, json fresh) {
  json manifest = std::move(fresh);
  if (fs::exists(dir / "sweep.json")) {
    json old = loadManifest(dir);
    if (!sameSweep(old, manifest)) {
      throw InputError(fmt::format(
          "{} holds a different sweep (case, --set or --vary differ); use another -o DIR",
          dir.string()));
    }
    manifest = std::move(old);
    int retried = 0;
    for (json& p : manifest["points"]) {
      const std::string s = p.value("status", "pending");
      if (s == "running" && stillRunning(p)) {
        spdlog::warn(
            "{}: still being run by process {} (left from an earlier sweep); not started "
            "again",
            p["name"].get<std::string>(), p["pid"].dump());
        continue;
      }
      if (s == "failed" || s == "running") {
        retried += s == "failed";
        p["status"] = "pending";
      }
    }
    const SweepCounts c = countPoints(manifest);
    spdlog::info("resuming {}: {} of {} points done, {} to run ({} failed before)", dir.string(),
                 c.done, c.total, c.pending, retried);
  }
  fs::create_directories(dir / "points");
  saveManifest(dir, manifest);
  return manifest;
}

/// `--emit slurm`: DIR/sweep.slurm, a job array of `--run-point` tasks.
void emitSlurm(const SweepArgs& a, const GlobalOptions& g, const fs::path& dir,
               const json& manifest, int cpus_per_task) {
  SlurmOptions o;
  o.icedem = icedemExecutable();
  o.sweep_dir = dir;
  o.work_dir = fs::current_path();
  o.points = static_cast<int>(manifest["points"].size());
  o.max_parallel = a.max_parallel;
  o.cpus_per_task = cpus_per_task;
  o.job_name = "icedem-" + sanitizeName(fs::path(a.case_file).stem().string());
  const fs::path script = dir / "sweep.slurm";
  std::ofstream(script, std::ios::binary) << slurmScript(o);
  fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
  spdlog::info(
      "{} points, {} CPUs (threads) each; submit with  sbatch {}  then  icedem sweep "
      "--collect {}",
      o.points, o.cpus_per_task, script.string(), dir.string());
  if (g.json) {
    json r = resultJson(dir, manifest);
    r["slurm_script"] = script.string();
    printJson(r);
  }
}

/// Runs the pending points here, `jobs` at a time with the threads split between them, then
/// writes the table; throws (exit 1) when interrupted or when a point failed.
void runHere(const SweepArgs& a, const GlobalOptions& g, const fs::path& dir, json& manifest,
             int jobs) {
  const int threads = std::max(1, (g.threads > 0 ? g.threads : ice::defaultThreads()) / jobs);
  const SweepCounts c0 = countPoints(manifest);
  if (c0.pending > 0) {
    spdlog::info("sweep of {} points ({} to run), {} at a time with {} thread(s) each, in {}",
                 c0.total, c0.pending, jobs, threads, dir.string());
  }
  const bool complete = runPendingPoints(dir, manifest, jobs, threads);
  writeResults(dir, manifest, !a.no_plot);
  const SweepCounts c = countPoints(manifest);
  if (!complete) {
    throw std::runtime_error(fmt::format(
        "sweep interrupted: {}/{} done, {} failed, {} pending; re-run the same command to resume",
        c.done, c.total, c.failed, c.pending));
  }
  if (c.running > 0) {
    throw std::runtime_error(fmt::format(
        "{}/{} done; {} point(s) still running in another process: re-run the same command (or "
        "--collect) when it has finished",
        c.done, c.total, c.running));
  }
  if (c.failed > 0) {
    throw std::runtime_error(fmt::format(
        "{} of {} sweep points failed (errors in {}); re-run the same command to retry them",
        c.failed, c.total, (dir / "sweep.csv").string()));
  }
  spdlog::info("sweep finished: {}/{} points done", c.done, c.total);
  if (g.json) printJson(resultJson(dir, manifest));
}

/// `icedem sweep`: read the study, check every point, open DIR, then run or emit.
void sweep(const SweepArgs& a, const GlobalOptions& g) {
  if (a.case_file.empty()) {
    throw InputError("sweep: a case file or a sweep file is required (or --collect DIR)");
  }
  if (!a.emit.empty() && a.emit != "slurm") {
    throw InputError(fmt::format("--emit {}: expected 'slurm'", a.emit));
  }
  const Study study = readStudy(a);
  const auto points = expandSweep(study.axes);
  const int solver_threads = validateSweep(study.case_file, study.overrides, points);
  // Slurm: the threads of every point, checked before anything is written.
  const int cpus_per_task =
      a.emit == "slurm" ? slurmCpusPerTask(a.cpus_per_task, g.threads, solver_threads) : 0;

  // Default DIR: sweeps/<name of the sweep file, else of the case>.
  const fs::path dir =
      fs::absolute(a.output_dir.empty() ? fs::path("sweeps") / fs::path(a.case_file).stem()
                                        : fs::path(a.output_dir))
          .lexically_normal();
  json fresh = newManifest(study.case_file, study.overrides, study.axes, points);
  if (study.from_file) fresh["sweep_file"] = fs::absolute(a.case_file).lexically_normal().string();
  json manifest = openManifest(dir, std::move(fresh));

  if (a.emit == "slurm") {
    emitSlurm(a, g, dir, manifest, cpus_per_task);
  } else {
    runHere(a, g, dir, manifest, study.jobs);
  }
}

}  // namespace

void registerSweepCommand(CLI::App& app, GlobalOptions& globals) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Parameter study: one run per point of the cross product of --vary values");
  cmd->add_option(
      "case", args->case_file,
      "Case file (TOML), or a sweep file (case = ..., [vary], [set]) instead of --vary");
  cmd->add_option("--vary", args->vary,
                  "KEY=V1,V2,...: values of one case key (repeat for a cross product)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  cmd->add_option("--set", args->overrides, "Override a case key for every point")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  cmd->add_option("-j,--jobs", args->jobs,
                  "Points run at the same time (threads split; default: the sweep file's jobs, "
                  "else 1)")
      ->check(integerAtLeast(1));
  cmd->add_option("-o,--output", args->output_dir,
                  "Sweep directory (default sweeps/<case or sweep file name>)");
  cmd->add_option("--emit", args->emit, "Write a cluster script instead of running: slurm");
  cmd->add_option("--max-parallel", args->max_parallel, "Slurm: at most M array tasks at once (%M)")
      ->check(integerAtLeast(1));
  cmd->add_option("--cpus-per-task", args->cpus_per_task,
                  "Slurm: CPUs = threads of each array task (default --threads, else the case's "
                  "solver.threads, else 1)")
      ->check(integerAtLeast(1));
  cmd->add_option("--collect", args->collect_dir,
                  "Build sweep.csv and plots in DIR from the points that have finished");
  cmd->add_option("--run-point", args->run_point,
                  "DIR INDEX: run point INDEX of the sweep in DIR (a Slurm array task)")
      ->expected(2);
  cmd->add_flag("--no-plot", args->no_plot, "Do not call scripts/plot_sweep.py");
  cmd->callback([args, &globals] {
    if (!args->run_point.empty()) {
      runPoint(*args, globals);
    } else if (!args->collect_dir.empty()) {
      collect(*args, globals);
    } else {
      sweep(*args, globals);
    }
  });
}

}  // namespace icedem::app
