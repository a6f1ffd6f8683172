// results.h5 + results.xmf of one run (README.md#output-dir, docs/model.md#outputs).
//
// results.h5
//   /                      attributes case_toml (resolved case), icedem_version, git_commit
//   /loads/time      [n]   s, middle of each output interval
//          distance  [n]   m, ship travel since the start
//          force     [n x 3] N, ice on hull, world frame, mean over the interval
//          moment    [n x 3] N m, about the hull reference point, mean over the interval
//          contacts  [n]   mean number of hull contacts over the interval
//   /snapshots/NNNNNN/     attribute time (s); NNNNNN = 000000, 000001, ... in write order
//          position  [N x 3] m      velocity [N x 3] m/s
//          radius    [N] m          floe     [N] floe label (uint32)
//          flooded   [N] 1 water on the particle's top, 0 sealed (uint8)
//   /bonds/pairs     [M x 2] particle indices (uint32)
//          intact/NNNNNN [M]  1 intact, 0 broken (uint8), attribute time; one per snapshot
//          contact_force [N] N, |summed ice-contact and hull forces| per sphere (paper Fig. 4)
//   /fracture/time [b] s, bond [b] (row of /bonds/pairs), mode [b] (0 tensile, 1 shear),
//             position [b x 3] m (bond centre at the break)
//   /panels/         hull panels (docs/local-pressure.md); attributes size, frame_spacing (m),
//                    regions (names, comma-separated), the region bounds (m, body frame)
//          area [P] m^2, centroid [P x 3] m, normal [P x 3] (outward, body frame),
//          region [P] (index into `regions`), frame [P] (line-load bin along x)
//          time [m] s, middle of each panel row's interval (output.panel_interval: one
//          row per /loads row by default, or per k of them)
//          force [m x P] N, interval mean normal force per panel
//          peak_force [m x P] N, largest single-step normal force in the interval (>= 0)
//          region_force [m x R] N, interval mean normal force per region
//          (force and peak_force float32, shuffle + deflate: mostly zeros)
//   /hull/           the panels as a triangle surface for hull.xmf (HullPanels::surface*)
//          vertices [V x 3] m (body frame), triangles [K x 3], panel [K] (index into /panels)
//          pressure [m x K] Pa, peak_pressure [m x K] Pa: each triangle's panel's
//          force / area and peak_force / area per panel row (float32, deflated)
// Every dataset carries a `unit` attribute. Row-based series (/loads, /fracture) are
// extendible and chunked; rows are buffered in memory and written when the buffer fills or
// on flush(). flush() also H5Fflush-es.
//
// Crash safety (README.md#output-dir, "Flush policy and crash safety"): HDF5 updates a file in
// place, so a process killed between two flushes can leave results.h5 with chunks or metadata that
// belong to neither flush (a rewritten compressed edge chunk, reused free space). At every
// checkpoint the flushed file is therefore copied to checkpoint_results.h5
// (saveCheckpointCopy); a resume starts from that copy, never from the results.h5 the crash
// left.
//
// results.xmf (XDMF 3) is rewritten after every snapshot: a temporal collection "ice" of
// polyvertex grids (velocity, radius, floe as point data) and, once bond pairs are written, a
// temporal collection "bonds" of 2-node polylines with `intact` as cell data. ParaView:
// File > Open results.xmf (reader "XDMF Reader" or "Xdmf3ReaderT").
//
// hull.xmf (XDMF 3, with /panels) is rewritten at every flush(): a temporal collection "hull"
// of the /hull surface in the body frame, one grid per panel row, with `pressure` and
// `peak_pressure` as cell data: the hull pressure map over time.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "case/case.hpp"
#include "icedem/ship/panels.hpp"
#include "io/h5.hpp"

namespace icedem::app {

class ResultsWriter {
 public:
  /// Creates `dir` (and parents) and dir/results.h5 (replacing an old one) with the root
  /// attributes. Throws std::runtime_error naming the path.
  ResultsWriter(const std::filesystem::path& dir, const CaseConfig& config);
  /// Where a checkpoint left results.h5: rows and snapshots written up to it.
  struct Cursor {
    std::size_t load_rows = 0;
    std::size_t fracture_rows = 0;
    std::size_t snapshots = 0;
    std::size_t panel_rows = 0;
  };
  /// Resume: replaces dir/results.h5 by dir/checkpoint_results.h5 when that exists (the file
  /// as the checkpoint left it, or as a later checkpoint that was cut off left it), reopens it
  /// read-write and cuts it back to `cursor` (rows, snapshots and bond flags written after the
  /// checkpoint are dropped, so the resumed run writes them again). Throws std::runtime_error
  /// naming the file when it is unreadable or shorter than the cursor.
  ResultsWriter(const std::filesystem::path& dir, const Cursor& cursor);
  /// The copy a checkpoint keeps of results.h5: dir/checkpoint_results.h5.
  static std::filesystem::path checkpointCopyPath(const std::filesystem::path& dir);
  /// Writes buffered rows and closes: the file is complete even when the run stopped early.
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// One /loads row (buffered). time s, distance m, force N, moment N m, contacts (mean count).
  void appendLoad(double time, double distance, const Eigen::Vector3d& force,
                  const Eigen::Vector3d& moment, double contacts);
  /// /bonds/pairs, once, before the first snapshot that has bond flags.
  void writeBondPairs(const std::vector<std::array<std::uint32_t, 2>>& pairs);
  /// /particles/cell_area [N] m², once: each sphere's plan-view share of the sheet A_c
  /// (docs/model.md#packing; constant during a run), from which floe areas are summed.
  void writeCellAreas(std::span<const double> cell_area);
  /// One snapshot (written at once, then flush() and results.xmf rewritten). Spans have N
  /// entries (floe, flooded may be empty: not written); intact has M entries (empty: not
  /// written).
  void writeSnapshot(double time, std::span<const Eigen::Vector3d> position,
                     std::span<const Eigen::Vector3d> velocity, std::span<const double> radius,
                     std::span<const std::uint32_t> floe, std::span<const std::uint8_t> intact,
                     std::span<const double> contact_force = {},
                     std::span<const std::uint8_t> flooded = {});
  /// /panels geometry, once, before the first panel row.
  void writePanels(const ship::HullPanels& panels, const ship::PanelRegionBounds& bounds);
  /// True when results.h5 has /panels (written, or found on resume).
  bool hasPanels() const { return panels_.valid(); }
  /// One /panels row (buffered): time s (middle of its interval), force [P], peak_force [P],
  /// region_force [kHullRegions], N; and the /hull pressures from them.
  void appendPanelRow(double time, std::span<const double> force,
                      std::span<const double> peak_force, std::span<const double> region_force);
  /// One /fracture row (buffered). mode 0 tensile, 1 shear; position m.
  void appendFracture(double time, std::uint32_t bond, int mode, const Eigen::Vector3d& position);
  /// Writes buffered rows and H5Fflush-es.
  void flush();
  /// flush(), then copies results.h5 to checkpointCopyPath (copyFileDurably). Call it before
  /// writing the checkpoint, so that a checkpoint never points past its copy.
  void saveCheckpointCopy();

  const std::filesystem::path& file() const { return file_; }
  std::size_t snapshotCount() const { return snapshots_.size(); }
  std::size_t loadRows() const { return load_rows_written_ + load_time_.size(); }
  std::size_t fractureRows() const { return fracture_rows_written_ + fracture_time_.size(); }
  std::size_t panelRows() const { return panel_rows_written_ + panel_time_.size(); }
  Cursor cursor() const { return {loadRows(), fractureRows(), snapshotCount(), panelRows()}; }
  /// The open file, for extra groups (e.g. /floes) written by other parts of the program.
  h5::File& h5() { return h5_; }

 private:
  static constexpr std::size_t kBufferRows = 4096;
  struct SnapshotInfo {
    double time;
    std::size_t particles;
    bool has_floe;
    bool has_intact;
    bool has_contact_force;
    bool has_flooded = false;
  };
  void reserveBuffers();  ///< the row buffers to kBufferRows rows (both constructors)
  void writeLoads();
  void writeFractures();
  void writePanelRows();
  void reservePanelRows();
  void writeXdmf() const;
  void writeHullXdmf() const;

  std::filesystem::path dir_;
  std::filesystem::path file_;
  h5::File h5_;
  h5::Group loads_, snapshots_group_, bonds_, intact_, fracture_;
  h5::Dataset load_time_ds_, load_distance_ds_, load_force_ds_, load_moment_ds_, load_contacts_ds_;
  h5::Dataset fr_time_ds_, fr_bond_ds_, fr_mode_ds_, fr_position_ds_;
  // Row buffers, reserved to kBufferRows at construction.
  std::vector<double> load_time_, load_distance_, load_force_, load_moment_, load_contacts_;
  std::vector<double> fracture_time_, fracture_position_;
  std::vector<std::uint32_t> fracture_bond_;
  std::vector<std::int32_t> fracture_mode_;
  std::size_t load_rows_written_ = 0;
  std::size_t fracture_rows_written_ = 0;
  std::size_t bond_count_ = 0;
  bool has_pairs_ = false;
  // /panels (when the run has panels)
  h5::Group panels_;
  h5::Dataset panel_force_ds_, panel_peak_ds_, panel_region_ds_;
  std::size_t panel_count_ = 0;
  std::size_t panel_chunk_rows_ = 1;
  std::vector<double> panel_force_, panel_peak_, panel_region_;  ///< buffered rows
  h5::Dataset panel_time_ds_;  ///< invalid: resumed from a file written without it
  std::vector<double> panel_time_;
  std::size_t panel_rows_written_ = 0;
  // /hull (with /panels; invalid when resumed from a file written without it)
  h5::Dataset hull_pressure_ds_, hull_peak_ds_;
  std::vector<std::uint32_t> hull_panel_;          ///< [K] panel of each surface triangle
  std::vector<double> panel_area_;                 ///< [P] m^2
  std::vector<double> hull_pressure_, hull_peak_;  ///< buffered rows [rows x K]
  std::size_t hull_vertices_ = 0;
  std::vector<double> panel_times_;  ///< every panel row's time, for hull.xmf
  std::vector<SnapshotInfo> snapshots_;
};

}  // namespace icedem::app
