#include "icedem/ice/params.hpp"

#include <cmath>
#include <numbers>

namespace icedem::ice {

double dampingRatio(double restitution) {
  // docs/model.md#damping-ratio-from-restitution: the ratio whose damped linear oscillator returns
  // e after half a period. e >= 1 is elastic (zeta = 0); e -> 0 is the critically damped limit
  // (zeta -> 1).
  if (restitution >= 1.0) return 0.0;
  if (restitution <= 0.0) return 1.0;
  const double ln_e = std::log(restitution);
  return -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
}

}  // namespace icedem::ice

#include <unistd.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace icedem::ice {

namespace {

[[noreturn]] void fail(const std::string& key, double value, const std::string& unit,
                       const std::string& expected) {
  std::ostringstream os;
  os << key << " (" << value << (unit.empty() ? "" : " ") << unit << ") " << expected;
  throw std::invalid_argument(os.str());
}

void positive(const std::string& key, double v, const std::string& unit) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(key, v, unit, "must be a positive finite number");
}

}  // namespace

double bondDampingRatio(const IceParams& p) {
  return std::isnan(p.bond.damping_ratio) ? dampingRatio(p.contact.restitution)
                                          : p.bond.damping_ratio;
}

void validate(const IceParams& p) {
  positive("ice.thickness", p.thickness, "m");
  if (p.layers < 1) fail("ice.layers", p.layers, "", "must be at least 1");
  const double d = latticeDiameter(p);
  positive("ice.length", p.length, "m");
  positive("ice.width", p.width, "m");
  if (p.length < d) {
    std::ostringstream os;
    os << "ice.length (" << p.length << " m) is smaller than one particle diameter (" << d << " m)";
    throw std::invalid_argument(os.str());
  }
  if (p.width < d) {
    std::ostringstream os;
    os << "ice.width (" << p.width << " m) is smaller than one particle diameter (" << d << " m)";
    throw std::invalid_argument(os.str());
  }
  const double estimate = p.length / d * p.width / d * 1.155 * p.layers;
  if (estimate > 5e7) {
    std::ostringstream os;
    os << "ice.thickness (" << p.thickness << " m) with ice.layers = " << p.layers
       << " gives about " << estimate << " spheres for a " << p.length << " m x " << p.width
       << " m sheet, above the 5e7 this solver accepts: use a thicker lattice or a smaller sheet";
    throw std::invalid_argument(os.str());
  }
  // Memory: refuse a sheet that cannot fit in this machine's RAM instead of being OOM-killed
  // minutes into the generation. kBytesPerSphere is the measured peak resident size per sphere
  // after setup (particles, bonds with their state, neighbour lists): 2.6 kB for close-packed
  // layers (0.52 M spheres: 1.35 GB), 1.5 kB for one layer (the 51 k Table 1 sheet: 76 MB).
  constexpr double kBytesPerSphere = 2.5e3;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  const double ram = static_cast<double>(pages) * static_cast<double>(page_size);
  if (pages > 0 && page_size > 0 && estimate * kBytesPerSphere > ram) {
    std::ostringstream os;
    os << "ice.thickness (" << p.thickness << " m) with ice.layers = " << p.layers
       << " gives about " << estimate << " spheres for a " << p.length << " m x " << p.width
       << " m sheet, needing about " << estimate * kBytesPerSphere / 1e9
       << " GB of memory, more than the " << ram / 1e9
       << " GB of this machine: use a thicker lattice or a smaller sheet";
    throw std::invalid_argument(os.str());
  }
  positive("ice.density", p.density, "kg/m^3");
  if (!(p.size_spread >= 0.0 && p.size_spread <= 0.5))
    fail("ice.size_spread", p.size_spread, "",
         "must be in [0, 0.5] (half-width of the radius distribution, a fraction of the mean)");
  if (p.packing == Packing::Random && p.layers > 1) {
    std::ostringstream os;
    os << "ice.packing = \"random\" supports ice.layers = 1 only (got " << p.layers
       << "): several layers need ice.packing = \"hexagonal\" (docs/model.md#packing)";
    throw std::invalid_argument(os.str());
  }
  if (!(p.size_jitter >= 0.0 && p.size_jitter < 1.0))
    fail("ice.size_jitter", p.size_jitter, "", "must be in [0, 1) (a fraction of the radius)");
  if (!(p.gravity >= 0.0)) fail("gravity", p.gravity, "m/s^2", "must be >= 0");
  positive("ice.contact.normal_stiffness", p.contact.normal_stiffness, "N/m");
  positive("ice.contact.stiffness_ratio", p.contact.stiffness_ratio, "");
  if (!(p.contact.friction >= 0.0))
    fail("ice.contact.friction", p.contact.friction, "", "must be >= 0");
  if (!(p.contact.restitution > 0.0 && p.contact.restitution <= 1.0))
    fail("ice.contact.restitution", p.contact.restitution, "", "must be in (0, 1]");
  // NaN bond values are the case file's "derived from the sheet's ice.young_modulus /
  // ice.flexural_strength" (sheet_material.hpp): they must be derived before the ice is built.
  for (const auto& [key, v] : {std::pair{"ice.bond.tensile_strength", p.bond.tensile_strength},
                               std::pair{"ice.bond.shear_strength", p.bond.shear_strength}})
    if (std::isnan(v))
      throw std::invalid_argument(std::string(key) +
                                  " is unset: give it, or derive it from the sheet's "
                                  "ice.flexural_strength (invertSheetMaterial)");
  positive("ice.bond.tensile_strength", p.bond.tensile_strength, "Pa");
  positive("ice.bond.shear_strength", p.bond.shear_strength, "Pa");
  if (std::isnan(p.bond.normal_stiffness) && std::isnan(p.bond.young_modulus))
    throw std::invalid_argument(
        "ice.bond.young_modulus is unset: give it (or ice.bond.normal_stiffness), or derive it "
        "from the sheet's ice.young_modulus (invertSheetMaterial)");
  if (std::isnan(p.bond.normal_stiffness))
    positive("ice.bond.young_modulus", p.bond.young_modulus, "Pa");
  else
    positive("ice.bond.normal_stiffness", p.bond.normal_stiffness, "N/m");
  positive("ice.bond.stiffness_ratio", p.bond.stiffness_ratio, "");
  if (!(p.bond.radius_ratio > 0.0 && p.bond.radius_ratio <= 1.0))
    fail("ice.bond.radius_ratio", p.bond.radius_ratio, "", "must be in (0, 1]");
  if (!std::isnan(p.bond.damping_ratio) && !(p.bond.damping_ratio >= 0.0))
    fail("ice.bond.damping_ratio", p.bond.damping_ratio, "", "must be >= 0");
  if (!(p.bond.gap_tolerance >= 0.0 && p.bond.gap_tolerance < 1.0))
    fail("ice.bond.gap_tolerance", p.bond.gap_tolerance, "", "must be in [0, 1) (of d)");
  if (p.water.enabled) {
    positive("water.density", p.water.density, "kg/m^3");
    if (!(p.water.drag_coefficient >= 0.0))
      fail("water.drag_coefficient", p.water.drag_coefficient, "", "must be >= 0");
    if (!(p.water.rotational_drag_coefficient >= 0.0))
      fail("water.rotational_drag_coefficient", p.water.rotational_drag_coefficient, "",
           "must be >= 0");
    positive("water.flooding_speed_factor", p.water.flooding_speed_factor, "");
    if (!p.water.current.allFinite())
      throw std::invalid_argument("water.current must be three finite numbers (m/s)");
  }
  if (!std::isnan(p.boundary.width) && !(p.boundary.width >= 0.0))
    fail("boundary.width", p.boundary.width, "m", "must be >= 0");
  if (!std::isnan(p.boundary.vertical_stiffness) && !(p.boundary.vertical_stiffness >= 0.0))
    fail("boundary.vertical_stiffness", p.boundary.vertical_stiffness, "N/m", "must be >= 0");
}

}  // namespace icedem::ice
