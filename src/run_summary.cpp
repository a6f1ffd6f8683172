#include "run_summary.hpp"

#include "calibration_cache.hpp"
#include "empirical.hpp"
#include "json_io.hpp"

namespace icedem::app {

nlohmann::json floeSummaryJson(const ice::FloeStats& floes, std::span<const std::uint8_t> flags) {
  const ice::BrokenFloeSummary broken = ice::summarizeBrokenFloes(floes, flags);
  nlohmann::json hist;
  hist["edges"] = broken.histogram.edges;
  hist["counts"] = broken.histogram.counts;
  hist["areas"] = broken.histogram.areas;
  return {{"count", broken.count},
          {"particles", broken.particles},
          {"mean_area", broken.mean_area},
          {"max_area", broken.max_area},
          {"total_area", broken.total_area},
          {"area_weighted_mean_area", broken.area_weighted_mean_area},
          {"sizes_histogram", hist}};
}

IceStrength empiricalIceStrength(const CaseConfig& config) {
  IceStrength s;
  s.flexural_strength = config.empirical.flexural_strength;
  s.young_modulus = config.empirical.young_modulus;
  if (s.flexural_strength && s.young_modulus) {
    s.source = "case (ice.flexural_strength, ice.young_modulus)";
    return s;
  }
  // The same ice as the DEM run: the virtual three-point bending test of the case's lattice
  // (docs/model.md#empirical-formulas), cached by the hash of the ice parameters.
  try {
    const IceStrengthEstimate e = calibratedIceStrength(config.ice);
    std::string from;
    if (!s.flexural_strength) {
      s.flexural_strength = e.flexural_strength;
      from += "flexural_strength";
    }
    if (!s.young_modulus) {
      s.young_modulus = e.young_modulus;
      from += from.empty() ? "young_modulus" : " and young_modulus";
    }
    s.source = from + " from " + e.source;
  } catch (const std::exception& ex) {
    s.source = std::string("virtual flexural test failed: ") + ex.what();
  }
  return s;
}

nlohmann::json empiricalJson(const CaseConfig& config, const ship::Particulars& p,
                             nlohmann::json& notes) {
  EmpiricalHull hull;
  hull.length_waterline = p.length_waterline;
  hull.beam = p.beam_waterline;
  hull.draught = p.draught;
  hull.bow_length = p.bow_length;
  hull.parallel_midbody_length = p.parallel_midbody_length;
  hull.stem_angle_deg = p.stem_angle_deg;
  hull.entrance_angle_deg = p.entrance_angle_deg;
  hull.flare_angle_deg = p.flare_angle_deg;

  const IceStrength strength = empiricalIceStrength(config);
  EmpiricalIce ice;
  ice.thickness = config.ice.thickness;
  ice.density = config.ice.density;
  ice.friction = config.ship.contact.friction;
  ice.flexural_strength = strength.flexural_strength.value_or(0.0);
  ice.young_modulus = strength.young_modulus.value_or(0.0);

  auto optionalJson = [](const std::optional<double>& v) -> nlohmann::json {
    return v ? finiteOrNull(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json out;
  out["flexural_strength"] = optionalJson(strength.flexural_strength);
  out["young_modulus"] = optionalJson(strength.young_modulus);
  out["strength_source"] = strength.source;

  if (strength.flexural_strength && strength.young_modulus) {
    const EmpiricalResult l =
        lindqvist(hull, ice, config.ship.speed, config.ice.water.density, config.ice.gravity);
    out["lindqvist"] = optionalJson(l.total);
    out["lindqvist_terms"] = {{"crushing", optionalJson(l.crushing)},
                              {"bending", optionalJson(l.bending)},
                              {"submersion", optionalJson(l.submersion)}};
    for (const auto& n : l.notes) notes.push_back("lindqvist: " + n);
  } else {
    out["lindqvist"] = nullptr;
    notes.push_back(
        "lindqvist: needs the ice's flexural strength and Young's modulus; set "
        "ice.flexural_strength and ice.young_modulus (icedem calibrate flexural gives them "
        "for the case's ice)");
  }
  const EmpiricalResult r = riska(hull, ice, config.ship.speed);
  out["riska"] = optionalJson(r.total);
  for (const auto& n : r.notes) notes.push_back("riska: " + n);
  return out;
}

}  // namespace icedem::app
