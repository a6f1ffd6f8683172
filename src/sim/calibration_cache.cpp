#include "sim/calibration_cache.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include "errors.hpp"
#include "io/json_io.hpp"

namespace icedem::app {

namespace {

constexpr int kFormat =
    6;  ///< bump when the test procedure or the sheet generator changes its results

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::filesystem::path cacheFile(ice::StrengthTest test, const std::string& key) {
  const std::filesystem::path dir = calibrationCacheDir();
  if (dir.empty()) return {};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
  return dir / (std::string(ice::testName(test)) + "-" + hex + ".json");
}

}  // namespace

std::filesystem::path calibrationCacheDir() {
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = std::filesystem::path(home) / ".cache";
  } else {
    return {};
  }
  const std::filesystem::path dir = base / "icedem";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0) return {};
  return dir;
}

std::string calibrationKey(ice::StrengthTest test, const ice::IceParams& p,
                           const ice::CalibrationOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "format=" << kFormat << " test=" << ice::testName(test) << " thickness=" << p.thickness
     << " density=" << p.density << " layers=" << p.layers
     << " packing=" << (p.packing == ice::Packing::Random ? "random" : "hexagonal")
     << " size_spread=" << p.size_spread << " size_jitter=" << p.size_jitter << " seed=" << p.seed
     << " contact=" << p.contact.normal_stiffness << ',' << p.contact.stiffness_ratio << ','
     << p.contact.friction << ',' << p.contact.restitution << " bond=" << p.bond.tensile_strength
     << ',' << p.bond.shear_strength << ',' << p.bond.young_modulus << ','
     << p.bond.normal_stiffness << ',' << p.bond.stiffness_ratio << ',' << p.bond.radius_ratio
     << ',' << p.bond.damping_ratio << ',' << p.bond.gap_tolerance
     << " options=" << o.span_over_thickness << ',' << o.rows_per_layer << ','
     << o.rows_scale_with_layers << ',' << o.compression_length_over_width << ','
     << o.compression_rows_per_layer << ',' << o.loading_periods << ',' << o.drop_fraction
     << " angle=" << o.angle_deg << " width=" << o.width;
  return os.str();
}

nlohmann::json calibrationJson(const ice::CalibrationResult& r, bool with_curve) {
  const auto& g = r.geometry;
  nlohmann::json geometry = {{"test", ice::testName(r.test)},
                             {"span", g.span},
                             {"width", g.width},
                             {"thickness", g.thickness},
                             {"length", g.length},
                             {"diameter", g.diameter},
                             {"layers", g.layers},
                             {"rows", g.rows},
                             {"particles", g.particles},
                             {"bonds", g.bonds},
                             {"loaded_particles", g.loaded_particles},
                             {"support_particles", g.support_particles},
                             {"loading_speed", g.loading_speed},
                             {"lowest_period", g.lowest_period},
                             {"time_step", g.time_step},
                             {"steps", g.steps},
                             {"angle_deg", g.angle_deg}};
  nlohmann::json j;
  j["test"] = ice::testName(r.test);
  j[r.test == ice::StrengthTest::Flexural ? "flexural_strength" : "compressive_strength"] =
      finiteOrNull(r.strength);
  j["effective_modulus"] = finiteOrNull(r.effective_modulus);
  j["bond_tensile_strength"] = r.bond_tensile_strength;
  j["bond_shear_strength"] = r.bond_shear_strength;
  j["bond_young_modulus"] = r.bond_young_modulus;
  j["peak_force"] = finiteOrNull(r.peak_force);
  j["peak_displacement"] = finiteOrNull(r.peak_displacement);
  j["first_break_force"] = finiteOrNull(r.first_break_force);
  j["first_break_strength"] = finiteOrNull(r.first_break_strength);
  j["broken_bonds"] = {{"tensile", r.broken_tensile}, {"shear", r.broken_shear}};
  if (r.test == ice::StrengthTest::Flexural)
    j["support_reaction_ratio"] = finiteOrNull(r.support_reaction_ratio);
  j["angle_deg"] = g.angle_deg;
  j["geometry"] = geometry;
  if (with_curve) j["curve"] = r.curve;
  return j;
}

ice::CalibrationResult calibrationFromJson(const nlohmann::json& j) {
  ice::CalibrationResult r;
  r.test = j.at("test").get<std::string>() == "flexural" ? ice::StrengthTest::Flexural
                                                         : ice::StrengthTest::Compressive;
  r.strength =
      j.at(r.test == ice::StrengthTest::Flexural ? "flexural_strength" : "compressive_strength")
          .get<double>();
  r.effective_modulus = j.at("effective_modulus").get<double>();
  r.bond_tensile_strength = j.at("bond_tensile_strength").get<double>();
  r.bond_shear_strength = j.at("bond_shear_strength").get<double>();
  r.bond_young_modulus = j.at("bond_young_modulus").get<double>();
  r.peak_force = j.at("peak_force").get<double>();
  r.peak_displacement = j.at("peak_displacement").get<double>();
  r.first_break_force = j.at("first_break_force").get<double>();
  r.first_break_strength = j.at("first_break_strength").get<double>();
  r.broken_tensile = j.at("broken_bonds").at("tensile").get<std::uint32_t>();
  r.broken_shear = j.at("broken_bonds").at("shear").get<std::uint32_t>();
  if (j.contains("support_reaction_ratio"))
    r.support_reaction_ratio = j.at("support_reaction_ratio").get<double>();
  const auto& g = j.at("geometry");
  auto& o = r.geometry;
  o.span = g.at("span").get<double>();
  o.width = g.at("width").get<double>();
  o.thickness = g.at("thickness").get<double>();
  o.length = g.at("length").get<double>();
  o.diameter = g.at("diameter").get<double>();
  o.layers = g.at("layers").get<int>();
  o.rows = g.at("rows").get<int>();
  o.particles = g.at("particles").get<std::uint32_t>();
  o.bonds = g.at("bonds").get<std::uint32_t>();
  o.loaded_particles = g.at("loaded_particles").get<std::uint32_t>();
  o.support_particles = g.at("support_particles").get<std::uint32_t>();
  o.loading_speed = g.at("loading_speed").get<double>();
  o.lowest_period = g.at("lowest_period").get<double>();
  o.time_step = g.at("time_step").get<double>();
  o.steps = g.at("steps").get<std::uint64_t>();
  o.angle_deg = g.value("angle_deg", 0.0);
  return r;
}

std::optional<ice::CalibrationResult> cachedResult(ice::StrengthTest test, const ice::IceParams& p,
                                                   const ice::CalibrationOptions& o) {
  const std::string key = calibrationKey(test, p, o);
  const std::filesystem::path file = cacheFile(test, key);
  if (file.empty()) return std::nullopt;
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("key").get<std::string>() != key) return std::nullopt;
    return calibrationFromJson(j.at("result"));
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or foreign file: a miss
  }
}

bool storeResult(const ice::CalibrationResult& r, const ice::IceParams& p,
                 const ice::CalibrationOptions& o) {
  const std::string key = calibrationKey(r.test, p, o);
  const std::filesystem::path file = cacheFile(r.test, key);
  if (file.empty()) return false;
  // Write beside and rename: a concurrent reader never sees half a file.
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    if (!out) return false;
    out << nlohmann::json{{"key", key}, {"result", calibrationJson(r)}}.dump(2) << '\n';
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

namespace {

constexpr int kInverseFormat = 1;  ///< bump when the inverse's procedure changes its results
constexpr double kInverseTolerance = 2e-3;  ///< rescale again when the verification misses more
constexpr int kInverseMaxTests = 4;

ice::SheetTargets targetsOf(const CaseConfig& c) {
  ice::SheetTargets t;
  t.young_modulus = c.sheet.young_modulus.value_or(ice::kUnset);
  t.flexural_strength = c.sheet.flexural_strength.value_or(ice::kUnset);
  return t;
}

std::filesystem::path inverseFile(const std::string& key) {
  const std::filesystem::path dir = calibrationCacheDir();
  if (dir.empty()) return {};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
  return dir / (std::string("sheet-material-") + hex + ".json");
}

nlohmann::json inverseJson(const ice::SheetInverse& v) {
  return {{"bond_young_modulus", v.bond_young_modulus},
          {"bond_tensile_strength", v.bond_tensile_strength},
          {"bond_shear_strength", v.bond_shear_strength},
          {"achieved_young_modulus", v.achieved_young_modulus},
          {"achieved_flexural_strength", v.achieved_flexural_strength},
          {"tests", v.tests},
          {"reference", calibrationJson(v.reference)},
          {"verification", calibrationJson(v.verification)}};
}

/// The cached inverse applied to p (the derived bond values written into params).
ice::SheetInverse inverseFromJson(const nlohmann::json& j, const ice::IceParams& p,
                                  const ice::SheetTargets& t) {
  ice::SheetInverse v;
  v.params = p;
  v.bond_young_modulus = j.at("bond_young_modulus").get<double>();
  v.bond_tensile_strength = j.at("bond_tensile_strength").get<double>();
  v.bond_shear_strength = j.at("bond_shear_strength").get<double>();
  v.achieved_young_modulus = j.at("achieved_young_modulus").get<double>();
  v.achieved_flexural_strength = j.at("achieved_flexural_strength").get<double>();
  v.tests = j.at("tests").get<int>();
  v.reference = calibrationFromJson(j.at("reference"));
  v.verification = calibrationFromJson(j.at("verification"));
  if (!std::isnan(t.young_modulus)) {
    v.params.bond.young_modulus = v.bond_young_modulus;
    v.params.bond.normal_stiffness = ice::kUnset;
  }
  if (!std::isnan(t.flexural_strength)) {
    v.params.bond.tensile_strength = v.bond_tensile_strength;
    v.params.bond.shear_strength = v.bond_shear_strength;
  }
  return v;
}

}  // namespace

std::string sheetMaterialKey(const ice::IceParams& p, const ice::SheetTargets& t,
                             const ice::CalibrationOptions& o) {
  ice::IceParams q = p;  // the targets stand in for the bond values they derive
  if (!std::isnan(t.young_modulus)) {
    q.bond.young_modulus = t.young_modulus;
    q.bond.normal_stiffness = ice::kUnset;
  }
  if (!std::isnan(t.flexural_strength)) {
    q.bond.tensile_strength = t.flexural_strength;
    q.bond.shear_strength = t.flexural_strength;
  }
  std::ostringstream os;
  os.precision(17);
  os << "inverse=" << kInverseFormat << " targets=" << t.young_modulus << ',' << t.flexural_strength
     << " tolerance=" << kInverseTolerance << " max_tests=" << kInverseMaxTests << " "
     << calibrationKey(ice::StrengthTest::Flexural, q, o);
  return os.str();
}

SheetMaterial resolveSheetMaterial(const CaseConfig& config) {
  SheetMaterial m;
  m.young_modulus = config.sheet.young_modulus;
  m.flexural_strength = config.sheet.flexural_strength;
  m.packing = config.ice.packing == ice::Packing::Random ? "random" : "hexagonal";
  const ice::SheetTargets t = targetsOf(config);
  const ice::CalibrationOptions options;  // the rig of `icedem calibrate flexural`
  const std::string key = sheetMaterialKey(config.ice, t, options);
  const std::filesystem::path file = inverseFile(key);
  if (!file.empty()) {
    std::ifstream in(file);
    if (in) {
      try {
        const nlohmann::json j = nlohmann::json::parse(in);
        if (j.at("key").get<std::string>() == key) {
          m.inverse = inverseFromJson(j.at("result"), config.ice, t);
          m.from_cache = true;
          return m;
        }
      } catch (const std::exception&) {
        // unreadable or foreign file: a miss
      }
    }
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    m.inverse =
        ice::invertSheetMaterial(config.ice, t, options, kInverseTolerance, kInverseMaxTests);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  } catch (const ice::CalibrationDiverged& e) {
    throw DivergenceError(std::string("ice.young_modulus / ice.flexural_strength: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        std::string("deriving the bonds from ice.young_modulus / ice.flexural_strength: ") +
        e.what());
  }
  m.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!file.empty()) {
    const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
    bool ok = false;
    {
      std::ofstream out(tmp);
      if (out) {
        out << nlohmann::json{{"key", key}, {"result", inverseJson(m.inverse)}}.dump(2) << '\n';
        ok = static_cast<bool>(out);
      }
    }
    std::error_code ec;
    if (ok) std::filesystem::rename(tmp, file, ec);
    if (!ok || ec) std::filesystem::remove(tmp, ec);
  }
  storeResult(m.inverse.verification, m.inverse.params, options);
  return m;
}

nlohmann::json sheetMaterialJson(const SheetMaterial& m) {
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  const ice::SheetInverse& v = m.inverse;
  return {{"young_modulus", opt(m.young_modulus)},
          {"flexural_strength", opt(m.flexural_strength)},
          {"achieved_young_modulus", finiteOrNull(v.achieved_young_modulus)},
          {"achieved_flexural_strength", finiteOrNull(v.achieved_flexural_strength)},
          {"bond_young_modulus", finiteOrNull(v.bond_young_modulus)},
          {"bond_tensile_strength", finiteOrNull(v.bond_tensile_strength)},
          {"bond_shear_strength", finiteOrNull(v.bond_shear_strength)},
          {"packing", m.packing},
          {"tests", v.tests}};
}

std::vector<std::string> sheetMaterialLines(const SheetMaterial& m) {
  const ice::SheetInverse& v = m.inverse;
  const auto& g = v.verification.geometry;
  std::vector<std::string> out;
  auto target = [](const std::optional<double>& x, double scale, const char* unit) {
    return x ? fmt::format("target {:.4g} {}", *x / scale, unit) : std::string("no target");
  };
  out.push_back(fmt::format(
      "sheet: E = {:.5g} GPa ({}), sigma_f = {:.5g} MPa ({}), from the virtual three-point "
      "bending test (span {:.3g} m, {} spheres; {} test{}{})",
      v.achieved_young_modulus / 1e9, target(m.young_modulus, 1e9, "GPa"),
      v.achieved_flexural_strength / 1e6, target(m.flexural_strength, 1e6, "MPa"), g.span,
      g.particles, v.tests, v.tests == 1 ? "" : "s",
      m.from_cache ? ", cached" : fmt::format(", {:.2f} s", m.wall_seconds)));
  out.push_back(fmt::format(
      "bonds: ice.bond.young_modulus = {:.6g} Pa{}, ice.bond.tensile_strength = {:.6g} Pa, "
      "ice.bond.shear_strength = {:.6g} Pa{}",
      v.bond_young_modulus, m.young_modulus ? " (derived)" : "", v.bond_tensile_strength,
      v.bond_shear_strength, m.flexural_strength ? " (derived)" : ""));
  return out;
}

}  // namespace icedem::app
