// Rigid hull surface as a closed, outward-wound triangle mesh in the body frame
// (docs/model.md#conventions: x forward, y port, z up, metres; origin at the hull reference point,
// i.e. midship on the centreline at the waterline; the keel at z = -draught).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(): used by every mesh client
#include <array>
#include <cstdint>
#include <vector>

namespace icedem::ship {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< [V] m, body frame
  std::vector<std::array<std::uint32_t, 3>>
      triangles;  ///< [T] vertex indices, counter-clockwise seen from outside
};

}  // namespace icedem::ship
