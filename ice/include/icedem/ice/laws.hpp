// Small pure functions of the ice model: contact time [4], floating sphere
// (docs/model.md#buoyancy), the immersed projected areas of the drag [3]. No state; each is tested
// on its own against closed-form values (tests/ice/laws_test.cpp).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace icedem::ice::law {

inline constexpr double kPi = std::numbers::pi;

/// Contact duration of a linear spring-dashpot, paper [4]:
/// T_bc = pi / sqrt(2K/M (1 - zeta^2)). K in N/m, M in kg (2K/M = K/m* for equal masses).
inline double contactTime(double stiffness, double mass, double zeta) {
  return kPi / std::sqrt(2.0 * stiffness / mass * (1.0 - zeta * zeta));
}

/// Immersed depth of a sphere (docs/model.md#buoyancy): s = clamp(z_w - (z_c - r), 0, 2r), m.
inline double immersedDepth(double z_centre, double radius, double z_water) {
  return std::clamp(z_water - (z_centre - radius), 0.0, 2.0 * radius);
}

/// Volume of a spherical cap of height s on a sphere of radius r: pi s^2 (3r - s)/3, m^3.
inline double capVolume(double s, double r) {
  return kPi * s * s * (3.0 * r - s) / 3.0;
}

/// Area of the immersed part seen from the side (projection on a vertical plane): the
/// circular segment of height s of a disc of radius r, m^2. s in [0, 2r].
inline double sideArea(double s, double r) {
  const double h = r - s;  // chord's height above the centre, negative when s > r
  const double c = std::clamp(h / r, -1.0, 1.0);
  return r * r * std::acos(c) - h * std::sqrt(std::max(0.0, 2.0 * r * s - s * s));
}

/// Area of the immersed part seen from below (projection on the horizontal plane), m^2:
/// the waterplane disc pi (2rs - s^2) while s < r, the full disc pi r^2 once the equator
/// is under water.
inline double bottomArea(double s, double r) {
  return s < r ? kPi * (2.0 * r * s - s * s) : kPi * r * r;
}

/// Projected immersed area normal to the relative velocity u, m^2. Exact for horizontal
/// (sideArea) and vertical (bottomArea) u; in between the two are blended with the
/// squared direction cosines, A_p = (A_side (ux^2 + uy^2) + A_bottom uz^2) / |u|^2, which
/// is continuous, symmetric and makes the drag F = -1/2 C_d rho_w A_p |u| u the sum of a
/// horizontal part with A_side and a vertical part with A_bottom weighted by direction.
inline double projectedArea(const Eigen::Vector3d& u, double s, double r) {
  const double u2 = u.squaredNorm();
  if (u2 == 0.0) return 0.0;
  const double uh2 = u.x() * u.x() + u.y() * u.y();
  return (sideArea(s, r) * uh2 + bottomArea(s, r) * u.z() * u.z()) / u2;
}

/// Quadratic drag [3] written dimensionally right: F = -1/2 C_d rho_w A_p |u| u, N.
/// u = v_i - v_w (m/s), s the immersed depth, r the radius.
inline Eigen::Vector3d dragForce(const Eigen::Vector3d& u, double s, double r, double c_d,
                                 double rho_w) {
  return (-0.5 * c_d * rho_w * projectedArea(u, s, r) * u.norm()) * u;
}

/// Normal force of the linear spring-dashpot (paper Fig. 2b, docs/model.md#contacts), N, repulsive
/// positive: F_n = K_n δ - c_n v_n with δ > 0 the overlap and v_n the separation rate
/// (m/s, positive when the spheres move apart), c_n = 2ζ√(m* K_n). Not clamped: a small
/// pull at the end of a contact is the price of the exact restitution
/// (docs/model.md#damping-ratio-from-restitution).
inline double contactNormalForce(double overlap, double separation_rate, double k_n, double c_n) {
  return k_n * overlap - c_n * separation_rate;
}

/// Tangential spring with history and Coulomb cap (docs/model.md#contacts). `spring` (ξ, m, in/out)
/// is the stored elongation: it is first turned into the plane ⟂ n keeping its length, then
/// incremented by the tangential relative displacement `slip` (m, ⟂ n) of the step. The
/// force on the second sphere is F_t = -K_s ξ, capped at μ|F_n|; when capped the spring is
/// shortened to ξ = -F_t/K_s (sliding). Returns F_t, N.
inline Eigen::Vector3d contactTangentialForce(const Eigen::Vector3d& n, const Eigen::Vector3d& slip,
                                              double f_n, double k_s, double mu,
                                              Eigen::Vector3d& spring) {
  const double s2 = spring.squaredNorm();
  if (s2 > 0.0) {
    spring -= n * n.dot(spring);
    const double s2new = spring.squaredNorm();
    if (s2new > 0.0) spring *= std::sqrt(s2 / s2new);
  }
  spring += slip;
  Eigen::Vector3d ft = -k_s * spring;
  const double cap = mu * std::abs(f_n);
  const double ft2 = ft.squaredNorm();
  if (ft2 > cap * cap) {
    ft *= cap / std::sqrt(ft2);
    spring = ft / -k_s;
  }
  return ft;
}

/// Immersed depth s in [0, 2r] at which a free sphere of density rho_i floats in water
/// of density rho_w (docs/model.md#buoyancy): rho_w pi s^2 (3r - s)/3 = rho_i 4/3 pi r^3. Bisection
/// to machine precision (the volume is monotonic in s). rho_i >= rho_w returns 2r (sunk).
double equilibriumImmersion(double radius, double rho_i, double rho_w);

}  // namespace icedem::ice::law
