// Helpers shared by the tests/app suites: a scratch folder and a minimal valid case.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace icedem::app::testing {

/// True in an ASan build (3-10x slower): tests of long runs shorten them there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// A fresh folder under the system temp dir, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name() : "t";
    path_ =
        std::filesystem::temp_directory_path() / ("icedem_" + name + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  /// Writes `text` to path()/name and returns the full path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// The smallest valid case: `extra` (from line 1 of the file) plus the required ship.mesh,
/// pointing at a hull.obj placeholder (the case loader checks existence; reading the mesh is
/// the ship module's job). The mesh line goes right after an "[ship]" header in `extra`
/// (shifting later lines by one) or into a trailing [ship] table; none if `extra` sets it.
inline std::filesystem::path writeMinimalCase(const ScratchDir& dir,
                                              const std::string& extra = "") {
  dir.write("hull.obj", "# placeholder\n");
  std::string text = extra;
  const std::string mesh = "mesh = \"hull.obj\"\n";
  if (text.find("mesh =") == std::string::npos) {
    const auto header = text.find("[ship]\n");
    if (header == std::string::npos) {
      text += "\n[ship]\n" + mesh;
    } else {
      text.insert(header + 7, mesh);
    }
  }
  return dir.write("case.toml", text);
}

/// A 12 m boat (the demo icebreaker read in feet) entering 8 m x 5 m of 0.6 m ice, 1.2 m of
/// travel: a whole `icedem run` in well under a second. `extra` is appended (more tables).
inline std::string tinyCase(const std::string& extra = "") {
  return std::string(R"([ice]
length = 8.0
width = 5.0
[ship]
mesh = ")") +
         ICEDEM_SOURCE_DIR + R"(/assets/hulls/demo_icebreaker.obj"
mesh_units = "ft"
draught = 0.7
speed = 2.0
start_gap = 0.1
travel = 1.2
[output]
load_interval = 0.02
snapshot_interval = 0.2
)" + extra;
}

}  // namespace icedem::app::testing
