// Hull mesh loading and checking (docs/model.md#hull, #conventions).
//
//   file (OBJ / STL via assimp)  --readMeshFile-->  raw TriangleMesh (file units and axes)
//        --prepareHull-->  checked, welded, outward-wound mesh in the body frame:
//   x forward, y port, z up, metres; x = 0 at midship (middle of the waterline length),
//   y = 0 on the centreline (middle of the waterline beam), z = 0 at the waterline,
//   keel (lowest point) at z = -draught.
//
// Every problem that makes the mesh unusable throws MeshError (exit code 2 from the CLI)
// with a message naming the file, the problem and the remedy. Problems that can be fixed
// without guessing (winding, inverted normals, degenerate / duplicate triangles) are fixed
// and reported as warnings in MeshReport.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/ship/mesh.hpp"

namespace icedem::ship {

/// How to read a mesh file (case keys ship.mesh_units, ship.up_axis, ship.forward_axis,
/// ship.draught).
struct MeshOptions {
  std::string units = "m";         ///< m, cm, mm, in, ft
  std::string up_axis = "z";       ///< file axis that points up: x, y, z, -x, -y, -z
  std::string forward_axis = "x";  ///< file axis that points to the bow
  double draught = 9.0;            ///< m, keel to waterline
};

/// What the checks found and fixed.
struct MeshReport {
  std::string source;          ///< file name (or the name given to prepareHull)
  int input_triangles = 0;     ///< triangles read from the file
  int input_vertices = 0;      ///< vertices read from the file
  int welded_vertices = 0;     ///< vertices merged into another at the same position
  int boundary_edges = 0;      ///< edges used by one triangle only (0 when closed)
  int holes = 0;               ///< connected loops of boundary edges
  int non_manifold_edges = 0;  ///< edges used by more than two triangles
  bool closed = false;         ///< no boundary and no non-manifold edge
  int flipped_triangles = 0;   ///< triangles reoriented to agree with their neighbours
  bool inverted = false;       ///< the whole surface was inward and has been flipped
  int degenerate_removed = 0;  ///< zero-area triangles removed
  int duplicates_removed = 0;  ///< repeated triangles (same three vertices) removed
  int components = 0;          ///< connected surface pieces
  double unit_scale = 1.0;     ///< m per file unit
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< m, body = R * unit_scale * file + offset
  std::vector<std::string> warnings;                 ///< one line per fix applied, for the user
};

/// A mesh problem the user has to fix; what() names the file, the problem and the remedy.
class MeshError : public std::invalid_argument {
 public:
  explicit MeshError(const std::string& what, MeshReport report = {})
      : std::invalid_argument(what), report_(std::move(report)) {}
  /// The checks done up to the failure (e.g. boundary_edges of an open mesh).
  const MeshReport& report() const { return report_; }

 private:
  MeshReport report_;
};

struct LoadedHull {
  TriangleMesh mesh;  ///< body frame, metres, closed, outward-wound
  MeshReport report;
};

/// Reads the triangles of every mesh in an OBJ or STL (ASCII or binary) file with assimp,
/// in file units and axes, without any check. Precision: Debian's assimp 5.2 stores
/// coordinates as float32 (ai_real), so they come back rounded to ~6e-8 relative (~1e-5 m
/// on a 160 m hull); binary STL is float32 by format. Throws MeshError when the file cannot be
/// read or holds no triangles.
TriangleMesh readMeshFile(const std::filesystem::path& file);

/// readMeshFile + prepareHull.
LoadedHull loadHull(const std::filesystem::path& file, const MeshOptions& options);

/// Checks and converts a raw mesh (file units and axes) into the body frame (see above).
/// source_name appears in messages.
LoadedHull prepareHull(TriangleMesh raw, const MeshOptions& options,
                       const std::string& source_name);

/// Metres per unit for "m", "cm", "mm", "in", "ft"; throws MeshError for anything else.
double unitScale(const std::string& units);

/// Signed enclosed volume, m^3 (divergence theorem, sum of p0 . (p1 x p2) / 6); positive
/// for a closed outward-wound mesh.
double signedVolume(const TriangleMesh& mesh);

/// Number of edges used by exactly one triangle (vertex indices, no welding).
int countBoundaryEdges(const TriangleMesh& mesh);

}  // namespace icedem::ship
