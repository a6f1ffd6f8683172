#include "sim/simulation.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include "analysis/panel_stats.hpp"
#include "cli/logging.hpp"
#include "errors.hpp"
#include "icedem/coupling/hull_coupling.hpp"
#include "icedem/ice/floes.hpp"
#include "icedem/ice/parallel.hpp"
#include "icedem/ice/solver.hpp"
#include "icedem/ship/hull_loader.hpp"
#include "icedem/ship/motion.hpp"
#include "icedem/ship/panels.hpp"
#include "icedem/ship/particulars.hpp"
#include "io/hull_json.hpp"
#include "io/json_io.hpp"
#include "io/results_writer.hpp"
#include "sim/calibration_cache.hpp"
#include "sim/checkpoint.hpp"
#include "sim/run_summary.hpp"
#include "sim/ship_motion.hpp"
#include "sim/ship_track.hpp"
#include "sim/split_tuner.hpp"
#include "sim/steady.hpp"
#include "version.hpp"

namespace icedem::app {
namespace {

/// Removes DIR's checkpoint.h5 and the copy of results.h5 it keeps: a finished run has nothing
/// to resume, and a new run's results would not match an earlier run's checkpoint.
void dropCheckpointState(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::remove(checkpointPath(dir), ec);
  std::filesystem::remove(ResultsWriter::checkpointCopyPath(dir), ec);
}

/// {"sleeps", "wakes", "wakes_by": {"neighbour_speed", "load", "new_contact", "wake_region"}}.
nlohmann::json sleepCountsJson(const ice::SleepState& s) {
  nlohmann::json by = nlohmann::json::object();
  for (int r = 0; r < ice::kWakeReasons; ++r) by[ice::kWakeReasonNames[r]] = s.wakes_by[r];
  return {{"sleeps", s.sleeps}, {"wakes", s.wakes}, {"wakes_by", by}};
}

using Clock = std::chrono::steady_clock;
using Eigen::Vector3d;

/// Mean of the hull load over one output interval (/loads rows, docs/model.md#global-load).
struct LoadAccumulator {
  Vector3d force = Vector3d::Zero();
  Vector3d moment = Vector3d::Zero();
  double contacts = 0.0;
  double start_time = 0.0;
  double start_travel = 0.0;
  long steps = 0;

  void add(const ship::HullLoad& load) {
    force += load.force;
    moment += load.moment;
    contacts += load.contacts;
    ++steps;
  }
};

/// The case's hull, loaded and checked (docs/model.md#hull) before the sheet is generated, so that
/// a bad mesh fails in milliseconds whatever the sheet's size. Throws ship::MeshError (exit 2).
ship::LoadedHull loadCaseHull(const CaseConfig& c) {
  ship::MeshOptions mesh_options;
  mesh_options.units = c.ship.mesh_units;
  mesh_options.up_axis = c.ship.up_axis;
  mesh_options.forward_axis = c.ship.forward_axis;
  mesh_options.draught = c.ship.draught;
  ship::LoadedHull hull = ship::loadHull(c.ship.mesh, mesh_options);
  for (const auto& w : hull.report.warnings) spdlog::warn("{}: {}", c.ship.mesh.string(), w);
  return hull;
}

/// Hull particulars; throws InputError when the waterline beam does not fit in the ice field
/// while a side edge of the field is held (a hull wider than a free-sided field is a 2-D test,
/// a ramp or a tank, and allowed).
ship::Particulars checkedParticulars(const CaseConfig& c, const ship::LoadedHull& hull) {
  const ship::Particulars p =
      ship::computeParticulars(hull.mesh, c.ship.draught, c.ice.water.density);
  const auto& edges = c.ice.boundary.edges;
  const bool side_held = std::find(edges.begin(), edges.end(), ice::Edge::Port) != edges.end() ||
                         std::find(edges.begin(), edges.end(), ice::Edge::Starboard) != edges.end();
  if (p.beam_waterline >= c.ice.width) {
    if (side_held) {
      throw InputError(fmt::format(
          "ship beam at the waterline ({:.2f} m, {}) is not smaller than the ice field width "
          "ice.width = {:.2f} m: widen the field or use a smaller hull (or free both side edges, "
          "boundary.edges without \"port\" and \"starboard\", for a 2-D test)",
          p.beam_waterline, c.ship.mesh.string(), c.ice.width));
    }
    spdlog::info(
        "ship beam at the waterline ({:.2f} m) spans the whole ice field width ({:.2f} m) with "
        "both side edges free: a 2-D test",
        p.beam_waterline, c.ice.width);
  }
  return p;
}

/// The derived bond parameters of the case (calibration_cache.hpp), logged.
SheetMaterial caseSheetMaterial(const CaseConfig& c) {
  SheetMaterial m = resolveSheetMaterial(c);
  for (const std::string& line : sheetMaterialLines(m)) spdlog::info("{}", line);
  return m;
}

/// The output directory (default runs/<case name>), created before the sheet is generated so
/// that an unwritable one fails at once. Throws InputError.
/// -o DIR, else runs/<case name>.
std::filesystem::path outputDirOf(const CaseConfig& c, const RunOptions& o) {
  return o.output_dir.empty() ? std::filesystem::path("runs") / c.name : o.output_dir;
}

std::filesystem::path createOutputDir(const CaseConfig& c, const RunOptions& o) {
  std::filesystem::path dir = outputDirOf(c, o);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("cannot create the output directory {}: {}", dir.string(), ec.message()));
  }
  return dir;
}

/// Sleeping ice from the case (solver.sleeping, solver.sleep_speed/_time, solver.wake_distance).
ice::SleepParams caseSleepParams(const CaseConfig& c) {
  ice::SleepParams p;
  p.enabled = c.solver.sleeping;
  p.speed = c.solver.sleep_speed;
  p.quiet_time = c.solver.sleep_time;
  p.wake_distance = c.solver.wake_distance;
  return p;
}

/// World AABB of the body-frame box [lo, hi] at `pose` (its 8 corners transformed): the
/// wake region of sleeping ice before the solver grows it by the wake distance.
ice::Aabb worldBox(const Vector3d& lo, const Vector3d& hi, const ship::Pose& pose) {
  ice::Aabb box;
  box.lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  box.hi = -box.lo;
  for (int k = 0; k < 8; ++k) {
    const Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                          (k & 4) ? hi.z() : lo.z());
    const Vector3d w = pose.position + pose.orientation * corner;
    box.lo = box.lo.cwiseMin(w);
    box.hi = box.hi.cwiseMax(w);
  }
  return box;
}

}  // namespace

double fieldShareOutsideWakeRegion(double length, double width, const ice::Aabb& hull,
                                   double wake_distance) {
  const auto overlap = [](double lo, double hi, double a, double b) {
    return std::max(0.0, std::min(hi, b) - std::max(lo, a));
  };
  const double d = wake_distance;
  const double inside = overlap(0.0, length, hull.lo.x() - d, hull.hi.x() + d) *
                        overlap(-0.5 * width, 0.5 * width, hull.lo.y() - d, hull.hi.y() + d);
  return std::clamp(1.0 - inside / (length * width), 0.0, 1.0);
}

CaseTimeStep caseTimeStep(const CaseConfig& c, const ice::IceSolver& ice) {
  // Time step [4], [5]: the stiffest spring in play, including the hull contact.
  const auto limit = ice.stableTimeStep(c.time.step_fraction);
  CaseTimeStep out;
  out.limit = limit.dt;
  out.spring = limit.spring;
  const double hull_k = c.ship.contact.normal_stiffness;
  if (hull_k > limit.stiffness) {
    const double m = *std::min_element(ice.particles().mass.begin(), ice.particles().mass.end());
    const double zeta = ice::dampingRatio(c.ice.contact.restitution);
    const double t_bc = M_PI / std::sqrt(2.0 * hull_k / m * (1.0 - zeta * zeta));
    out.limit = t_bc * c.time.step_fraction;
    out.spring = "hull contact normal (ship.contact.normal_stiffness)";
    if (limit.dashpot_dt < out.limit) {  // the bond dashpots' own limit (docs/model.md#time-step)
      out.limit = limit.dashpot_dt;
      out.spring = "bond dashpot";
    }
  }
  out.dt = out.limit;
  if (c.time.step) {
    if (*c.time.step > out.limit && !c.time.allow_unstable) {
      throw InputError(fmt::format(
          "time.step = {:.6g} s is above the stability limit {:.6g} s of [4], [5] (set by the {} "
          "spring): lower time.step, or set time.allow_unstable = true to run anyway",
          *c.time.step, out.limit, out.spring));
    }
    out.dt = *c.time.step;
    out.fixed = true;
  }
  return out;
}

namespace {

int resolveThreads(int requested, int from_case) {
  int n = requested > 0 ? requested : from_case;
  return n > 0 ? n : ice::defaultThreads();
}

}  // namespace

struct Simulation::Impl {
  CaseConfig config;
  RunOptions options;
  int threads = 1;

  // Declared (so constructed) before the sheet: cheap checks fail first.
  ship::LoadedHull hull;
  ship::Particulars particulars;
  std::filesystem::path dir;
  SheetMaterial material;  ///< the bonds derived from ice.young_modulus / flexural_strength

  ice::IceSolver ice;
  std::unique_ptr<coupling::HullIceCoupling> coupling;
  std::unique_ptr<ship::Motion> motion;  ///< ship.motion: prescribed or free
  bool free_ship = false;

  double dt = 0.0;
  std::string time_step_spring;  ///< the spring that sets the step limit
  double time = 0.0;
  long steps = 0;
  double start_x = 0.0;      ///< x of the hull reference point at t = 0
  double travel_goal = 0.0;  ///< m of ship travel to run
  /// solver.sleeping: the field's share outside the wake region (fieldShareOutsideWakeRegion) at
  /// the start, at the end of the travel, and its mean over the travel.
  std::array<double, 3> sleepable_share{1.0, 1.0, 1.0};

  Vector3d hull_lo = Vector3d::Zero(), hull_hi = Vector3d::Zero();  ///< body-frame AABB, m

  std::vector<ice::BondBreak> breaks;  ///< this step's breaks (capacity kept)
  std::size_t tensile = 0, shear = 0;
  double next_load = 0.0;        ///< s, end of the open load interval
  double next_checkpoint = 0.0;  ///< s; +inf without output.checkpoint_interval
  double wall_before = 0.0;      ///< s, wall time of the run before the resume
  bool resumed = false;
  double output_seconds = 0.0;  ///< wall s in output: rows, snapshots, flushes, checkpoints

  // Output.
  std::unique_ptr<ResultsWriter> writer;
  LoadAccumulator interval;
  double next_snapshot = 0.0;
  std::vector<double> load_distance;  ///< [n] m, row travel (steady statistics at the end)
  std::vector<Vector3d> load_force;   ///< [n] N
  std::vector<double> load_speed;     ///< [n] m/s, free ship: surge speed at the row's end
  std::vector<double> load_thrust;    ///< [n] N, free ship: thrust at the row's end
  std::unique_ptr<ShipTrackWriter> ship_track;  ///< /ship rows (free ship)
  ship::HullLoad last_load;
  ice::StepCheck last_check;  ///< the divergence guard's status after the last step

  // Local ice pressure (docs/local-pressure.md).
  ship::PanelRegionBounds panel_bounds;
  std::shared_ptr<const ship::HullPanels> panels;
  PanelInterval panel_interval;  ///< the open load interval's panel sums
  PanelStatistics panel_stats;   ///< steady-window maxima for summary.json
  SteadyWindow steady_window;
  bool panel_rows = true;  ///< false: resumed from a run written without panels
  std::vector<double> panel_mean, region_force;  ///< [P], [regions] scratch of writeLoadRow

  Impl(const CaseConfig& c, const RunOptions& o)
      : config(c),
        options(o),
        threads(resolveThreads(o.threads, c.solver.threads)),
        hull(loadCaseHull(c)),
        particulars(checkedParticulars(c, hull)),
        dir(createOutputDir(c, o)),
        material(caseSheetMaterial(c)),
        ice(material.inverse.params) {
    config.ice = material.inverse.params;  // the bonds in use, for everything below
    ice.setThreads(threads);
    if (c.solver.sleeping) {
      try {
        ice.setSleeping(caseSleepParams(c));
      } catch (const std::invalid_argument& e) {
        throw InputError(
            fmt::format("solver.sleeping: {} (set solver.sleep_speed, solver.sleep_time and "
                        "solver.wake_distance explicitly)",
                        e.what()));
      }
      const auto& sp = ice.sleepParams();
      spdlog::info(
          "sleeping ice: below {:.3g} m/s for {:.3g} s, wake distance {:.3g} m around the hull",
          sp.speed, sp.quiet_time, sp.wake_distance);
    }
    hull_lo = hull_hi = hull.mesh.vertices.empty() ? Vector3d::Zero() : hull.mesh.vertices[0];
    for (const Vector3d& v : hull.mesh.vertices) {
      hull_lo = hull_lo.cwiseMin(v);
      hull_hi = hull_hi.cwiseMax(v);
    }

    const CaseTimeStep step = caseTimeStep(config, ice);
    dt = step.dt;
    spdlog::info(
        "time step {:.4g} us{} (limit {:.4g} us set by the {} spring), {} particles, {} bonds, "
        "{} threads",
        dt * 1e6, step.fixed ? " (time.step)" : "", step.limit * 1e6, step.spring,
        ice.particles().size(), ice.bondModel().pairs.size(), threads);
    time_step_spring = step.spring;

    coupling = std::make_unique<coupling::HullIceCoupling>(
        hull.mesh, c.ship.contact,
        0.5 * *std::max_element(ice.particles().radius.begin(), ice.particles().radius.end()));
    coupling->setThreads(threads);
    panel_bounds = ship::iceClassRegionBounds(particulars, c.ice.thickness);
    try {
      panels = std::make_shared<const ship::HullPanels>(hull.mesh, c.ship.panel_size, panel_bounds);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("ship.panels.size = {}: {}", c.ship.panel_size, e.what()));
    }
    coupling->setPanels(panels);
    panel_interval.resize(panels->size());
    panel_stats = PanelStatistics(panels.get());
    panel_mean.assign(panels->size(), 0.0);
    region_force.assign(ship::kHullRegions, 0.0);
    steady_window = resolveSteadyWindow(
        defaultSteadyWindow(particulars.bow_length, c.ship.start_gap, c.ice.length),
        c.analysis.steady_start, c.analysis.steady_end);
    spdlog::info("{} hull panels of {} m", panels->size(), c.ship.panel_size);
    if (o.parallel_threshold >= 0) {
      ice.setParallelThreshold(o.parallel_threshold);
      coupling->setParallelThreshold(o.parallel_threshold);
    }
    // The waterline stem starts ship.start_gap ahead of the ice edge x = 0
    // (docs/model.md#conventions).
    start_x = -c.ship.start_gap - particulars.bow_x;
    motion = makeShipMotion(c, hull.mesh, particulars, Vector3d(start_x, 0.0, 0.0));
    free_ship = c.ship.motion == "free";
    const auto& held = c.ice.boundary.edges;
    const double boundary_width =
        std::isnan(c.ice.boundary.width) ? ice::latticeDiameter(c.ice) : c.ice.boundary.width;
    travel_goal = c.ship.travel.value_or(defaultTravel(
        c.ship.start_gap, c.ice.length,
        std::find(held.begin(), held.end(), ice::Edge::Far) != held.end(), boundary_width));
    if (c.solver.sleeping) {
      // What the wake region leaves to sleep along a straight transit in x: at the start, at
      // the end, and the mean over the travel (the midpoints of kSamples equal pieces).
      const ice::Aabb start = worldBox(hull_lo, hull_hi, motion->pose());
      const double d = ice.sleepParams().wake_distance;
      const auto share = [&](double travel) {
        ice::Aabb box = start;
        box.lo.x() += travel;
        box.hi.x() += travel;
        return fieldShareOutsideWakeRegion(c.ice.length, c.ice.width, box, d);
      };
      constexpr int kSamples = 256;
      double sum = 0.0;
      for (int k = 0; k < kSamples; ++k) sum += share((k + 0.5) / kSamples * travel_goal);
      sleepable_share = {share(0.0), share(travel_goal), sum / kSamples};
      if (std::max(sleepable_share[0], sleepable_share[1]) == 0.0) {
        spdlog::warn(
            "sleeping ice: the wake region (the hull's box grown by {:.3g} m) covers the whole "
            "{:.3g} m x {:.3g} m field from the start to the end of the travel, so nothing can "
            "fall asleep and the run costs what it costs with solver.sleeping = false "
            "(docs/model.md#sleeping-ice)",
            d, c.ice.length, c.ice.width);
      } else {
        spdlog::info(
            "sleeping ice: {:.0f} % of the field lies outside the wake region at the start, {:.0f} "
            "% at the end of the travel, {:.0f} % on average over it (the most that can sleep)",
            100.0 * sleepable_share[0], 100.0 * sleepable_share[1], 100.0 * sleepable_share[2]);
      }
    }
    breaks.reserve(1 << 16);
    next_load = c.output.load_interval;
    next_snapshot = c.output.snapshot_interval;
    next_checkpoint = c.output.checkpoint_interval > 0.0 ? c.output.checkpoint_interval
                                                         : std::numeric_limits<double>::infinity();

    if (o.resume) {
      restore(*o.resume);
    } else {
      dropCheckpointState(dir);
      writer = std::make_unique<ResultsWriter>(dir, c);
      writer->writeBondPairs(ice.bondModel().pairs);
      writer->writeCellAreas(ice.cellArea());
      writer->writePanels(*panels, panel_bounds);
      if (free_ship) ship_track = std::make_unique<ShipTrackWriter>(writer->h5());
    }
  }

  /// The state between two steps (checkpoint.hpp lists what and why).
  Checkpoint capture(double wall_now) const {
    Checkpoint cp;
    cp.case_toml = config.resolved_toml;
    cp.case_name = config.name;
    cp.time = time;
    cp.steps = steps;
    cp.dt = dt;
    cp.last_step = ice.lastStep();
    cp.tensile = tensile;
    cp.shear = shear;
    cp.next_load = next_load;
    cp.next_snapshot = next_snapshot;
    cp.next_checkpoint = next_checkpoint;
    cp.wall_seconds = wall_before + wall_now;
    cp.interval_force = interval.force;
    cp.interval_moment = interval.moment;
    cp.interval_contacts = interval.contacts;
    cp.interval_start_time = interval.start_time;
    cp.interval_start_travel = interval.start_travel;
    cp.interval_steps = interval.steps;
    cp.cursor = writer->cursor();
    cp.load_distance = load_distance;
    cp.load_force = load_force;
    cp.load_speed = load_speed;
    cp.load_thrust = load_thrust;
    cp.ship_state = motion->save();
    cp.particles = ice.state();
    cp.radius = ice.particles().radius;
    cp.bonds = ice.bondState();
    const auto& nl = ice.neighbourList();
    cp.built_at.assign(nl.builtAt().begin(), nl.builtAt().end());
    cp.offsets.assign(nl.offsets().begin(), nl.offsets().end());
    cp.neighbours.assign(nl.neighbours().begin(), nl.neighbours().end());
    cp.tangential = ice.contactState().tangential;
    cp.overlap = ice.contactState().overlap;
    cp.hull_springs = coupling->tangentialHistory();
    if (panel_rows) {
      cp.panel_sum = panel_interval.sum;
      cp.panel_peak = panel_interval.peak;
      cp.panel_steps = panel_interval.steps;
      cp.panel_load_rows = panel_interval.load_rows;
      cp.panel_start_time = panel_interval.start_time;
      cp.panel_start_travel = panel_interval.start_travel;
    }
    cp.panel_stats = panel_stats.state();
    cp.flood = ice.floodState();
    cp.sleeping = config.solver.sleeping;
    if (cp.sleeping) {
      cp.sleep = ice.sleepState();
      cp.bond_force.assign(ice.lastBondForces().begin(), ice.lastBondForces().end());
      cp.contact_force.assign(ice.lastContactForces().begin(), ice.lastContactForces().end());
    }
    return cp;
  }

  /// Continues from `cp`: the sheet generated from the same case must match it (particle and
  /// bond counts, radii bitwise), then every piece of state is overwritten. Throws InputError.
  void restore(const Checkpoint& cp) {
    const auto mismatch = [&](const std::string& what) {
      return InputError(fmt::format(
          "cannot resume from {}: {} (the checkpoint was written by icedem {} at commit {}; "
          "this is commit {}). Start the run again without --resume",
          checkpointPath(dir).string(), what, cp.icedem_version, cp.git_commit, git_commit));
    };
    const auto n = ice.particles().size();
    if (cp.radius.size() != n || cp.bonds.intact.size() != ice.bondModel().size()) {
      throw mismatch(fmt::format("it holds {} particles and {} bonds, the case gives {} and {}",
                                 cp.radius.size(), cp.bonds.intact.size(), n,
                                 ice.bondModel().size()));
    }
    if (!std::equal(cp.radius.begin(), cp.radius.end(), ice.particles().radius.begin())) {
      throw mismatch("the particle radii differ from the sheet this case generates");
    }
    if (cp.dt != dt) {
      throw mismatch(
          fmt::format("its time step {:.9g} s differs from this case's {:.9g} s", cp.dt, dt));
    }
    // (An all-awake checkpoint may resume with sleeping on: every particle awake at the start.)
    if (cp.sleeping && !config.solver.sleeping) {
      throw mismatch("it holds a sleep state, the case has solver.sleeping = false");
    }
    if (cp.git_commit != git_commit) {
      spdlog::warn(
          "resuming a checkpoint of commit {} with commit {}: the results may differ from an "
          "uninterrupted run",
          cp.git_commit, git_commit);
    }
    time = cp.time;
    steps = static_cast<long>(cp.steps);
    tensile = cp.tensile;
    shear = cp.shear;
    next_load = cp.next_load;
    next_snapshot = cp.next_snapshot;
    next_checkpoint = cp.next_checkpoint;
    wall_before = cp.wall_seconds;
    interval.force = cp.interval_force;
    interval.moment = cp.interval_moment;
    interval.contacts = cp.interval_contacts;
    interval.start_time = cp.interval_start_time;
    interval.start_travel = cp.interval_start_travel;
    interval.steps = static_cast<long>(cp.interval_steps);
    load_distance = cp.load_distance;
    load_force = cp.load_force;
    load_speed = cp.load_speed;
    load_thrust = cp.load_thrust;
    try {
      motion->restore(cp.ship_state);
    } catch (const std::invalid_argument& e) {
      throw mismatch(fmt::format("{} (ship.motion = \"{}\")", e.what(), config.ship.motion));
    }
    ice.state() = cp.particles;
    ice.bondState() = cp.bonds;
    ice.setLastStep(cp.last_step);
    try {
      ice.restoreContacts(cp.built_at, cp.offsets, cp.neighbours, cp.tangential, cp.overlap);
      ice.restoreFloodState(cp.flood);
      writer = std::make_unique<ResultsWriter>(dir, cp.cursor);
      if (free_ship)
        ship_track = std::make_unique<ShipTrackWriter>(writer->h5(), cp.cursor.load_rows);
    } catch (const std::exception& e) {
      throw mismatch(e.what());
    }
    if (cp.sleeping) {
      try {
        ice.restoreLastLoads(cp.bond_force, cp.contact_force);  // (restoreSleepState reads them)
        ice.restoreSleepState(cp.sleep);
      } catch (const std::exception& e) {
        throw mismatch(e.what());
      }
    }
    coupling->setTangentialHistory(cp.hull_springs);
    if (cp.panel_sum.empty()) {
      // A checkpoint of a run without hull panels: continue without /panels rows.
      spdlog::warn("{} holds no hull panel state: this run continues without panel output",
                   checkpointPath(dir).string());
      panel_rows = false;
    } else if (cp.panel_sum.size() != panels->size() || cp.panel_peak.size() != panels->size() ||
               cp.panel_stats.pressure_area.size() != panel_stats.state().pressure_area.size()) {
      throw mismatch(fmt::format("it holds {} hull panel sums, the case gives {} panels",
                                 cp.panel_sum.size(), panels->size()));
    } else {
      panel_interval.sum = cp.panel_sum;
      panel_interval.peak = cp.panel_peak;
      panel_interval.steps = cp.panel_steps;
      panel_interval.load_rows = cp.panel_load_rows;
      panel_interval.start_time = cp.panel_start_time;
      panel_interval.start_travel = cp.panel_start_travel;
      panel_stats.setState(cp.panel_stats);
    }
    if (!writer->hasPanels()) panel_rows = false;
    resumed = true;
    spdlog::info("resuming at t = {:.6g} s (step {}, travel {:.3f} m) from {}", time, steps,
                 travel(), checkpointPath(dir).string());
  }

  double travel() const { return motion->pose().position.x() - start_x; }

  /// The hull in the ice's step (ice::StepHooks): its contact forces join the ice's own, and
  /// the ship advances under their load once the ice is integrated.
  struct HullHooks final : ice::StepHooks {
    Impl& run;
    explicit HullHooks(Impl& r) : run(r) {}
    void externalLoads(ice::IceSolver& ice, double dt) override {
      run.last_load = run.coupling->apply(
          run.motion->pose(), ice.particles(), ice.state(), dt, ice.dampVelocity(),
          ice.dampAngularVelocity());  // docs/model.md#hull-ice-coupling
    }
    void afterIntegrate(ice::IceSolver&, double dt) override {
      run.motion->advance(dt, run.last_load);
    }
  };

  /// One time step: the ice's stages with the hull (IceSolver::step, docs/model.md#one-time-step).
  void step() {
    if (config.solver.sleeping) ice.setWakeRegion(worldBox(hull_lo, hull_hi, motion->pose()));
    breaks.clear();
    HullHooks hull{*this};
    last_check = ice.step(dt, time, breaks, hull);
    time += dt;
    ++steps;
  }

  void recordBreaks() {
    for (const auto& b : breaks) {
      writer->appendFracture(b.time, b.bond, b.mode, b.position);
      (b.mode == 0 ? tensile : shear) += 1;
    }
  }

  /// The open panel interval as one /panels row (mean and peak normal force per panel, mean
  /// per region), into the steady-window statistics when its middle is in the window.
  void writePanelRow() {
    if (panel_interval.steps == 0) return;
    const double n = static_cast<double>(panel_interval.steps);
    const double mid_time = 0.5 * (panel_interval.start_time + time);
    const double mid_travel = 0.5 * (panel_interval.start_travel + travel());
    std::fill(region_force.begin(), region_force.end(), 0.0);
    for (std::uint32_t p = 0; p < panels->size(); ++p) {
      panel_mean[p] = panel_interval.sum[p] / n;
      region_force[static_cast<int>(panels->region()[p])] += panel_mean[p];
    }
    if (panel_rows) {
      writer->appendPanelRow(mid_time, panel_mean, panel_interval.peak, region_force);
      if (mid_travel >= steady_window.start_distance && mid_travel <= steady_window.end_distance)
        panel_stats.addRow(panel_mean, panel_interval.peak, mid_travel);
    }
    panel_interval.clear(time, travel());
  }

  void writeLoadRow() {
    if (interval.steps == 0) return;
    const double n = static_cast<double>(interval.steps);
    const Vector3d f = interval.force / n;
    const Vector3d m = interval.moment / n;
    const double mid_time = 0.5 * (interval.start_time + time);
    const double mid_travel = 0.5 * (interval.start_travel + travel());
    writer->appendLoad(mid_time, mid_travel, f, m, interval.contacts / n);
    panel_interval.steps += interval.steps;
    ++panel_interval.load_rows;
    if (panel_interval.load_rows >= config.output.loadRowsPerPanelRow()) writePanelRow();
    load_distance.push_back(mid_travel);
    load_force.push_back(f);
    if (free_ship) {
      const ship::Pose& pose = motion->pose();
      ship_track->append(time, pose, motion->thrust(), travel());
      load_speed.push_back(pose.velocity.x());
      load_thrust.push_back(motion->thrust());
    }
    interval = LoadAccumulator{};
    interval.start_time = time;
    interval.start_travel = travel();
  }

  void writeSnapshot() {
    const auto& bonds = ice.bondState();
    const auto floes = ice::labelFloes(ice.particles().size(), ice.bondModel().pairs, bonds.intact,
                                       ice.cellArea());
    writer->writeSnapshot(time, ice.state().position, ice.state().velocity, ice.particles().radius,
                          floes.label, bonds.intact, contactForceMagnitudes(),
                          ice.floodState().flooded);
  }

  /// [N] N: |Σ ice-contact forces + Σ hull forces| on each sphere in the last step (the
  /// paper's Fig. 4 colouring; bonds, water and gravity left out).
  std::vector<double> contactForceMagnitudes() const {
    const auto n = ice.particles().size();
    std::vector<Vector3d> f(n, Vector3d::Zero());
    const auto& cs = ice.contactState();
    const auto pair_force = ice.lastContactForces();  // force on i of each pair
    for (std::size_t p = 0; p < cs.pairs.size() && p < pair_force.size(); ++p) {
      if (!(cs.overlap[p] > 0.0)) continue;
      f[cs.pairs[p][0]] += pair_force[p];
      f[cs.pairs[p][1]] -= pair_force[p];
    }
    for (const auto& c : coupling->contacts()) f[c.particle] += c.force;
    std::vector<double> out(n);
    for (std::uint32_t i = 0; i < n; ++i) out[i] = f[i].norm();
    return out;
  }

  void checkOrThrow() {
    const ice::StepCheck& check = last_check;
    if (check.ok) return;
    writeLoadRow();
    writer->flush();
    throw DivergenceError(fmt::format(
        "simulation diverged at t = {:.6g} s (step {}), particle {}: {}. Results so far are in {}. "
        "Lower {} or the contact/bond stiffness "
        "(ice.contact.normal_stiffness, ice.bond.young_modulus, ship.contact.normal_stiffness)",
        time, steps, check.particle, check.reason, dir.string(),
        config.time.step
            ? fmt::format("time.step (now {:.4g} s{})", *config.time.step,
                          config.time.allow_unstable ? ", with allow_unstable" : "")
            : fmt::format("time.step_fraction (now {:.4g})", config.time.step_fraction)));
  }

  nlohmann::json summary(bool complete, double wall) const;
};

Simulation::Simulation(const CaseConfig& config, const RunOptions& options) {
  const std::filesystem::path dir = outputDirOf(config, options);
  std::error_code ec;
  const bool existed = std::filesystem::exists(dir, ec);
  try {
    impl_ = std::make_unique<Impl>(config, options);
  } catch (...) {
    // A case refused during setup (e.g. an unstable time step, found once the sheet exists)
    // leaves no empty output directory behind; a directory that was there is left alone.
    if (!existed && std::filesystem::is_directory(dir, ec) && std::filesystem::is_empty(dir, ec)) {
      std::filesystem::remove(dir, ec);
    }
    throw;
  }
}
Simulation::~Simulation() = default;

void Simulation::step() {
  impl_->step();
  impl_->checkOrThrow();  // as in the run loop, so that a bench times what a run does
}
void Simulation::writeCheckpoint() {
  impl_->writer->flush();
  app::writeCheckpoint(impl_->dir, impl_->capture(0.0));
}
double Simulation::timeStep() const {
  return impl_->dt;
}
double Simulation::time() const {
  return impl_->time;
}
double Simulation::travel() const {
  return impl_->travel();
}
std::uint32_t Simulation::particleCount() const {
  return impl_->ice.particles().size();
}
std::uint32_t Simulation::awakeParticleCount() const {
  return impl_->ice.awakeCount();
}
std::uint64_t Simulation::awakeParticleSteps() const {
  return impl_->ice.sleepState().awake_particle_steps;
}
nlohmann::json Simulation::sleepCounts() const {
  return sleepCountsJson(impl_->ice.sleepState());
}
int Simulation::threads() const {
  return impl_->threads;
}

nlohmann::json Simulation::phaseTimes() const {
  const auto& t = impl_->ice.phaseTimes();
  const auto& c = impl_->coupling->times();
  return {{"neighbours", t.neighbours}, {"contacts", t.contacts}, {"bonds", t.bonds},
          {"water", t.water},           {"boundary", t.boundary}, {"hull_query", c.query},
          {"hull_narrow", c.narrow},    {"hull_force", c.force},  {"integrate", t.integrate},
          {"fracture", t.fracture},     {"check", t.check}};
}

void Simulation::resetPhaseTimes() {
  impl_->ice.resetPhaseTimes();
  impl_->coupling->resetTimes();
}

RunOutcome Simulation::run() {
  Impl& s = *impl_;
  const auto wall_start = Clock::now();
  // The run ends on travel or on time.end, whichever comes first; a free ship's travel is
  // checked every step (a stopped ship ends on time.end: a result, not an error).
  const double end_time = std::min(
      s.free_ship ? std::numeric_limits<double>::infinity() : s.travel_goal / s.config.ship.speed,
      s.config.time.end.value_or(std::numeric_limits<double>::infinity()));
  const auto total_steps = static_cast<long>(std::ceil(end_time / s.dt - 1e-9));
  Progress::Options progress_options;
  if (!s.options.show_progress) progress_options.mode = Progress::Mode::Off;
  progress_options.start_fraction = static_cast<double>(s.steps) / total_steps;  // resumed
  Progress progress(progress_options);
  const double load_interval = s.config.output.load_interval;
  const double snapshot_interval = s.config.output.snapshot_interval;
  const double checkpoint_interval = s.config.output.checkpoint_interval;
  // Flush policy: results.h5 is flushed (H5Fflush) every 10 s of wall time, after every
  // snapshot and before every checkpoint; a crash loses at most the rows since then.
  double next_flush = 10.0;
  const auto wallNow = [&] {
    return std::chrono::duration<double>(Clock::now() - wall_start).count();
  };
  // Wall time spent writing output (summary.json output_seconds; target: <= 5 % of the run).
  struct OutputTimer {
    double& total;
    Clock::time_point start = Clock::now();
    ~OutputTimer() { total += std::chrono::duration<double>(Clock::now() - start).count(); }
  };
  const auto checkpoint = [&] {
    OutputTimer timer{s.output_seconds};
    s.writer->saveCheckpointCopy();  // first: a checkpoint never points past its copy
    app::writeCheckpoint(s.dir, s.capture(wallNow()));
  };

  if (!s.resumed) s.writeSnapshot();
  // The tuner's units: the ice's phases (0 .. kPhaseCount-1, ice::Phase order), then the hull
  // coupling.
  constexpr int kHullUnit = ice::kPhaseCount;
  SplitTuner tuner(
      s.options.tune_split && s.options.parallel_threshold < 0 && s.threads > 1, kHullUnit + 1,
      [&s](SplitTuner::Mask low) {
        const auto isLow = [low](int u) { return (low >> u) & 1u; };
        for (int u = 0; u < ice::kPhaseCount; ++u)
          s.ice.setParallelThreshold(static_cast<ice::Phase>(u),
                                     isLow(u) ? SplitTuner::kLowThreshold : ice::kParallelMinItems);
        s.coupling->setParallelThreshold(
            isLow(kHullUnit) ? SplitTuner::kLowThreshold
                             : coupling::HullIceCoupling::kDefaultParallelThreshold);
      },
      [&s] {
        SplitTuner::UnitSeconds t{};
        const auto& ice = s.ice.phaseTimes();
        for (int u = 0; u < ice::kPhaseCount; ++u) t[u] = ice.of(static_cast<ice::Phase>(u));
        const auto& hull = s.coupling->times();
        t[kHullUnit] = hull.query + hull.narrow + hull.force;
        return t;
      });
  tuner.begin(s.output_seconds);
  RecentRate rate;  // the progress line's steps/s: the last 10 s of wall time
  rate.update(s.steps, 0.0);
  bool stopped = false;
  const auto travelled = [&] { return s.free_ship && s.travel() >= s.travel_goal; };
  while (s.steps < total_steps && !travelled()) {
    if ((s.options.stop && s.options.stop->load(std::memory_order_relaxed)) ||
        (s.options.stop_after_steps > 0 && s.steps >= s.options.stop_after_steps)) {
      stopped = true;
      checkpoint();
      spdlog::warn(
          "stopped at t = {:.6g} s: checkpoint written; continue with icedem run --resume {}",
          s.time, s.dir.string());
      break;
    }
    s.step();
    tuner.afterStep(s.output_seconds);
    s.interval.add(s.last_load);
    s.panel_interval.add(s.coupling->touchedPanels(), s.coupling->panelNormalForce());
    s.checkOrThrow();  // every step: a blown-up state must never reach the neighbour search
    if (!s.breaks.empty()) {
      OutputTimer timer{s.output_seconds};
      s.recordBreaks();
    }
    if (s.time >= s.next_load - 1e-12) {
      OutputTimer timer{s.output_seconds};
      s.writeLoadRow();
      s.next_load += load_interval;
    }
    if (s.time >= s.next_snapshot - 1e-12) {
      OutputTimer timer{s.output_seconds};
      s.writeSnapshot();
      s.next_snapshot += snapshot_interval;
    }
    if (s.time >= s.next_checkpoint - 1e-12 && s.steps < total_steps && !travelled()) {
      s.next_checkpoint += checkpoint_interval;
      checkpoint();
    }
    const double wall = wallNow();
    if (wall >= next_flush) {
      OutputTimer timer{s.output_seconds};
      s.writer->flush();
      next_flush = wall + 10.0;
    }
    if (s.steps % 200 == 0) {
      progress.update(s.time, s.travel(), static_cast<double>(s.steps) / total_steps,
                      rate.update(s.steps, wall), -s.last_load.force.x());
    }
  }
  if (tuner.enabled())
    spdlog::debug(
        "loop threshold: {} of {} steps with some phase on the low one ({} items; "
        "last phase mask {:#x})",
        tuner.lowSteps(), s.steps, SplitTuner::kLowThreshold, tuner.mask());
  s.checkOrThrow();
  s.writeLoadRow();
  if (!stopped) s.writePanelRow();  // the last, shorter panel interval (a stopped run resumes it)
  s.writeSnapshot();
  s.writer->flush();
  progress.finish();
  const double wall = s.wall_before + wallNow();
  RunOutcome outcome;
  outcome.complete = !stopped;
  if (outcome.complete) dropCheckpointState(s.dir);
  outcome.summary = s.summary(outcome.complete, wall);
  writeJsonFile(s.dir / "summary.json", outcome.summary);
  return outcome;
}

nlohmann::json Simulation::Impl::summary(bool complete, double wall) const {
  using nlohmann::json;
  json notes = json::array();
  json out;
  out["complete"] = complete;
  out["particles"] = ice.particles().size();
  out["bonds"] = ice.bondModel().pairs.size();
  out["time_step"] = dt;
  out["time_step_spring"] = time_step_spring;
  out["steps"] = steps;
  out["simulated_time"] = time;
  out["wall_seconds"] = wall;
  out["output_seconds"] = output_seconds;  // this piece of the run (since the last resume)
  out["particle_steps_per_second"] =
      finiteOrNull(static_cast<double>(ice.particles().size()) * steps / std::max(wall, 1e-9));
  out["threads"] = threads;
  out["travel"] = travel();
  out["output_dir"] = dir.string();
  out["icedem_version"] = icedem_version;  // as results.h5's root attributes
  out["git_commit"] = git_commit;

  // Steady phase (docs/model.md#steady-window): default window from the bow length, overridable.
  const SteadyWindow window = resolveSteadyWindow(
      defaultSteadyWindow(particulars.bow_length, config.ship.start_gap, config.ice.length),
      config.analysis.steady_start, config.analysis.steady_end);
  const SteadyStats st = steadyStats(load_distance, load_force, window);
  json steady;
  steady["start_distance"] = window.start_distance;
  steady["end_distance"] = window.end_distance;
  steady["samples"] = st.samples;
  if (st.samples > 0) {
    steady["mean_force"] = {st.mean_force.x(), st.mean_force.y(), st.mean_force.z()};
    steady["max_force"] = {st.max_force.x(), st.max_force.y(), st.max_force.z()};
    steady["std_force"] = {st.std_force.x(), st.std_force.y(), st.std_force.z()};
    steady["mean_resistance"] = st.mean_resistance;
    steady["max_resistance"] = st.max_resistance;
  } else {
    for (const char* k :
         {"mean_force", "max_force", "std_force", "mean_resistance", "max_resistance"})
      steady[k] = nullptr;
    for (const auto& n : st.notes) notes.push_back("steady: " + n);
    notes.push_back(fmt::format(
        "steady: window [{:.1f}, {:.1f}] m of travel holds no load samples (travel {:.1f} m): "
        "set analysis.steady_start / analysis.steady_end or run longer",
        window.start_distance, window.end_distance, travel()));
  }
  out["steady"] = steady;
  if (free_ship) {
    out["ship"] = shipSummaryJson(config, load_distance, load_speed, load_thrust,
                                  window.start_distance, window.end_distance);
  }

  out["fracture"] = {{"broken_bonds", tensile + shear}, {"tensile", tensile}, {"shear", shear}};
  {
    // docs/model.md#sealed-floating-sheet: particles with water on their top (free edges, crack
    // faces, flooded since) and the rest; with water.sealed_sheet = false every particle counts as
    // flooded.
    const std::uint32_t flooded = ice.floodedCount();
    out["sheet"] = {{"sealed_model", config.ice.water.sealed_sheet},
                    {"sealed", ice.particles().size() - flooded},
                    {"flooded", flooded}};
  }
  {
    const auto& sp = ice.sleepParams();
    const bool on = config.solver.sleeping;
    out["sleeping"] = {{"enabled", on},
                       {"mean_awake_fraction", ice.meanAwakeFraction()},
                       {"sleep_speed", on ? json(sp.speed) : json(nullptr)},
                       {"sleep_time", on ? json(sp.quiet_time) : json(nullptr)},
                       {"wake_distance", on ? json(sp.wake_distance) : json(nullptr)},
                       {"field_outside_wake_region", on ? json{{"start", sleepable_share[0]},
                                                               {"end", sleepable_share[1]},
                                                               {"travel_mean", sleepable_share[2]}}
                                                        : json(nullptr)}};
    out["sleeping"].update(sleepCountsJson(ice.sleepState()));
  }

  const auto floes = ice::labelFloes(ice.particles().size(), ice.bondModel().pairs,
                                     ice.bondState().intact, ice.cellArea());
  out["floes"] = floeSummaryJson(floes, ice.particles().flags);

  out["panels"] = panel_stats.json(notes);
  out["ice"] = sheetMaterialJson(material);
  out["empirical"] = empiricalJson(config, material, particulars, notes);
  out["hull"] = hullJson(particulars);
  out["notes"] = notes;
  return out;
}

}  // namespace icedem::app
