// Reliability of a run: determinism across thread counts and repeated runs, and
// checkpoint/resume — in process, after SIGTERM and after kill -9 — giving results bitwise
// equal to those of an uninterrupted run.
#include "sim/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <thread>

#include "case/case_schema.hpp"
#include "errors.hpp"
#include "io/h5.hpp"
#include "sim/simulation.hpp"
#include "test_util.hpp"

extern char** environ;

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

/// The tiny case (test_util.hpp) with a soft sheet, ice.young_modulus = 0.46 GPa: these tests
/// check the checkpoint machinery, not the ice, and the default E = 3 GPa would make every run
/// 2.6x as many steps (docs/model.md#time-step). The derivation of the bonds still runs.
std::string tinyCase() {
  std::string text = testing::tinyCase();
  text.insert(text.find("[ice]\n") + 6, "young_modulus = 4.6e8\n");
  return text;
}

/// The tiny case with `travel` metres of travel (default 3 m; 1.5 m in a sanitizer build,
/// ~10x slower), so that it breaks ice and has several load intervals, snapshots and fracture
/// rows.
std::string longerTinyCase(const std::string& output_extra = "",
                           const char* travel = testing::kSanitized ? "1.5" : "3.0") {
  std::string text = tinyCase();
  const auto at = text.find("travel = 1.2");
  text.replace(at, 12, std::string("travel = ") + travel);
  return text + output_extra;
}

/// Every row dataset and snapshot of results.h5, as raw bytes by path (wall-clock free).
std::map<std::string, std::vector<unsigned char>> resultBytes(const fs::path& file) {
  std::map<std::string, std::vector<unsigned char>> out;
  const h5::File f = h5::File::openReadOnly(file);
  const auto add = [&](const std::string& path, bool integral) {
    const h5::Dataset d = f.openDataset(path);
    std::vector<unsigned char> bytes;
    if (integral) {
      const auto v = d.read<std::int64_t>();
      bytes.resize(v.size() * 8);
      if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
    } else {
      const auto v = d.read<double>();
      bytes.resize(v.size() * 8);
      if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
    }
    out[path] = std::move(bytes);
  };
  for (const char* p : {"loads/time", "loads/distance", "loads/force", "loads/moment",
                        "loads/contacts", "fracture/time", "fracture/position"})
    add(p, false);
  for (const char* p : {"fracture/bond", "fracture/mode"}) add(p, true);
  // Local ice pressure: the panel rows (float32, compared after conversion to double) carry
  // the open interval's panel sums across a resume.
  for (const char* p : {"panels/force", "panels/peak_force", "panels/region_force", "panels/time",
                        "hull/pressure", "hull/peak_pressure"})
    if (f.contains(p)) add(p, false);
  if (f.contains("ship")) {  // free motion
    for (const char* p : {"ship/time", "ship/position", "ship/orientation", "ship/velocity",
                          "ship/angular_velocity", "ship/thrust"})
      add(p, false);
  }
  const h5::Group snaps = f.openGroup("snapshots");
  for (const std::string& name : snaps.members()) {
    add("snapshots/" + name + "/position", false);
    add("snapshots/" + name + "/velocity", false);
    add("snapshots/" + name + "/floe", true);
    add("snapshots/" + name + "/contact_force", false);
    add("snapshots/" + name + "/flooded", true);  // the sealed sheet's flood state
    add("bonds/intact/" + name, true);
  }
  return out;
}

/// FNV-1a over every dataset of resultBytes (the whole result in one number).
std::uint64_t resultHash(const fs::path& file) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& [path, bytes] : resultBytes(file)) {
    for (char c : path) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
  return h;
}

void expectSameResults(const fs::path& a, const fs::path& b) {
  const auto ra = resultBytes(a / "results.h5");
  const auto rb = resultBytes(b / "results.h5");
  ASSERT_EQ(ra.size(), rb.size()) << "different dataset/snapshot count";
  for (const auto& [path, bytes] : ra) {
    ASSERT_TRUE(rb.count(path)) << path;
    EXPECT_TRUE(bytes == rb.at(path))
        << path << " differs (" << bytes.size() << " vs " << rb.at(path).size() << " bytes)";
  }
  std::ifstream sa(a / "summary.json"), sb(b / "summary.json");
  nlohmann::json ja = nlohmann::json::parse(sa), jb = nlohmann::json::parse(sb);
  for (auto* j : {&ja, &jb}) {  // wall-clock and location fields
    for (const char* k :
         {"wall_seconds", "particle_steps_per_second", "output_seconds", "output_dir", "threads"})
      j->erase(k);
    // Whether the virtual flexural test ran or came from the calibration cache (", cached")
    // depends on the runs before this one, not on the results.
    if (j->contains("empirical") && (*j)["empirical"].contains("strength_source")) {
      std::string& s = (*j)["empirical"]["strength_source"].get_ref<std::string&>();
      if (const auto at = s.rfind(", cached"); at != std::string::npos) s.erase(at);
    }
  }
  EXPECT_EQ(ja.dump(), jb.dump());
}

RunOutcome runCase(const CaseConfig& c, const fs::path& out, int threads, long stop_after_steps = 0,
                   std::shared_ptr<const Checkpoint> resume = nullptr) {
  RunOptions o;
  o.output_dir = out;
  o.threads = threads;
  o.show_progress = false;
  o.parallel_threshold = 0;  // every loop on every thread, even on a tiny sheet
  o.stop_after_steps = stop_after_steps;
  o.resume = std::move(resume);
  Simulation sim(c, o);
  return sim.run();
}

// Every loop is parallel here (RunOptions::parallel_threshold = 0), so a two-thread step has
// a dozen fork/joins: on a loaded machine each can cost a scheduler slice. 0.6 m of travel
// (35,600 steps of 8.43 µs; the first bond breaks at 0.58 m, 26 by 0.6 m) keeps this test
// short.
TEST(Determinism, LoadsHashIsTheSameForOneAndTwoThreadsAndRepeatedRuns) {
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", tinyCase()), {"ship.travel=0.6"});
  const auto a = runCase(c, dir / "t1a", 1);
  runCase(c, dir / "t1b", 1);
  runCase(c, dir / "t2a", 2);
  runCase(c, dir / "t2b", 2);
  ASSERT_TRUE(a.complete);
  ASSERT_GT(a.summary["fracture"]["broken_bonds"].get<int>(), 0) << "the case must break ice";
  const std::uint64_t h = resultHash(dir / "t1a" / "results.h5");
  EXPECT_EQ(resultHash(dir / "t1b" / "results.h5"), h) << "two runs on one thread differ";
  EXPECT_EQ(resultHash(dir / "t2a" / "results.h5"), h) << "two threads differ from one";
  EXPECT_EQ(resultHash(dir / "t2b" / "results.h5"), h) << "two runs on two threads differ";
  expectSameResults(dir / "t1a", dir / "t2b");
}

// `icedem run` times two loop thresholds on two threads and switches between them
// (split_tuner.hpp): the results are bitwise those of one thread.
TEST(Determinism, TunedSplitGivesTheOneThreadResults) {
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", tinyCase()), {"ship.travel=0.5"});
  runCase(c, dir / "one", 1);
  RunOptions o;
  o.output_dir = dir / "tuned";
  o.threads = 2;
  o.show_progress = false;
  o.tune_split = true;
  Simulation(c, o).run();
  EXPECT_EQ(resultHash(dir / "tuned" / "results.h5"), resultHash(dir / "one" / "results.h5"));
  expectSameResults(dir / "one", dir / "tuned");
}

TEST(Checkpoint, ResumeGivesBitwiseTheUninterruptedRun) {
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", longerTinyCase()), {});
  const auto full = runCase(c, dir / "full", 1);
  ASSERT_TRUE(full.complete);
  // The flood state is part of what must resume: the run floods more than its free edge.
  ASSERT_TRUE(full.summary["sheet"]["sealed_model"].get<bool>());
  ASSERT_GT(full.summary["sheet"]["sealed"].get<long>(), 0);
  const long steps = full.summary["steps"].get<long>();
  // Stop off any output boundary (mid load interval, between snapshots), twice.
  const long first = steps / 3 + 7, second = 2 * steps / 3 + 3;
  const auto part1 = runCase(c, dir / "split", 1, first);
  ASSERT_FALSE(part1.complete);
  ASSERT_TRUE(fs::exists(dir / "split" / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir / "split" / "checkpoint.h5.tmp"));
  auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  EXPECT_EQ(cp->steps, first);
  // Resume on two threads, stop again, resume on one: thread counts may change in between.
  const auto part2 = runCase(c, dir / "split", 2, second, cp);
  ASSERT_FALSE(part2.complete);
  cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  EXPECT_EQ(cp->steps, second);
  const auto part3 = runCase(c, dir / "split", 1, 0, cp);
  ASSERT_TRUE(part3.complete);
  EXPECT_FALSE(fs::exists(dir / "split" / "checkpoint.h5")) << "a finished run keeps no checkpoint";
  expectSameResults(dir / "full", dir / "split");
}

TEST(Checkpoint, ResumeStartsFromTheCopyTheCheckpointKeptOfResults) {
  // HDF5 rewrites a file in place, so a process killed between two flushes can leave
  // results.h5 damaged (a rewritten compressed chunk, reused free space). The checkpoint keeps
  // a copy; the resume must start from it and not from the results.h5 the crash left.
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", longerTinyCase()), {});
  const auto full = runCase(c, dir / "full", 1);
  ASSERT_TRUE(full.complete);
  EXPECT_FALSE(fs::exists(dir / "full" / "checkpoint_results.h5"));
  const long steps = full.summary["steps"].get<long>();
  ASSERT_FALSE(runCase(c, dir / "split", 1, steps / 2 + 5).complete);
  const fs::path results = dir / "split" / "results.h5";
  ASSERT_TRUE(fs::exists(dir / "split" / "checkpoint_results.h5"));
  EXPECT_FALSE(fs::exists(dir / "split" / "checkpoint_results.h5.tmp"));
  {  // zeros over the second half of results.h5: its chunks and metadata there are gone
    const auto size = fs::file_size(results);
    std::fstream f(results, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    const std::vector<char> zeros(size - size / 2, 0);
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  ASSERT_TRUE(runCase(c, dir / "split", 1, 0, cp).complete);
  EXPECT_FALSE(fs::exists(dir / "split" / "checkpoint_results.h5")) << "kept after the end";
  expectSameResults(dir / "full", dir / "split");
}

/// `text` with a free-floating ship (all six DOFs, heading control) under the net thrust of
/// T_B = 20 kN and v_ow = 2 m/s (the tiny case's hull displaces 13.5 t), ending on travel or at
/// `end` seconds.
std::string freeShip(std::string text, const char* end) {
  text.replace(text.find("[ship]\n"), 7,
               "[ship]\nmotion = \"free\"\nthrust.bollard_pull = 2e4\n"
               "thrust.open_water_speed = 2.0\nheading_control = true\n");
  return text + "[time]\nend = " + end + "\n";
}

// A free ship's state (ship/include/icedem/ship/free_motion.hpp) is the motion's own part of the
// checkpoint: a resumed run is bitwise the uninterrupted one, /ship included.
TEST(Checkpoint, FreeShipResumeGivesBitwiseTheUninterruptedRun) {
  ScratchDir dir;
  // 3 m of travel, steady window 1-3 m; in a sanitizer build 1.5 m and 0.5-1.5 m (the free
  // ship's hydrostatics, once per step, make this case ~4x dearer per step than the others).
  const CaseConfig c =
      testing::kSanitized
          ? loadCase(dir.write("tiny.toml", freeShip(longerTinyCase("", "1.5"), "10.0")),
                     {"analysis.steady_start=0.5", "analysis.steady_end=1.5"})
          : loadCase(dir.write("tiny.toml", freeShip(longerTinyCase(), "10.0")),
                     {"analysis.steady_start=1.0", "analysis.steady_end=3.0"});
  const auto full = runCase(c, dir / "full", 1);
  ASSERT_TRUE(full.complete);
  ASSERT_TRUE(full.summary.contains("ship"));
  std::printf("free ship: %s, travel %.3f m in %.3f s\n", full.summary["ship"].dump().c_str(),
              full.summary["travel"].get<double>(), full.summary["simulated_time"].get<double>());
  // Ended on its travel, before time.end.
  EXPECT_GE(full.summary["travel"].get<double>(), c.ship.travel.value());
  const auto& ship = full.summary["ship"];
  ASSERT_GT(ship["samples"].get<int>(), 0);
  EXPECT_GT(ship["mean_speed"].get<double>(), 0.0);
  EXPECT_LE(ship["min_speed"].get<double>(), ship["mean_speed"].get<double>());
  EXPECT_GT(ship["mean_thrust"].get<double>(), 0.0);
  EXPECT_FALSE(ship["stopped"].get<bool>());
  {
    const h5::File f = h5::File::openReadOnly(dir / "full" / "results.h5");
    EXPECT_EQ(f.openDataset("ship/time").rows(), f.openDataset("loads/time").rows());
    EXPECT_EQ(f.openDataset("ship/orientation").cols(), 4u);
  }
  const long steps = full.summary["steps"].get<long>();
  const auto part1 = runCase(c, dir / "split", 1, steps / 2 + 5);
  ASSERT_FALSE(part1.complete);
  auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  const auto part2 = runCase(c, dir / "split", 1, 0, cp);
  ASSERT_TRUE(part2.complete);
  expectSameResults(dir / "full", dir / "split");
}

// The run ends at time.end when that comes before the travel (prescribed motion too).
TEST(Checkpoint, TimeEndStopsARunBeforeItsTravel) {
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", tinyCase()), {"time.end=0.2"});
  const auto r = runCase(c, dir / "out", 1);
  ASSERT_TRUE(r.complete);
  EXPECT_NEAR(r.summary["simulated_time"].get<double>(), 0.2, r.summary["time_step"].get<double>());
  EXPECT_LT(r.summary["travel"].get<double>(), 1.2);
}

TEST(Checkpoint, IntervalWritesWholeCheckpointsAndResumeMatches) {
  ScratchDir dir;
  const CaseConfig c =
      loadCase(dir.write("tiny.toml", longerTinyCase("checkpoint_interval = 0.2\n")), {});
  const auto full = runCase(c, dir / "full", 1);
  // Stop after the third checkpoint (t = 0.6 s) but before the fourth.
  const long stop = static_cast<long>(0.7 / full.summary["time_step"].get<double>());
  runCase(c, dir / "split", 1, stop);
  const auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  EXPECT_EQ(cp->steps, stop) << "a stop writes its own checkpoint";
  EXPECT_NEAR(cp->next_checkpoint, 0.8, 1e-9);
  runCase(c, dir / "split", 1, 0, cp);
  expectSameResults(dir / "full", dir / "split");
}

// output.panel_interval = 3 load intervals: a resume in the middle of a panel interval carries
// its sums, step count and start (checkpoint.hpp), so the split run is bitwise the whole one;
// and each coarse row is the step-weighted mean (and the max of the peaks) of the three load
// rows a run with one panel row per load row writes, with its time in the middle.
TEST(Checkpoint, CoarsePanelRowsResumeBitwiseAndAggregateTheLoadRows) {
  constexpr double coarse_panel_interval = 0.06;  // s: three load intervals of 0.02 s
  ScratchDir dir;
  const CaseConfig fine = loadCase(dir.write("fine.toml", longerTinyCase()), {});
  const CaseConfig coarse = loadCase(
      dir.write("coarse.toml",
                longerTinyCase(fmt::format("panel_interval = {}\n", coarse_panel_interval))),
      {});
  const auto full = runCase(coarse, dir / "full", 1);
  ASSERT_TRUE(full.complete);
  // Stop half way through the panel interval nearest the run's middle.
  const long per = std::lround(coarse_panel_interval / full.summary["time_step"].get<double>());
  const long stop = (full.summary["steps"].get<long>() / 2 / per) * per + per / 2;
  runCase(coarse, dir / "split", 1, stop);
  const auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
  ASSERT_GT(cp->panel_load_rows, 0) << "the stop must fall inside a panel interval";
  runCase(coarse, dir / "split", 1, 0, cp);
  expectSameResults(dir / "full", dir / "split");

  runCase(fine, dir / "fine", 1);
  const h5::File c = h5::File::openReadOnly(dir / "full" / "results.h5");
  const h5::File f = h5::File::openReadOnly(dir / "fine" / "results.h5");
  // /loads/time is the middle of each load interval; the ends follow from it (the run starts
  // at t = 0): e_i = 2 m_i - e_(i-1).
  const auto load_mid = f.openDataset("loads/time").read<double>();
  std::vector<double> load_time(load_mid.size());
  for (std::size_t i = 0; i < load_mid.size(); ++i)
    load_time[i] = 2.0 * load_mid[i] - (i == 0 ? 0.0 : load_time[i - 1]);
  const auto fine_time = f.openDataset("panels/time").read<double>();
  const auto coarse_time = c.openDataset("panels/time").read<double>();
  const h5::Dataset fine_force = f.openDataset("panels/force");
  const std::size_t np = fine_force.cols(), nf = fine_force.rows();
  ASSERT_EQ(fine_time.size(), load_time.size()) << "default: one panel row per load row";
  ASSERT_EQ(coarse_time.size(), (nf + 2) / 3);
  const auto ff = fine_force.read<double>(), fp = f.openDataset("panels/peak_force").read<double>();
  const auto cf = c.openDataset("panels/force").read<double>();
  const auto cpk = c.openDataset("panels/peak_force").read<double>();
  const double dt = full.summary["time_step"].get<double>();
  double largest = 0.0;
  for (double v : ff) largest = std::max(largest, std::abs(v));
  ASSERT_GT(largest, 0.0) << "the hull must load some panel";
  for (std::size_t r = 0; r < coarse_time.size(); ++r) {
    const std::size_t a = 3 * r, b = std::min(nf, a + 3);
    const double t0 = a == 0 ? 0.0 : load_time[a - 1];
    EXPECT_NEAR(coarse_time[r], 0.5 * (t0 + load_time[b - 1]), 1e-12) << "row " << r;
    std::vector<double> w;  // steps in each load row
    for (std::size_t i = a; i < b; ++i)
      w.push_back(std::round((load_time[i] - (i == 0 ? 0.0 : load_time[i - 1])) / dt));
    const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
    for (std::size_t p = 0; p < np; ++p) {
      double mean = 0.0, peak = 0.0;
      for (std::size_t i = a; i < b; ++i) {
        mean += w[i - a] * ff[i * np + p] / wsum;
        peak = std::max(peak, fp[i * np + p]);
      }
      ASSERT_EQ(cpk[r * np + p], peak) << "row " << r << " panel " << p;
      ASSERT_NEAR(cf[r * np + p], mean, 1e-6 * largest) << "row " << r << " panel " << p;
    }
  }
  // /hull: each picture triangle carries its panel's force / area.
  const auto panel = c.openDataset("hull/panel").read<std::uint32_t>();
  const auto area = c.openDataset("panels/area").read<double>();
  const auto pressure = c.openDataset("hull/pressure").read<double>();
  const std::size_t k = panel.size();
  ASSERT_EQ(pressure.size(), coarse_time.size() * k);
  for (std::size_t r = 0; r < coarse_time.size(); ++r)
    for (std::size_t t = 0; t < k; ++t)
      ASSERT_NEAR(pressure[r * k + t], cf[r * np + panel[t]] / area[panel[t]],
                  1e-6 * largest / area[panel[t]]);
  EXPECT_TRUE(fs::exists(dir / "full" / "hull.xmf"));
}

// With solver.sleeping the checkpoint also holds the sleep state and the last step's pair
// loads the wake checks read (checkpoint.hpp /sleep); without them a resumed run would wake
// other spheres than the uninterrupted one.
TEST(Checkpoint, ResumeWithSleepingIceGivesBitwiseTheUninterruptedRun) {
  ScratchDir dir;
  const CaseConfig c = loadCase(
      dir.write(
          "tiny.toml",
          longerTinyCase(
              "",
              "3.0")),  // 2 m: nothing sleeps
                        // The lattice (a machinery test): on the random packing no stop of this
                        // tiny case caught a sphere asleep, and its 3x steps made the test 5 min.
      {"solver.sleeping=true", "solver.sleep_time=0.01", "solver.wake_distance=0.0",
       "ice.packing=hexagonal"});
  const auto full = runCase(c, dir / "full", 1);
  ASSERT_TRUE(full.complete);
  const auto& sleeping = full.summary["sleeping"];
  ASSERT_GT(sleeping["sleeps"].get<long>(), 0) << "nothing fell asleep: the test tests nothing";
  ASSERT_GT(sleeping["wakes"].get<long>(), 0) << "nothing was woken";
  const long steps = full.summary["steps"].get<long>();
  // A stop at which some spheres are asleep (the far end of the sheet is wake-free ice).
  long first = 0;
  std::shared_ptr<Checkpoint> cp;
  for (const long at : {3 * steps / 4 + 5, steps / 2 + 5, 7 * steps / 8 + 5}) {
    fs::remove_all(dir / "split");
    runCase(c, dir / "split", 2, at);
    cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "split"));
    ASSERT_TRUE(cp->sleeping);
    const auto awake = std::count(cp->sleep.awake.begin(), cp->sleep.awake.end(), 1);
    std::printf("[measured] stop at step %ld of %ld: %ld of %zu spheres awake\n", at, steps,
                static_cast<long>(awake), cp->sleep.awake.size());
    if (awake < static_cast<long>(cp->sleep.awake.size())) {
      first = at;
      break;
    }
  }
  ASSERT_GT(first, 0) << "no stop caught a sphere asleep: the test would test nothing";
  // A checkpoint with a sleep state does not resume a case without sleeping (refused before
  // anything in the run directory is touched).
  const CaseConfig awake =
      loadCase(dir.write("tiny.toml", longerTinyCase("", "3.0")), {"ice.packing=hexagonal"});
  EXPECT_THROW(runCase(awake, dir / "split", 1, 0, cp), InputError);

  const auto rest = runCase(c, dir / "split", 1, 0, cp);
  ASSERT_TRUE(rest.complete);
  expectSameResults(dir / "full", dir / "split");  // incl. summary sleeping.*
}

TEST(Checkpoint, MismatchedOrMissingCheckpointIsAnInputError) {
  ScratchDir dir;
  EXPECT_THROW(readCheckpoint(dir / "nowhere"), InputError);
  dir.write("junk/checkpoint.h5", "not hdf5");
  try {
    readCheckpoint(dir / "junk");
    FAIL() << "junk accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.h5"), std::string::npos) << e.what();
  }
  // A checkpoint of another sheet (other thickness) is refused, naming the mismatch.
  const CaseConfig c = loadCase(dir.write("tiny.toml", longerTinyCase()), {});
  runCase(c, dir / "run", 1, 50);
  auto cp = std::make_shared<Checkpoint>(readCheckpoint(dir / "run"));
  const CaseConfig other = loadCase(dir.write("tiny.toml", longerTinyCase()), {"ice.length=6.0"});
  try {
    runCase(other, dir / "run", 1, 0, cp);
    FAIL() << "a checkpoint of another sheet was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particles"), std::string::npos) << e.what();
  }
}

// ---- the CLI process: SIGTERM and kill -9 ----

/// Starts icedem with `args`, stderr to `log`, stdout to `out` (default: discarded).
pid_t spawn(std::vector<std::string> args, const fs::path& log, const fs::path& out = "/dev/null") {
  args.insert(args.begin(), ICEDEM_BINARY);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, ICEDEM_BINARY, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0);
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Waits up to `seconds` until `file` exists; true when it does.
bool waitFor(const fs::path& file, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(file)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return fs::exists(file);
}

/// A run long enough (many seconds) to be interrupted: 8 m of travel at 2 m/s.
std::string interruptibleCase() {
  std::string text = tinyCase();
  // Long enough in wall time for kills at random moments between checkpoints; ASan builds
  // are ~4x slower, so a shorter run lasts as long there.
  text.replace(text.find("travel = 1.2"), 12,
               testing::kSanitized ? "travel = 1.5" : "travel = 7.0");
  return text + "checkpoint_interval = 0.25\n";
}

TEST(CheckpointCli, SigtermWritesACheckpointAndResumeCompletesBitwise) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", interruptibleCase());
  ASSERT_EQ(waitExit(spawn({"run", case_file.string(), "-o", (dir / "full").string(), "--quiet"},
                           dir / "full.log")),
            0)
      << slurp(dir / "full.log");
  const pid_t pid =
      spawn({"run", case_file.string(), "-o", (dir / "cut").string(), "--quiet"}, dir / "cut.log");
  ASSERT_TRUE(waitFor(dir / "cut" / "checkpoint.h5", 60.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // mid-way to the next one
  kill(pid, SIGTERM);
  ASSERT_EQ(waitExit(pid), 0) << slurp(dir / "cut.log");
  ASSERT_TRUE(fs::exists(dir / "cut" / "checkpoint.h5")) << slurp(dir / "cut.log");
  EXPECT_NE(slurp(dir / "cut.log").find("--resume"), std::string::npos) << slurp(dir / "cut.log");
  ASSERT_EQ(
      waitExit(spawn({"run", "--resume", (dir / "cut").string(), "--quiet"}, dir / "resume.log")),
      0)
      << slurp(dir / "resume.log");
  expectSameResults(dir / "full", dir / "cut");
}

void killNineTwiceThenResume(const std::string& case_text) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", case_text);
  ASSERT_EQ(waitExit(spawn({"run", case_file.string(), "-o", (dir / "full").string(), "--quiet"},
                           dir / "full.log")),
            0);
  const double full_wall =
      nlohmann::json::parse(slurp(dir / "full" / "summary.json"))["wall_seconds"].get<double>();
  std::mt19937 rng(12345);  // the moments vary with the machine's speed anyway
  const fs::path out = dir / "killed";
  // Kill twice at random moments after the first checkpoint, resuming in between.
  std::vector<std::string> args = {"run", case_file.string(), "-o", out.string(), "--quiet"};
  for (int round = 0; round < 2; ++round) {
    const pid_t pid = spawn(args, dir / "killed.log");
    ASSERT_TRUE(waitFor(out / "checkpoint.h5", 60.0)) << slurp(dir / "killed.log");
    const double delay = std::uniform_real_distribution<double>(0.0, 0.4)(rng) * full_wall;
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    kill(pid, SIGKILL);
    const int code = waitExit(pid);
    if (code != 128 + SIGKILL) break;  // it finished first: nothing left to resume

    // The copy the checkpoint kept of results.h5 opens (here and with h5py) and holds every
    // load row up to the checkpoint. (results.h5 itself may be damaged: HDF5 rewrites it in
    // place between flushes; the resume starts from the copy.)
    const auto cp = readCheckpoint(out);
    const fs::path copy = out / "checkpoint_results.h5";
    {
      const h5::File f = h5::File::openReadOnly(copy);
      EXPECT_GE(f.openDataset("loads/time").rows(), cp.cursor.load_rows);
      EXPECT_GE(f.openGroup("snapshots").members().size(), cp.cursor.snapshots);
    }
    const std::string py =
        "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1],'r'); "
        "assert f['loads/force'].shape[0] >= " +
        std::to_string(cp.cursor.load_rows) + "\" " + copy.string();
    EXPECT_EQ(std::system(py.c_str()), 0) << "h5py cannot open the checkpoint's copy";
    // Half-written ones may be left.
    std::filesystem::remove(out / "checkpoint.h5.tmp");
    std::filesystem::remove(out / "checkpoint_results.h5.tmp");
    args = {"run", "--resume", out.string(), "--quiet"};
  }
  if (fs::exists(out / "checkpoint.h5")) {
    ASSERT_EQ(waitExit(spawn({"run", "--resume", out.string(), "--quiet"}, dir / "resume.log")), 0)
        << slurp(dir / "resume.log");
  }
  expectSameResults(dir / "full", out);
}

TEST(CheckpointCli, KillNineAtRandomMomentsThenResumeCompletesBitwise) {
  killNineTwiceThenResume(interruptibleCase());
}

TEST(CheckpointCli, FreeShipKillNineAtRandomMomentsThenResumeCompletesBitwise) {
  // Ends on time.end (4 s, about 190,000 steps; 1.5 s in a sanitizer build) before its travel.
  killNineTwiceThenResume(freeShip(interruptibleCase(), testing::kSanitized ? "1.5" : "4.0"));
}

TEST(CheckpointCli, ResumeArgumentErrors) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  EXPECT_EQ(waitExit(spawn({"run", "--resume", (dir / "none").string()}, dir / "a.log")), 2);
  EXPECT_NE(slurp(dir / "a.log").find("checkpoint.h5"), std::string::npos) << slurp(dir / "a.log");
  EXPECT_EQ(
      waitExit(spawn({"run", case_file.string(), "--resume", dir.path().string()}, dir / "b.log")),
      2);
  EXPECT_NE(slurp(dir / "b.log").find("--resume"), std::string::npos) << slurp(dir / "b.log");
  EXPECT_EQ(waitExit(spawn({"run"}, dir / "c.log")), 2);

  // A checkpoint without the results.h5 it continues: an input error naming that file.
  runCase(loadCase(case_file, {}), dir / "run", 1, 20);
  fs::create_directories(dir / "lone");
  fs::copy_file(dir / "run" / "checkpoint.h5", dir / "lone" / "checkpoint.h5");
  EXPECT_EQ(waitExit(spawn({"run", "--resume", (dir / "lone").string()}, dir / "d.log")), 2);
  EXPECT_NE(slurp(dir / "d.log").find((dir / "lone" / "results.h5").string() + " is missing"),
            std::string::npos)
      << slurp(dir / "d.log");
}

}  // namespace
}  // namespace icedem::app

namespace icedem::app {
namespace {

TEST(CheckpointCli, BenchFromACheckpointStartsThereAndLeavesTheRunAlone) {
  ScratchDir dir;
  const CaseConfig c = loadCase(dir.write("tiny.toml", tinyCase()), {});
  runCase(c, dir / "run", 1, 4000);  // stopped: checkpoint at step 4000, hull in the ice
  const auto before = fs::last_write_time(dir / "run" / "results.h5");
  const auto kept_before = fs::last_write_time(dir / "run" / "checkpoint_results.h5");
  const auto log = dir / "bench.json";
  ASSERT_EQ(waitExit(spawn({"bench", "--from", (dir / "run").string(), "--steps", "50", "--warmup",
                            "0", "--json"},
                           dir / "bench.log", log)),
            0)
      << slurp(dir / "bench.log");
  const auto j = nlohmann::json::parse(slurp(log));
  EXPECT_EQ(j["start"], "checkpoint");
  const double dt = j["time_step"].get<double>();
  EXPECT_NEAR(j["simulated_time"].get<double>(), 4050 * dt, 1e-9);
  EXPECT_GT(j["particle_steps_per_second"].get<double>(), 0.0);
  for (const char* kernel :
       {"bonds", "water", "integration"}) {  // the packs' width: 4, or 8 with AVX-512
    const int lanes = j["simd_lanes"][kernel].get<int>();
    EXPECT_TRUE(lanes == 4 || lanes == 8) << kernel << ": " << lanes;
  }
  EXPECT_TRUE(fs::exists(dir / "run" / "checkpoint.h5"));
  EXPECT_EQ(fs::last_write_time(dir / "run" / "results.h5"), before) << "bench modified the run";
  // It starts from the checkpoint's copy of results.h5, as a resume does (no warning that the
  // copy is missing), and leaves that copy alone too.
  EXPECT_EQ(slurp(dir / "bench.log").find("as it was left"), std::string::npos)
      << slurp(dir / "bench.log");
  EXPECT_EQ(fs::last_write_time(dir / "run" / "checkpoint_results.h5"), kept_before);

  // The sleeping keys may be set (an all-awake checkpoint resumes with sleeping on); other
  // keys are refused (exit 2).
  const auto sleep_log = dir / "sleep.json";
  ASSERT_EQ(
      waitExit(spawn({"bench", "--from", (dir / "run").string(), "--steps", "20", "--warmup", "0",
                      "--json", "--set", "solver.sleeping=true", "--set", "solver.sleep_time=0.01"},
                     dir / "sleep.log", sleep_log)),
      0)
      << slurp(dir / "sleep.log");
  EXPECT_TRUE(nlohmann::json::parse(slurp(sleep_log)).contains("sleeping"));
  EXPECT_EQ(waitExit(spawn({"bench", "--from", (dir / "run").string(), "--steps", "5", "--set",
                            "ice.thickness=1"},
                           dir / "refused.log")),
            2);
  EXPECT_NE(slurp(dir / "refused.log").find("only the sleeping keys"), std::string::npos)
      << slurp(dir / "refused.log");

  // A checkpoint copied without its run's results.h5: a clear input error (exit 2) that
  // names the missing file, and no scratch directory left behind.
  fs::create_directories(dir / "lone");
  fs::copy_file(dir / "run" / "checkpoint.h5", dir / "lone" / "checkpoint.h5");
  const auto lone_log = dir / "lone.log";
  const pid_t pid = spawn({"bench", "--from", (dir / "lone").string(), "--steps", "5"}, lone_log);
  EXPECT_EQ(waitExit(pid), 2);
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / ("icedem-bench-" + std::to_string(pid))));
  const std::string text = slurp(lone_log);
  EXPECT_NE(text.find((dir / "lone" / "results.h5").string() + " is missing"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("filesystem error"), std::string::npos) << text;
}

}  // namespace
}  // namespace icedem::app
