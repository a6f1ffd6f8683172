// Particle arrays of the ice sheet: structure-of-arrays indexed by uint32_t.
// ParticleModel is constant during a step; ParticleState is what the step changes.
// Every array has length N (number of spheres). Other modules (coupling/, src/) read
// these and add external forces into ParticleState::force / torque between phases.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace icedem::ice {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

enum ParticleFlag : std::uint8_t {
  kBoundary = 1u << 0,  ///< held horizontally, vertical spring to rest_z (docs/model.md#boundaries)
  kFixed = 1u << 1,  ///< fully prescribed: the integrator leaves it alone (tests, calibration rigs)
};

struct ParticleModel {
  std::vector<double> radius;       ///< [N] m
  std::vector<double> mass;         ///< [N] kg, rho_i 4/3 pi r^3
  std::vector<double> inv_mass;     ///< [N] 1/kg
  std::vector<double> inertia;      ///< [N] kg m^2, 2/5 m r^2
  std::vector<double> inv_inertia;  ///< [N] 1/(kg m^2)
  std::vector<std::uint8_t> flags;  ///< [N] ParticleFlag bits
  std::vector<Vec3> rest_position;  ///< [N] m, position at generation (boundary springs)

  std::uint32_t size() const { return static_cast<std::uint32_t>(radius.size()); }
};

struct ParticleState {
  std::vector<Vec3> position;          ///< [N] m, world frame, sphere centre
  std::vector<Vec3> velocity;          ///< [N] m/s
  std::vector<Vec3> angular_velocity;  ///< [N] rad/s, world frame
  std::vector<Quat> orientation;       ///< [N] body -> world rotation
  std::vector<Vec3> force;             ///< [N] N, sum of all forces this step
  std::vector<Vec3> torque;            ///< [N] N m, about the centre, world frame
};

}  // namespace icedem::ice
