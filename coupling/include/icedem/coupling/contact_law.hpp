// Sphere-hull contact law (docs/model.md#hull-ice-coupling, #contacts): linear spring-dashpot
// normal force plus a tangential spring with history capped by Coulomb friction. The hull is rigid
// and infinitely massive, so the effective mass is the sphere's, m* = m_i.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "icedem/ice/params.hpp"

namespace icedem::coupling {

/// Coefficients of the law derived once from the hull's ContactLaw.
struct HullContactCoefficients {
  double normal_stiffness = 0.0;      ///< K_n, N/m
  double tangential_stiffness = 0.0;  ///< K_s = K_n / stiffness_ratio, N/m
  double friction = 0.0;              ///< mu_wp
  double damping_ratio = 0.0;  ///< zeta of e_wp (docs/model.md#damping-ratio-from-restitution)

  static HullContactCoefficients from(const ice::ContactLaw& law);
};

/// Damping ratio from restitution (docs/model.md#damping-ratio-from-restitution): zeta = -ln e /
/// sqrt(pi^2 + ln^2 e); e >= 1 gives 0. (Same formula as ice::dampingRatio; kept here so coupling/
/// does not need ice's sources.)
double hullDampingRatio(double restitution);

/// Result of one contact evaluation.
struct HullContactForce {
  Eigen::Vector3d force;   ///< N, on the sphere, world frame
  Eigen::Vector3d spring;  ///< m, updated tangential spring (in the tangent plane of `normal`)
  double normal_force;     ///< N, signed F_n = K_n delta - c_n v_n (positive = repulsive)
  bool sliding;            ///< true when the Coulomb cap was active
};

/// Contact force on a sphere of mass m pressed by `depth` (m, > 0) against the hull.
///   normal      unit vector from the hull to the sphere
///   v_rel       velocity of the sphere's material point at the contact minus the hull's, m/s
///   spring      tangential spring from the previous step, already in this step's tangent plane
///   dt          s
/// Normal: F_n = K_n delta - c_n v_n, c_n = 2 zeta sqrt(m K_n), v_n = v_rel·n; the dashpot is
/// not clamped (docs/model.md#contacts), so the damping ratio gives the restitution exactly.
/// Tangential: s <- s + v_t dt, f_t = -K_s s, |f_t| <= mu |F_n|; on slip s is reset to
/// -f_t / K_s (the spring stays at the Coulomb limit). No tangential dashpot
/// (docs/model.md#contacts names none).
HullContactForce hullContactForce(const HullContactCoefficients& k, double mass, double depth,
                                  const Eigen::Vector3d& normal, const Eigen::Vector3d& v_rel,
                                  const Eigen::Vector3d& spring, double dt);

/// Same law with separate velocities for the two roles (leapfrog integration, see the ice
/// solver's header): `v_damp` (predicted full-step relative velocity) feeds the dashpot, and
/// `v_incr` (the half-step relative velocity, v dt = exact displacement) the spring increment.
HullContactForce hullContactForce(const HullContactCoefficients& k, double mass, double depth,
                                  const Eigen::Vector3d& normal, const Eigen::Vector3d& v_damp,
                                  const Eigen::Vector3d& v_incr, const Eigen::Vector3d& spring,
                                  double dt);

/// Carries a tangential spring into the tangent plane of `normal`, keeping its length (a rigid
/// rotation of the contact frame must not change the stored elastic force).
Eigen::Vector3d projectSpring(const Eigen::Vector3d& spring, const Eigen::Vector3d& normal);

}  // namespace icedem::coupling
