#include "io/results_writer.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

#include "io/durable_file.hpp"
#include "version.hpp"

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d arrays are [N x 3] doubles");

/// Writes `text` to `target` through a temporary file and a rename, so that a reader (ParaView
/// while the run goes on) never sees half a file.
void writeAtomically(const fs::path& target, const std::string& text) {
  const fs::path tmp =
      target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw std::runtime_error("cannot write " + target.string() + ": " + ec.message());
}

std::span<const double> flat(std::span<const Eigen::Vector3d> v) {
  return {v.empty() ? nullptr : v.data()->data(), 3 * v.size()};
}

std::string snapshotName(std::size_t i) {
  return fmt::format("{:06d}", i);
}

h5::Dataset series(h5::Group& g, std::string_view name, std::size_t cols, std::string_view unit,
                   bool is_double = true) {
  h5::Dataset d = is_double ? g.createExtendible<double>(name, cols, 1024)
                            : g.createExtendible<std::uint32_t>(name, cols, 1024);
  d.setAttribute("unit", unit);
  return d;
}

}  // namespace

ResultsWriter::ResultsWriter(const fs::path& dir, const CaseConfig& config)
    : dir_(dir), file_(dir / "results.h5") {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot create output folder {}: {}", dir_.string(), ec.message()));
  h5_ = h5::File::create(file_);
  h5_.setAttribute("case_toml", config.resolved_toml);
  h5_.setAttribute("icedem_version", icedem_version);
  h5_.setAttribute("git_commit", git_commit);

  loads_ = h5_.createGroup("loads");
  load_time_ds_ = series(loads_, "time", 0, "s");
  load_distance_ds_ = series(loads_, "distance", 0, "m");
  load_force_ds_ = series(loads_, "force", 3, "N");
  load_moment_ds_ = series(loads_, "moment", 3, "N m");
  load_contacts_ds_ = series(loads_, "contacts", 0, "1");
  snapshots_group_ = h5_.createGroup("snapshots");
  bonds_ = h5_.createGroup("bonds");
  intact_ = bonds_.createGroup("intact");
  fracture_ = h5_.createGroup("fracture");
  fr_time_ds_ = series(fracture_, "time", 0, "s");
  fr_bond_ds_ = series(fracture_, "bond", 0, "1", false);
  fr_mode_ds_ = fracture_.createExtendible<std::int32_t>("mode", 0, 1024);
  fr_mode_ds_.setAttribute("unit", "0 tensile, 1 shear");
  fr_position_ds_ = series(fracture_, "position", 3, "m");

  reserveBuffers();
  h5_.flush();
}

ResultsWriter::ResultsWriter(const fs::path& dir, const Cursor& cursor)
    : dir_(dir), file_(dir / "results.h5") {
  const fs::path copy = checkpointCopyPath(dir);
  if (fs::exists(copy)) {
    copyFileDurably(copy, file_);
  } else if (!fs::exists(file_)) {
    throw std::runtime_error(fmt::format("cannot resume: {} does not exist", file_.string()));
  } else {
    spdlog::warn("{} is missing: resuming from {} as it was left, which a crash may have damaged",
                 copy.string(), file_.string());
  }
  h5_ = h5::File::openReadWrite(file_);
  loads_ = h5_.openGroup("loads");
  load_time_ds_ = loads_.openDataset("time");
  load_distance_ds_ = loads_.openDataset("distance");
  load_force_ds_ = loads_.openDataset("force");
  load_moment_ds_ = loads_.openDataset("moment");
  load_contacts_ds_ = loads_.openDataset("contacts");
  snapshots_group_ = h5_.openGroup("snapshots");
  bonds_ = h5_.openGroup("bonds");
  intact_ = bonds_.openGroup("intact");
  fracture_ = h5_.openGroup("fracture");
  fr_time_ds_ = fracture_.openDataset("time");
  fr_bond_ds_ = fracture_.openDataset("bond");
  fr_mode_ds_ = fracture_.openDataset("mode");
  fr_position_ds_ = fracture_.openDataset("position");

  const auto shorter = [&](std::size_t have, std::size_t want, const char* what) {
    if (have < want) {
      throw std::runtime_error(fmt::format(
          "cannot resume: {} holds {} {} but the checkpoint needs {} (the file was not flushed "
          "at the checkpoint?)",
          file_.string(), have, what, want));
    }
  };
  for (h5::Dataset* d : {&load_time_ds_, &load_distance_ds_, &load_force_ds_, &load_moment_ds_,
                         &load_contacts_ds_}) {
    shorter(d->rows(), cursor.load_rows, "load rows");
    d->resize(cursor.load_rows);
  }
  for (h5::Dataset* d : {&fr_time_ds_, &fr_bond_ds_, &fr_mode_ds_, &fr_position_ds_}) {
    shorter(d->rows(), cursor.fracture_rows, "fracture rows");
    d->resize(cursor.fracture_rows);
  }
  load_rows_written_ = cursor.load_rows;
  fracture_rows_written_ = cursor.fracture_rows;
  if (h5_.contains("panels")) {
    panels_ = h5_.openGroup("panels");
    panel_force_ds_ = panels_.openDataset("force");
    panel_peak_ds_ = panels_.openDataset("peak_force");
    panel_region_ds_ = panels_.openDataset("region_force");
    panel_count_ = panel_force_ds_.cols();
    panel_chunk_rows_ = std::max<std::size_t>(1, 65536 / std::max<std::size_t>(panel_count_, 1));
    std::vector<h5::Dataset*> rows = {&panel_force_ds_, &panel_peak_ds_, &panel_region_ds_};
    if (panels_.contains("time")) {
      panel_time_ds_ = panels_.openDataset("time");
      rows.push_back(&panel_time_ds_);
    }
    if (h5_.contains("hull") && panel_time_ds_.valid()) {
      const h5::Group hull = h5_.openGroup("hull");
      hull_pressure_ds_ = hull.openDataset("pressure");
      hull_peak_ds_ = hull.openDataset("peak_pressure");
      rows.push_back(&hull_pressure_ds_);
      rows.push_back(&hull_peak_ds_);
      const h5::Dataset panel = hull.openDataset("panel");
      hull_panel_ = panel.read<std::uint32_t>();
      hull_vertices_ = hull.openDataset("vertices").rows();
      panel_area_ = panels_.openDataset("area").read<double>();
    }
    for (h5::Dataset* d : rows) {
      shorter(d->rows(), cursor.panel_rows, "panel rows");
      d->resize(cursor.panel_rows);
    }
    panel_rows_written_ = cursor.panel_rows;
    if (panel_time_ds_.valid()) {
      panel_times_ = panel_time_ds_.read<double>();
      panel_times_.resize(cursor.panel_rows);
    }
    reservePanelRows();
  }

  has_pairs_ = bonds_.contains("pairs");
  if (has_pairs_) bond_count_ = bonds_.openDataset("pairs").rows();
  for (const std::string& name : snapshots_group_.members()) {
    const std::size_t index = std::stoul(name);
    if (index >= cursor.snapshots) {
      snapshots_group_.remove(name);
      intact_.remove(name);
    }
  }
  shorter(snapshots_group_.members().size(), cursor.snapshots, "snapshots");
  for (std::size_t i = 0; i < cursor.snapshots; ++i) {
    const std::string name = snapshotName(i);
    const h5::Group g = snapshots_group_.openGroup(name);
    snapshots_.push_back({g.doubleAttribute("time"), g.openDataset("radius").rows(),
                          g.contains("floe"), intact_.contains(name), g.contains("contact_force"),
                          g.contains("flooded")});
  }

  reserveBuffers();
  h5_.flush();
  writeXdmf();
}

ResultsWriter::~ResultsWriter() {
  try {
    flush();
  } catch (const std::exception& e) {
    spdlog::error("closing {}: {}", file_.string(), e.what());
  }
}

void ResultsWriter::reserveBuffers() {
  for (auto* v : {&load_time_, &load_distance_, &load_contacts_, &fracture_time_})
    v->reserve(kBufferRows);
  for (auto* v : {&load_force_, &load_moment_, &fracture_position_}) v->reserve(3 * kBufferRows);
  fracture_bond_.reserve(kBufferRows);
  fracture_mode_.reserve(kBufferRows);
}

void ResultsWriter::appendLoad(double time, double distance, const Eigen::Vector3d& force,
                               const Eigen::Vector3d& moment, double contacts) {
  load_time_.push_back(time);
  load_distance_.push_back(distance);
  load_force_.insert(load_force_.end(), force.data(), force.data() + 3);
  load_moment_.insert(load_moment_.end(), moment.data(), moment.data() + 3);
  load_contacts_.push_back(contacts);
  if (load_time_.size() >= kBufferRows) writeLoads();
}

void ResultsWriter::appendFracture(double time, std::uint32_t bond, int mode,
                                   const Eigen::Vector3d& position) {
  fracture_time_.push_back(time);
  fracture_bond_.push_back(bond);
  fracture_mode_.push_back(mode);
  fracture_position_.insert(fracture_position_.end(), position.data(), position.data() + 3);
  if (fracture_time_.size() >= kBufferRows) writeFractures();
}

void ResultsWriter::writeLoads() {
  if (load_time_.empty()) return;
  load_time_ds_.append<double>(load_time_);
  load_distance_ds_.append<double>(load_distance_);
  load_force_ds_.append<double>(load_force_);
  load_moment_ds_.append<double>(load_moment_);
  load_contacts_ds_.append<double>(load_contacts_);
  load_rows_written_ += load_time_.size();
  for (auto* v : {&load_time_, &load_distance_, &load_force_, &load_moment_, &load_contacts_})
    v->clear();
}

void ResultsWriter::writeFractures() {
  if (fracture_time_.empty()) return;
  fr_time_ds_.append<double>(fracture_time_);
  fr_bond_ds_.append<std::uint32_t>(fracture_bond_);
  fr_mode_ds_.append<std::int32_t>(fracture_mode_);
  fr_position_ds_.append<double>(fracture_position_);
  fracture_rows_written_ += fracture_time_.size();
  fracture_time_.clear();
  fracture_bond_.clear();
  fracture_mode_.clear();
  fracture_position_.clear();
}

void ResultsWriter::writePanels(const ship::HullPanels& panels,
                                const ship::PanelRegionBounds& bounds) {
  if (panels_.valid()) throw std::logic_error("ResultsWriter: /panels written twice");
  panels_ = h5_.createGroup("panels");
  panel_count_ = panels.size();
  std::string names;
  for (const auto& n : ship::kHullRegionNames) {
    if (!names.empty()) names += ',';
    names += n;
  }
  panels_.setAttribute("regions", names);
  panels_.setAttribute("size", panels.panelSize());
  panels_.setAttribute("frame_spacing", panels.frameSpacing());
  panels_.setAttribute("bow_aft_x", bounds.bow_aft_x);
  panels_.setAttribute("bow_intermediate_aft_x", bounds.bow_intermediate_aft_x);
  panels_.setAttribute("midbody_aft_x", bounds.midbody_aft_x);
  panels_.setAttribute("ice_belt_bottom_z", bounds.ice_belt_bottom_z);
  panels_.setAttribute("ice_belt_top_z", bounds.ice_belt_top_z);
  panels_.write<double>("area", panels.area()).setAttribute("unit", "m^2");
  panels_.write<double>("centroid", flat(panels.centroid()), 3)
      .setAttribute("unit", "m, body frame");
  panels_.write<double>("normal", flat(panels.normal()), 3)
      .setAttribute("unit", "1, outward, body frame");
  std::vector<std::uint8_t> region(panels.size());
  std::vector<std::int32_t> frame(panels.frame().begin(), panels.frame().end());
  for (std::uint32_t p = 0; p < panels.size(); ++p)
    region[p] = static_cast<std::uint8_t>(panels.region()[p]);
  panels_.write<std::uint8_t>("region", region)
      .setAttribute("unit", "index into the attribute regions");
  panels_.write<std::int32_t>("frame", frame)
      .setAttribute("unit", "floor(centroid x / frame_spacing)");
  // Chunks of ~64k values (a few rows of a big hull, many of a small one).
  panel_chunk_rows_ = std::max<std::size_t>(1, 65536 / std::max<std::size_t>(panel_count_, 1));
  panel_force_ds_ =
      panels_.createCompressed<double>("force", panel_count_, panel_chunk_rows_, 4, true);
  panel_force_ds_.setAttribute("unit", "N");
  panel_peak_ds_ =
      panels_.createCompressed<double>("peak_force", panel_count_, panel_chunk_rows_, 4, true);
  panel_peak_ds_.setAttribute("unit", "N");
  panel_region_ds_ = panels_.createExtendible<double>("region_force", ship::kHullRegions, 1024);
  panel_region_ds_.setAttribute("unit", "N");
  panel_time_ds_ = panels_.createExtendible<double>("time", 0, 1024);
  panel_time_ds_.setAttribute("unit", "s, middle of the row's interval");

  h5::Group hull = h5_.createGroup("hull");
  // float32 and deflated: the surface is for pictures.
  const std::span<const double> vertices = flat(panels.surfaceVertices());
  h5::Dataset vertices_ds = hull.createCompressed<double>(
      "vertices", 3, std::max<std::size_t>(1, vertices.size() / 3), 4, true);
  vertices_ds.append<double>(vertices);
  vertices_ds.setAttribute("unit", "m, body frame");
  const auto tris = panels.surfaceTriangles();
  const std::span<const std::uint32_t> flat_tris(tris.empty() ? nullptr : tris.data()->data(),
                                                 3 * tris.size());
  h5::Dataset triangles_ds = hull.createCompressed<std::uint32_t>(
      "triangles", 3, std::max<std::size_t>(1, tris.size()), 4);
  triangles_ds.append<std::uint32_t>(flat_tris);
  triangles_ds.setAttribute("unit", "vertex index");
  hull.write<std::uint32_t>("panel", panels.surfacePanel())
      .setAttribute("unit", "index into /panels");
  hull_panel_.assign(panels.surfacePanel().begin(), panels.surfacePanel().end());
  hull_vertices_ = panels.surfaceVertices().size();
  panel_area_.assign(panels.area().begin(), panels.area().end());
  const std::size_t k = std::max<std::size_t>(hull_panel_.size(), 1);
  hull_pressure_ds_ = hull.createCompressed<double>("pressure", hull_panel_.size(),
                                                    std::max<std::size_t>(1, 65536 / k), 4, true);
  hull_pressure_ds_.setAttribute("unit", "Pa, panel force / area");
  hull_peak_ds_ = hull.createCompressed<double>("peak_pressure", hull_panel_.size(),
                                                std::max<std::size_t>(1, 65536 / k), 4, true);
  hull_peak_ds_.setAttribute("unit", "Pa, panel peak_force / area");
  reservePanelRows();
}

void ResultsWriter::reservePanelRows() {
  panel_time_.reserve(panel_chunk_rows_);
  hull_pressure_.reserve(panel_chunk_rows_ * hull_panel_.size());
  hull_peak_.reserve(panel_chunk_rows_ * hull_panel_.size());
  panel_force_.reserve(panel_chunk_rows_ * panel_count_);
  panel_peak_.reserve(panel_chunk_rows_ * panel_count_);
  panel_region_.reserve(panel_chunk_rows_ * ship::kHullRegions);
}

void ResultsWriter::appendPanelRow(double time, std::span<const double> force,
                                   std::span<const double> peak,
                                   std::span<const double> region_force) {
  if (!panels_.valid() || force.size() != panel_count_ || peak.size() != panel_count_ ||
      region_force.size() != static_cast<std::size_t>(ship::kHullRegions))
    throw std::invalid_argument("ResultsWriter::appendPanelRow: sizes do not fit /panels");
  panel_force_.insert(panel_force_.end(), force.begin(), force.end());
  panel_peak_.insert(panel_peak_.end(), peak.begin(), peak.end());
  panel_region_.insert(panel_region_.end(), region_force.begin(), region_force.end());
  panel_time_.push_back(time);
  panel_times_.push_back(time);
  if (hull_pressure_ds_.valid()) {
    for (const std::uint32_t p : hull_panel_) {
      hull_pressure_.push_back(force[p] / panel_area_[p]);
      hull_peak_.push_back(peak[p] / panel_area_[p]);
    }
  }
  if (panel_force_.size() >= panel_chunk_rows_ * panel_count_) writePanelRows();
}

void ResultsWriter::writePanelRows() {
  if (panel_region_.empty()) return;
  panel_force_ds_.append<double>(panel_force_);
  panel_peak_ds_.append<double>(panel_peak_);
  panel_region_ds_.append<double>(panel_region_);
  if (panel_time_ds_.valid()) panel_time_ds_.append<double>(panel_time_);
  if (hull_pressure_ds_.valid()) {
    hull_pressure_ds_.append<double>(hull_pressure_);
    hull_peak_ds_.append<double>(hull_peak_);
  }
  panel_rows_written_ += panel_time_.size();
  panel_force_.clear();
  panel_peak_.clear();
  panel_region_.clear();
  panel_time_.clear();
  hull_pressure_.clear();
  hull_peak_.clear();
}

void ResultsWriter::flush() {
  writeLoads();
  writeFractures();
  writePanelRows();
  h5_.flush();
  writeHullXdmf();
}

fs::path ResultsWriter::checkpointCopyPath(const fs::path& dir) {
  return dir / "checkpoint_results.h5";
}

void ResultsWriter::saveCheckpointCopy() {
  flush();
  copyFileDurably(file_, checkpointCopyPath(dir_));
}

void ResultsWriter::writeBondPairs(const std::vector<std::array<std::uint32_t, 2>>& pairs) {
  if (has_pairs_) throw std::logic_error("ResultsWriter: /bonds/pairs written twice");
  static_assert(sizeof(std::array<std::uint32_t, 2>) == 2 * sizeof(std::uint32_t));
  const std::span<const std::uint32_t> flat_pairs(pairs.empty() ? nullptr : pairs.data()->data(),
                                                  2 * pairs.size());
  h5::Dataset d = bonds_.write<std::uint32_t>("pairs", flat_pairs, 2);
  d.setAttribute("unit", "particle index");
  bond_count_ = pairs.size();
  has_pairs_ = true;
}

void ResultsWriter::writeCellAreas(std::span<const double> cell_area) {
  h5_.createGroup("particles").write<double>("cell_area", cell_area).setAttribute("unit", "m^2");
}

void ResultsWriter::writeSnapshot(double time, std::span<const Eigen::Vector3d> position,
                                  std::span<const Eigen::Vector3d> velocity,
                                  std::span<const double> radius,
                                  std::span<const std::uint32_t> floe,
                                  std::span<const std::uint8_t> intact,
                                  std::span<const double> contact_force,
                                  std::span<const std::uint8_t> flooded) {
  const std::size_t n = position.size();
  if (velocity.size() != n || radius.size() != n || (!floe.empty() && floe.size() != n) ||
      (!flooded.empty() && flooded.size() != n)) {
    throw std::invalid_argument(fmt::format(
        "ResultsWriter::writeSnapshot: position {}, velocity {}, radius {}, floe {}, flooded {} "
        "entries differ",
        n, velocity.size(), radius.size(), floe.size(), flooded.size()));
  }
  if (!intact.empty() && (!has_pairs_ || intact.size() != bond_count_)) {
    throw std::invalid_argument(fmt::format(
        "ResultsWriter::writeSnapshot: {} bond flags for {} bond pairs (writeBondPairs first)",
        intact.size(), bond_count_));
  }
  const std::string name = snapshotName(snapshots_.size());
  h5::Group g = snapshots_group_.createGroup(name);
  g.setAttribute("time", time);
  g.write<double>("position", flat(position), 3).setAttribute("unit", "m");
  g.write<double>("velocity", flat(velocity), 3).setAttribute("unit", "m/s");
  g.write<double>("radius", radius).setAttribute("unit", "m");
  if (!floe.empty()) g.write<std::uint32_t>("floe", floe).setAttribute("unit", "floe label");
  if (contact_force.size() == n)
    g.write<double>("contact_force", contact_force).setAttribute("unit", "N");
  if (!flooded.empty())
    g.write<std::uint8_t>("flooded", flooded).setAttribute("unit", "1 flooded, 0 sealed");
  if (!intact.empty()) {
    h5::Dataset d = intact_.write<std::uint8_t>(name, intact);
    d.setAttribute("time", time);
    d.setAttribute("unit", "1 intact, 0 broken");
  }
  snapshots_.push_back(
      {time, n, !floe.empty(), !intact.empty(), contact_force.size() == n, !flooded.empty()});
  flush();
  writeXdmf();
}

void ResultsWriter::writeXdmf() const {
  const std::string h5name = file_.filename().string();
  std::string x =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n <Domain>\n"
      "  <Grid Name=\"ice\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const auto item = [&](std::size_t rows, std::size_t cols, const char* type, int precision,
                        const std::string& path) {
    const std::string dims = cols ? fmt::format("{} {}", rows, cols) : fmt::format("{}", rows);
    return fmt::format(
        "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
        "Format=\"HDF\">{}:{}</DataItem>",
        dims, type, precision, h5name, path);
  };
  for (std::size_t i = 0; i < snapshots_.size(); ++i) {
    const SnapshotInfo& s = snapshots_[i];
    const std::string base = "/snapshots/" + snapshotName(i);
    x += fmt::format("   <Grid Name=\"particles_{}\" GridType=\"Uniform\">\n", snapshotName(i));
    x += fmt::format("    <Time Value=\"{}\"/>\n", s.time);
    x += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\"/>\n",
        s.particles);
    x += "    <Geometry GeometryType=\"XYZ\">" +
         item(s.particles, 3, "Float", 8, base + "/position") + "</Geometry>\n";
    x += "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">" +
         item(s.particles, 3, "Float", 8, base + "/velocity") + "</Attribute>\n";
    x += "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">" +
         item(s.particles, 0, "Float", 8, base + "/radius") + "</Attribute>\n";
    if (s.has_floe) {
      x += "    <Attribute Name=\"floe\" AttributeType=\"Scalar\" Center=\"Node\">" +
           item(s.particles, 0, "UInt", 4, base + "/floe") + "</Attribute>\n";
    }
    if (s.has_contact_force) {
      x += "    <Attribute Name=\"contact_force\" AttributeType=\"Scalar\" Center=\"Node\">" +
           item(s.particles, 0, "Float", 8, base + "/contact_force") + "</Attribute>\n";
    }
    if (s.has_flooded) {
      x += "    <Attribute Name=\"flooded\" AttributeType=\"Scalar\" Center=\"Node\">" +
           item(s.particles, 0, "UChar", 1, base + "/flooded") + "</Attribute>\n";
    }
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n";
  if (has_pairs_) {
    x += "  <Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < snapshots_.size(); ++i) {
      const SnapshotInfo& s = snapshots_[i];
      if (!s.has_intact) continue;
      const std::string name = snapshotName(i);
      x += fmt::format("   <Grid Name=\"bonds_{}\" GridType=\"Uniform\">\n", name);
      x += fmt::format("    <Time Value=\"{}\"/>\n", s.time);
      x += fmt::format(
               "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" "
               "NodesPerElement=\"2\">",
               bond_count_) +
           item(bond_count_, 2, "UInt", 4, "/bonds/pairs") + "</Topology>\n";
      x += "    <Geometry GeometryType=\"XYZ\">" +
           item(s.particles, 3, "Float", 8, "/snapshots/" + name + "/position") + "</Geometry>\n";
      x += "    <Attribute Name=\"intact\" AttributeType=\"Scalar\" Center=\"Cell\">" +
           item(bond_count_, 0, "UChar", 1, "/bonds/intact/" + name) + "</Attribute>\n";
      x += "   </Grid>\n";
    }
    x += "  </Grid>\n";
  }
  x += " </Domain>\n</Xdmf>\n";

  writeAtomically(dir_ / "results.xmf", x);
}

void ResultsWriter::writeHullXdmf() const {
  if (!hull_pressure_ds_.valid()) return;
  const std::string h5name = file_.filename().string();
  const std::size_t k = hull_panel_.size();
  const auto item = [&](const std::string& dims, const char* type, int precision,
                        const std::string& path) {
    return fmt::format(
        "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
        "Format=\"HDF\">{}:{}</DataItem>",
        dims, type, precision, h5name, path);
  };
  // One row of an [m x K] dataset as a HyperSlab (start, stride, count).
  const auto row = [&](std::size_t r, const std::string& path) {
    return fmt::format(
        "<DataItem ItemType=\"HyperSlab\" Dimensions=\"1 {1}\" Type=\"HyperSlab\">"
        "<DataItem Dimensions=\"3 2\" Format=\"XML\">{0} 0 1 1 1 {1}</DataItem>{2}</DataItem>",
        r, k, item(fmt::format("{} {}", panel_times_.size(), k), "Float", 4, path));
  };
  std::string x =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n <Domain>\n"
      "  <Grid Name=\"hull\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string topology =
      fmt::format("    <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">{}</Topology>\n",
                  k, item(fmt::format("{} 3", k), "UInt", 4, "/hull/triangles"));
  const std::string geometry =
      "    <Geometry GeometryType=\"XYZ\">" +
      item(fmt::format("{} 3", hull_vertices_), "Float", 4, "/hull/vertices") + "</Geometry>\n";
  for (std::size_t r = 0; r < panel_times_.size(); ++r) {
    x += fmt::format("   <Grid Name=\"hull_{:06d}\" GridType=\"Uniform\">\n", r);
    x += fmt::format("    <Time Value=\"{}\"/>\n", panel_times_[r]);
    x += topology + geometry;
    x += "    <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\">" +
         row(r, "/hull/pressure") + "</Attribute>\n";
    x += "    <Attribute Name=\"peak_pressure\" AttributeType=\"Scalar\" Center=\"Cell\">" +
         row(r, "/hull/peak_pressure") + "</Attribute>\n";
    x += "    <Attribute Name=\"panel\" AttributeType=\"Scalar\" Center=\"Cell\">" +
         item(fmt::format("{}", k), "UInt", 4, "/hull/panel") + "</Attribute>\n";
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  writeAtomically(dir_ / "hull.xmf", x);
}

}  // namespace icedem::app
