// libFuzzer target: the hull mesh loader. The input bytes are written to a temporary file named
// input ICEDEM_FUZZ_MESH_EXT (".obj" or ".stl": assimp chooses its importer by the extension
// and the content) and loaded with ship::loadHull, as `icedem hull FILE` and `icedem run` do.
//
// Options: mesh_units = "m", up z, forward x, and the draught half the file's z extent (when
// the file can be read at all), so that readable meshes reach every check of prepareHull
// (size, welding, topology, orientation, waterline) instead of stopping at "draught above the
// hull depth".
//
// Contract checked (ship/include/icedem/ship/hull_loader.hpp):
//   - any input either loads or throws ship::MeshError (exit code 2 from the CLI); any other
//     exception escapes and libFuzzer reports it (the CLI would exit 1);
//   - a loaded hull is finite, closed (report.closed), encloses a positive volume and has its
//     keel at z = -draught.
// Note: assimp is Debian's shared library, not instrumented: libFuzzer sees no coverage inside
// it and ASan checks only the allocations it makes, not its reads and writes.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "icedem/ship/hull_loader.hpp"

namespace {

namespace fs = std::filesystem;

/// One file per process (libFuzzer -jobs/-fork run several), removed at exit.
struct TempFile {
  fs::path dir;
  fs::path file;
  TempFile() {
    dir = fs::temp_directory_path() / ("icedem_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    file = dir / (std::string("input") + ICEDEM_FUZZ_MESH_EXT);
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_mesh: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace icedem::ship;
  static const TempFile temp;
  {
    std::ofstream out(temp.file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) fail("cannot write the temporary file");
  }
  MeshOptions options;
  options.units = "m";
  try {
    TriangleMesh raw = readMeshFile(temp.file);
    double zlo = std::numeric_limits<double>::infinity();
    double zhi = -zlo;
    for (const auto& v : raw.vertices) {
      zlo = std::min(zlo, v.z());
      zhi = std::max(zhi, v.z());
    }
    options.draught = std::isfinite(zhi - zlo) && zhi > zlo ? 0.5 * (zhi - zlo) : 1.0;
    const LoadedHull hull = prepareHull(std::move(raw), options, temp.file.string());
    if (!hull.report.closed) fail("a loaded hull is not marked closed");
    if (countBoundaryEdges(hull.mesh) != 0) fail("a loaded hull has boundary edges");
    const double volume = signedVolume(hull.mesh);
    if (!(volume > 0.0) || !std::isfinite(volume)) fail("a loaded hull has no positive volume");
    double keel = std::numeric_limits<double>::infinity();
    for (const auto& v : hull.mesh.vertices) {
      if (!v.allFinite()) fail("a loaded hull has a non-finite vertex");
      keel = std::min(keel, v.z());
    }
    if (std::abs(keel + options.draught) > 1e-9 * (1.0 + options.draught))
      fail("a loaded hull's keel is not at z = -draught");
  } catch (const MeshError&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }
  return 0;
}
