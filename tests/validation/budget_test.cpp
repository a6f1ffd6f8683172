// Physical budget checks of a whole run (issue 9, point 6): over a short ship-in-ice run
// whose hull breaks bonds, read back from results.h5 and summary.json,
//   * particle count: every snapshot holds the N particles of the generated sheet;
//   * ice mass: sum rho_i 4/3 pi r^3 over the snapshot radii equals the first snapshot's
//     (radii and count never change; 1e-12 relative, i.e. bitwise up to summation order);
//   * bond budget: intact bonds never come back, and M - intact(last) = the /fracture rows
//     = summary broken_bonds (every break recorded exactly once);
//   * no NaN or infinity in any load row, snapshot field, fracture row or summary number.
// The time-step half of the budget (halving dt vs the seed spread on the demo) takes
// minutes and lives in scripts/validate_timestep.py (docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "case_schema.hpp"
#include "h5.hpp"
#include "simulation.hpp"

namespace icedem::app {
namespace {

namespace fs = std::filesystem;

/// Counts the non-finite numbers in a JSON tree (null is not a number and is allowed).
int nonFinite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? 0 : 1;
  int n = 0;
  if (j.is_structured()) {
    for (const auto& v : j) n += nonFinite(v);
  }
  return n;
}

int nonFinite(const std::vector<double>& v) {
  int n = 0;
  for (double x : v) n += std::isfinite(x) ? 0 : 1;
  return n;
}

TEST(RunBudget, ParticleCountMassAndBondsAreConservedAndNothingIsNaN) {
  // The 12 m demo boat (the 1:4 hull read in feet) entering 8 m x 5 m of 0.6 m ice at
  // 2 m/s for 1.2 m of travel; jittered radii so that the mass is not N times one value.
  const std::string toml = R"(
[ice]
length = 8.0
width = 5.0
size_jitter = 0.02
seed = 5
[ship]
mesh = "../hulls/demo_icebreaker.obj"
mesh_units = "ft"
draught = 0.7
speed = 2.0
start_gap = 0.1
travel = 1.2
[output]
load_interval = 0.02
snapshot_interval = 0.05
[analysis]
steady_start = 0.3
steady_end = 1.2
)";
  const fs::path origin = fs::path(ICEDEM_SOURCE_DIR) / "assets/cases/budget.toml";
  const CaseConfig config = loadCaseFromString(toml, origin, {});
  RunOptions options;
  options.output_dir =
      fs::temp_directory_path() / ("icedem_budget_" + std::to_string(std::random_device{}()));
  options.threads = 2;
  options.show_progress = false;
  nlohmann::json summary;
  {
    Simulation sim(config, options);
    summary = sim.run().summary;
  }
  ASSERT_TRUE(summary.value("complete", false)) << summary.dump(2);
  const double rho = config.ice.density;
  const auto n_particles = summary["particles"].get<std::size_t>();
  const auto n_bonds = summary["bonds"].get<std::size_t>();
  ASSERT_GT(n_particles, 100u);

  {
    h5::File f = h5::File::openReadOnly(options.output_dir / "results.h5");

    // Loads: every row finite.
    h5::Group loads = f.openGroup("loads");
    for (const char* name : {"time", "distance", "force", "moment"}) {
      const auto v = loads.openDataset(name).read<double>();
      EXPECT_FALSE(v.empty()) << name;
      EXPECT_EQ(nonFinite(v), 0) << "/loads/" << name;
    }

    // Snapshots: count, mass, finiteness, bonds.
    const auto names = f.openGroup("snapshots").members();
    ASSERT_GE(names.size(), 10u) << "too few snapshots to call anything conserved";
    double mass0 = 0.0;
    std::size_t intact_prev = n_bonds;
    std::vector<std::uint8_t> prev_flags;
    for (std::size_t s = 0; s < names.size(); ++s) {
      h5::Group g = f.openGroup("snapshots/" + names[s]);
      const auto r = g.openDataset("radius").read<double>();
      const auto x = g.openDataset("position").read<double>();
      const auto v = g.openDataset("velocity").read<double>();
      EXPECT_EQ(r.size(), n_particles) << "snapshot " << names[s];
      EXPECT_EQ(x.size(), 3 * n_particles) << "snapshot " << names[s];
      EXPECT_EQ(v.size(), 3 * n_particles) << "snapshot " << names[s];
      EXPECT_EQ(nonFinite(r) + nonFinite(x) + nonFinite(v), 0) << "snapshot " << names[s];
      double mass = 0.0;
      for (double ri : r) mass += rho * 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
      if (s == 0) {
        mass0 = mass;
        // Independent of the snapshots: N spheres of d <= H (jitter shrinks them) of the
        // case's ice; the sheet's mass lies between N (1-j)^3 and N times one full sphere.
        const double full = rho * std::numbers::pi / 6.0 * std::pow(config.ice.thickness, 3);
        EXPECT_LE(mass, n_particles * full * (1 + 1e-12));
        EXPECT_GE(mass, n_particles * full * std::pow(1 - 0.02, 3) * (1 - 1e-12));
      } else {
        EXPECT_NEAR(mass, mass0, 1e-12 * mass0) << "snapshot " << names[s];
      }
      // Bonds: a broken bond stays broken.
      if (f.contains("bonds/intact/" + names[s])) {
        const auto flags = f.openDataset("bonds/intact/" + names[s]).read<std::uint8_t>();
        ASSERT_EQ(flags.size(), n_bonds);
        std::size_t intact = 0;
        for (std::size_t b = 0; b < flags.size(); ++b) {
          intact += flags[b] ? 1 : 0;
          if (!prev_flags.empty() && !prev_flags[b]) {
            EXPECT_EQ(flags[b], 0) << "bond " << b << " healed at snapshot " << names[s];
          }
        }
        EXPECT_LE(intact, intact_prev);
        intact_prev = intact;
        prev_flags = flags;
      }
    }
    std::printf(
        "[measured] %zu particles, ice mass %.6e kg in all %zu snapshots; bonds %zu -> "
        "%zu intact\n",
        n_particles, mass0, names.size(), n_bonds, intact_prev);

    // Fracture: one row per break, finite, and the budget closes.
    h5::Group fracture = f.openGroup("fracture");
    const auto ft = fracture.openDataset("time").read<double>();
    EXPECT_EQ(nonFinite(ft), 0);
    EXPECT_EQ(nonFinite(fracture.openDataset("position").read<double>()), 0);
    const auto broken = summary["fracture"]["broken_bonds"].get<std::size_t>();
    EXPECT_GT(broken, 0u) << "the hull broke nothing: the bond budget checks nothing";
    EXPECT_EQ(ft.size(), broken);
    ASSERT_FALSE(prev_flags.empty()) << "no bond flags in the snapshots";
    // Breaks after the last snapshot are in /fracture but not yet in its flags.
    std::size_t after_last = 0;
    const double t_last = f.openGroup("snapshots/" + names.back()).doubleAttribute("time");
    for (double t : ft) after_last += t > t_last ? 1 : 0;
    EXPECT_EQ(n_bonds - intact_prev + after_last, broken);
  }

  // Summary: no NaN/Inf (JSON cannot hold them; a writer bug would show as a parse error
  // or here), and the steady statistics exist.
  {
    std::ifstream in(options.output_dir / "summary.json");
    const auto on_disk = nlohmann::json::parse(in);
    EXPECT_EQ(nonFinite(on_disk), 0);
    EXPECT_TRUE(on_disk["steady"]["mean_resistance"].is_number()) << on_disk.dump(2);
  }
  fs::remove_all(options.output_dir);
}

}  // namespace
}  // namespace icedem::app
