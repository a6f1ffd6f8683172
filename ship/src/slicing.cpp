#include "slicing.hpp"

namespace icedem::ship::detail {

std::vector<Segment> sliceAt(const TriangleMesh& mesh, double z0) {
  std::vector<Segment> segments;
  for (const auto& t : mesh.triangles) {
    Eigen::Vector3d crossing[2];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& a = mesh.vertices[t[i]];
      const Eigen::Vector3d& b = mesh.vertices[t[(i + 1) % 3]];
      const bool a_below = a.z() < z0;
      const bool b_below = b.z() < z0;
      if (a_below == b_below || n == 2) continue;
      crossing[n++] = planeCrossing(a, b, z0);
    }
    if (n == 2 && crossing[0] != crossing[1]) segments.push_back({crossing[0], crossing[1]});
  }
  return segments;
}

}  // namespace icedem::ship::detail
