// `icedem run` end to end on tiny cases: the output contract (README.md#output-dir), input errors
// (exit 2), the divergence guard (exit 3) and a clean stop on SIGTERM.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli/cli.hpp"
#include "icedem/ice/solver.hpp"
#include "sim/simulation.hpp"
#include "test_util.hpp"
#include "version.hpp"

extern char** environ;

namespace icedem::app {
namespace {

using testing::ScratchDir;
using testing::tinyCase;

int run(std::vector<std::string> args) {
  std::vector<char*> argv;
  std::string program = "icedem";
  argv.push_back(program.data());
  for (auto& a : args) argv.push_back(a.data());
  return runCli(static_cast<int>(argv.size()), argv.data());
}

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::vector<hsize_t> shape(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0) return {};
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(s));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

bool hasAttribute(hid_t obj, const char* name) {
  return H5Aexists(obj, name) > 0;
}

TEST(Run, OutputContract) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "out";
  ASSERT_EQ(run({"run", case_file.string(), "-o", out.string(), "--quiet", "--threads", "2"}), 0);

  // summary.json: every documented key (docs/model.md#outputs), SI units.
  const auto s = readJson(out / "summary.json");
  for (const char* k : {"particles", "bonds", "time_step", "steps", "simulated_time",
                        "wall_seconds", "particle_steps_per_second", "threads", "steady",
                        "fracture", "floes", "ice", "empirical", "hull", "notes"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  for (const char* k : {"start_distance", "end_distance", "mean_force", "max_force", "std_force",
                        "mean_resistance", "max_resistance"}) {
    EXPECT_TRUE(s["steady"].contains(k)) << k;
  }
  for (const char* k : {"broken_bonds", "tensile", "shear"}) EXPECT_TRUE(s["fracture"].contains(k));
  for (const char* k : {"count", "sizes_histogram", "mean_area", "max_area", "total_area",
                        "area_weighted_mean_area"}) {
    EXPECT_TRUE(s["floes"].contains(k)) << k;
  }
  for (const char* k : {"edges", "counts", "areas"}) {
    EXPECT_TRUE(s["floes"]["sizes_histogram"].contains(k)) << k;
  }
  EXPECT_TRUE(s["sleeping"]["field_outside_wake_region"].is_null());  // sleeping off
  {
    // The histogram accounts for every broken floe and all of their area.
    const auto& h = s["floes"]["sizes_histogram"];
    std::uint64_t floes = 0;
    double area = 0.0;
    for (const auto& c : h["counts"]) floes += c.get<std::uint64_t>();
    for (const auto& a : h["areas"]) area += a.get<double>();
    EXPECT_EQ(h["counts"].size(), h["areas"].size());
    EXPECT_EQ(floes, s["floes"]["count"].get<std::uint64_t>());
    EXPECT_NEAR(area, s["floes"]["total_area"].get<double>(),
                1e-9 * s["floes"]["total_area"].get<double>());
    EXPECT_GE(s["floes"]["area_weighted_mean_area"].get<double>(),
              s["floes"]["mean_area"].get<double>());
  }
  for (const char* k : {"lindqvist", "riska", "flexural_strength", "young_modulus"}) {
    EXPECT_TRUE(s["empirical"].contains(k)) << k;
  }
  for (const char* k : {"length_waterline", "beam_waterline", "depth", "draught",
                        "displacement_volume", "displacement_mass", "waterplane_area", "bow_length",
                        "parallel_midbody_length", "stem_angle_deg", "entrance_angle_deg",
                        "flare_angle_deg", "triangles", "vertices", "closed"}) {
    EXPECT_TRUE(s["hull"].contains(k)) << k;
  }
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["threads"].get<int>(), 2);
  // The code version, as in results.h5 (the brief: output files record the code version).
  EXPECT_EQ(s["git_commit"].get<std::string>(), std::string(git_commit));
  EXPECT_EQ(s["icedem_version"].get<std::string>(), std::string(icedem_version));
  EXPECT_FALSE(s["git_commit"].get<std::string>().empty());
  const double dt = s["time_step"].get<double>();
  // The default random packing: the bond dashpot limit (docs/model.md#random-packing-time-step)
  // sets dt, 8.4 us for this sheet (the lattice's bond spring gives 18 us).
  EXPECT_GT(dt, 3e-6);
  EXPECT_LT(dt, 1e-4);
  EXPECT_EQ(s["time_step_spring"].get<std::string>(), "bond dashpot");
  // The sheet's modulus and strength (docs/model.md#outputs "ice"): the default target E = 3 GPa
  // reached by the derived bonds, no σ_f target (the bond strengths as given).
  for (const char* k :
       {"young_modulus", "flexural_strength", "achieved_young_modulus",
        "achieved_flexural_strength", "bond_young_modulus", "bond_tensile_strength", "packing"}) {
    EXPECT_TRUE(s["ice"].contains(k)) << k;
  }
  EXPECT_EQ(s["ice"]["young_modulus"].get<double>(), 3e9);
  EXPECT_TRUE(s["ice"]["flexural_strength"].is_null());
  EXPECT_NEAR(s["ice"]["achieved_young_modulus"].get<double>() / 3e9, 1.0, 0.02);
  EXPECT_EQ(s["ice"]["bond_tensile_strength"].get<double>(), 1.2e6);
  EXPECT_EQ(s["ice"]["packing"].get<std::string>(), "random");  // the case default
  // The empirical formulas use the same sheet's E and σ_f.
  EXPECT_EQ(s["empirical"]["young_modulus"], s["ice"]["achieved_young_modulus"]);
  EXPECT_EQ(s["empirical"]["flexural_strength"], s["ice"]["achieved_flexural_strength"]);
  EXPECT_NEAR(s["simulated_time"].get<double>(), 1.2 / 2.0, dt);
  EXPECT_EQ(s["fracture"]["broken_bonds"].get<int>(),
            s["fracture"]["tensile"].get<int>() + s["fracture"]["shear"].get<int>());
  EXPECT_NEAR(s["hull"]["draught"].get<double>(), 0.7, 1e-9);

  // results.h5: datasets and shapes of README.md#output-dir.
  hid_t f = H5Fopen((out / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* a : {"case_toml", "icedem_version", "git_commit"})
    EXPECT_TRUE(hasAttribute(f, a)) << a;
  const auto n = shape(f, "/loads/time");
  ASSERT_EQ(n.size(), 1u);
  // 0.6 s at 0.02 s per row.
  EXPECT_NEAR(static_cast<double>(n[0]), 30.0, 1.0);
  EXPECT_EQ(shape(f, "/loads/distance"), n);
  EXPECT_EQ(shape(f, "/loads/contacts"), n);
  EXPECT_EQ(shape(f, "/loads/force"), (std::vector<hsize_t>{n[0], 3}));
  EXPECT_EQ(shape(f, "/loads/moment"), (std::vector<hsize_t>{n[0], 3}));
  const auto particles = s["particles"].get<hsize_t>();
  EXPECT_EQ(shape(f, "/snapshots/000000/position"), (std::vector<hsize_t>{particles, 3}));
  EXPECT_EQ(shape(f, "/snapshots/000000/velocity"), (std::vector<hsize_t>{particles, 3}));
  EXPECT_EQ(shape(f, "/snapshots/000000/radius"), (std::vector<hsize_t>{particles}));
  EXPECT_EQ(shape(f, "/snapshots/000000/floe"), (std::vector<hsize_t>{particles}));
  EXPECT_EQ(shape(f, "/bonds/pairs"), (std::vector<hsize_t>{s["bonds"].get<hsize_t>(), 2}));
  const auto breaks = shape(f, "/fracture/time");
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_EQ(breaks[0], s["fracture"]["broken_bonds"].get<hsize_t>());
  H5Fclose(f);
  EXPECT_TRUE(std::filesystem::exists(out / "results.xmf"));
}

TEST(Run, TimeStepAboveTheLimitIsRefused) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase("[time]\nstep = 1e-3\n"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"run", case_file.string(), "-o", (dir / "out").string()}), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("time.step"), std::string::npos) << err;
  EXPECT_NE(err.find("allow_unstable"), std::string::npos) << err;
  // Refused after the sheet was generated: no empty output directory is left behind ...
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  // ... but a directory that was there before stays, with what it holds.
  dir.write("kept/notes.txt", "mine");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"run", case_file.string(), "-o", (dir / "kept").string()}), 2);
  ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(std::filesystem::exists(dir / "kept" / "notes.txt"));
}

TEST(Run, ShipWiderThanTheIceIsRefusedWhileASideEdgeIsHeld) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  for (const char* edges : {"boundary.edges=port,starboard,far", "boundary.edges=starboard"}) {
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(run({"run", case_file.string(), "-o", (dir / "out").string(), "--set",
                   "ice.width=1.5", "--set", edges}),
              2);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("ship beam at the waterline"), std::string::npos) << err;
    EXPECT_NE(err.find("ice.width = 1.50 m"), std::string::npos) << err;
    EXPECT_NE(err.find("free both side edges"), std::string::npos) << err;
  }
}

TEST(Run, ShipWiderThanTheIceRunsWhenBothSideEdgesAreFree) {
  // A 2-D test (a ramp, a tank): the 2.06 m hull in a 1.5 m strip held only at its far end.
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto out = dir / "out";
  ASSERT_EQ(run({"run", case_file.string(), "-o", out.string(), "--quiet", "--set", "ice.width=1.5",
                 "--set", "boundary.edges=far", "--set", "ship.travel=0.5"}),
            0);
  const auto s = readJson(out / "summary.json");
  EXPECT_GT(s["hull"]["beam_waterline"].get<double>(), 1.5);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_GT(s["particles"].get<int>(), 0);
}

// The plan-view share of the field [0, L] x [-B/2, B/2] outside the hull's box grown by d, by
// hand: the mid-size case's 75 m x 40 m field and its 43.9 m x 6.75 m hull box.
TEST(Run, FieldShareOutsideTheWakeRegionIsThePlanAreaLeftOver) {
  ice::Aabb hull;
  hull.lo = {-44.4, -3.375, -2.25};
  hull.hi = {-0.5, 3.375, 3.0};
  // d = 31.6 m: x in [0, 31.1] of 75 m, the whole 40 m width.
  EXPECT_NEAR(fieldShareOutsideWakeRegion(75.0, 40.0, hull, 31.6), 1.0 - 31.1 / 75.0, 1e-12);
  // d = 1 m: x in [0, 0.5], y in [-4.375, 4.375].
  EXPECT_NEAR(fieldShareOutsideWakeRegion(75.0, 40.0, hull, 1.0), 1.0 - 0.5 * 8.75 / 3000.0, 1e-12);
  // d = 0: the box ends before the ice edge.
  EXPECT_EQ(fieldShareOutsideWakeRegion(75.0, 40.0, hull, 0.0), 1.0);
  // The stem 74.3 m on: [29.9 - 31.6, 73.8 + 31.6] covers the 75 m.
  hull.lo.x() += 74.3;
  hull.hi.x() += 74.3;
  EXPECT_EQ(fieldShareOutsideWakeRegion(75.0, 40.0, hull, 31.6), 0.0);
  // d = 6.625 m: y in [-10, 10], x in [23.275, 75].
  EXPECT_NEAR(fieldShareOutsideWakeRegion(75.0, 40.0, hull, 6.625), 1.0 - 51.725 * 20.0 / 3000.0,
              1e-12);
}

// summary.json sleeping.field_outside_wake_region: the share at the start, at the end of the
// travel and its mean over it; all 0 (and a warning) when the region covers a small field
// throughout, as the derived wake distance (π l, tens of metres for 0.6 m ice) does on the tiny
// case and on the demo.
TEST(Run, SummaryReportsTheFieldShareTheWakeRegionLeavesToSleep) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase());
  const auto covered = dir / "covered";
  ASSERT_EQ(run({"run", case_file.string(), "-o", covered.string(), "--quiet", "--set",
                 "solver.sleeping=true", "--set", "ship.travel=0.3"}),
            0);
  const auto a = readJson(covered / "summary.json")["sleeping"]["field_outside_wake_region"];
  EXPECT_EQ(a["start"].get<double>(), 0.0);
  EXPECT_EQ(a["end"].get<double>(), 0.0);
  EXPECT_EQ(a["travel_mean"].get<double>(), 0.0);
  // 0.5 m: the hull's box (2.06 m beam) grown to about 3 m of the 5 m width, and reaching less
  // than a metre into the 8 m field. Along the travel the share falls linearly (the box's end
  // moves into the field, its width stays), so its mean is the mean of the two ends.
  const auto small = dir / "small";
  ASSERT_EQ(run({"run", case_file.string(), "-o", small.string(), "--quiet", "--set",
                 "solver.sleeping=true", "--set", "solver.wake_distance=0.5", "--set",
                 "ship.travel=0.3"}),
            0);
  const auto b = readJson(small / "summary.json")["sleeping"]["field_outside_wake_region"];
  const double start = b["start"].get<double>(), end = b["end"].get<double>();
  EXPECT_LT(start, 1.0);
  EXPECT_GT(start, end);  // the hull 0.3 m further in
  EXPECT_GT(end, 0.5);
  EXPECT_NEAR(b["travel_mean"].get<double>(), 0.5 * (start + end), 1e-12);
}

TEST(Run, DivergenceStopsWithExitThreeAndKeepsResults) {
  ScratchDir dir;
  // Ten times the stable step, explicitly allowed: the explicit scheme blows up.
  const auto case_file =
      dir.write("tiny.toml", tinyCase("[time]\nstep = 1.5e-3\nallow_unstable = true\n"));
  const auto out = dir / "out";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"run", case_file.string(), "-o", out.string(), "--quiet"}), 3);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("particle"), std::string::npos) << err;
  EXPECT_NE(err.find("time.step"), std::string::npos) << err;
  hid_t f = H5Fopen((out / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0) << "results.h5 must stay readable after a divergence";
  H5Fclose(f);
}

TEST(Run, SigtermStopsCleanlyAndKeepsEveryInterval) {
  ScratchDir dir;
  const auto case_file = dir.write("tiny.toml", tinyCase("") + "\n");
  const auto out = dir / "out";
  // A long run (travel overridden) stopped after about a second.
  std::vector<std::string> args = {ICEDEM_BINARY, "run",   case_file.string(), "-o", out.string(),
                                   "--quiet",     "--set", "ship.travel=1000"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, ICEDEM_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);

  const auto s = readJson(out / "summary.json");
  EXPECT_FALSE(s["complete"].get<bool>());
  hid_t f = H5Fopen((out / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto n = shape(f, "/loads/time");
  ASSERT_EQ(n.size(), 1u);
  // Every full interval up to the stop is there (the last partial one too).
  const double simulated = s["simulated_time"].get<double>();
  EXPECT_GT(simulated, 0.0);
  EXPECT_GE(static_cast<double>(n[0]), std::floor(simulated / 0.02));
  H5Fclose(f);
}

}  // namespace
}  // namespace icedem::app
