// `icedem sweep` (docs/sweeps.md): expansion of --vary, up-front validation (exit 2 naming the
// key), sweep files (the same expansion as --vary; the shipped paper studies; errors naming
// file:line and key -- more bad sweep files in tests/bad_inputs), a failing point that does
// not stop the others, resume after SIGTERM running only the missing points, the Slurm
// script (--cpus-per-task from the point's threads) and one simulated array task,
// --collect on a partial sweep. Runs use the tiny case of test_util.hpp (well under a
// second each).
#include "sweep/sweep.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "case/case_schema.hpp"
#include "cli/cli.hpp"
#include "errors.hpp"
#include "test_util.hpp"

extern char** environ;

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ScratchDir;

/// The shared tiny case with its steady window inside the short travel.
std::string tinyCase() {
  // A soft sheet (ice.young_modulus = 0.46 GPa): these tests check the sweep machinery, and the
  // default E = 3 GPa would make every point 2.6x as many steps (docs/model.md#time-step).
  std::string text = testing::tinyCase("[analysis]\nsteady_start = 0.3\nsteady_end = 1.2\n");
  text.insert(text.find("[ice]\n") + 6, "young_modulus = 4.6e8\n");
  return text;
}

/// tinyCase() with half the travel under the sanitizers (a point takes ~20 s there).
std::string shortTinyCase() {
  std::string text = tinyCase();
  if (testing::kSanitized) text.replace(text.find("travel = 1.2"), 12, "travel = 0.6");
  return text;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

/// Rows of a CSV without quoted commas in the fields we look at: header name -> column.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string cell(std::size_t row, const std::string& col) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == col) return i < rows.at(row).size() ? rows.at(row)[i] : "";
    }
    ADD_FAILURE() << "no column " << col;
    return {};
  }
};

Csv readCsv(const fs::path& p) {
  Csv csv;
  std::istringstream in(readText(p));
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        out.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    out.push_back(cur);
    return out;
  };
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

/// Starts ICEDEM_BINARY with `args`, output into `log`, in this process's environment plus
/// `extra_env` ("NAME=value" entries, put first so that they win). Returns the pid.
pid_t start(const std::vector<std::string>& args, const fs::path& log,
            std::vector<std::string> extra_env = {}) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> all = {ICEDEM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (auto& e : extra_env) envp.push_back(e.data());
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  envp.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, ICEDEM_BINARY, &fa, nullptr, argv.data(), envp.data()), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int icedem(const std::vector<std::string>& args, const fs::path& log,
           std::vector<std::string> extra_env = {}) {
  return waitExit(start(args, log, std::move(extra_env)));
}

// --- expansion -------------------------------------------------------------------------

TEST(Sweep, ExpandsTheCrossProductInRowMajorOrder) {
  const auto axes = parseVarySpecs(
      {"ice.thickness=0.4, 0.6,0.8", "ship.speed=1,2", "water.current=[0.1,0,0],[0,0,0]"});
  ASSERT_EQ(axes.size(), 3u);
  EXPECT_EQ(axes[0].key, "ice.thickness");
  EXPECT_EQ(axes[0].values, (std::vector<std::string>{"0.4", "0.6", "0.8"}));
  EXPECT_EQ(axes[2].values, (std::vector<std::string>{"[0.1,0,0]", "[0,0,0]"}));
  const auto points = expandSweep(axes);
  ASSERT_EQ(points.size(), 12u);  // 3 x 2 x 2
  EXPECT_EQ(points[0].overrides, (std::vector<std::string>{"ice.thickness=0.4", "ship.speed=1",
                                                           "water.current=[0.1,0,0]"}));
  // Last axis fastest: index 5 = (1, 0, 1).
  EXPECT_EQ(points[5].overrides, (std::vector<std::string>{"ice.thickness=0.6", "ship.speed=1",
                                                           "water.current=[0,0,0]"}));
  EXPECT_EQ(points[11].index, 11);
  EXPECT_EQ(points[1].name, "ice.thickness=0.4_ship.speed=1_water.current=-0-0-0-");
  EXPECT_EQ(points[0].name, "ice.thickness=0.4_ship.speed=1_water.current=-0.1-0-0-");
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) EXPECT_NE(points[i].name, points[j].name);
  }
}

TEST(Sweep, SanitisedNameCollisionsAreMadeUnique) {
  const auto points = expandSweep(parseVarySpecs({"ship.mesh=a/b.obj,a b.obj"}));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].name, "ship.mesh=a-b.obj");
  EXPECT_EQ(points[1].name, "ship.mesh=a-b.obj_1");
}

TEST(Sweep, MalformedVarySpecsAreInputErrors) {
  EXPECT_THROW(parseVarySpecs({"ice.thickness"}), InputError);
  EXPECT_THROW(parseVarySpecs({"=1,2"}), InputError);
  EXPECT_THROW(parseVarySpecs({"ice.thickness=0.4,,0.6"}), InputError);
  EXPECT_THROW(parseVarySpecs({"ice.thickness=0.4", "ice.thickness=0.6"}), InputError);
}

TEST(Sweep, InvalidKeyOrValueIsExit2NamingItBeforeAnythingRuns) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  try {
    validateSweep(case_file, {}, expandSweep(parseVarySpecs({"ice.thikness=0.4,0.6"})));
    FAIL() << "no error for an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ice.thikness"), std::string::npos) << e.what();
  }
  try {
    validateSweep(case_file, {}, expandSweep(parseVarySpecs({"ice.thickness=0.6,-1"})));
    FAIL() << "no error for a negative thickness";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sweep point 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ice.thickness"), std::string::npos) << msg;
  }
  // Through the CLI: exit 2, message on stderr names the key, no sweep directory made.
  const auto out = dir / "sw";
  EXPECT_EQ(icedem({"sweep", case_file.string(), "--vary", "ice.thickness=0.6", "--vary",
                    "ship.sped=1,2", "-o", out.string()},
                   dir / "log.txt"),
            2);
  EXPECT_NE(readText(dir / "log.txt").find("ship.sped"), std::string::npos)
      << readText(dir / "log.txt");
  EXPECT_FALSE(fs::exists(out));
}

// --- sweep files -----------------------------------------------------------------------

std::vector<std::pair<std::string, std::vector<std::string>>> axesOf(
    const std::vector<SweepAxis>& axes) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const auto& a : axes) out.emplace_back(a.key, a.values);
  return out;
}

TEST(Sweep, SweepFileExpandsLikeTheVaryCommandLine) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  // Axes in file order (not TOML's sorted order), a sub-table axis, floats written as
  // integers-with-.0, a bare string, vectors; [set] with a string and a number.
  const auto sweep_file = dir.write("study/fig.toml", R"(# a study
case = "../tiny.toml"
jobs = 3
[set]
"ship.mesh_units" = "ft"
"ship.draught" = 0.75
[vary]
"ship.speed" = [1.5, 2.0]
"water.current" = [[0.1, 0, 0], [0.0, 0.0, 0.0]]
[vary.ice]
thickness = [0.5, 0.6]
)");
  ASSERT_TRUE(isSweepFile(sweep_file));
  EXPECT_FALSE(isSweepFile(case_file));
  EXPECT_FALSE(isSweepFile(dir / "no_such.toml"));
  const SweepFile sf = loadSweepFile(sweep_file);
  EXPECT_EQ(sf.case_file, fs::absolute(case_file).lexically_normal());
  EXPECT_EQ(sf.jobs, 3);
  EXPECT_EQ(sf.overrides, (std::vector<std::string>{"ship.mesh_units=ft", "ship.draught=0.75"}));
  const std::vector<std::string> vary = {
      "ship.speed=1.5,2.0", "water.current=[0.1,0,0],[0.0,0.0,0.0]", "ice.thickness=0.5,0.6"};
  EXPECT_EQ(axesOf(sf.axes), axesOf(parseVarySpecs(vary)));
  const auto a = expandSweep(sf.axes);
  const auto b = expandSweep(parseVarySpecs(vary));
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].overrides, b[i].overrides);
  }

  // Through the CLI: the sweep file and the equivalent command line write the same
  // manifest (case, --set, axes, points), and either resumes the other's directory.
  std::vector<std::string> cli = {"sweep", case_file.string(), "--set", "ship.mesh_units=ft",
                                  "--set", "ship.draught=0.75"};
  for (const auto& v : vary) cli.insert(cli.end(), {"--vary", v});
  std::vector<std::string> from_cli = cli;
  from_cli.insert(from_cli.end(), {"-o", (dir / "a").string(), "--emit", "slurm", "--quiet"});
  ASSERT_EQ(runCli(from_cli), 0);
  ASSERT_EQ(runCli({"sweep", sweep_file.string(), "-o", (dir / "b").string(), "--emit", "slurm",
                    "--quiet"}),
            0);
  const json ma = readJson(dir / "a" / "sweep.json");
  const json mb = readJson(dir / "b" / "sweep.json");
  for (const char* k : {"case", "base_overrides", "axes", "points"}) EXPECT_EQ(ma[k], mb[k]) << k;
  EXPECT_EQ(mb["sweep_file"], fs::absolute(sweep_file).lexically_normal().string());
  ASSERT_EQ(runCli({"sweep", sweep_file.string(), "-o", (dir / "a").string(), "--emit", "slurm",
                    "--quiet"}),
            0)
      << "the sweep file is not the same sweep as its command line";
  // Default directory: sweeps/<sweep file name> in the current directory.
  const auto cwd = fs::current_path();
  fs::current_path(dir.path());
  const int code = runCli({"sweep", sweep_file.string(), "--emit", "slurm", "--quiet"});
  fs::current_path(cwd);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(fs::exists(dir / "sweeps/fig/sweep.json"));
  EXPECT_NE(readText(dir / "sweeps/fig/sweep.slurm").find("--job-name=icedem-fig"),
            std::string::npos);
}

TEST(Sweep, ShippedSweepFilesAreThePapersStudies) {
  // assets/cases/sweeps/: paper Fig. 6 (thickness 0.4-1.0 m at 1.028 m/s) and Fig. 7
  // (speed 1-3 m/s at 0.6 m), on the demo field and on the full Snow Dragon field.
  const fs::path cases = fs::path(ICEDEM_SOURCE_DIR) / "assets/cases";
  struct Study {
    const char* file;
    const char* case_name;
    const char* vary;
  };
  for (const Study& st :
       {Study{"thickness_demo", "demo", "ice.thickness=0.4,0.6,0.8,1.0"},
        Study{"speed_demo", "demo", "ship.speed=1.0,2.0,3.0"},
        Study{"thickness_snow_dragon", "snow_dragon", "ice.thickness=0.4,0.6,0.8,1.0"},
        Study{"speed_snow_dragon", "snow_dragon", "ship.speed=1.0,1.5,2.0,2.5,3.0"}}) {
    SCOPED_TRACE(st.file);
    const SweepFile sf = loadSweepFile(cases / "sweeps" / (std::string(st.file) + ".toml"));
    EXPECT_EQ(sf.case_file, (cases / (std::string(st.case_name) + ".toml")).lexically_normal());
    EXPECT_TRUE(sf.overrides.empty());
    EXPECT_EQ(axesOf(sf.axes), axesOf(parseVarySpecs({st.vary})));
    // The fixed parameter of each study is the paper's, from the case itself.
    const CaseConfig c = loadCase(sf.case_file, {});
    if (std::string(st.vary).starts_with("ice.thickness")) {
      EXPECT_DOUBLE_EQ(c.ship.speed, 1.028);
    } else {
      EXPECT_DOUBLE_EQ(c.ice.thickness, 0.6);
    }
  }
}

TEST(Sweep, SweepFileErrorsNameFileLineAndKey) {
  ScratchDir dir;
  dir.write("tiny.toml", tinyCase());
  const auto expectError = [&](const std::string& text, const std::vector<std::string>& parts) {
    const auto f = dir.write("bad.toml", text);
    try {
      (void)loadSweepFile(f);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const InputError& e) {
      for (const auto& part : parts) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "missing \"" << part << "\" in:\n"
            << e.what();
      }
    }
  };
  const std::string head = "case = \"tiny.toml\"\n";
  // All problems together, each with its line.
  expectError("cas = \"tiny.toml\"\njobs = -1\n[vary]\n\"ice.thickness\" = 0.5\n",
              {"bad.toml:1:1: unknown key 'cas'", "bad.toml: missing key 'case'",
               "bad.toml:2:8: jobs = -1: expected an integer",
               "bad.toml:4:19: vary.\"ice.thickness\" = 0.5: expected a non-empty array"});
  expectError(
      head + "[vary]\n\"ice.thickness\" = [0.5, 0.6, -1.0]\n",
      {"bad.toml:3:30: vary.\"ice.thickness\"[2]: --set ice.thickness=-1.0", "out of range"});
  expectError(head + "[vary]\n\"ice.thikness\" = [0.5, 0.6]\n",
              {"bad.toml:3:19: vary.\"ice.thikness\"[0]", "did you mean 'ice.thickness'"});
  expectError(head + "[set]\n\"ship.speed\" = \"fast\"\n[vary]\n\"ice.thickness\" = [0.5]\n",
              {"bad.toml:3:16: set.\"ship.speed\"", "expected number >= 0 (m/s), got a string"});
  expectError(head + "[vary]\n\"ship.mesh\" = [\"no_such_hull.obj\"]\n",
              {"bad.toml:3:16: vary.\"ship.mesh\"[0]", "file not found",
               (dir / "no_such_hull.obj").string()});
  expectError(head + "[vary]\n", {"bad.toml:2:1: [vary] is empty"});
  // Through the CLI: exit 2, nothing written.
  const auto f = dir.write("bad.toml", head + "[vary]\n\"ice.thickness\" = [0.5, -0.6]\n");
  EXPECT_EQ(runCli({"sweep", f.string(), "-o", (dir / "sw").string(), "--quiet"}), 2);
  EXPECT_FALSE(fs::exists(dir / "sw"));
}

// --- local runs ------------------------------------------------------------------------

TEST(Sweep, FailedPointIsReportedAndTheOthersComplete) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "sw";
  // ice.width = 1.5 passes the schema but is narrower than the 3.7 m boat: that point's
  // run exits 2 at startup, the other runs to the end.
  const std::vector<std::string> args = {
      "sweep", case_file.string(), "--vary", "ice.width=5,1.5", "-o", out.string(), "-j",
      "2",     "--threads",        "2",      "--no-plot"};
  ASSERT_EQ(icedem(args, dir / "log1.txt"), 1) << readText(dir / "log1.txt");
  const json m = readJson(out / "sweep.json");
  ASSERT_EQ(m["points"].size(), 2u);
  EXPECT_EQ(m["points"][0]["status"], "done");
  EXPECT_EQ(m["points"][0]["exit_code"], 0);
  EXPECT_EQ(m["points"][1]["status"], "failed");
  EXPECT_EQ(m["points"][1]["exit_code"], 2);
  EXPECT_NE(m["points"][1]["error"].get<std::string>().find("ice.width"), std::string::npos)
      << m["points"][1]["error"];
  EXPECT_TRUE(fs::exists(out / "points" / "ice.width=5" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "points" / "ice.width=1.5" / "run.log"));

  const Csv csv = readCsv(out / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.cell(0, "ice.width"), "5");
  EXPECT_EQ(csv.cell(0, "status"), "done");
  const json s = readJson(out / "points" / "ice.width=5" / "summary.json");
  // The table carries the summary's numbers (same shortest round-trip text).
  EXPECT_DOUBLE_EQ(std::stod(csv.cell(0, "mean_resistance")),
                   s["steady"]["mean_resistance"].get<double>());
  EXPECT_DOUBLE_EQ(std::stod(csv.cell(0, "max_force_x")),
                   s["steady"]["max_force"][0].get<double>());
  EXPECT_EQ(std::stol(csv.cell(0, "broken_bonds")), s["fracture"]["broken_bonds"].get<long>());
  EXPECT_EQ(csv.cell(1, "status"), "failed");
  EXPECT_EQ(csv.cell(1, "mean_resistance"), "");
  EXPECT_NE(csv.cell(1, "error").find("ice.width"), std::string::npos);

  // Re-running the same command keeps the done point and retries only the failed one.
  const auto done_time = fs::last_write_time(out / "points" / "ice.width=5" / "summary.json");
  const auto failed_log_time = fs::last_write_time(out / "points" / "ice.width=1.5" / "run.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(icedem(args, dir / "log2.txt"), 1) << readText(dir / "log2.txt");
  EXPECT_EQ(fs::last_write_time(out / "points" / "ice.width=5" / "summary.json"), done_time);
  EXPECT_NE(fs::last_write_time(out / "points" / "ice.width=1.5" / "run.log"), failed_log_time);
  EXPECT_NE(readText(dir / "log2.txt").find("1 of 2 points done"), std::string::npos)
      << readText(dir / "log2.txt");
}

TEST(Sweep, WithoutThreadsTheSweepSplitsWhatTheThreadsZeroRuleGives) {
  // No --threads: the sweep splits the threads a run's `--threads 0` would use (OMP_NUM_THREADS
  // here; else the affinity mask's CPUs), not the machine's core count. 6 over -j 2: 3 each.
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", shortTinyCase());
  const auto out = dir / "sw";
  ASSERT_EQ(icedem({"sweep", case_file.string(), "--vary", "ship.speed=1.5,2", "-o", out.string(),
                    "-j", "2", "--no-plot"},
                   dir / "log.txt", {"OMP_NUM_THREADS=6"}),
            0)
      << readText(dir / "log.txt");
  EXPECT_NE(readText(dir / "log.txt").find("2 at a time with 3 thread(s) each"), std::string::npos)
      << readText(dir / "log.txt");
  for (const char* point : {"ship.speed=1.5", "ship.speed=2"})
    EXPECT_EQ(readJson(out / "points" / point / "summary.json")["threads"], 3) << point;
}

TEST(Sweep, ResumeAfterSigtermRunsOnlyTheMissingPoints) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", shortTinyCase());
  const auto out = dir / "sw";
  const std::vector<std::string> args = {"sweep",     case_file.string(),
                                         "--vary",    "ice.thickness=0.5,0.6",
                                         "--vary",    "ship.speed=1.5,2",
                                         "-o",        out.string(),
                                         "-j",        "1",
                                         "--threads", "1",
                                         "--no-plot"};
  const pid_t pid = start(args, dir / "log1.txt");
  // Stop the sweep once the first point is done (while the second is running). Under ASan a
  // point takes ~20 s alone and more beside other tests on 2 cores.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(testing::kSanitized ? 180 : 60);
  bool first_done = false;
  while (!first_done && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    try {
      first_done = readJson(out / "sweep.json")["points"][0]["status"] == "done";
    } catch (const std::exception&) {
    }
  }
  ASSERT_TRUE(first_done);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(waitExit(pid), 1) << readText(dir / "log1.txt");
  json m = readJson(out / "sweep.json");
  int done = 0;
  std::vector<fs::file_time_type> done_times;
  for (const auto& p : m["points"]) {
    EXPECT_TRUE(p["status"] == "done" || p["status"] == "pending") << p.dump();
    if (p["status"] == "done") {
      ++done;
      done_times.push_back(
          fs::last_write_time(out / "points" / p["name"].get<std::string>() / "summary.json"));
    }
  }
  ASSERT_GE(done, 1);
  ASSERT_LT(done, 4) << "the sweep finished before the signal; nothing left to resume";

  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(icedem(args, dir / "log2.txt"), 0) << readText(dir / "log2.txt");
  const std::string log2 = readText(dir / "log2.txt");
  EXPECT_NE(log2.find(std::to_string(4 - done) + " to run"), std::string::npos) << log2;
  m = readJson(out / "sweep.json");
  std::size_t k = 0;
  for (const auto& p : m["points"]) {
    EXPECT_EQ(p["status"], "done") << p.dump();
    const auto t =
        fs::last_write_time(out / "points" / p["name"].get<std::string>() / "summary.json");
    if (k < done_times.size() && p["index"].get<int>() < done) {
      EXPECT_EQ(t, done_times[k++]) << "a finished point was run again: " << p["name"];
    }
  }
  EXPECT_EQ(readCsv(out / "sweep.csv").rows.size(), 4u);
}

TEST(Sweep, APointStillRunByALiveProcessIsNotStartedTwice) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "sw";
  const std::vector<std::string> args = {
      "sweep",    case_file.string(), "--vary",    "ice.thickness=0.5,0.6",
      "-o",       out.string(),       "--threads", "1",
      "--no-plot"};
  std::vector<std::string> emit = args;
  emit.insert(emit.end(), {"--emit", "slurm"});
  ASSERT_EQ(icedem(emit, dir / "emit.txt"), 0) << readText(dir / "emit.txt");
  // A run left behind by a killed sweep: "running", its pid alive on this host.
  pid_t sleeper = -1;
  {
    std::string prog = "/bin/sleep", secs = "60";
    char* argv[] = {prog.data(), secs.data(), nullptr};
    ASSERT_EQ(posix_spawn(&sleeper, "/bin/sleep", nullptr, nullptr, argv, environ), 0);
  }
  char host[256] = {};
  ASSERT_EQ(gethostname(host, sizeof host - 1), 0);
  json m = readJson(out / "sweep.json");
  m["points"][0]["status"] = "running";
  m["points"][0]["pid"] = sleeper;
  m["points"][0]["host"] = host;
  std::ofstream(out / "sweep.json") << m.dump(2);

  const int code = icedem(args, dir / "log.txt");
  kill(sleeper, SIGKILL);
  waitExit(sleeper);
  EXPECT_EQ(code, 1) << readText(dir / "log.txt");
  EXPECT_NE(readText(dir / "log.txt").find("still being run by process"), std::string::npos)
      << readText(dir / "log.txt");
  m = readJson(out / "sweep.json");
  EXPECT_EQ(m["points"][0]["status"], "running");
  EXPECT_EQ(m["points"][1]["status"], "done");
  EXPECT_FALSE(fs::exists(out / "points" / "ice.thickness=0.5" / "summary.json"));
}

// --- Slurm and --collect ---------------------------------------------------------------

TEST(Sweep, SlurmScriptAndOneArrayTaskThenCollect) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "sw";
  ASSERT_EQ(icedem({"sweep", case_file.string(), "--vary", "ice.thickness=0.5,0.6,0.7", "--vary",
                    "ship.speed=1.5,2", "-o", out.string(), "--emit", "slurm", "--max-parallel",
                    "2", "--threads", "2"},
                   dir / "emit.txt"),
            0)
      << readText(dir / "emit.txt");
  const std::string script = readText(out / "sweep.slurm");
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=0-5%2\n"), std::string::npos) << script;
  // The point's thread count (--threads) is the array task's CPUs.
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << script;
  EXPECT_NE(script.find("SLURM_CPUS_PER_TASK"), std::string::npos) << script;
  EXPECT_NE(script.find(std::string("'") + ICEDEM_BINARY + "' sweep --run-point '" +
                        fs::absolute(out).string() + "'"),
            std::string::npos)
      << script;
  json m = readJson(out / "sweep.json");
  ASSERT_EQ(m["points"].size(), 6u);
  for (const auto& p : m["points"]) EXPECT_EQ(p["status"], "pending");
  EXPECT_FALSE(fs::exists(out / "points" / m["points"][3]["name"].get<std::string>()));

  // A simulated array task: the script itself, as Slurm would start task 3.
  {
    const auto log = dir / "task.txt";
    const std::string cmd = "SLURM_ARRAY_TASK_ID=3 SLURM_CPUS_PER_TASK=2 bash '" +
                            (out / "sweep.slurm").string() + "' > '" + log.string() + "' 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(log);
  }
  for (const auto& p : m["points"]) {
    const auto pd = out / "points" / p["name"].get<std::string>();
    EXPECT_EQ(fs::exists(pd / "summary.json"), p["index"] == 3) << p["name"];
  }
  const auto pd3 = out / "points" / m["points"][3]["name"].get<std::string>();
  EXPECT_EQ(readJson(pd3 / "point.json")["status"], "done");
  EXPECT_EQ(readJson(pd3 / "summary.json")["threads"], 2);  // SLURM_CPUS_PER_TASK
  EXPECT_EQ(m["points"][3]["name"], "ice.thickness=0.6_ship.speed=2");

  // --collect on the partial sweep: one done row with numbers, five pending without.
  ASSERT_EQ(runCli({"sweep", "--collect", out.string(), "--quiet"}), 0);
  m = readJson(out / "sweep.json");
  const Csv csv = readCsv(out / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 6u);
  for (std::size_t r = 0; r < 6; ++r) {
    EXPECT_EQ(m["points"][r]["status"], r == 3 ? "done" : "pending");
    EXPECT_EQ(csv.cell(r, "status"), r == 3 ? "done" : "pending");
    EXPECT_EQ(csv.cell(r, "mean_resistance").empty(), r != 3);
  }
  EXPECT_EQ(csv.cell(3, "ice.thickness"), "0.6");
  EXPECT_EQ(csv.cell(3, "ship.speed"), "2");
  EXPECT_NE(csv.cell(3, "lindqvist"), "");
  // --collect also drew the plots, one per varied key (scripts/plot_sweep.py).
  if (fs::exists("/usr/bin/python3")) {
    EXPECT_GT(fs::file_size(out / "plots" / "resistance_vs_ice.thickness.png"), 1000u)
        << readText(out / "plot.log");
    EXPECT_GT(fs::file_size(out / "plots" / "resistance_vs_ship.speed.png"), 1000u)
        << readText(out / "plot.log");
  }

  // --collect of a directory without a manifest is bad input.
  EXPECT_EQ(runCli({"sweep", "--collect", (dir / "nothing").string(), "--quiet"}), 2);
}

TEST(Sweep, SlurmCpusPerTaskIsThePointsThreadCount) {
  // --cpus-per-task, else --threads, else the largest solver.threads of the points, else 1.
  EXPECT_EQ(slurmCpusPerTask(0, 0, 0), 1);
  EXPECT_EQ(slurmCpusPerTask(0, 0, 6), 6);
  EXPECT_EQ(slurmCpusPerTask(0, 3, 6), 3);
  EXPECT_EQ(slurmCpusPerTask(4, 0, 6), 4);
  EXPECT_EQ(slurmCpusPerTask(4, 4, 6), 4);
  EXPECT_THROW(slurmCpusPerTask(4, 2, 0), InputError);

  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto cpus = [&](std::vector<std::string> extra) -> std::string {
    const auto out = dir / ("sw" + std::to_string(std::random_device{}()));
    std::vector<std::string> args = {
        "sweep",  case_file.string(), "--vary", "ice.thickness=0.5,0.6",
        "-o",     out.string(),       "--emit", "slurm",
        "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    if (runCli(args) != 0) return "exit != 0";
    const std::string script = readText(out / "sweep.slurm");
    const auto p = script.find("#SBATCH --cpus-per-task=");
    return p == std::string::npos ? "none" : script.substr(p + 24, script.find('\n', p) - p - 24);
  };
  EXPECT_EQ(cpus({}), "1");
  EXPECT_EQ(cpus({"--threads", "3"}), "3");
  EXPECT_EQ(cpus({"--cpus-per-task", "5"}), "5");
  EXPECT_EQ(cpus({"--set", "solver.threads=6"}), "6");
  EXPECT_EQ(cpus({"--set", "solver.threads=6", "--threads", "2"}), "2");
  // A varied solver.threads: the largest, so that no point has fewer CPUs than it asks for.
  EXPECT_EQ(cpus({"--vary", "solver.threads=2,8"}), "8");
  // Disagreeing options: exit 2 before anything is written.
  const auto out = dir / "conflict";
  EXPECT_EQ(runCli({"sweep", case_file.string(), "--vary", "ice.thickness=0.5", "-o", out.string(),
                    "--emit", "slurm", "--cpus-per-task", "2", "--threads", "4", "--quiet"}),
            2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, ADifferentSweepInTheSameDirectoryIsRefused) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "sw";
  ASSERT_EQ(runCli({"sweep", case_file.string(), "--vary", "ice.thickness=0.5,0.6", "-o",
                    out.string(), "--emit", "slurm", "--quiet"}),
            0);
  EXPECT_EQ(runCli({"sweep", case_file.string(), "--vary", "ice.thickness=0.5,0.7", "-o",
                    out.string(), "--emit", "slurm", "--quiet"}),
            2);
}

}  // namespace
}  // namespace icedem::app
