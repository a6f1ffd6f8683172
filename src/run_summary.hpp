// Pieces of summary.json (docs/model.md#outputs) that are not the loop's own: the floe statistics
// and the empirical cross-check (Lindqvist 1989, Riska et al. 1997) for the run's hull and ice.
#pragma once

#include <nlohmann/json.hpp>

#include "case.hpp"
#include "icedem/ice/floes.hpp"
#include "icedem/ship/particulars.hpp"

namespace icedem::app {

/// `floes`: {count, sizes_histogram, mean_area, max_area} of the broken floes (the parent
/// sheet excluded, ice/floes.hpp), plus `particles` in broken floes.
nlohmann::json floeSummaryJson(const ice::FloeStats& floes, std::span<const std::uint8_t> flags);

/// Flexural strength and Young's modulus of the case's ice for the empirical formulas:
/// ice.flexural_strength / ice.young_modulus when set, else from the virtual tests when
/// available. `source` says which; empty optionals when neither is available.
struct IceStrength {
  std::optional<double> flexural_strength;  ///< Pa
  std::optional<double> young_modulus;      ///< Pa
  std::string source;
};
IceStrength empiricalIceStrength(const CaseConfig& config);

/// `empirical`: {lindqvist, riska, flexural_strength, young_modulus} in N and Pa; null
/// with a reason appended to `notes` when a value cannot be computed.
nlohmann::json empiricalJson(const CaseConfig& config, const ship::Particulars& hull,
                             nlohmann::json& notes);

}  // namespace icedem::app
