// Physical inputs of the level-ice model (docs/model.md#the-ice-sheet). Plain data: the case file
// (src/) fills it, tests build it directly. Defaults are the paper's Table 1.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace icedem::ice {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

/// Linear spring-dashpot + Coulomb contact law (docs/model.md#contacts).
struct ContactLaw {
  double normal_stiffness = 3.8e7;  ///< K_n, N/m (Table 1)
  double stiffness_ratio = 2.0;     ///< K_n / K_s, tangential spring K_s = K_n / ratio
  double friction = 0.3;            ///< Coulomb coefficient mu (Table 1: mu_pp)
  double restitution = 0.4;         ///< normal restitution e -> damping ratio (Table 1: e_pp)
};

/// Parallel bond (Potyondy & Cundall 2004; docs/model.md#parallel-bonds, paper [1], [2]).
struct BondLaw {
  double tensile_strength = 1.2e6;  ///< sigma_t, Pa (Table 1 "maximum bonding strength");
                                    ///< NaN: to be derived from ice.flexural_strength
  double shear_strength = 1.2e6;    ///< tau_s, Pa
  double young_modulus = 6.26e8;    ///< E_b, Pa: k_n (per area) = E_b / (r_i + r_j). This bare
                                    ///< default (the bond that reproduces Table 1's dt; a sheet of
                                    ///< E = 0.46 GPa) is for code that builds IceParams directly; a
                                    ///< case file derives E_b from the sheet's ice.young_modulus
                                    ///< (sheet_material.hpp). NaN: not yet derived.
  double normal_stiffness = kUnset;  ///< k_n*A in N/m; when set it replaces young_modulus
  double stiffness_ratio = 2.0;      ///< k_n / k_s
  double radius_ratio = 1.0;         ///< lambda: bond radius R = lambda * min(r_i, r_j)
  double damping_ratio = kUnset;     ///< zeta_b; unset -> zeta of the ice contact restitution
  double gap_tolerance = 0.05;       ///< bond every pair whose gap at generation < tolerance * d
};

/// Which edges of the sheet are held (docs/model.md#boundaries). World frame: x ahead, y port.
enum class Edge : std::uint8_t {
  Entry /* x = 0 */,
  Far /* x = L */,
  Port /* y = +B/2 */,
  Starboard /* y = -B/2 */
};

/// Port, starboard and far edges held; the entry edge x = 0 free (the ship comes in there).
/// (A function, not an initializer list: GCC 12 gives a false -Wmaybe-uninitialized on that.)
inline std::vector<Edge> defaultHeldEdges() {
  static constexpr Edge kHeld[] = {Edge::Port, Edge::Starboard, Edge::Far};
  return std::vector<Edge>(std::begin(kHeld), std::end(kHeld));
}

struct BoundaryParams {
  std::vector<Edge> edges = defaultHeldEdges();
  double width = kUnset;               ///< m; unset -> one particle diameter
  double vertical_stiffness = kUnset;  ///< k_v, N/m; unset -> the ice contact K_n
};

/// What a sealed particle displaces (docs/model.md#sealed-floating-sheet).
enum class SealedFoundation : std::uint8_t {
  Winkler,  ///< its cell's prism: V(s_rest) + A_c (z_rest - z_c); k = rho_w g A_c from rest
  Column    ///< the sphere's cap plus the column above its top: V(s) + A_c max(0, z_w - z_top)
};

struct WaterParams {
  bool enabled = true;             ///< false: no buoyancy and no drag (validation tests)
  double density = 1025.0;         ///< rho_w, kg/m^3
  double drag_coefficient = 0.15;  ///< C_d of [3] (paper text)
  double rotational_drag_coefficient =
      0.15;  ///< C_m: M = -1/2 C_m rho_w r^5 |w| w (not in the paper)
  Eigen::Vector3d current = Eigen::Vector3d::Zero();  ///< v_w, m/s, world frame
  double surface_z = 0.0;                             ///< z_w, m
  /// docs/model.md#sealed-floating-sheet: a sealed particle whose top is below z_w also
  /// displaces the water column above it over its plan-view cell; false: every particle is
  /// flooded from the start (sphere buoyancy only, the earlier model).
  bool sealed_sheet = true;
  /// What a sealed particle displaces: the floating plate's Winkler foundation from rest
  /// (default) or the column above the sphere's top only.
  SealedFoundation sealed_foundation = SealedFoundation::Winkler;
  /// C of the flooding front speed c = C sqrt(g dz), dz the depth of still water over the top
  /// of the particle being flooded (C = 1: the shallow-water wave speed).
  double flooding_speed_factor = 1.0;
};

/// How the sheet's spheres are placed (docs/model.md#packing).
enum class Packing : std::uint8_t {
  Random,    ///< disordered, isotropic: relaxed disc packing, Delaunay bonds (one layer)
  Hexagonal  ///< close-packed rows along x, `layers` ABAB layers
};

struct IceParams {
  // The sheet occupies x in [0, L], y in [-B/2, B/2] (docs/model.md#conventions).
  double length = 200.0;   ///< L, m
  double width = 80.0;     ///< B, m
  double thickness = 0.6;  ///< H, m
  double density = 970.0;  ///< rho_i, kg/m^3
  int layers = 1;          ///< 1: one layer, d = H; n: n close-packed layers, d = H/n
  /// ice.packing (docs/model.md#packing). The case default is Random (src/case/case_schema.cpp);
  /// this library default stays the lattice, the packing the closed forms of the ice unit and
  /// validation tests are written for (a test of the random packing sets it).
  Packing packing = Packing::Hexagonal;
  /// Random packing: radii uniform in r̄ [1 − spread, 1 + spread] (docs/model.md#packing);
  /// the hexagonal lattice ignores it.
  double size_spread = 0.1;
  double size_jitter = 0.0;  ///< radii r*(1 - jitter*U[0,1)), seeded; 0 = uniform lattice
  std::uint64_t seed = 1;    ///< seed of the packing and the jitter generator
  double gravity = 9.81;     ///< g, m/s^2, downward; 0 switches gravity off (tests)

  ContactLaw contact;
  BondLaw bond;
  WaterParams water;
  BoundaryParams boundary;
};

/// Damping ratio from restitution (docs/model.md#damping-ratio-from-restitution): zeta = -ln e /
/// sqrt(pi^2 + ln^2 e).
double dampingRatio(double restitution);

}  // namespace icedem::ice

namespace icedem::ice {

/// Checks every field for a physically possible value; throws std::invalid_argument
/// naming the case key, its value and what is expected (input edge, never in the step).
void validate(const IceParams& p);

/// Bond damping ratio in use: bond.damping_ratio, or the ζ of the contact restitution.
double bondDampingRatio(const IceParams& p);

/// Particle diameter of the lattice, m: thickness / layers.
inline double latticeDiameter(const IceParams& p) {
  return p.thickness / p.layers;
}

}  // namespace icedem::ice
