#include "icedem/coupling/contact_law.hpp"

#include <cmath>
#include <numbers>

namespace icedem::coupling {

using Eigen::Vector3d;

double hullDampingRatio(double restitution) {
  if (restitution >= 1.0) return 0.0;
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

HullContactCoefficients HullContactCoefficients::from(const ice::ContactLaw& law) {
  HullContactCoefficients k;
  k.normal_stiffness = law.normal_stiffness;
  k.tangential_stiffness = law.normal_stiffness / law.stiffness_ratio;
  k.friction = law.friction;
  k.damping_ratio = hullDampingRatio(law.restitution);
  return k;
}

Vector3d projectSpring(const Vector3d& spring, const Vector3d& normal) {
  const double len2 = spring.squaredNorm();
  if (len2 == 0.0) return spring;
  const Vector3d t = spring - normal * normal.dot(spring);
  const double t2 = t.squaredNorm();
  if (t2 == 0.0) return Vector3d::Zero();
  return t * std::sqrt(len2 / t2);
}

HullContactForce hullContactForce(const HullContactCoefficients& k, double mass, double depth,
                                  const Vector3d& normal, const Vector3d& v_rel,
                                  const Vector3d& spring, double dt) {
  return hullContactForce(k, mass, depth, normal, v_rel, v_rel, spring, dt);
}

HullContactForce hullContactForce(const HullContactCoefficients& k, double mass, double depth,
                                  const Vector3d& normal, const Vector3d& v_damp,
                                  const Vector3d& v_incr, const Vector3d& spring, double dt) {
  // Normal: the ice contact law with m* = m_i (the hull is infinitely massive;
  // docs/model.md#hull-ice-coupling).
  const double c_n = 2.0 * k.damping_ratio * std::sqrt(mass * k.normal_stiffness);
  const double v_n = v_damp.dot(normal);
  const double f_n = k.normal_stiffness * depth - c_n * v_n;

  // Tangential spring with history, Coulomb cap mu |F_n|.
  const Vector3d v_t = v_incr - v_incr.dot(normal) * normal;
  Vector3d s = spring + v_t * dt;
  if (k.tangential_stiffness <= 0.0) s.setZero();
  Vector3d f_t = -k.tangential_stiffness * s;
  const double cap = k.friction * std::abs(f_n);
  const double ft2 = f_t.squaredNorm();
  bool sliding = false;
  if (ft2 > cap * cap) {
    f_t *= cap / std::sqrt(ft2);
    s = k.tangential_stiffness > 0.0 ? Vector3d(-f_t / k.tangential_stiffness) : Vector3d::Zero();
    sliding = true;
  }
  return {f_n * normal + f_t, s, f_n, sliding};
}

}  // namespace icedem::coupling
