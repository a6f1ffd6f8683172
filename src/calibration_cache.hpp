// Cache of the virtual strength tests (ice/calibrate.hpp) so that `icedem run` can report
// the case ice's own flexural strength and modulus (summary.json "empirical",
// docs/model.md#empirical-formulas) without re-running the test every time.
//
// Key: every IceParams field that changes the test result (thickness, density, layers,
// size_jitter, seed, the contact and bond laws) plus the test's options and a format
// version; not the sheet length/width, gravity, water or boundary (the specimen switches
// them off). Files: $XDG_CACHE_HOME/icedem/<test>-<hash>.json (fallback ~/.cache/icedem/);
// each file repeats the full key text, so a hash collision reads as a miss. When the
// directory cannot be created or written the cache is silently absent.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "icedem/ice/calibrate.hpp"
#include "icedem/ice/params.hpp"

namespace icedem::app {

/// The cache folder, created on demand; empty when there is none (no HOME, not writable).
std::filesystem::path calibrationCacheDir();

/// Canonical text of everything the result depends on (the hash input).
std::string calibrationKey(ice::StrengthTest test, const ice::IceParams& p,
                           const ice::CalibrationOptions& o = {});

/// A stored result (scalars and geometry; the load curve is not cached), or nothing.
std::optional<ice::CalibrationResult> cachedResult(ice::StrengthTest test, const ice::IceParams& p,
                                                   const ice::CalibrationOptions& o = {});
/// Stores a result; returns false (silently) when there is no writable cache.
bool storeResult(const ice::CalibrationResult& r, const ice::IceParams& p,
                 const ice::CalibrationOptions& o = {});

inline std::optional<ice::CalibrationResult> cachedFlexural(const ice::IceParams& p) {
  return cachedResult(ice::StrengthTest::Flexural, p);
}
inline bool storeFlexural(const ice::IceParams& p, const ice::CalibrationResult& r) {
  return storeResult(r, p);
}

/// The `icedem calibrate --json` object of a result (docs/calibration.md): flexural_strength or
/// compressive_strength, effective_modulus, bond_tensile_strength, geometry {...}, plus the peak,
/// first-failure and broken-bond figures; `curve` [[displacement m, force N], ...] when asked for.
nlohmann::json calibrationJson(const ice::CalibrationResult& r, bool with_curve = false);
/// Inverse of calibrationJson (without the curve); throws nlohmann::json::exception.
ice::CalibrationResult calibrationFromJson(const nlohmann::json& j);

/// σ_f and E of the case's ice from the default three-point test (cache, or run it and
/// store it: about a second for layers = 1, a minute for layers = 3).
struct IceStrengthEstimate {
  double flexural_strength = 0.0;  ///< Pa, σ_f = 3 F_max L / (2 b h²)
  double young_modulus = 0.0;      ///< Pa, apparent modulus of the same test
  bool from_cache = false;
  std::string source;  ///< e.g. "virtual three-point bending (icedem calibrate flexural), cached"
};
/// Throws what flexuralTest throws (std::invalid_argument, std::runtime_error).
IceStrengthEstimate calibratedIceStrength(const ice::IceParams& p);

}  // namespace icedem::app
