#include "sim/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <optional>
#include <span>

#include "errors.hpp"
#include "io/durable_file.hpp"
#include "io/h5.hpp"
#include "version.hpp"

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
// 2: /contacts/overlap (was /sleep/overlap, written only with sleeping; without it a contact
//    ending at the first resumed step kept its spring), /sleep wake counters by reason.
// 3: /flooding (the sealed sheet's flood state), /sleep wakes_flooding.
constexpr std::int64_t kFormat = 3;

std::span<const double> flat(const std::vector<Vector3d>& v) {
  return {v.empty() ? nullptr : v.data()->data(), 3 * v.size()};
}
std::span<const double> flat(const std::vector<Eigen::Quaterniond>& q) {
  static_assert(sizeof(Eigen::Quaterniond) == 4 * sizeof(double));
  return {q.empty() ? nullptr : q.data()->coeffs().data(), 4 * q.size()};
}
std::span<const double> flat(const Vector3d& v) {
  return {v.data(), 3};
}

std::vector<Vector3d> vectors(const std::vector<double>& flat_xyz) {
  std::vector<Vector3d> out(flat_xyz.size() / 3);
  if (!out.empty()) std::memcpy(out.data()->data(), flat_xyz.data(), flat_xyz.size() * 8);
  return out;
}

/// Reads the datasets of one checkpoint, checking shapes; throws InputError naming the path.
class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file), h5_(h5::File::openReadOnly(file)) {}
  template <class T>
  std::vector<T> read(const std::string& path, std::size_t rows, std::size_t cols) const {
    if (!h5_.contains(path)) bad(path + " is missing");
    const h5::Dataset d = h5_.openDataset(path);
    if ((rows != kAny && d.rows() != rows) || d.cols() != cols) {
      bad(fmt::format("{} has {} x {} values, expected {} x {}", path, d.rows(), d.cols(),
                      rows == kAny ? std::string("n") : std::to_string(rows), cols));
    }
    return d.read<T>();
  }
  std::vector<Vector3d> vec3(const std::string& path, std::size_t rows) const {
    return vectors(read<double>(path, rows, 3));
  }
  Vector3d one3(const std::string& path) const { return vec3(path, 1)[0]; }
  std::size_t rows(const std::string& path) const {
    if (!h5_.contains(path)) bad(path + " is missing");
    return h5_.openDataset(path).rows();
  }
  bool contains(const std::string& path) const { return h5_.contains(path); }
  std::vector<std::string> members(const std::string& group) const {
    if (!h5_.contains(group)) bad(group + " is missing");
    return h5_.openGroup(group).members();
  }
  std::size_t cols(const std::string& path) const {
    if (!h5_.contains(path)) bad(path + " is missing");
    return h5_.openDataset(path).cols();
  }
  template <class F>
  auto attr(const char* name, F get) const -> decltype(get()) {
    if (!h5_.hasAttribute(name)) bad(fmt::format("attribute {} is missing", name));
    return get();
  }
  /// Attributes of a group.
  double real(const char* group, const char* name) const {
    const h5::Group g = h5_.openGroup(group);
    if (!g.hasAttribute(name)) bad(fmt::format("attribute {}/{} is missing", group, name));
    return g.doubleAttribute(name);
  }
  std::int64_t integer(const char* group, const char* name) const {
    const h5::Group g = h5_.openGroup(group);
    if (!g.hasAttribute(name)) bad(fmt::format("attribute {}/{} is missing", group, name));
    return g.intAttribute(name);
  }
  bool hasRootAttribute(const char* name) const { return h5_.hasAttribute(name); }
  bool hasAttribute(const char* group, const char* name) const {
    return h5_.contains(group) && h5_.openGroup(group).hasAttribute(name);
  }
  double real(const char* name) const {
    return attr(name, [&] { return h5_.doubleAttribute(name); });
  }
  std::int64_t integer(const char* name) const {
    return attr(name, [&] { return h5_.intAttribute(name); });
  }
  std::string text(const char* name) const {
    return attr(name, [&] { return h5_.stringAttribute(name); });
  }
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError(
        fmt::format("checkpoint {}: {} (the file is not a checkpoint of this icedem "
                    "version, or it is damaged)",
                    file_.string(), what));
  }
  static constexpr std::size_t kAny = static_cast<std::size_t>(-1);

 private:
  fs::path file_;
  h5::File h5_;
};

}  // namespace

fs::path checkpointPath(const fs::path& dir) {
  return dir / "checkpoint.h5";
}

void writeCheckpoint(const fs::path& dir, const Checkpoint& c) {
  const fs::path target = checkpointPath(dir);
  const fs::path tmp = dir / "checkpoint.h5.tmp";
  {
    h5::File f = h5::File::create(tmp);
    f.setAttribute("format", kFormat);
    f.setAttribute("icedem_version", std::string_view(icedem_version));
    f.setAttribute("git_commit", std::string_view(git_commit));
    f.setAttribute("case_toml", c.case_toml);
    f.setAttribute("case_name", c.case_name);
    f.setAttribute("time", c.time);
    f.setAttribute("steps", c.steps);
    f.setAttribute("dt", c.dt);
    f.setAttribute("last_step", c.last_step);
    f.setAttribute("tensile", static_cast<std::int64_t>(c.tensile));
    f.setAttribute("shear", static_cast<std::int64_t>(c.shear));
    f.setAttribute("next_load", c.next_load);
    f.setAttribute("next_snapshot", c.next_snapshot);
    f.setAttribute("next_checkpoint", c.next_checkpoint);
    f.setAttribute("wall_seconds", c.wall_seconds);
    f.setAttribute("load_rows", static_cast<std::int64_t>(c.cursor.load_rows));
    f.setAttribute("fracture_rows", static_cast<std::int64_t>(c.cursor.fracture_rows));
    f.setAttribute("panel_rows", static_cast<std::int64_t>(c.cursor.panel_rows));
    f.setAttribute("snapshots", static_cast<std::int64_t>(c.cursor.snapshots));
    f.setAttribute("interval_contacts", c.interval_contacts);
    f.setAttribute("interval_start_time", c.interval_start_time);
    f.setAttribute("interval_start_travel", c.interval_start_travel);
    f.setAttribute("interval_steps", c.interval_steps);

    h5::Group g = f.createGroup("interval");
    g.write<double>("force", flat(c.interval_force), 3);
    g.write<double>("moment", flat(c.interval_moment), 3);

    g = f.createGroup("ship");
    for (const auto& [name, values] : c.ship_state) g.write<double>(name, values, values.size());

    const ice::ParticleState& p = c.particles;
    g = f.createGroup("particles");
    g.write<double>("position", flat(p.position), 3);
    g.write<double>("velocity", flat(p.velocity), 3);
    g.write<double>("angular_velocity", flat(p.angular_velocity), 3);
    g.write<double>("orientation", flat(p.orientation), 4);
    g.write<double>("force", flat(p.force), 3);
    g.write<double>("torque", flat(p.torque), 3);
    g.write<double>("radius", c.radius);

    const ice::BondState& b = c.bonds;
    g = f.createGroup("bonds");
    g.write<std::uint8_t>("intact", b.intact);
    g.write<double>("normal_force", b.normal_force);
    g.write<double>("shear_force", flat(b.shear_force), 3);
    g.write<double>("twist_moment", b.twist_moment);
    g.write<double>("bend_moment", flat(b.bend_moment), 3);
    g.write<double>("normal", flat(b.normal), 3);
    g.write<double>("sigma_max", b.sigma_max);
    g.write<double>("tau_max", b.tau_max);

    g = f.createGroup("contacts");
    g.write<double>("built_at", flat(c.built_at), 3);
    g.write<std::uint32_t>("offsets", c.offsets);
    g.write<std::uint32_t>("neighbours", c.neighbours);
    g.write<double>("tangential", flat(c.tangential), 3);
    g.write<double>("overlap", c.overlap);

    const std::size_t h = c.hull_springs.size();
    std::vector<std::uint32_t> particle(h), a(h), bb(h);
    std::vector<std::uint8_t> kind(h);
    std::vector<Vector3d> spring(h);
    for (std::size_t k = 0; k < h; ++k) {
      const auto& e = c.hull_springs[k];
      particle[k] = e.particle;
      kind[k] = static_cast<std::uint8_t>(e.key.kind);
      a[k] = e.key.a;
      bb[k] = e.key.b;
      spring[k] = e.spring;
    }
    g = f.createGroup("hull_contacts");
    g.write<std::uint32_t>("particle", particle);
    g.write<std::uint8_t>("kind", kind);
    g.write<std::uint32_t>("a", a);
    g.write<std::uint32_t>("b", bb);
    g.write<double>("spring", flat(spring), 3);

    g = f.createGroup("loads");
    g.write<double>("distance", c.load_distance);
    g.write<double>("force", flat(c.load_force), 3);
    if (!c.load_speed.empty()) {
      g.write<double>("speed", c.load_speed);
      g.write<double>("thrust", c.load_thrust);
    }
    if (!c.panel_sum.empty()) {
      const PanelStatistics::State& ps = c.panel_stats;
      g = f.createGroup("panels");
      g.write<double>("sum", c.panel_sum);
      g.write<double>("peak", c.panel_peak);
      g.setAttribute("steps", c.panel_steps);
      g.setAttribute("load_rows", static_cast<std::int64_t>(c.panel_load_rows));
      g.setAttribute("start_time", c.panel_start_time);
      g.setAttribute("start_travel", c.panel_start_travel);
      g.write<double>("pressure_area", ps.pressure_area);
      g.setAttribute("rows", ps.rows);
      g.setAttribute("max_pressure", ps.max_pressure);
      g.setAttribute("max_pressure_panel", ps.max_pressure_panel);
      g.setAttribute("max_pressure_travel", ps.max_pressure_travel);
      g.setAttribute("max_line_load", ps.max_line_load);
      g.setAttribute("max_line_load_x", ps.max_line_load_x);
      g.setAttribute("max_line_load_side", ps.max_line_load_side);
      g.setAttribute("max_line_load_travel", ps.max_line_load_travel);
    }
    g = f.createGroup("flooding");
    g.write<std::uint8_t>("flooded", c.flood.flooded);
    g.write<double>("progress", c.flood.progress);
    if (c.sleeping) {
      const ice::SleepState& s = c.sleep;
      g = f.createGroup("sleep");
      g.write<std::uint8_t>("awake", s.awake);
      g.write<double>("quiet_time", s.quiet_time);
      g.write<std::uint8_t>("moving", s.moving);
      g.write<double>("bond_force", flat(c.bond_force), 3);
      g.write<double>("contact_force", flat(c.contact_force), 3);
      g.write<double>("asleep_load", flat(s.asleep_load), 3);
      g.setAttribute("steps_since_check", static_cast<std::int64_t>(s.steps_since_check));
      g.setAttribute("time_since_check", s.time_since_check);
      g.setAttribute("steps", static_cast<std::int64_t>(s.steps));
      g.setAttribute("awake_particle_steps", static_cast<std::int64_t>(s.awake_particle_steps));
      g.setAttribute("sleeps", static_cast<std::int64_t>(s.sleeps));
      g.setAttribute("wakes", static_cast<std::int64_t>(s.wakes));
      for (int r = 0; r < ice::kWakeReasons; ++r)
        g.setAttribute(std::string("wakes_") + ice::kWakeReasonNames[r],
                       static_cast<std::int64_t>(s.wakes_by[r]));
    }
    f.flush();
  }  // closed here
  syncPath(tmp);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot rename {} to {}: {}", tmp.string(), target.string(), ec.message()));
  }
  syncPath(dir);
}

fs::path requireResultsBeside(const fs::path& dir, const std::string& command) {
  const fs::path results = dir / "results.h5";
  if (!fs::is_regular_file(results)) {
    throw InputError(fmt::format(
        "{}: {} is missing; the checkpoint continues the results it was written with, so "
        "keep checkpoint.h5 and results.h5 together and give the whole run directory",
        command, results.string()));
  }
  return results;
}

Checkpoint readCheckpoint(const fs::path& dir) {
  const fs::path file = checkpointPath(dir);
  if (!fs::exists(file)) {
    throw InputError(fmt::format(
        "cannot resume from {}: {} does not exist (set output.checkpoint_interval, or stop a run "
        "with SIGTERM / Ctrl-C, to write one)",
        dir.string(), file.string()));
  }
  std::optional<Reader> opened;
  try {
    opened.emplace(file);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("cannot read checkpoint {}: {}", file.string(), e.what()));
  }
  const Reader& r = *opened;
  if (r.integer("format") != kFormat) {
    r.bad(fmt::format("format {} (this icedem reads format {})", r.integer("format"), kFormat));
  }
  Checkpoint c;
  c.case_toml = r.text("case_toml");
  c.case_name = r.text("case_name");
  c.icedem_version = r.text("icedem_version");
  c.git_commit = r.text("git_commit");
  c.time = r.real("time");
  c.steps = r.integer("steps");
  c.dt = r.real("dt");
  c.last_step = r.real("last_step");
  c.tensile = static_cast<std::uint64_t>(r.integer("tensile"));
  c.shear = static_cast<std::uint64_t>(r.integer("shear"));
  c.next_load = r.real("next_load");
  c.next_snapshot = r.real("next_snapshot");
  c.next_checkpoint = r.real("next_checkpoint");
  c.wall_seconds = r.real("wall_seconds");
  c.cursor.load_rows = static_cast<std::size_t>(r.integer("load_rows"));
  c.cursor.fracture_rows = static_cast<std::size_t>(r.integer("fracture_rows"));
  // Written before output.panel_interval existed: one panel row per load row.
  c.cursor.panel_rows = r.hasRootAttribute("panel_rows")
                            ? static_cast<std::size_t>(r.integer("panel_rows"))
                            : c.cursor.load_rows;
  c.cursor.snapshots = static_cast<std::size_t>(r.integer("snapshots"));
  c.interval_contacts = r.real("interval_contacts");
  c.interval_start_time = r.real("interval_start_time");
  c.interval_start_travel = r.real("interval_start_travel");
  c.interval_steps = r.integer("interval_steps");
  c.interval_force = r.one3("interval/force");
  c.interval_moment = r.one3("interval/moment");

  for (const std::string& name : r.members("ship")) {
    const std::string path = "ship/" + name;
    c.ship_state.emplace_back(name, r.read<double>(path, 1, r.cols(path)));
  }

  const std::size_t n = r.rows("particles/radius");
  ice::ParticleState& p = c.particles;
  p.position = r.vec3("particles/position", n);
  p.velocity = r.vec3("particles/velocity", n);
  p.angular_velocity = r.vec3("particles/angular_velocity", n);
  p.force = r.vec3("particles/force", n);
  p.torque = r.vec3("particles/torque", n);
  const auto orientation = r.read<double>("particles/orientation", n, 4);
  p.orientation.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.orientation[i].coeffs() << orientation[4 * i], orientation[4 * i + 1], orientation[4 * i + 2],
        orientation[4 * i + 3];
  }
  c.radius = r.read<double>("particles/radius", n, 0);

  const std::size_t m = r.rows("bonds/intact");
  ice::BondState& b = c.bonds;
  b.intact = r.read<std::uint8_t>("bonds/intact", m, 0);
  b.normal_force = r.read<double>("bonds/normal_force", m, 0);
  b.shear_force = r.vec3("bonds/shear_force", m);
  b.twist_moment = r.read<double>("bonds/twist_moment", m, 0);
  b.bend_moment = r.vec3("bonds/bend_moment", m);
  b.normal = r.vec3("bonds/normal", m);
  b.sigma_max = r.read<double>("bonds/sigma_max", m, 0);
  b.tau_max = r.read<double>("bonds/tau_max", m, 0);

  c.built_at = r.vec3("contacts/built_at", n);
  c.offsets = r.read<std::uint32_t>("contacts/offsets", n + 1, 0);
  const std::size_t pairs = r.rows("contacts/neighbours");
  c.neighbours = r.read<std::uint32_t>("contacts/neighbours", pairs, 0);
  c.tangential = r.vec3("contacts/tangential", pairs);
  c.overlap = r.read<double>("contacts/overlap", pairs, 0);

  const std::size_t h = r.rows("hull_contacts/particle");
  const auto particle = r.read<std::uint32_t>("hull_contacts/particle", h, 0);
  const auto kind = r.read<std::uint8_t>("hull_contacts/kind", h, 0);
  const auto a = r.read<std::uint32_t>("hull_contacts/a", h, 0);
  const auto bb = r.read<std::uint32_t>("hull_contacts/b", h, 0);
  const auto spring = r.vec3("hull_contacts/spring", h);
  c.hull_springs.resize(h);
  for (std::size_t k = 0; k < h; ++k) {
    if (kind[k] > static_cast<std::uint8_t>(coupling::Feature::Vertex) || particle[k] >= n) {
      r.bad(fmt::format("hull contact {} has feature kind {} / particle {}", k, kind[k],
                        particle[k]));
    }
    c.hull_springs[k] = {
        particle[k], {static_cast<coupling::Feature>(kind[k]), a[k], bb[k]}, spring[k]};
  }

  const std::size_t rows = r.rows("loads/distance");
  c.load_distance = r.read<double>("loads/distance", rows, 0);
  c.load_force = r.vec3("loads/force", rows);
  if (r.contains("loads/speed")) {
    c.load_speed = r.read<double>("loads/speed", rows, 0);
    c.load_thrust = r.read<double>("loads/thrust", rows, 0);
  }

  if (r.contains("panels")) {
    const std::size_t np = r.rows("panels/sum");
    c.panel_sum = r.read<double>("panels/sum", np, 0);
    c.panel_peak = r.read<double>("panels/peak", np, 0);
    // The open panel interval; a checkpoint written before output.panel_interval existed
    // has one panel row per load row: its panel interval is the open load interval.
    if (r.hasAttribute("panels", "steps")) {
      c.panel_steps = r.integer("panels", "steps");
      c.panel_load_rows = static_cast<int>(r.integer("panels", "load_rows"));
      c.panel_start_time = r.real("panels", "start_time");
      c.panel_start_travel = r.real("panels", "start_travel");
    } else {
      c.panel_steps = c.interval_steps;
      c.panel_load_rows = 0;
      c.panel_start_time = c.interval_start_time;
      c.panel_start_travel = c.interval_start_travel;
    }
    PanelStatistics::State& ps = c.panel_stats;
    ps.pressure_area = r.read<double>("panels/pressure_area", r.rows("panels/pressure_area"), 0);
    ps.rows = r.integer("panels", "rows");
    ps.max_pressure = r.real("panels", "max_pressure");
    ps.max_pressure_panel = r.integer("panels", "max_pressure_panel");
    ps.max_pressure_travel = r.real("panels", "max_pressure_travel");
    ps.max_line_load = r.real("panels", "max_line_load");
    ps.max_line_load_x = r.real("panels", "max_line_load_x");
    ps.max_line_load_side = r.integer("panels", "max_line_load_side");
    ps.max_line_load_travel = r.real("panels", "max_line_load_travel");
  }
  c.flood.flooded = r.read<std::uint8_t>("flooding/flooded", n, 0);
  c.flood.progress = r.read<double>("flooding/progress", n, 0);

  c.sleeping = r.contains("sleep");
  if (c.sleeping) {
    ice::SleepState& s = c.sleep;
    s.awake = r.read<std::uint8_t>("sleep/awake", n, 0);
    s.quiet_time = r.read<double>("sleep/quiet_time", n, 0);
    s.moving = r.read<std::uint8_t>("sleep/moving", n, 0);
    c.bond_force = r.vec3("sleep/bond_force", m);
    c.contact_force = r.vec3("sleep/contact_force", pairs);
    // (absent in a checkpoint of an earlier build: restoreSleepState takes the last loads)
    if (r.contains("sleep/asleep_load")) s.asleep_load = r.vec3("sleep/asleep_load", n);
    const auto count = [&](const char* name) {
      return static_cast<std::uint64_t>(r.integer("sleep", name));
    };
    s.steps_since_check = static_cast<std::uint32_t>(count("steps_since_check"));
    s.time_since_check = r.real("sleep", "time_since_check");
    s.steps = count("steps");
    s.awake_particle_steps = count("awake_particle_steps");
    s.sleeps = count("sleeps");
    s.wakes = count("wakes");
    for (int r = 0; r < ice::kWakeReasons; ++r)
      s.wakes_by[r] = count((std::string("wakes_") + ice::kWakeReasonNames[r]).c_str());
  }
  return c;
}

}  // namespace icedem::app
