// The case-file schema table and everything derived from it (case_schema.hpp).
#include "case/case_schema.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <variant>

#include "errors.hpp"

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// ice.bond.tensile_strength / shear_strength default, Pa: Table 1's maximum bonding strength.
constexpr double kTable1BondStrength = 1.2e6;

/// A key's value; monostate = unset (only for optional keys).
using Value =
    std::variant<std::monostate, double, std::int64_t, bool, std::string, std::vector<std::string>,
                 std::array<double, 3>, std::vector<double>, std::vector<std::array<double, 2>>>;

/// Closed or open interval for numbers.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text() const {
    if (lo == -kInf && hi == kInf) return "any";
    if (hi == kInf) return fmt::format("{} {}", lo_open ? ">" : ">=", fmt::format("{}", lo));
    if (lo == -kInf) return fmt::format("{} {}", hi_open ? "<" : "<=", fmt::format("{}", hi));
    return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
};
const Range kPositive{0.0, kInf, true, false};
const Range kNonNegative{0.0, kInf, false, false};
const Range kAny{};
const Range kRestitution{0.0, 1.0, true, false};

struct Entry {
  CaseKey key;
  Range range;
  std::vector<std::string> choices;  ///< Choice keys
  Value default_value;               ///< monostate: required, optional, or derived
  std::string derived_from;  ///< unset: copy this key's value (ship.contact.normal_stiffness)
  std::function<Value(const CaseConfig&)> get;
  std::function<void(CaseConfig&, const Value&)> set;
};

std::string formatReal(double x);

std::string table1(std::string_view what) {
  return fmt::format("paper Table 1: {}", what);
}

// Builders: `field` is a generic lambda returning a reference to the CaseConfig member.
template <class F>
Entry real(std::string name, std::string unit, double dflt, Range range, std::string desc,
           F field) {
  Entry e;
  e.key = {std::move(name), KeyType::Real, std::move(unit), "", range.text(), std::move(desc)};
  e.range = range;
  e.default_value = dflt;
  e.get = [field](const CaseConfig& c) { return Value(field(c)); };
  e.set = [field](CaseConfig& c, const Value& v) { field(c) = std::get<double>(v); };
  return e;
}

/// Optional real stored as NaN when unset (ice::IceParams convention).
template <class F>
Entry nanReal(std::string name, std::string unit, std::string unset_means, Range range,
              std::string desc, F field) {
  Entry e;
  e.key = {std::move(name),         KeyType::Real, std::move(unit),
           "unset: " + unset_means, range.text(),  std::move(desc)};
  e.key.optional = true;
  e.range = range;
  e.get = [field](const CaseConfig& c) {
    const double x = field(c);
    return std::isnan(x) ? Value{} : Value(x);
  };
  e.set = [field](CaseConfig& c, const Value& v) {
    field(c) = std::holds_alternative<double>(v) ? std::get<double>(v) : ice::kUnset;
  };
  return e;
}

/// Optional real stored as std::optional<double>.
template <class F>
Entry optReal(std::string name, std::string unit, std::string unset_means, Range range,
              std::string desc, F field) {
  Entry e;
  e.key = {std::move(name),         KeyType::Real, std::move(unit),
           "unset: " + unset_means, range.text(),  std::move(desc)};
  e.key.optional = true;
  e.range = range;
  e.get = [field](const CaseConfig& c) {
    const std::optional<double>& x = field(c);
    return x ? Value(*x) : Value{};
  };
  e.set = [field](CaseConfig& c, const Value& v) {
    field(c) = std::holds_alternative<double>(v) ? std::optional<double>(std::get<double>(v))
                                                 : std::nullopt;
  };
  return e;
}

template <class F>
Entry integer(std::string name, std::string unit, std::int64_t dflt, Range range, std::string desc,
              F field) {
  Entry e;
  e.key = {std::move(name), KeyType::Integer, std::move(unit), "", range.text(), std::move(desc)};
  e.range = range;
  e.default_value = dflt;
  e.get = [field](const CaseConfig& c) { return Value(static_cast<std::int64_t>(field(c))); };
  e.set = [field](CaseConfig& c, const Value& v) {
    using T = std::remove_reference_t<decltype(field(c))>;
    field(c) = static_cast<T>(std::get<std::int64_t>(v));
  };
  return e;
}

template <class F>
Entry boolean(std::string name, bool dflt, std::string desc, F field) {
  Entry e;
  e.key = {std::move(name), KeyType::Boolean, "", "", "true | false", std::move(desc)};
  e.default_value = dflt;
  e.get = [field](const CaseConfig& c) { return Value(static_cast<bool>(field(c))); };
  e.set = [field](CaseConfig& c, const Value& v) { field(c) = std::get<bool>(v); };
  return e;
}

/// The key of a choice: its name, the accepted strings (the range "\"a\" | \"b\"") and its
/// description; default, get and set are the caller's.
Entry choiceKey(std::string name, std::vector<std::string> choices, std::string desc) {
  Entry e;
  std::string range;
  for (const auto& ch : choices) range += (range.empty() ? "" : " | ") + fmt::format("\"{}\"", ch);
  e.key = {std::move(name), KeyType::Choice, "", "", range, std::move(desc)};
  e.choices = std::move(choices);
  return e;
}

template <class F>
Entry choice(std::string name, std::string dflt, std::vector<std::string> choices, std::string desc,
             F field) {
  Entry e = choiceKey(std::move(name), std::move(choices), std::move(desc));
  e.default_value = std::move(dflt);
  e.get = [field](const CaseConfig& c) { return Value(field(c)); };
  e.set = [field](CaseConfig& c, const Value& v) { field(c) = std::get<std::string>(v); };
  return e;
}

/// A choice stored as an enum: `names` maps each accepted string to its value.
template <class E, class F>
Entry enumChoice(std::string name, E dflt, std::vector<std::pair<std::string, E>> names,
                 std::string desc, F field) {
  std::vector<std::string> choices;
  std::string dflt_name;
  for (const auto& [n, v] : names) {
    choices.push_back(n);
    if (v == dflt) dflt_name = n;
  }
  Entry e = choiceKey(std::move(name), std::move(choices), std::move(desc));
  e.default_value = std::move(dflt_name);
  e.get = [field, names](const CaseConfig& c) {
    for (const auto& [n, v] : names)
      if (field(c) == v) return Value(n);
    return Value(names.front().first);
  };
  e.set = [field, names](CaseConfig& c, const Value& v) {
    for (const auto& [n, val] : names)
      if (n == std::get<std::string>(v)) field(c) = val;
  };
  return e;
}

/// Fixed-length list of reals stored as std::vector<double> (empty: unset when no default).
template <class F>
Entry realList(std::string name, std::string unit, std::size_t size, std::vector<double> dflt,
               std::string unset_means, Range range, std::string desc, F field) {
  Entry e;
  e.key = {std::move(name), KeyType::RealList, std::move(unit), "", "", std::move(desc)};
  e.key.size = size;
  e.key.range_text =
      fmt::format("{} numbers{}", size, range.text() == "any" ? "" : ", each " + range.text());
  e.range = range;
  if (dflt.empty()) {
    e.key.optional = true;
    e.key.default_text = "unset: " + unset_means;
  } else {
    e.default_value = dflt;
  }
  e.get = [field](const CaseConfig& c) {
    const std::vector<double>& x = field(c);
    return x.empty() ? Value{} : Value(x);
  };
  e.set = [field](CaseConfig& c, const Value& v) {
    field(c) = std::holds_alternative<std::vector<double>>(v) ? std::get<std::vector<double>>(v)
                                                              : std::vector<double>{};
  };
  return e;
}

/// Optional table of [x, y] rows (empty: unset).
template <class F>
Entry table(std::string name, std::string unit, std::string unset_means, std::string desc,
            F field) {
  Entry e;
  e.key = {std::move(name),
           KeyType::Table,
           std::move(unit),
           "unset: " + unset_means,
           "[[x, y], ...], >= 2 rows, x >= 0 ascending",
           std::move(desc)};
  e.key.optional = true;
  e.get = [field](const CaseConfig& c) {
    const auto& x = field(c);
    return x.empty() ? Value{} : Value(x);
  };
  e.set = [field](CaseConfig& c, const Value& v) {
    using T = std::vector<std::array<double, 2>>;
    field(c) = std::holds_alternative<T>(v) ? std::get<T>(v) : T{};
  };
  return e;
}

constexpr std::array<std::string_view, 6> kDofNames{"surge", "sway",  "heave",
                                                    "roll",  "pitch", "yaw"};

constexpr std::array<std::pair<std::string_view, ice::Edge>, 4> kEdgeNames{{
    {"entry", ice::Edge::Entry},
    {"far", ice::Edge::Far},
    {"port", ice::Edge::Port},
    {"starboard", ice::Edge::Starboard},
}};

std::string edgeName(ice::Edge edge) {
  for (const auto& [name, e] : kEdgeNames) {
    if (e == edge) return std::string(name);
  }
  return "?";
}

/// All schema entries, grouped by table in the order of the resolved case.
std::vector<Entry> buildSchema() {
  using C = CaseConfig;
  std::vector<Entry> s;

  // ---- [ice] ----
  s.push_back(real(
      "ice.length", "m", 200.0, kPositive, "sheet length L along x (" + table1("L") + ")",
      [](auto& c) -> auto& { return c.ice.length; }));
  s.push_back(real(
      "ice.width", "m", 80.0, kPositive, "sheet width B along y (" + table1("B") + ")",
      [](auto& c) -> auto& { return c.ice.width; }));
  s.push_back(real(
      "ice.thickness", "m", 0.6, kPositive,
      "ice thickness H; with layers = 1 the particle diameter (" + table1("H_i") + ")",
      [](auto& c) -> auto& { return c.ice.thickness; }));
  s.push_back(real(
      "ice.density", "kg/m^3", 970.0, kPositive, "sea-ice density rho_i (" + table1("rho") + ")",
      [](auto& c) -> auto& { return c.ice.density; }));
  s.push_back(integer(
      "ice.layers", "", 1, Range{1, 64}, "close-packed particle layers; d = H / layers",
      [](auto& c) -> auto& { return c.ice.layers; }));
  s.push_back(enumChoice(
      "ice.packing", ice::Packing::Random,
      {{"random", ice::Packing::Random}, {"hexagonal", ice::Packing::Hexagonal}},
      "sphere placement: \"random\" (disordered, isotropic bonds, one layer; about 3 "
      "times the lattice's steps, docs/model.md#packing) or \"hexagonal\" "
      "(close-packed rows along x, any layers; cracks follow its rows)",
      [](auto& c) -> auto& { return c.ice.packing; }));
  s.push_back(real(
      "ice.size_spread", "", 0.1, Range{0.0, 0.5},
      "random packing: radii uniform in rbar * [1 - spread, 1 + spread] (0.1: a standard "
      "deviation of 5.8 % of the mean, docs/model.md#packing; hexagonal: ignored)",
      [](auto& c) -> auto& { return c.ice.size_spread; }));
  s.push_back(real(
      "ice.size_jitter", "", 0.0, Range{0.0, 1.0, false, true},
      "radii r * (1 - jitter * U[0,1)), seeded; 0 = uniform lattice",
      [](auto& c) -> auto& { return c.ice.size_jitter; }));
  s.push_back(integer(
      "ice.seed", "", 1, kNonNegative, "seed of the random packing and the size jitter",
      [](auto& c) -> auto& { return c.ice.seed; }));
  s.push_back(real(
      "ice.gravity", "m/s^2", 9.81, kNonNegative,
      "gravitational acceleration g, downward; 0 switches gravity off",
      [](auto& c) -> auto& { return c.ice.gravity; }));
  // The sheet's modulus and strength: targets of the virtual bending test from which the bond
  // parameters are derived (applySheetDefaults below, docs/case-reference.md).
  {
    Entry e = optReal(
        "ice.young_modulus", "Pa", "", kPositive,
        "the sheet's elastic modulus E; the bond modulus is derived from it by the case's own "
        "virtual three-point bending test (docs/calibration.md)",
        [](auto& c) -> auto& { return c.sheet.young_modulus; });
    e.key.default_text = fmt::format(
        "{} (first-year sea ice, see below); unset when ice.bond.young_modulus or "
        "ice.bond.normal_stiffness is given",
        formatReal(kDefaultSheetModulus));
    s.push_back(std::move(e));
  }
  s.push_back(optReal(
      "ice.flexural_strength", "Pa", "the bond strengths as given (Table 1: 1.2e6 Pa each)",
      kPositive,
      "the sheet's flexural strength sigma_f; when set, the bond strengths sigma_t = tau_s are "
      "derived from it by the virtual bending test (docs/calibration.md)",
      [](auto& c) -> auto& { return c.sheet.flexural_strength; }));
  // ---- [ice.contact] ----
  s.push_back(real(
      "ice.contact.normal_stiffness", "N/m", 3.8e7, kPositive,
      "particle-particle contact spring K_n (" + table1("K_n") + ")",
      [](auto& c) -> auto& { return c.ice.contact.normal_stiffness; }));
  s.push_back(real(
      "ice.contact.stiffness_ratio", "", 2.0, kPositive,
      "K_n / K_s of the tangential contact spring",
      [](auto& c) -> auto& { return c.ice.contact.stiffness_ratio; }));
  s.push_back(real(
      "ice.contact.friction", "", 0.3, kNonNegative,
      "Coulomb friction mu_pp (" + table1("mu_pp") + ")",
      [](auto& c) -> auto& { return c.ice.contact.friction; }));
  s.push_back(real(
      "ice.contact.restitution", "", 0.4, kRestitution,
      "restitution e_pp -> damping ratio (docs/model.md#damping-ratio-from-restitution; " +
          table1("e_pp") + ")",
      [](auto& c) -> auto& { return c.ice.contact.restitution; }));
  // ---- [ice.bond] ----
  {
    const std::string dflt = formatReal(kTable1BondStrength) + " (" + table1("sigma_max") +
                             "); unset (derived) when ice.flexural_strength is given";
    Entry e = nanReal(
        "ice.bond.tensile_strength", "Pa", "", kPositive,
        "bond tensile strength sigma_t, eq. [1]; not with ice.flexural_strength",
        [](auto& c) -> auto& { return c.ice.bond.tensile_strength; });
    e.key.default_text = dflt;
    s.push_back(std::move(e));
    e = nanReal(
        "ice.bond.shear_strength", "Pa", "", kPositive,
        "bond shear strength tau_s, eq. [2]; not with ice.flexural_strength",
        [](auto& c) -> auto& { return c.ice.bond.shear_strength; });
    e.key.default_text = dflt;
    s.push_back(std::move(e));
  }
  s.push_back(nanReal(
      "ice.bond.young_modulus", "Pa", "derived from ice.young_modulus (virtual bending test)",
      kPositive,
      "bond modulus E_b: k_n per area = E_b / (r_i + r_j); not with ice.young_modulus (the "
      "paper's Table 1 dt corresponds to 6.26e8, a sheet of E = 0.46 GPa)",
      [](auto& c) -> auto& { return c.ice.bond.young_modulus; }));
  s.push_back(nanReal(
      "ice.bond.normal_stiffness", "N/m", "from ice.bond.young_modulus", kPositive,
      "bond normal stiffness k_n * A, instead of ice.bond.young_modulus; not with "
      "ice.young_modulus",
      [](auto& c) -> auto& { return c.ice.bond.normal_stiffness; }));
  s.push_back(real(
      "ice.bond.stiffness_ratio", "", 2.0, kPositive, "bond k_n / k_s",
      [](auto& c) -> auto& { return c.ice.bond.stiffness_ratio; }));
  s.push_back(real(
      "ice.bond.radius_ratio", "", 1.0, Range{0.0, 1.0, true, false},
      "lambda: bond radius R = lambda * min(r_i, r_j)",
      [](auto& c) -> auto& { return c.ice.bond.radius_ratio; }));
  s.push_back(nanReal(
      "ice.bond.damping_ratio", "", "the zeta of ice.contact.restitution", Range{0.0, 1.0},
      "viscous bond damping ratio zeta_b",
      [](auto& c) -> auto& { return c.ice.bond.damping_ratio; }));
  s.push_back(real(
      "ice.bond.gap_tolerance", "", 0.05, Range{0.0, 1.0, false, true},
      "bond every pair whose gap at generation < tolerance * d",
      [](auto& c) -> auto& { return c.ice.bond.gap_tolerance; }));
  // ---- [water] ----
  s.push_back(boolean(
      "water.enabled", true, "buoyancy and drag on; false for dry validation tests",
      [](auto& c) -> auto& { return c.ice.water.enabled; }));
  s.push_back(real(
      "water.density", "kg/m^3", 1025.0, kPositive, "sea-water density rho_w",
      [](auto& c) -> auto& { return c.ice.water.density; }));
  s.push_back(real(
      "water.drag_coefficient", "", 0.15, kNonNegative,
      "translational drag C_d, eq. [3] (paper text: 0.15)",
      [](auto& c) -> auto& { return c.ice.water.drag_coefficient; }));
  s.push_back(real(
      "water.rotational_drag_coefficient", "", 0.15, kNonNegative,
      "rotational drag C_m: M = -1/2 C_m rho_w r^5 |w| w (not in the paper)",
      [](auto& c) -> auto& { return c.ice.water.rotational_drag_coefficient; }));
  {
    Entry e;
    e.key = {"water.current",
             KeyType::Vector3,
             "m/s",
             "",
             "3 finite numbers",
             "water velocity v_w [x, y, z], world frame"};
    e.default_value = std::array<double, 3>{0.0, 0.0, 0.0};
    e.get = [](const C& c) {
      const auto& v = c.ice.water.current;
      return Value(std::array<double, 3>{v.x(), v.y(), v.z()});
    };
    e.set = [](C& c, const Value& v) {
      const auto& a = std::get<std::array<double, 3>>(v);
      c.ice.water.current = Eigen::Vector3d(a[0], a[1], a[2]);
    };
    s.push_back(std::move(e));
  }
  s.push_back(real(
      "water.surface_z", "m", 0.0, kAny, "still-water level z_w",
      [](auto& c) -> auto& { return c.ice.water.surface_z; }));
  s.push_back(boolean(
      "water.sealed_sheet", true,
      "sealed floating sheet (docs/model.md#sealed-floating-sheet): a particle that water cannot "
      "reach (not at a free edge or crack, not flooded) displaces more than its sphere "
      "(water.sealed_foundation), so the intact sheet keeps the Winkler support rho_w g of a "
      "floating plate (default true); false: sphere buoyancy only (docs/model.md#buoyancy), the "
      "earlier model",
      [](auto& c) -> auto& { return c.ice.water.sealed_sheet; }));
  s.push_back(enumChoice(
      "water.sealed_foundation", ice::SealedFoundation::Winkler,
      {{"winkler", ice::SealedFoundation::Winkler}, {"column", ice::SealedFoundation::Column}},
      "what a sealed particle in the water displaces (docs/model.md#sealed-floating-sheet): "
      "\"winkler\" its cell's prism, V(s_rest) + A_c (z_rest - z_c), the floating plate's "
      "foundation rho_w g per area for every deflection from rest (default); \"column\" the "
      "sphere's cap plus the column A_c max(0, z_w - z_top) above its top only (softer "
      "until the top is under water); ignored with water.sealed_sheet = false",
      [](auto& c) -> auto& { return c.ice.water.sealed_foundation; }));
  s.push_back(real(
      "water.flooding_speed_factor", "", 1.0, kPositive,
      "C of the flooding front speed c = C sqrt(g dz), dz the depth of still water over the top "
      "of the particle being flooded; default 1: the shallow-water wave speed (the frictionless "
      "dry-bed dam-break front is 2 sqrt(g dz)) (docs/model.md#flooding)",
      [](auto& c) -> auto& { return c.ice.water.flooding_speed_factor; }));
  // ---- [boundary] ----
  {
    Entry e;
    e.key = {
        "boundary.edges",
        KeyType::EdgeList,
        "",
        "",
        "array of \"entry\" | \"far\" | \"port\" | \"starboard\"",
        "held edges of the sheet (entry x = 0, far x = L, port y = +B/2, starboard y = -B/2), "
        "rigid walls (docs/model.md#boundaries); free side edges on a narrow field let the "
        "sheet be pushed aside (docs/validation.md#side-edges-field-width-and-the-lateral-load)"};
    e.default_value = std::vector<std::string>{"port", "starboard", "far"};
    e.get = [](const C& c) {
      std::vector<std::string> names;
      for (const ice::Edge edge : c.ice.boundary.edges) names.push_back(edgeName(edge));
      return Value(names);
    };
    e.set = [](C& c, const Value& v) {
      c.ice.boundary.edges.clear();
      for (const auto& name : std::get<std::vector<std::string>>(v)) {
        for (const auto& [n, edge] : kEdgeNames) {
          if (n == name) c.ice.boundary.edges.push_back(edge);
        }
      }
    };
    s.push_back(std::move(e));
  }
  s.push_back(nanReal(
      "boundary.width", "m", "one particle diameter", kPositive,
      "particles within this distance of a held edge are boundary elements",
      [](auto& c) -> auto& { return c.ice.boundary.width; }));
  s.push_back(nanReal(
      "boundary.vertical_stiffness", "N/m", "ice.contact.normal_stiffness", kPositive,
      "vertical spring k_v holding boundary elements at their height",
      [](auto& c) -> auto& { return c.ice.boundary.vertical_stiffness; }));
  // ---- [ship] ----
  {
    Entry e;
    e.key = {"ship.mesh",
             KeyType::Path,
             "",
             "required",
             "existing OBJ/STL file",
             "hull surface mesh, relative to the case file's folder"};
    e.key.required = true;
    e.get = [](const C& c) {
      return c.ship.mesh.empty() ? Value{} : Value(c.ship.mesh.generic_string());
    };
    e.set = [](C& c, const Value& v) {
      c.ship.mesh =
          std::holds_alternative<std::string>(v) ? fs::path(std::get<std::string>(v)) : fs::path();
    };
    s.push_back(std::move(e));
  }
  s.push_back(choice(
      "ship.mesh_units", "m", {"m", "cm", "mm", "in", "ft"}, "length unit of the mesh file",
      [](auto& c) -> auto& { return c.ship.mesh_units; }));
  const std::vector<std::string> axes{"x", "y", "z", "-x", "-y", "-z"};
  s.push_back(choice(
      "ship.up_axis", "z", axes, "mesh axis pointing up",
      [](auto& c) -> auto& { return c.ship.up_axis; }));
  s.push_back(choice(
      "ship.forward_axis", "x", axes, "mesh axis pointing forward (to the bow)",
      [](auto& c) -> auto& { return c.ship.forward_axis; }));
  s.push_back(real(
      "ship.draught", "m", 9.0, kPositive, "keel depth below the waterline (paper: 9 m)",
      [](auto& c) -> auto& { return c.ship.draught; }));
  s.push_back(real(
      "ship.speed", "m/s", 1.028, kNonNegative,
      "speed along +x: prescribed (> 0), or a free ship's initial speed (" + table1("V_ship") + ")",
      [](auto& c) -> auto& { return c.ship.speed; }));
  s.push_back(real(
      "ship.start_gap", "m", 1.0, kNonNegative, "bow at x = -start_gap at t = 0",
      [](auto& c) -> auto& { return c.ship.start_gap; }));
  s.push_back(optReal(
      "ship.travel", "m",
      "until the stem is 2 boundary.width before a held far edge (at x = L if it is free)",
      kPositive, "distance the ship moves in the run",
      [](auto& c) -> auto& { return c.ship.travel; }));
  // ---- free-floating ship (docs/free-ship.md) ----
  s.push_back(choice(
      "ship.motion", "prescribed", {"prescribed", "free"},
      "prescribed: constant ship.speed along +x; free: a rigid body under gravity, exact "
      "hydrostatics, hydrodynamics, thrust and the ice load",
      [](auto& c) -> auto& { return c.ship.motion; }));
  {
    Entry e;
    e.key = {"ship.free_dofs",
             KeyType::DofList,
             "",
             "",
             "array of \"surge\" | \"sway\" | \"heave\" | \"roll\" | \"pitch\" | \"yaw\"",
             "free motion: the degrees of freedom that move (translations in world axes, rotations "
             "about body axes); the others keep their initial velocity"};
    e.default_value = std::vector<std::string>{"surge", "sway", "heave", "roll", "pitch", "yaw"};
    e.get = [](const C& c) { return Value(c.ship.free_dofs); };
    e.set = [](C& c, const Value& v) { c.ship.free_dofs = std::get<std::vector<std::string>>(v); };
    s.push_back(std::move(e));
  }
  s.push_back(optReal(
      "ship.mass", "kg", "the displacement at ship.draught", kPositive, "free motion: ship mass m",
      [](auto& c) -> auto& { return c.ship.mass; }));
  s.push_back(realList(
      "ship.centre_of_gravity", "m", 3, {},
      "above the centre of buoyancy at ship.draught, KG = 0.6 x hull depth", kAny,
      "free motion: centre of gravity G [x, y, z] in the hull's body frame (waterline z = 0)",
      [](auto& c) -> auto& { return c.ship.centre_of_gravity; }));
  s.push_back(realList(
      "ship.radii_of_gyration", "m", 3, {}, "[0.35 B_wl, 0.25 L_wl, 0.25 L_wl]", kPositive,
      "free motion: radii of gyration about G for roll, pitch, yaw",
      [](auto& c) -> auto& { return c.ship.radii_of_gyration; }));
  s.push_back(realList(
      "ship.added_mass", "kg, kg m^2", 6, {}, "flat-plate strip values (docs/free-ship.md)",
      kNonNegative,
      "free motion: added mass [surge, sway, heave] (kg) and added inertia [roll, pitch, yaw] "
      "(kg m^2)",
      [](auto& c) -> auto& { return c.ship.added_mass; }));
  s.push_back(realList(
      "ship.damping", "", 3, {0.2, 0.05, 0.2}, "", Range{0.0, 1.0, false, true},
      "free motion: linear damping of [heave, roll, pitch] as a fraction of critical",
      [](auto& c) -> auto& { return c.ship.damping; }));
  s.push_back(real(
      "ship.form_factor", "", 0.2, kNonNegative,
      "free motion: form factor k of the ITTC-1957 open-water resistance (1 + k) C_F",
      [](auto& c) -> auto& { return c.ship.form_factor; }));
  s.push_back(table(
      "ship.open_water_resistance", "m/s, N", "ITTC-1957 friction on the mesh's wetted surface",
      "free motion: open-water resistance R_ow(v) as [[v, R], ...], linear between rows",
      [](auto& c) -> auto& { return c.ship.open_water_resistance; }));
  s.push_back(boolean(
      "ship.heading_control", false,
      "free motion: PD yaw moment holding the initial heading (autopilot)",
      [](auto& c) -> auto& { return c.ship.heading_control; }));
  s.push_back(real(
      "ship.heading_control_period", "s", 30.0, kPositive,
      "free motion: natural period of the critically damped heading loop",
      [](auto& c) -> auto& { return c.ship.heading_control_period; }));
  s.push_back(real(
      "ship.panels.size", "m", 0.5, Range{0.0, 50.0},
      "hull panels for local ice pressure, about size x size along frames and waterlines; 0: "
      "one panel per triangle (docs/local-pressure.md)",
      [](auto& c) -> auto& { return c.ship.panel_size; }));
  // ---- [ship.contact] ----
  {
    Entry e = real(
        "ship.contact.normal_stiffness", "N/m", 0.0, kPositive, "hull-ice contact spring K_n",
        [](auto& c) -> auto& { return c.ship.contact.normal_stiffness; });
    e.default_value = std::monostate{};
    e.derived_from = "ice.contact.normal_stiffness";
    e.key.default_text = "= ice.contact.normal_stiffness";
    s.push_back(std::move(e));
  }
  s.push_back(real(
      "ship.contact.stiffness_ratio", "", 2.0, kPositive,
      "K_n / K_s of the hull-ice tangential spring",
      [](auto& c) -> auto& { return c.ship.contact.stiffness_ratio; }));
  s.push_back(real(
      "ship.contact.friction", "", 0.1, kNonNegative,
      "hull-ice Coulomb friction mu_wp (" + table1("mu_wp") + ")",
      [](auto& c) -> auto& { return c.ship.contact.friction; }));
  s.push_back(real(
      "ship.contact.restitution", "", 0.3, kRestitution,
      "hull-ice restitution e_wp -> damping ratio (docs/model.md#damping-ratio-from-restitution; " +
          table1("e_wp") + ")",
      [](auto& c) -> auto& { return c.ship.contact.restitution; }));
  // ---- [ship.thrust] (free motion) ----
  s.push_back(optReal(
      "ship.thrust.bollard_pull", "N", "no thrust (unless ship.thrust.curve)", kPositive,
      "free motion: bollard pull T_B of the Finnish-Swedish net-thrust approximation",
      [](auto& c) -> auto& { return c.ship.bollard_pull; }));
  s.push_back(optReal(
      "ship.thrust.open_water_speed", "m/s", "no thrust (unless ship.thrust.curve)", kPositive,
      "free motion: open-water speed v_ow of the net-thrust approximation",
      [](auto& c) -> auto& { return c.ship.open_water_speed; }));
  s.push_back(table(
      "ship.thrust.curve", "m/s, N", "from bollard_pull and open_water_speed",
      "free motion: propeller thrust T(v) as [[v, T], ...], linear between rows",
      [](auto& c) -> auto& { return c.ship.thrust_curve; }));
  // ---- [time] ----
  s.push_back(real(
      "time.step_fraction", "", 1.0 / 30.0, Range{0.0, 1.0, true, false},
      "dt = step_fraction * T_bc, eqs. [4], [5] (paper: 1/30)",
      [](auto& c) -> auto& { return c.time.step_fraction; }));
  s.push_back(optReal(
      "time.step", "s", "from eqs. [4], [5]", kPositive,
      "fixed time step; above the stable limit only with allow_unstable",
      [](auto& c) -> auto& { return c.time.step; }));
  s.push_back(boolean(
      "time.allow_unstable", false, "accept a time.step above the computed limit",
      [](auto& c) -> auto& { return c.time.allow_unstable; }));
  s.push_back(optReal(
      "time.end", "s", "the run ends on ship.travel only (required for ship.motion = \"free\")",
      kPositive, "simulated time at which a run ends at the latest (or on travel, if first)",
      [](auto& c) -> auto& { return c.time.end; }));
  // ---- [output] ----
  s.push_back(real(
      "output.load_interval", "s", 0.05, kPositive, "averaging interval of the /loads rows",
      [](auto& c) -> auto& { return c.output.load_interval; }));
  s.push_back(optReal(
      "output.panel_interval", "s", "output.load_interval (one /panels row per /loads row)",
      kPositive,
      "interval of the /panels rows (mean and peak hull panel forces, hull.xmf), a whole "
      "multiple of output.load_interval: coarser rows make results.h5 smaller",
      [](auto& c) -> auto& { return c.output.panel_interval; }));
  s.push_back(real(
      "output.snapshot_interval", "s", 10.0, kPositive, "simulated time between particle snapshots",
      [](auto& c) -> auto& { return c.output.snapshot_interval; }));
  s.push_back(real(
      "output.checkpoint_interval", "s", 0.0, kNonNegative,
      "simulated time between checkpoints for --resume; 0: none",
      [](auto& c) -> auto& { return c.output.checkpoint_interval; }));
  // ---- [analysis] ----
  s.push_back(optReal(
      "analysis.steady_start", "m", "stem one bow length into the ice", kNonNegative,
      "start of the steady window, ship travel since the start",
      [](auto& c) -> auto& { return c.analysis.steady_start; }));
  s.push_back(optReal(
      "analysis.steady_end", "m", "stem one bow length before the far edge", kNonNegative,
      "end of the steady window, ship travel since the start",
      [](auto& c) -> auto& { return c.analysis.steady_end; }));
  // ---- [solver] ----
  s.push_back(integer(
      "solver.threads", "", 0, Range{0, 4096},
      "threads of the step; 0: OMP_NUM_THREADS if set, else the CPUs of the process's affinity",
      [](auto& c) -> auto& { return c.solver.threads; }));
  s.push_back(boolean(
      "solver.sleeping", false,
      "skip ice at rest away from the ship: not integrated, no forces (sleeping ice, "
      "ice/include/icedem/ice/solver.hpp)",
      [](auto& c) -> auto& { return c.solver.sleeping; }));
  s.push_back(nanReal(
      "solver.sleep_speed", "m/s", "g sqrt(m/K_n), m the mean sphere mass", kPositive,
      "sleeping: a sphere slower than this (and spinning slower than it / r) for "
      "solver.sleep_time falls asleep; an awake neighbour faster than twice it wakes it",
      [](auto& c) -> auto& { return c.solver.sleep_speed; }));
  s.push_back(nanReal(
      "solver.sleep_time", "s", "the heave period 2 pi sqrt(m / (rho_w g pi r^2))", kPositive,
      "sleeping: how long a sphere must stay below solver.sleep_speed to fall asleep",
      [](auto& c) -> auto& { return c.solver.sleep_time; }));
  s.push_back(nanReal(
      "solver.wake_distance", "m",
      "pi times the floating-plate length (E_b H^3 / (12 (1 - 0.3^2) rho_w g))^(1/4)", kNonNegative,
      "sleeping: spheres within this distance of the hull's bounding box stay awake "
      "(at least 2 r_max + Verlet skin)",
      [](auto& c) -> auto& { return c.solver.wake_distance; }));

  for (Entry& e : s) {
    if (!e.key.default_text.empty()) continue;
    std::visit(
        [&e](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            e.key.default_text = e.key.name == "time.step_fraction" ? "1/30" : formatReal(v);
          } else if constexpr (std::is_same_v<T, std::int64_t>) {
            e.key.default_text = fmt::format("{}", v);
          } else if constexpr (std::is_same_v<T, bool>) {
            e.key.default_text = v ? "true" : "false";
          } else if constexpr (std::is_same_v<T, std::string>) {
            e.key.default_text = fmt::format("\"{}\"", v);
          } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            std::string t;
            for (const auto& x : v) t += (t.empty() ? "" : ", ") + fmt::format("\"{}\"", x);
            e.key.default_text = "[" + t + "]";
          } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
            e.key.default_text = fmt::format("[{}, {}, {}]", v[0], v[1], v[2]);
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            std::string t;
            for (const double x : v) t += (t.empty() ? "" : ", ") + formatReal(x);
            e.key.default_text = "[" + t + "]";
          }
        },
        e.default_value);
  }
  return s;
}

const std::vector<Entry>& schema() {
  static const std::vector<Entry> s = buildSchema();
  return s;
}

const Entry* findEntry(std::string_view name) {
  for (const Entry& e : schema()) {
    if (e.key.name == name) return &e;
  }
  return nullptr;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The valid key nearest to `name` by edit distance (ties: the first in schema order).
std::string nearestKey(std::string_view name) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const Entry& e : schema()) {
    const std::size_t d = editDistance(name, e.key.name);
    if (d < best_d) {
      best_d = d;
      best = e.key.name;
    }
  }
  return best;
}

bool isTablePrefix(std::string_view path) {
  for (const Entry& e : schema()) {
    const std::string& n = e.key.name;
    if (n.size() > path.size() && n.compare(0, path.size(), path) == 0 && n[path.size()] == '.') {
      return true;
    }
  }
  return false;
}

/// Shortest text that parses back to exactly `x`; exponent form for large and small values.
std::string formatReal(double x) {
  const double a = std::fabs(x);
  if (a >= 1e5 || (a < 1e-3 && a > 0)) {
    for (int p = 0; p <= 17; ++p) {
      std::string t = fmt::format("{:.{}e}", x, p);
      if (std::strtod(t.c_str(), nullptr) == x) return t;
    }
  }
  std::string t = fmt::format("{}", x);
  if (t.find_first_of(".eEni") == std::string::npos) t += ".0";
  return t;
}

std::string tomlString(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string typeName(KeyType t) {
  switch (t) {
    case KeyType::Real:
      return "number";
    case KeyType::Integer:
      return "integer";
    case KeyType::Boolean:
      return "boolean";
    case KeyType::Choice:
      return "string";
    case KeyType::Path:
      return "string (file path)";
    case KeyType::EdgeList:
      return "array of strings";
    case KeyType::Vector3:
      return "array of 3 numbers";
    case KeyType::RealList:
      return "array of numbers";
    case KeyType::Table:
      return "array of [x, y] pairs";
    case KeyType::DofList:
      return "array of strings";
  }
  return "?";
}

std::string nodeTypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

/// The node in TOML syntax, for messages (numbers in their shortest exact form).
std::string nodeText(const toml::node& n) {
  std::string t;
  if (const auto* f = n.as_floating_point()) {
    t = formatReal(f->get());
  } else if (const auto* i = n.as_integer()) {
    t = fmt::format("{}", i->get());
  } else if (const auto* b = n.as_boolean()) {
    t = b->get() ? "true" : "false";
  } else if (const auto* s = n.as_string()) {
    t = tomlString(s->get());
  } else if (const auto* a = n.as_array()) {
    t = "[";
    for (std::size_t k = 0; k < a->size(); ++k) t += (k ? ", " : "") + nodeText(*a->get(k));
    t += "]";
  } else if (n.is_table()) {
    t = "{...}";
  } else {
    std::ostringstream os;
    n.visit([&os](const auto& v) {
      if constexpr (!toml::is_table<decltype(v)>) os << toml::toml_formatter(v);
    });
    t = os.str();
  }
  if (t.size() > 60) t = t.substr(0, 57) + "...";
  return t;
}

/// A TOML number (n.is_number()) as a double: floats as they are, integers rounded to the
/// nearest double. toml++'s value<double>() returns nothing for an integer beyond 2^53 (e.g.
/// 9223372036854775807), which made `time.step = <huge integer>` end in "bad optional access"
/// (exit 1; found by fuzz/fuzz_case); the range check then judges the rounded value.
double numberValue(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

std::string whereOf(const toml::source_region& r, const std::string& file) {
  if (r.begin.line == 0) return file;
  return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

std::string expectedText(const Entry& e) {
  std::string t = "expected " + typeName(e.key.type);
  if (e.key.type == KeyType::Real || e.key.type == KeyType::Integer) {
    if (e.range.text() != "any") t += " " + e.range.text();
  } else if (e.key.type == KeyType::Choice) {
    t = "expected one of " + e.key.range_text;
  } else if (e.key.type == KeyType::EdgeList || e.key.type == KeyType::DofList) {
    t += " of " + e.key.range_text.substr(std::string_view("array of ").size());
  } else if (e.key.type == KeyType::RealList) {
    t = "expected an array of " + e.key.range_text;
  } else if (e.key.type == KeyType::Table) {
    t = "expected " + e.key.range_text;
  }
  if (!e.key.unit.empty()) t += " (" + e.key.unit + ")";
  return t;
}

/// One value given for a key: the TOML node and where it came from.
struct Given {
  const toml::node* node = nullptr;
  std::string where;  ///< "file:line:col" or "--set K=V"
  std::string raw;    ///< --set: the text after '='
  bool from_set = false;
};

class Resolver {
 public:
  Resolver(const fs::path& origin) : origin_(origin), file_(origin.string()) {}

  CaseConfig resolve(std::string_view text, const std::vector<std::string>& overrides) {
    toml::table root;
    try {
      root = toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      throw InputError(fmt::format("{}: TOML syntax error: {}", whereOf(e.source(), file_),
                                   std::string(e.description())));
    }
    checkUnknown(root, "");
    std::map<std::string, Given> given;
    collectFile(root, given);
    for (const std::string& ov : overrides) collectOverride(ov, given);

    CaseConfig c;
    for (const Entry& e : schema()) {
      const auto it = given.find(e.key.name);
      if (it == given.end()) {
        if (e.key.required) {
          errors_.push_back(fmt::format("{}: missing required key {} ({})", file_, e.key.name,
                                        e.key.description));
          continue;
        }
        if (e.derived_from.empty()) e.set(c, e.default_value);
        continue;
      }
      if (auto v = convert(e, it->second)) e.set(c, *v);
    }
    // Derived defaults: after all explicit values are known.
    for (const Entry& e : schema()) {
      if (!e.derived_from.empty() && !given.contains(e.key.name)) {
        e.set(c, findEntry(e.derived_from)->get(c));
      }
    }
    applySheetDefaults(c, given);
    crossCheck(c, given);
    if (!errors_.empty()) {
      std::string msg;
      for (const auto& line : errors_) msg += (msg.empty() ? "" : "\n") + line;
      throw InputError(msg);
    }
    c.name = origin_.stem().string();
    c.source = fs::absolute(origin_).lexically_normal();
    c.resolved_toml = resolvedToml(c);
    return c;
  }

 private:
  void checkUnknown(const toml::table& t, const std::string& prefix) {
    for (auto&& [k, v] : t) {
      const std::string path =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (findEntry(path)) continue;
      if (isTablePrefix(path)) {
        if (const toml::table* sub = v.as_table()) {
          checkUnknown(*sub, path);
        } else {
          errors_.push_back(fmt::format("{}: {} = {}: expected a table of keys {}.*, got {}",
                                        whereOf(k.source(), file_), path, nodeText(v), path,
                                        nodeTypeName(v)));
        }
        continue;
      }
      errors_.push_back(fmt::format("{}: unknown key '{}' (did you mean '{}'?)",
                                    whereOf(k.source(), file_), path, nearestKey(path)));
    }
  }

  void collectFile(const toml::table& root, std::map<std::string, Given>& given) {
    for (const Entry& e : schema()) {
      const toml::node* n = root.at_path(e.key.name).node();
      if (n) given[e.key.name] = Given{n, whereOf(n->source(), file_), "", false};
    }
  }

  void collectOverride(const std::string& ov, std::map<std::string, Given>& given) {
    const std::string where = "--set " + ov;
    const auto eq = ov.find('=');
    if (eq == std::string::npos || eq == 0) {
      errors_.push_back(fmt::format("{}: expected KEY=VALUE, e.g. --set ice.thickness=0.8", where));
      return;
    }
    const std::string key = ov.substr(0, eq);
    const std::string raw = ov.substr(eq + 1);
    const Entry* e = findEntry(key);
    if (!e) {
      errors_.push_back(
          fmt::format("{}: unknown key '{}' (did you mean '{}'?)", where, key, nearestKey(key)));
      return;
    }
    auto doc = std::make_unique<toml::table>();
    try {
      const std::string text = "v = " + raw;
      *doc = toml::parse(std::string_view(text), std::string_view("--set"));
    } catch (const toml::parse_error&) {
      doc->clear();
    }
    if (!doc->contains("v") || doc->size() != 1) {
      doc->clear();
      doc->insert("v", raw);  // not a TOML value: the plain text, as a string
    }
    const toml::node* n = doc->get("v");
    given[key] = Given{n, where, raw, true};
    set_docs_.push_back(std::move(doc));
  }

  /// Type and range check; nullopt (and an error recorded) when invalid.
  std::optional<Value> convert(const Entry& e, const Given& g) {
    const toml::node& n = *g.node;
    const std::string head = fmt::format("{}: {} = {}", g.where, e.key.name, nodeText(n));
    auto fail = [&](const std::string& why) {
      errors_.push_back(head + ": " + why);
      return std::nullopt;
    };
    const std::string wrong = expectedText(e) + ", got " + nodeTypeName(n);
    // A list of names: a TOML array of strings or, from --set, "a,b,c". Returns why not, or "".
    auto readNames = [&](std::vector<std::string>& names) -> std::string {
      if (const toml::array* a = n.as_array()) {
        for (const toml::node& x : *a) {
          if (!x.is_string())
            return expectedText(e) + ", got an element that is " + nodeTypeName(x);
          names.push_back(x.as_string()->get());
        }
      } else if (g.from_set && n.is_string()) {
        std::string item;
        std::istringstream is(g.raw);
        while (std::getline(is, item, ',')) {
          if (!item.empty()) names.push_back(item);
        }
      } else {
        return wrong;
      }
      return {};
    };
    switch (e.key.type) {
      case KeyType::Real: {
        if (!n.is_number()) return fail(wrong);
        const double x = numberValue(n);
        if (!std::isfinite(x)) return fail(expectedText(e) + ", got a non-finite value");
        if (!e.range.contains(x)) return fail("out of range, " + expectedText(e));
        return Value(x);
      }
      case KeyType::Integer: {
        if (!n.is_integer()) return fail(wrong);
        const std::int64_t x = n.as_integer()->get();
        if (!e.range.contains(static_cast<double>(x)))
          return fail("out of range, " + expectedText(e));
        return Value(x);
      }
      case KeyType::Boolean: {
        if (!n.is_boolean()) return fail(wrong);
        return Value(n.as_boolean()->get());
      }
      case KeyType::Choice: {
        std::string s;
        if (n.is_string()) {
          s = n.as_string()->get();
        } else if (g.from_set) {
          s = g.raw;
        } else {
          return fail(wrong);
        }
        if (std::find(e.choices.begin(), e.choices.end(), s) == e.choices.end()) {
          return fail(expectedText(e));
        }
        return Value(s);
      }
      case KeyType::Path: {
        std::string s;
        if (n.is_string()) {
          s = n.as_string()->get();
        } else if (g.from_set) {
          s = g.raw;
        } else {
          return fail(wrong);
        }
        if (s.empty()) return fail("expected a file path, got an empty string");
        // Case-file paths are relative to the case file's folder; --set paths to the CWD.
        fs::path p(s);
        if (p.is_relative()) {
          p = g.from_set ? fs::absolute(p) : fs::absolute(origin_).parent_path() / p;
        }
        p = p.lexically_normal();
        std::error_code ec;
        if (fs::is_directory(p, ec)) return fail("is a directory, expected a file: " + p.string());
        if (!fs::is_regular_file(p, ec)) return fail("file not found: " + p.string());
        return Value(p.generic_string());
      }
      case KeyType::EdgeList: {
        std::vector<std::string> names;
        if (const std::string why = readNames(names); !why.empty()) return fail(why);
        for (std::size_t i = 0; i < names.size(); ++i) {
          const bool known = std::any_of(kEdgeNames.begin(), kEdgeNames.end(),
                                         [&](const auto& p) { return p.first == names[i]; });
          if (!known)
            return fail(fmt::format("unknown edge \"{}\", {}", names[i], expectedText(e)));
          if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
              names.begin() + static_cast<std::ptrdiff_t>(i)) {
            return fail(fmt::format("edge \"{}\" given twice", names[i]));
          }
        }
        return Value(names);
      }
      case KeyType::DofList: {
        std::vector<std::string> names;
        if (const std::string why = readNames(names); !why.empty()) return fail(why);
        for (std::size_t i = 0; i < names.size(); ++i) {
          if (std::find(kDofNames.begin(), kDofNames.end(), names[i]) == kDofNames.end())
            return fail(
                fmt::format("unknown degree of freedom \"{}\", {}", names[i], expectedText(e)));
          if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
              names.begin() + static_cast<std::ptrdiff_t>(i))
            return fail(fmt::format("\"{}\" given twice", names[i]));
        }
        return Value(names);
      }
      case KeyType::RealList: {
        std::vector<double> xs;
        bool ok = true;
        if (const toml::array* a = n.as_array()) {
          for (const toml::node& x : *a) {
            ok = ok && x.is_number();
            if (ok) xs.push_back(numberValue(x));
          }
        } else if (g.from_set && n.is_string()) {
          std::string item;
          std::istringstream is(g.raw);
          while (ok && std::getline(is, item, ',')) {
            char* end = nullptr;
            xs.push_back(std::strtod(item.c_str(), &end));
            ok = end != item.c_str() && *end == '\0';
          }
        } else {
          return fail(wrong);
        }
        if (!ok || xs.size() != e.key.size) return fail(expectedText(e));
        for (const double x : xs) {
          if (!std::isfinite(x)) return fail(expectedText(e) + ", got a non-finite value");
          if (!e.range.contains(x)) return fail("out of range, " + expectedText(e));
        }
        return Value(xs);
      }
      case KeyType::Table: {
        std::vector<std::array<double, 2>> rows;
        const toml::array* a = n.as_array();
        if (!a) return fail(wrong);
        for (const toml::node& row : *a) {
          const toml::array* r = row.as_array();
          if (!r || r->size() != 2 || !r->get(0)->is_number() || !r->get(1)->is_number())
            return fail(expectedText(e) + ", got a row " + nodeText(row));
          rows.push_back({numberValue(*r->get(0)), numberValue(*r->get(1))});
          if (!std::isfinite(rows.back()[0]) || !std::isfinite(rows.back()[1]))
            return fail(expectedText(e) + ", got a non-finite value");
        }
        if (rows.size() < 2) return fail(expectedText(e) + ", got fewer than 2 rows");
        if (rows.front()[0] < 0.0) return fail(expectedText(e) + ", got a negative x");
        for (std::size_t k = 1; k < rows.size(); ++k) {
          if (!(rows[k][0] > rows[k - 1][0]))
            return fail(fmt::format("{}: row {} has x = {} not above the row before",
                                    expectedText(e), k + 1, formatReal(rows[k][0])));
        }
        return Value(rows);
      }
      case KeyType::Vector3: {
        std::vector<double> xs;
        bool ok = true;
        if (const toml::array* a = n.as_array()) {
          for (const toml::node& x : *a) {
            if (!x.is_number()) {
              ok = false;
              break;
            }
            xs.push_back(numberValue(x));
          }
        } else if (g.from_set && n.is_string()) {
          std::string item;
          std::istringstream is(g.raw);
          while (ok && std::getline(is, item, ',')) {
            char* end = nullptr;
            xs.push_back(std::strtod(item.c_str(), &end));
            ok = end != item.c_str() && *end == '\0';
          }
        } else {
          return fail(wrong);
        }
        if (!ok || xs.size() != 3) return fail(expectedText(e) + ", e.g. [0.1, 0.0, 0.0]");
        for (const double x : xs) {
          if (!std::isfinite(x)) return fail(expectedText(e) + ", got a non-finite value");
        }
        return Value(std::array<double, 3>{xs[0], xs[1], xs[2]});
      }
    }
    return std::nullopt;
  }

  std::string whereKey(const std::map<std::string, Given>& given, const std::string& key) const {
    const auto it = given.find(key);
    return it == given.end() ? file_ + ": " + key + " (default)" : it->second.where + ": " + key;
  }

  /// The sheet's modulus and strength against the bond keys (docs/case-reference.md "The
  /// sheet's modulus and strength"): a material key derives the matching bond values, so the
  /// two are never given together; the material default (E = 3 GPa) applies only when no bond
  /// modulus key is given, and Table 1's bond strengths only when no σ_f is.
  void applySheetDefaults(CaseConfig& c, const std::map<std::string, Given>& given) {
    auto conflict = [&](const char* material, const char* bond) {
      if (!given.contains(material) || !given.contains(bond)) return;
      errors_.push_back(fmt::format(
          "{} and {}: both set, but {} derives {} from the case's own virtual bending test "
          "(docs/calibration.md): give one of them",
          given.at(material).where + ": " + material, given.at(bond).where + ": " + bond, material,
          bond));
    };
    conflict("ice.young_modulus", "ice.bond.young_modulus");
    conflict("ice.young_modulus", "ice.bond.normal_stiffness");
    conflict("ice.flexural_strength", "ice.bond.tensile_strength");
    conflict("ice.flexural_strength", "ice.bond.shear_strength");
    if (given.contains("ice.bond.young_modulus") && given.contains("ice.bond.normal_stiffness")) {
      errors_.push_back(fmt::format(
          "{} and {}: both set; the bond's normal stiffness is either a modulus or a spring: "
          "give one of them",
          given.at("ice.bond.young_modulus").where + ": ice.bond.young_modulus",
          given.at("ice.bond.normal_stiffness").where + ": ice.bond.normal_stiffness"));
    }
    const bool bond_modulus =
        given.contains("ice.bond.young_modulus") || given.contains("ice.bond.normal_stiffness");
    if (!given.contains("ice.young_modulus") && !bond_modulus)
      c.sheet.young_modulus = kDefaultSheetModulus;
    if (!given.contains("ice.flexural_strength")) {
      if (!given.contains("ice.bond.tensile_strength"))
        c.ice.bond.tensile_strength = kTable1BondStrength;
      if (!given.contains("ice.bond.shear_strength"))
        c.ice.bond.shear_strength = kTable1BondStrength;
    }
  }

  void crossCheck(const CaseConfig& c, const std::map<std::string, Given>& given) {
    if (!errors_.empty()) return;  // values may be defaults standing in for invalid ones
    const auto axis = [](const std::string& a) { return a.back(); };
    if (axis(c.ship.up_axis) == axis(c.ship.forward_axis)) {
      errors_.push_back(
          fmt::format("{} = \"{}\": must not be parallel to ship.forward_axis = \"{}\"",
                      whereKey(given, "ship.up_axis"), c.ship.up_axis, c.ship.forward_axis));
    }
    if (c.analysis.steady_start && c.analysis.steady_end &&
        *c.analysis.steady_start >= *c.analysis.steady_end) {
      errors_.push_back(fmt::format("{} = {}: must be below analysis.steady_end = {}",
                                    whereKey(given, "analysis.steady_start"),
                                    *c.analysis.steady_start, *c.analysis.steady_end));
    }
    crossCheckShipMotion(c, given);
    if (c.output.panel_interval) {
      const double k = *c.output.panel_interval / c.output.load_interval;
      if (k < 1.0 - 1e-9 || std::abs(k - std::round(k)) > 1e-6 * k) {
        errors_.push_back(fmt::format(
            "{} = {}: expected a whole multiple of output.load_interval = {} s (e.g. {})",
            whereKey(given, "output.panel_interval"), *c.output.panel_interval,
            c.output.load_interval, std::max(1.0, std::round(k)) * c.output.load_interval));
      }
    }
    if (c.ice.packing == ice::Packing::Random && c.ice.layers > 1) {
      errors_.push_back(fmt::format(
          "{} = {}: ice.packing = \"random\" supports one layer only; set ice.packing = "
          "\"hexagonal\" for several layers (docs/model.md#packing)",
          whereKey(given, "ice.layers"), c.ice.layers));
    }
    // Checked here as well as by the sheet generator, so that a sinking sheet is refused
    // before the virtual bending test derives its bonds (seconds for the random packing).
    if (c.ice.water.enabled && c.ice.density >= c.ice.water.density) {
      errors_.push_back(fmt::format(
          "{} = {}: ice.density ({} kg/m^3) is not below water.density ({} kg/m^3): the sheet "
          "cannot float",
          whereKey(given, "ice.density"), c.ice.density, c.ice.density, c.ice.water.density));
    }
    if (c.ice.thickness / c.ice.layers > std::min(c.ice.length, c.ice.width)) {
      errors_.push_back(fmt::format("{} = {}: the particle diameter exceeds the sheet ({} x {} m)",
                                    whereKey(given, "ice.thickness"), c.ice.thickness, c.ice.length,
                                    c.ice.width));
    }
  }

  /// The keys of the free-floating ship (docs/free-ship.md) together.
  void crossCheckShipMotion(const CaseConfig& c, const std::map<std::string, Given>& given) {
    const bool free = c.ship.motion == "free";
    if (!free && !(c.ship.speed > 0.0)) {
      errors_.push_back(
          fmt::format("{} = {}: out of range for a prescribed motion, expected number > 0 (m/s)",
                      whereKey(given, "ship.speed"), formatReal(c.ship.speed)));
    }
    if (free && !c.time.end) {
      errors_.push_back(fmt::format(
          "{}: ship.motion = \"free\" needs time.end (s): a free ship may stop in the ice, so "
          "the run needs an end in time as well as ship.travel",
          whereKey(given, "time.end")));
    }
    if (c.ship.bollard_pull.has_value() != c.ship.open_water_speed.has_value()) {
      const char* missing =
          c.ship.bollard_pull ? "ship.thrust.open_water_speed" : "ship.thrust.bollard_pull";
      const char* set =
          c.ship.bollard_pull ? "ship.thrust.bollard_pull" : "ship.thrust.open_water_speed";
      errors_.push_back(fmt::format("{}: set {} too (the net-thrust approximation needs both)",
                                    whereKey(given, set), missing));
    }
    if (c.ship.bollard_pull && !c.ship.thrust_curve.empty()) {
      errors_.push_back(
          fmt::format("{}: give either ship.thrust.curve or ship.thrust.bollard_pull with "
                      "ship.thrust.open_water_speed, not both",
                      whereKey(given, "ship.thrust.curve")));
    }
  }

  fs::path origin_;
  std::string file_;
  std::vector<std::string> errors_;
  std::vector<std::unique_ptr<toml::table>> set_docs_;  ///< own the --set nodes
};

std::string valueToToml(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return "";
        } else if constexpr (std::is_same_v<T, double>) {
          return formatReal(x);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return fmt::format("{}", x);
        } else if constexpr (std::is_same_v<T, bool>) {
          return x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return tomlString(x);
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          std::string t;
          for (const auto& s : x) t += (t.empty() ? "" : ", ") + tomlString(s);
          return "[" + t + "]";
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string t;
          for (const double y : x) t += (t.empty() ? "" : ", ") + formatReal(y);
          return "[" + t + "]";
        } else if constexpr (std::is_same_v<T, std::vector<std::array<double, 2>>>) {
          std::string t;
          for (const auto& r : x)
            t += (t.empty() ? "" : ", ") +
                 fmt::format("[{}, {}]", formatReal(r[0]), formatReal(r[1]));
          return "[" + t + "]";
        } else {
          return fmt::format("[{}, {}, {}]", formatReal(x[0]), formatReal(x[1]), formatReal(x[2]));
        }
      },
      v);
}

nlohmann::json valueToJson(const Value& v) {
  return std::visit(
      [](const auto& x) -> nlohmann::json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return nullptr;
        } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
          return nlohmann::json::array({x[0], x[1], x[2]});
        } else if constexpr (std::is_same_v<T, std::vector<std::array<double, 2>>>) {
          nlohmann::json rows = nlohmann::json::array();
          for (const auto& r : x) rows.push_back({r[0], r[1]});
          return rows;
        } else {
          return x;
        }
      },
      v);
}

std::string tableOf(const std::string& key) {
  return key.substr(0, key.rfind('.'));
}
std::string leafOf(const std::string& key) {
  return key.substr(key.rfind('.') + 1);
}

}  // namespace

const std::vector<CaseKey>& caseKeys() {
  static const std::vector<CaseKey> keys = [] {
    std::vector<CaseKey> k;
    for (const Entry& e : schema()) k.push_back(e.key);
    return k;
  }();
  return keys;
}

std::vector<std::string> caseKeyNames() {
  std::vector<std::string> names;
  for (const Entry& e : schema()) names.push_back(e.key.name);
  return names;
}

CaseConfig loadCaseFromString(std::string_view toml, const std::filesystem::path& origin,
                              const std::vector<std::string>& overrides) {
  return Resolver(origin).resolve(toml, overrides);
}

CaseConfig loadCase(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(file, ec)) {
    throw InputError(fmt::format("{}: cannot read case file (resolved path: {})", file.string(),
                                 std::filesystem::absolute(file).lexically_normal().string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return loadCaseFromString(text.str(), file, overrides);
}

std::string resolvedToml(const CaseConfig& config) {
  std::string out =
      "# icedem resolved case: every key (docs/case-reference.md); unset optional keys are "
      "commented out.\n";
  std::string table;
  for (const Entry& e : schema()) {
    const std::string t = tableOf(e.key.name);
    if (t != table) {
      table = t;
      out += fmt::format("\n[{}]\n", table);
    }
    const Value v = e.get(config);
    const std::string unit = e.key.unit.empty() ? "" : "  # " + e.key.unit;
    if (std::holds_alternative<std::monostate>(v)) {
      out += fmt::format("# {} =   # {}\n", leafOf(e.key.name), e.key.default_text);
    } else {
      out += fmt::format("{} = {}{}\n", leafOf(e.key.name), valueToToml(v), unit);
    }
  }
  return out;
}

nlohmann::json caseToJson(const CaseConfig& config) {
  nlohmann::json j = nlohmann::json::object();
  for (const Entry& e : schema()) {
    std::string pointer = e.key.name;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    pointer.insert(pointer.begin(), '/');
    j[nlohmann::json::json_pointer(pointer)] = valueToJson(e.get(config));
  }
  return j;
}

bool sameKeys(const CaseConfig& a, const CaseConfig& b) {
  for (const Entry& e : schema()) {
    if (e.get(a) != e.get(b)) return false;
  }
  return true;
}

std::string caseReferenceMarkdown() {
  std::string md = R"(# Case file reference

<!-- Generated from src/case/case_schema.cpp by `cmake --build build/release --target case-reference`;
     a test fails when this file is stale. Do not edit by hand. -->

A case file is TOML. Every key below is optional except `ship.mesh`; a missing key takes its
default, which is the paper's Table 1 case. Relative paths are relative to the case file's folder.
Units are SI ([conventions](model.md#conventions)). A minimal case:

```toml
[ship]
mesh = "../hulls/snow_dragon.obj"

[ice]
thickness = 0.8
```

Any key can be overridden on the command line with the same validation, e.g.
`icedem run case.toml --set ice.thickness=0.8 --set boundary.edges=port,starboard`
(strings need no quotes; arrays may be given as comma-separated values; relative paths in
`--set` are relative to the current directory). `--set` wins over the file; a later `--set`
wins over an earlier one. `icedem check CASE.toml [--set K=V]...` validates a case and prints
the fully resolved case (every key); the same text is stored in every output
(`results.h5` root attribute `case_toml`).

Errors name the place and what is expected (exit code 2), e.g.

```
case.toml:3:1: unknown key 'ice.thikness' (did you mean 'ice.thickness'?)
case.toml:4:13: ice.thickness = -0.6: out of range, expected number > 0 (m)
--set ice.density=abc: ice.density = "abc": expected number > 0 (kg/m^3), got a string
```

Optional keys marked "unset" have no value unless given; the text says what is used instead.

## The sheet's modulus and strength

`ice.young_modulus` (E) and `ice.flexural_strength` (sigma_f) describe the sheet; the bond
parameters that give them are derived from the case's own virtual three-point bending test
(docs/calibration.md, "The modulus and strength inverse"): one test at a reference, a rescale
(E is proportional to the bond modulus, sigma_f to the bond strength), and a second test with
the derived bonds whose result is reported as the achieved values (`icedem check`, the run log,
summary.json `ice`). The result is cached. Every run, `icedem check` and `icedem calibrate`
use the derived bonds.

- Nothing set: E = 3e9 Pa and the bond strengths of Table 1 (1.2e6 Pa each; sigma_f follows
  from them, 1.09 MPa for the Table 1 lattice). 3 GPa is a mid-range effective modulus of
  first-year sea ice, after the review Timco & Weeks (2010), "A review of the
  engineering properties of sea ice", Cold Reg. Sci. Technol. 60(2):107-129 (see
  docs/calibration.md for what of it could be checked here).
- `ice.young_modulus` set: the bond modulus is derived from it.
- `ice.bond.young_modulus` or `ice.bond.normal_stiffness` set (and `ice.young_modulus` not):
  that bond value is used as given and the 3 GPa default is NOT applied (`ice.young_modulus`
  resolves to unset); the achieved E is still measured and reported. This is how the earlier
  model is run: `--set ice.bond.young_modulus=6.26e8` (the bond that reproduces the paper's
  Table 1 time step, a sheet of E = 0.46 GPa).
- `ice.flexural_strength` set: sigma_t = tau_s are derived from it; not set: the bond strengths
  are used as given.
- A material key together with its bond key (`ice.young_modulus` with `ice.bond.young_modulus`
  or `ice.bond.normal_stiffness`; `ice.flexural_strength` with `ice.bond.tensile_strength` or
  `ice.bond.shear_strength`), from the file or `--set`, is an input error (exit 2) naming both
  keys: give one of them. So a case file that sets `ice.young_modulus` cannot be compared
  against a bond modulus with `--set`; leave the default in such a file instead.

The time step follows the bonds: with E = 3 GPa the bond spring sets dt = 18.3 us for the
Table 1 sheet (the earlier bond of 6.26e8 Pa gave the paper's 47 us). `icedem run` and
`icedem check` print dt and the spring that sets it.
)";
  std::string top;
  for (const Entry& e : schema()) {
    const std::string section = e.key.name.substr(0, e.key.name.find('.'));
    if (section != top) {
      top = section;
      md += fmt::format("\n## `[{}]`\n\n", top);
      md += "| Key | Type | Unit | Default | Allowed | Description |\n";
      md += "|---|---|---|---|---|---|\n";
    }
    std::string range = e.key.range_text;
    std::string desc = e.key.description;
    for (std::string* s : {&range, &desc}) {
      std::string esc;
      for (const char ch : *s) esc += ch == '|' ? std::string("\\|") : std::string(1, ch);
      *s = esc;
    }
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", e.key.name, typeName(e.key.type),
                      e.key.unit.empty() ? "–" : e.key.unit, e.key.default_text, range, desc);
  }
  return md;
}

}  // namespace icedem::app
