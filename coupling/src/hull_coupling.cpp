#include "icedem/coupling/hull_coupling.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

// Bullet, double precision (bullet-float64.pc defines BT_USE_DOUBLE_PRECISION). Private to
// this file.
#include <BulletCollision/BroadphaseCollision/btQuantizedBvh.h>
#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btOptimizedBvh.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>

#include "icedem/coupling/contact_law.hpp"
#include "icedem/ice/parallel.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "coupling/ needs Bullet in double precision");

namespace icedem::coupling {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Two closest points closer than this are the same contact (m). The feature rule below.
constexpr double kCoincide = 1e-9;
/// Most triangles one sphere may overlap in one step before the rest are ignored (counted).
constexpr int kMaxTouch = 256;
constexpr std::int64_t kScanChunk = 4096;   ///< spheres per chunk of the candidate scan
constexpr std::int64_t kMinScanChunk = 64;  ///< ... at the smallest (tests: threshold 1)

/// Collects the triangle indices the BVH reports for one AABB (Bullet calls processNode once
/// per overlapping leaf; the leaf index is the index into our BVH triangle array).
struct CollectTriangles final : btNodeOverlapCallback {
  explicit CollectTriangles(std::vector<std::uint32_t>& out, const std::uint32_t* bvh_to_mesh)
      : out_(out), map_(bvh_to_mesh) {}
  void processNode(int /*subPart*/, int triangle_index) override {
    out_.push_back(map_[triangle_index]);
  }
  std::vector<std::uint32_t>& out_;
  const std::uint32_t* map_;
};

struct Touch {
  std::uint32_t tri;
  TrianglePoint cp;
  double dist2;
};

/// Narrow-phase contact of one candidate sphere, body frame.
struct NarrowContact {
  FeatureKey key;
  std::uint32_t tri;
  std::uint32_t panel_tri;  // triangle the force is booked on for panels (panel rule)
  Vector3d point;           // body frame
  Vector3d normal;          // body frame, hull -> sphere
  double depth;
};

/// The hull's pose for one call: its rotation R (body -> world) and reference point x_ref.
struct Frame {
  const ship::Pose& pose;
  Matrix3d R;
  Vector3d x_ref;
};

int featureRank(Feature f) {
  return static_cast<int>(f);
}

}  // namespace

struct HullIceCoupling::Impl {
  // ---- model: constant after construction ----
  std::vector<Vector3d> vertex;                   ///< [V] m, body frame, welded positions
  std::vector<std::array<std::uint32_t, 3>> tri;  ///< [T] welded vertex indices
  std::vector<Vector3d> tri_normal;               ///< [T] unit outward normal, body frame
  std::vector<double> tri_offset;                 ///< [T] m, n·v0 (plane n·x = offset)
  std::vector<std::uint32_t> bvh_to_mesh;         ///< [T_bvh] BVH leaf -> mesh triangle
  std::vector<int> bt_index;                      ///< [3 T_bvh] Bullet index buffer
  std::vector<double> bt_vertex;                  ///< [3 V] Bullet vertex buffer, m
  std::unique_ptr<btTriangleIndexVertexArray> bt_array;
  std::unique_ptr<btBvhTriangleMeshShape> bt_shape;
  const btOptimizedBvh* bvh = nullptr;
  Vector3d body_min, body_max;  ///< m, body-frame AABB of the hull
  HullContactCoefficients law;
  double skin = 0.0;  ///< m
  int threads = 0;
  std::int64_t parallel_min = kDefaultParallelThreshold;  ///< candidates from which loops split

  // ---- per particle, sized N on first use ----
  std::vector<std::vector<std::uint32_t>> tri_cache;  ///< [N] candidate triangles (sorted)
  std::vector<Vector3d> cache_centre;                 ///< [N] m, body-frame centre at the query
  std::vector<std::uint8_t> cache_valid;              ///< [N] 1 when tri_cache holds a query
  std::vector<std::uint8_t> hist_count;               ///< [N] springs stored
  std::vector<FeatureKey> hist_key;                   ///< [N kMaxContacts] feature of each spring
  std::vector<Vector3d> hist_spring;                  ///< [N kMaxContacts] m, world frame
  std::vector<std::int64_t> hist_stamp;               ///< [N] call that wrote the springs
  std::vector<std::uint32_t> scan_offset;  ///< [chunks + 1] candidates before each scan chunk

  // ---- per candidate of the current call ----
  std::vector<std::uint32_t> cand;          ///< [C] particle index, ascending
  std::vector<Vector3d> cand_centre;        ///< [C] m, body-frame centre
  std::vector<std::uint8_t> cand_count;     ///< [C] contacts
  std::vector<NarrowContact> cand_contact;  ///< [C kMaxContacts]
  std::vector<Vector3d> cand_point;         ///< [C kMaxContacts] m, world contact point
  std::vector<Vector3d> cand_force;         ///< [C kMaxContacts] N, on the sphere

  std::vector<ContactRecord> records;              ///< this call's contacts
  std::shared_ptr<const ship::HullPanels> panels;  ///< null: no panel booking
  std::vector<Vector3d> panel_force;               ///< [P] N, world, ice on the hull
  std::vector<double> panel_normal_force;          ///< [P] N, pressing on the panel
  std::vector<std::uint32_t> touched;              ///< panels with a contact this call
  std::vector<std::int64_t> panel_stamp;           ///< [P] call that last touched the panel
  std::vector<double> impulse;                     ///< [T] N s
  CouplingTimes times;
  std::int64_t call = 0;

  void ensureParticles(std::uint32_t n);
  void reserveCandidates(const ice::ParticleModel& particles);
  std::size_t cand_reserved = 0;  ///< candidates the per-step arrays have room for
  int threadCount() const { return threads > 0 ? threads : ice::defaultThreads(); }
  /// The split of a loop over candidates (ice/parallel.hpp: inline up to parallel_min).
  ice::Parallel overCandidates() const { return {threadCount(), parallel_min}; }
  bool incident(std::uint32_t t, const FeatureKey& key) const;
  bool sharesVertex(const FeatureKey& x, const FeatureKey& y) const;
  void narrowPhase(const Vector3d& c, double r, const std::vector<std::uint32_t>& tris,
                   NarrowContact* out, std::uint8_t& count, std::int64_t& overflow) const;

  // ---- the stages of apply(), in order ----
  /// cand = the spheres inside the hull's world AABB grown by radius + skin, ascending.
  void findCandidates(const Frame& frame, const ice::ParticleModel& particles,
                      const ice::ParticleState& state);
  /// Body-frame centres of the candidates; re-queries the BVH for those that left their
  /// cached box. Returns the BVH queries made.
  std::int64_t refreshTriangleCaches(const Frame& frame, const ice::ParticleModel& particles,
                                     const ice::ParticleState& state);
  /// Contacts of every candidate with its cached triangles. Returns the contacts dropped.
  std::int64_t narrowAll(const ice::ParticleModel& particles);
  /// The contact law on every contact: forces and torques onto the spheres, springs kept.
  void applyContactForces(const Frame& frame, const ice::ParticleModel& particles,
                          ice::ParticleState& state, const Vector3d* v_damp, const Vector3d* w_damp,
                          double dt);
  /// The hull's load, per-triangle impulse, panel forces and contact records.
  ship::HullLoad sumHullLoad(const Frame& frame, double dt);
};

void HullIceCoupling::Impl::ensureParticles(std::uint32_t n) {
  if (tri_cache.size() == n) return;
  // Growing keeps the springs (setTangentialHistory may run before the first apply); the
  // triangle caches are cheap to rebuild and are dropped.
  tri_cache.resize(n);
  cache_centre.resize(n, Vector3d::Zero());
  cache_valid.assign(n, 0);
  hist_count.resize(n, 0);
  hist_key.resize(std::size_t(n) * kMaxContacts, FeatureKey{});
  hist_spring.resize(std::size_t(n) * kMaxContacts, Vector3d::Zero());
  hist_stamp.resize(n, -1);
  scan_offset.resize(n / kMinScanChunk + 2);  // room for any chunk size
}

// Room for the per-step candidate arrays, the contact records and the per-sphere triangle
// lists, so that apply() does not allocate in the step: candidates are spheres
// whose centre lies in the hull AABB grown by r_max + skin, so at most as many as fit in that
// box at the density of a close packing (0.74 of its volume in spheres of the smallest
// radius), and at most N. The box is the body-frame one (upright hull; a turned hull's world
// AABB is larger and the arrays then grow, once). Records: 2 per candidate; triangle lists:
// 64 per sphere (beyond these the vectors grow, once). Snow Dragon case: N = 51k, ~1 kB each.
void HullIceCoupling::Impl::reserveCandidates(const ice::ParticleModel& particles) {
  const std::uint32_t n = particles.size();
  if (cand_reserved > 0 || n == 0) return;
  const double r_min = *std::min_element(particles.radius.begin(), particles.radius.end());
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  const Vector3d box = (body_max - body_min).array() + 2.0 * (r_max + skin);
  const double fit = 0.74 * box.prod() / (4.0 / 3.0 * M_PI * r_min * r_min * r_min);
  const std::size_t c = fit < n ? static_cast<std::size_t>(fit) + 1 : n;
  cand.reserve(c);
  cand_centre.resize(c);
  cand_count.resize(c);
  cand_contact.resize(c * kMaxContacts);
  cand_point.resize(c * kMaxContacts);
  cand_force.resize(c * kMaxContacts);
  records.reserve(2 * c);
  for (auto& list : tri_cache) list.reserve(64);
  cand_reserved = c;
}

bool HullIceCoupling::Impl::incident(std::uint32_t t, const FeatureKey& key) const {
  const auto& v = tri[t];
  auto has = [&](std::uint32_t i) { return v[0] == i || v[1] == i || v[2] == i; };
  switch (key.kind) {
    case Feature::Face:
      return t == key.a;
    case Feature::Edge:
      return has(key.a) && has(key.b);
    case Feature::Vertex:
      return has(key.a);
  }
  return false;
}

bool HullIceCoupling::Impl::sharesVertex(const FeatureKey& x, const FeatureKey& y) const {
  auto verts = [&](const FeatureKey& k, std::array<std::uint32_t, 3>& out) -> int {
    switch (k.kind) {
      case Feature::Face:
        out = tri[k.a];
        return 3;
      case Feature::Edge:
        out = {k.a, k.b, 0};
        return 2;
      case Feature::Vertex:
        out = {k.a, 0, 0};
        return 1;
    }
    return 0;
  };
  std::array<std::uint32_t, 3> vx{}, vy{};
  const int nx = verts(x, vx), ny = verts(y, vy);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      if (vx[i] == vy[j]) return true;
  return false;
}

// Feature rule ("one force per touching hull feature", docs/model.md#hull-ice-coupling). For one
// sphere (centre c, radius r, body frame):
//  1. every candidate triangle gives its exact closest point q_t and Voronoi feature; it
//     touches when |c - q_t| < r.
//  2. An edge or vertex point is a real contact only if it is a local minimum of the distance
//     over the whole surface: every touching triangle incident to that edge/vertex must have
//     its own closest point there (within kCoincide). On a tessellated flat plate the triangle
//     containing the projection of c is incident to the neighbouring edges and vertices and
//     has a closer point, so their spurious contacts (Bullet's per-triangle detector reports
//     them: 1-6 points for one true contact) are dropped; at a convex edge or vertex all
//     incident triangles agree and the contact stays. Face-interior points are always minima.
//  3. The rest are processed faces first, then edges, then vertices (ties: triangle index),
//     and a contact is dropped when its feature key was already kept or its closest point
//     coincides within kCoincide with one already kept (a point on a coplanar shared edge
//     reported as a face point by one triangle and an edge point by its neighbour).
//  A concave crease therefore keeps two face contacts (two distinct minima), a convex box
//  edge one edge contact, a box corner one vertex contact.
// Depth and normal: r - |c - q| along (c - q)/|c - q|; triangles are one-sided: when c is
// behind the outward face it overlaps (centre inside the hull) the normal is the outward face
// normal and the depth r + |c - q|, so the force always pushes the sphere out of the hull.
void HullIceCoupling::Impl::narrowPhase(const Vector3d& c, double r,
                                        const std::vector<std::uint32_t>& tris, NarrowContact* out,
                                        std::uint8_t& count, std::int64_t& overflow) const {
  Touch touch[kMaxTouch];
  int nt = 0;
  const double r2 = r * r;
  for (const std::uint32_t t : tris) {
    // A triangle whose plane is r or more away cannot be touched: one dot product rejects
    // most of the cached list before the closest-point routine.
    if (std::abs(tri_normal[t].dot(c) - tri_offset[t]) >= r) continue;
    const auto& v = tri[t];
    const TrianglePoint cp = closestPointOnTriangle(c, vertex[v[0]], vertex[v[1]], vertex[v[2]]);
    const double d2 = (c - cp.point).squaredNorm();
    if (d2 >= r2) continue;
    if (nt == kMaxTouch) {
      ++overflow;
      continue;
    }
    touch[nt++] = {t, cp, d2};
  }
  // Faces first, then edges, then vertices; ties by triangle index (insertion sort, nt small).
  for (int i = 1; i < nt; ++i) {
    const Touch x = touch[i];
    int j = i - 1;
    while (j >= 0 && (featureRank(touch[j].cp.feature) > featureRank(x.cp.feature) ||
                      (touch[j].cp.feature == x.cp.feature && touch[j].tri > x.tri))) {
      touch[j + 1] = touch[j];
      --j;
    }
    touch[j + 1] = x;
  }
  const double tol2 = kCoincide * kCoincide;
  count = 0;
  for (int i = 0; i < nt; ++i) {
    const Touch& t = touch[i];
    const auto& v = tri[t.tri];
    FeatureKey key{t.cp.feature, 0, 0};
    switch (t.cp.feature) {
      case Feature::Face:
        key.a = t.tri;
        break;
      case Feature::Edge: {
        const std::uint32_t p = v[t.cp.index], q = v[(t.cp.index + 1) % 3];
        key.a = std::min(p, q);
        key.b = std::max(p, q);
        break;
      }
      case Feature::Vertex:
        key.a = v[t.cp.index];
        break;
    }
    if (key.kind != Feature::Face) {
      bool minimum = true;
      for (int j = 0; j < nt && minimum; ++j) {
        if (j != i && incident(touch[j].tri, key) &&
            (touch[j].cp.point - t.cp.point).squaredNorm() > tol2)
          minimum = false;
      }
      if (!minimum) continue;
    }
    bool duplicate = false;
    for (int k = 0; k < count && !duplicate; ++k)
      duplicate = out[k].key == key || (out[k].point - t.cp.point).squaredNorm() <= tol2;
    if (duplicate) continue;
    if (count == kMaxContacts) {
      ++overflow;
      continue;
    }
    const Vector3d& n_face = tri_normal[t.tri];
    const Vector3d d = c - t.cp.point;
    const double dist = std::sqrt(t.dist2);
    NarrowContact& o = out[count++];
    o.key = key;
    o.tri = t.tri;
    o.panel_tri = t.tri;
    o.point = t.cp.point;
    if (key.kind == Feature::Face && d.dot(n_face) < 0.0) {
      o.normal = n_face;
      o.depth = r + dist;
    } else {
      o.normal = dist > 1e-12 * r ? Vector3d(d / dist) : n_face;
      o.depth = r - dist;
    }
    if (key.kind != Feature::Face) {
      // Panel rule (header): the incident triangle leaned on most, ties to the lowest index.
      double best = tri_normal[t.tri].dot(o.normal);
      for (int j = 0; j < nt; ++j) {
        const std::uint32_t tj = touch[j].tri;
        if (tj == o.panel_tri || !incident(tj, key)) continue;
        const double dot = tri_normal[tj].dot(o.normal);
        if (dot > best + 1e-9 || (dot >= best - 1e-9 && tj < o.panel_tri)) {
          best = std::max(best, dot);
          o.panel_tri = tj;
        }
      }
    }
  }
}

HullIceCoupling::HullIceCoupling(const ship::TriangleMesh& body_mesh,
                                 const ice::ContactLaw& hull_law, double skin)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (body_mesh.vertices.empty() || body_mesh.triangles.empty())
    throw std::invalid_argument("hull coupling: the hull mesh has no triangles");
  if (!(skin >= 0.0)) throw std::invalid_argument("hull coupling: skin must be >= 0 m");
  if (!(hull_law.normal_stiffness > 0.0) || !(hull_law.stiffness_ratio > 0.0) ||
      !(hull_law.friction >= 0.0) || !(hull_law.restitution > 0.0 && hull_law.restitution <= 1.0))
    throw std::invalid_argument(
        "hull coupling: ship.contact needs normal_stiffness > 0, stiffness_ratio > 0, "
        "friction >= 0 and 0 < restitution <= 1");
  m.law = HullContactCoefficients::from(hull_law);
  m.skin = skin;

  const auto nv = static_cast<std::uint32_t>(body_mesh.vertices.size());
  m.body_min = m.body_max = body_mesh.vertices[0];
  for (const auto& p : body_mesh.vertices) {
    m.body_min = m.body_min.cwiseMin(p);
    m.body_max = m.body_max.cwiseMax(p);
  }
  const double diag = (m.body_max - m.body_min).norm();
  // Weld to 1e-9 of the hull size: STL repeats each vertex bit-identically per triangle.
  const std::vector<std::uint32_t> rep = weldVertices(body_mesh.vertices, 1e-9 * diag);
  m.vertex.resize(nv);
  for (std::uint32_t i = 0; i < nv; ++i) m.vertex[i] = body_mesh.vertices[rep[i]];

  const auto nt = static_cast<std::uint32_t>(body_mesh.triangles.size());
  m.tri.resize(nt);
  m.tri_normal.resize(nt);
  m.tri_offset.assign(nt, 0.0);
  for (std::uint32_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = body_mesh.triangles[t][k];
      if (i >= nv)
        throw std::invalid_argument("hull coupling: triangle " + std::to_string(t) +
                                    " has vertex index " + std::to_string(i) +
                                    " >= " + std::to_string(nv));
      m.tri[t][k] = rep[i];
    }
    const auto& v = m.tri[t];
    const Vector3d n = (m.vertex[v[1]] - m.vertex[v[0]]).cross(m.vertex[v[2]] - m.vertex[v[0]]);
    const double len = n.norm();
    // Degenerate (zero-area after welding) triangles carry no surface: left out of the BVH.
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0] || !(len > 1e-14 * diag * diag)) {
      m.tri_normal[t] = Vector3d::Zero();
      continue;
    }
    m.tri_normal[t] = n / len;
    m.tri_offset[t] = m.tri_normal[t].dot(m.vertex[v[0]]);
    m.bvh_to_mesh.push_back(t);
    for (int k = 0; k < 3; ++k) m.bt_index.push_back(static_cast<int>(v[k]));
  }
  if (m.bvh_to_mesh.empty())
    throw std::invalid_argument("hull coupling: every hull triangle is degenerate");
  m.bt_vertex.resize(3 * std::size_t(nv));
  for (std::uint32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) m.bt_vertex[3 * i + k] = m.vertex[i][k];

  // Shape choice: the hull is a concave mesh that moves rigidly. btBvhTriangleMeshShape builds
  // its (quantized, hence conservative) AABB tree once over the body-frame mesh; we query it
  // in the body frame by moving each sphere into that frame, so the tree never needs a refit
  // or rebuild. btGImpactMeshShape would refit its tree to the world-frame triangles every
  // step, and a world-frame btBvhTriangleMeshShape would need refitting as the ship moves.
  m.bt_array = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(m.bvh_to_mesh.size()), m.bt_index.data(), 3 * int(sizeof(int)),
      static_cast<int>(nv), m.bt_vertex.data(), 3 * int(sizeof(double)));
  m.bt_shape = std::make_unique<btBvhTriangleMeshShape>(m.bt_array.get(), true, true);
  m.bvh = m.bt_shape->getOptimizedBvh();
  m.impulse.assign(nt, 0.0);
}

HullIceCoupling::~HullIceCoupling() = default;

ship::HullLoad HullIceCoupling::apply(const ship::Pose& pose, const ice::ParticleModel& particles,
                                      ice::ParticleState& state, double dt) {
  return apply(pose, particles, state, dt, {}, {});
}

ship::HullLoad HullIceCoupling::apply(const ship::Pose& pose, const ice::ParticleModel& particles,
                                      ice::ParticleState& state, double dt,
                                      std::span<const Vector3d> damp_velocity,
                                      std::span<const Vector3d> damp_angular_velocity) {
  Impl& m = *impl_;
  const std::uint32_t n = particles.size();
  m.ensureParticles(n);
  m.reserveCandidates(particles);
  ++m.call;
  ++m.times.calls;
  const Frame frame{pose, pose.orientation.toRotationMatrix(), pose.position};
  const Vector3d* v_damp = damp_velocity.size() == n ? damp_velocity.data() : state.velocity.data();
  const Vector3d* w_damp = damp_angular_velocity.size() == n ? damp_angular_velocity.data()
                                                             : state.angular_velocity.data();
  const auto t0 = Clock::now();
  m.findCandidates(frame, particles, state);
  m.times.bvh_queries += m.refreshTriangleCaches(frame, particles, state);
  const auto t1 = Clock::now();
  m.times.overflows += m.narrowAll(particles);
  const auto t2 = Clock::now();
  m.applyContactForces(frame, particles, state, v_damp, w_damp, dt);
  const ship::HullLoad load = m.sumHullLoad(frame, dt);
  const auto t3 = Clock::now();
  m.times.query += seconds(t0, t1);
  m.times.narrow += seconds(t1, t2);
  m.times.force += seconds(t2, t3);
  m.times.candidates += static_cast<std::int64_t>(m.cand.size());
  return load;
}

void HullIceCoupling::Impl::findCandidates(const Frame& frame, const ice::ParticleModel& particles,
                                           const ice::ParticleState& state) {
  const std::uint32_t n = particles.size();
  // World AABB of the hull: the body-frame box's eight corners moved by the pose.
  Vector3d wmin = Vector3d::Constant(INFINITY), wmax = Vector3d::Constant(-INFINITY);
  for (int k = 0; k < 8; ++k) {
    const Vector3d corner((k & 1) ? body_max.x() : body_min.x(),
                          (k & 2) ? body_max.y() : body_min.y(),
                          (k & 4) ? body_max.z() : body_min.z());
    const Vector3d w = frame.R * corner + frame.x_ref;
    wmin = wmin.cwiseMin(w);
    wmax = wmax.cwiseMax(w);
  }
  // Candidates in ascending particle order: chunks of spheres are counted, then filled at
  // their prefix offsets. On the threads only for large sheets (from 32 x the candidate
  // threshold, 32,768 spheres by default): the serial scan costs ~3 ns per sphere, and on a
  // machine whose cores are busy every fork/join can cost a scheduler time slice
  // (docs/performance.md). The list is the serial scan's whatever the threads and chunks.
  auto inside = [&](std::uint32_t i) {
    const Vector3d& c = state.position[i];
    const double g = particles.radius[i] + skin;
    return c.x() >= wmin.x() - g && c.x() <= wmax.x() + g && c.y() >= wmin.y() - g &&
           c.y() <= wmax.y() + g && c.z() >= wmin.z() - g && c.z() <= wmax.z() + g;
  };
  const std::int64_t chunk = std::clamp<std::int64_t>(4 * parallel_min, kMinScanChunk, kScanChunk);
  const std::int64_t chunks = (std::int64_t(n) + chunk - 1) / chunk;
  const ice::Parallel scan_par = ice::Parallel{threadCount(), 32 * parallel_min}.perChunk(chunk);
  std::uint32_t* scan = scan_offset.data();
  ice::parallelFor(chunks, scan_par, [&](std::int64_t ch) {
    const auto end = static_cast<std::uint32_t>(std::min<std::int64_t>(n, (ch + 1) * chunk));
    std::uint32_t count = 0;
    for (auto i = static_cast<std::uint32_t>(ch * chunk); i < end; ++i) count += inside(i);
    scan[ch + 1] = count;
  });
  scan[0] = 0;
  for (std::int64_t ch = 0; ch < chunks; ++ch) scan[ch + 1] += scan[ch];
  cand.resize(scan[chunks]);  // within the reserve (reserveCandidates) unless the box grew
  std::uint32_t* out = cand.data();
  ice::parallelFor(chunks, scan_par, [&](std::int64_t ch) {
    if (scan[ch + 1] == scan[ch]) return;
    const auto end = static_cast<std::uint32_t>(std::min<std::int64_t>(n, (ch + 1) * chunk));
    std::uint32_t k = scan[ch];
    for (auto i = static_cast<std::uint32_t>(ch * chunk); i < end; ++i)
      if (inside(i)) out[k++] = i;
  });
  if (cand_centre.size() < cand.size()) {
    cand_centre.resize(cand.size());
    cand_count.resize(cand.size());
    cand_contact.resize(cand.size() * kMaxContacts);
    cand_point.resize(cand.size() * kMaxContacts);
    cand_force.resize(cand.size() * kMaxContacts);
  }
}

std::int64_t HullIceCoupling::Impl::refreshTriangleCaches(const Frame& frame,
                                                          const ice::ParticleModel& particles,
                                                          const ice::ParticleState& state) {
  const Matrix3d Rt = frame.R.transpose();
  const auto nc = static_cast<std::int64_t>(cand.size());
  return ice::parallelCount(nc, overCandidates(), [&](std::int64_t k) -> std::int64_t {
    const std::uint32_t i = cand[k];
    const Vector3d cb = Rt * (state.position[i] - frame.x_ref);
    cand_centre[k] = cb;
    // The cached list holds every triangle overlapping the box cb_query ± (r + skin), so it
    // covers the sphere's box cb ± r while |cb - cb_query|_inf <= skin (exact criterion for the
    // displacement of the sphere relative to the hull, whichever of the two moved).
    if (skin > 0.0 && cache_valid[i] && (cb - cache_centre[i]).cwiseAbs().maxCoeff() <= skin)
      return 0;
    const double h = particles.radius[i] + skin;
    std::vector<std::uint32_t>& list = tri_cache[i];
    list.clear();
    CollectTriangles collect(list, bvh_to_mesh.data());
    bvh->reportAabbOverlappingNodex(&collect, btVector3(cb.x() - h, cb.y() - h, cb.z() - h),
                                    btVector3(cb.x() + h, cb.y() + h, cb.z() + h));
    std::sort(list.begin(), list.end());
    cache_centre[i] = cb;
    cache_valid[i] = 1;
    return 1;
  });
}

std::int64_t HullIceCoupling::Impl::narrowAll(const ice::ParticleModel& particles) {
  const auto nc = static_cast<std::int64_t>(cand.size());
  return ice::parallelCount(nc, overCandidates(), [&](std::int64_t k) {
    const std::uint32_t i = cand[k];
    std::int64_t overflow = 0;
    narrowPhase(cand_centre[k], particles.radius[i], tri_cache[i], &cand_contact[k * kMaxContacts],
                cand_count[k], overflow);
    return overflow;
  });
}

void HullIceCoupling::Impl::applyContactForces(const Frame& frame,
                                               const ice::ParticleModel& particles,
                                               ice::ParticleState& state, const Vector3d* v_damp,
                                               const Vector3d* w_damp, double dt) {
  const auto nc = static_cast<std::int64_t>(cand.size());
  const Matrix3d& R = frame.R;
  ice::parallelFor(nc, overCandidates(), [&](std::int64_t k) {
    const std::uint32_t i = cand[k];
    const int nk = cand_count[k];
    const std::size_t slot = std::size_t(i) * kMaxContacts;
    // Springs of the previous call (only if this sphere was in contact then).
    FeatureKey old_key[kMaxContacts];
    Vector3d old_spring[kMaxContacts];
    bool used[kMaxContacts] = {};
    const int no = hist_stamp[i] == call - 1 ? hist_count[i] : 0;
    for (int j = 0; j < no; ++j) {
      old_key[j] = hist_key[slot + j];
      old_spring[j] = hist_spring[slot + j];
    }
    const Vector3d& c = state.position[i];
    const Vector3d& v = state.velocity[i];
    const Vector3d& w = state.angular_velocity[i];
    const double mass = particles.mass[i];
    for (int j = 0; j < nk; ++j) {
      const NarrowContact& nc_j = cand_contact[k * kMaxContacts + j];
      // History: the same feature, else a spring left by a neighbouring feature (shares a
      // welded vertex: the contact slid across an edge onto the next face), else a new one.
      int from = -1;
      for (int o = 0; o < no && from < 0; ++o)
        if (!used[o] && old_key[o] == nc_j.key) from = o;
      for (int o = 0; o < no && from < 0; ++o)
        if (!used[o] && sharesVertex(old_key[o], nc_j.key)) from = o;
      const Vector3d q = R * nc_j.point + frame.x_ref;
      const Vector3d nrm = R * nc_j.normal;
      Vector3d spring = Vector3d::Zero();
      if (from >= 0) {
        used[from] = true;
        spring = projectSpring(old_spring[from], nrm);
      }
      const Vector3d v_hull = frame.pose.pointVelocity(q);
      const Vector3d v_incr = v + w.cross(q - c) - v_hull;
      const Vector3d v_rel = v_damp[i] + w_damp[i].cross(q - c) - v_hull;
      const HullContactForce f =
          hullContactForce(law, mass, nc_j.depth, nrm, v_rel, v_incr, spring, dt);
      state.force[i] += f.force;
      state.torque[i] += (q - c).cross(f.force);
      cand_point[k * kMaxContacts + j] = q;
      cand_force[k * kMaxContacts + j] = f.force;
      hist_key[slot + j] = nc_j.key;
      hist_spring[slot + j] = f.spring;
    }
    hist_count[i] = static_cast<std::uint8_t>(nk);
    hist_stamp[i] = call;
  });
}

ship::HullLoad HullIceCoupling::Impl::sumHullLoad(const Frame& frame, double dt) {
  // Serial sum in candidate order (ascending particle, then contact order), so the result is
  // bitwise independent of the thread count. F = -Σ f_i, M = Σ (x_c - x_ref) × (-f_i).
  ship::HullLoad load;
  records.clear();
  const ship::HullPanels* hull_panels = panels.get();
  for (const std::uint32_t p : touched) {
    panel_force[p].setZero();
    panel_normal_force[p] = 0.0;
  }
  touched.clear();
  const auto nc = static_cast<std::int64_t>(cand.size());
  for (std::int64_t k = 0; k < nc; ++k) {
    const std::uint32_t i = cand[k];
    for (int j = 0; j < cand_count[k]; ++j) {
      const NarrowContact& c = cand_contact[k * kMaxContacts + j];
      const Vector3d& q = cand_point[k * kMaxContacts + j];
      const Vector3d& f = cand_force[k * kMaxContacts + j];
      load.force -= f;
      load.moment += (q - frame.x_ref).cross(-f);
      impulse[c.tri] += f.norm() * dt;
      std::uint32_t panel = ship::HullPanels::kNoPanel;
      if (hull_panels) {
        panel = hull_panels->panelAt(c.panel_tri, c.point);
        if (panel != ship::HullPanels::kNoPanel) {
          if (panel_stamp[panel] != call) {
            panel_stamp[panel] = call;
            touched.push_back(panel);
          }
          panel_force[panel] -= f;
        }
      }
      records.push_back({i, c.tri, c.key.kind, q, frame.R * c.normal, c.depth, f, c.key, panel});
    }
  }
  for (const std::uint32_t p : touched)
    panel_normal_force[p] = -panel_force[p].dot(frame.R * hull_panels->normal()[p]);
  load.contacts = static_cast<int>(records.size());
  return load;
}

std::span<const ContactRecord> HullIceCoupling::contacts() const {
  return impl_->records;
}
const CouplingTimes& HullIceCoupling::times() const {
  return impl_->times;
}
void HullIceCoupling::resetTimes() {
  impl_->times = {};
}
void HullIceCoupling::setThreads(int n) {
  impl_->threads = n;
}
void HullIceCoupling::setParallelThreshold(std::int64_t candidates) {
  impl_->parallel_min = candidates;
}
std::span<const double> HullIceCoupling::triangleImpulse() const {
  return impl_->impulse;
}
void HullIceCoupling::resetTriangleImpulse() {
  std::fill(impl_->impulse.begin(), impl_->impulse.end(), 0.0);
}
void HullIceCoupling::setPanels(std::shared_ptr<const ship::HullPanels> panels) {
  Impl& m = *impl_;
  m.panels = std::move(panels);
  const std::size_t p = m.panels ? m.panels->size() : 0;
  m.panel_force.assign(p, Vector3d::Zero());
  m.panel_normal_force.assign(p, 0.0);
  m.panel_stamp.assign(p, -1);
  m.touched.clear();
  m.touched.reserve(p);
}
std::span<const std::uint32_t> HullIceCoupling::touchedPanels() const {
  return impl_->touched;
}
std::span<const Vector3d> HullIceCoupling::panelForce() const {
  return impl_->panel_force;
}
std::span<const double> HullIceCoupling::panelNormalForce() const {
  return impl_->panel_normal_force;
}
std::uint32_t HullIceCoupling::triangleCount() const {
  return static_cast<std::uint32_t>(impl_->tri.size());
}
std::span<const std::array<std::uint32_t, 3>> HullIceCoupling::weldedTriangles() const {
  return impl_->tri;
}

std::vector<TangentialHistoryEntry> HullIceCoupling::tangentialHistory() const {
  const Impl& m = *impl_;
  std::vector<TangentialHistoryEntry> out;
  for (std::uint32_t i = 0; i < m.hist_count.size(); ++i) {
    if (m.hist_stamp[i] != m.call) continue;
    for (int j = 0; j < m.hist_count[i]; ++j) {
      const std::size_t s = std::size_t(i) * kMaxContacts + j;
      out.push_back({i, m.hist_key[s], m.hist_spring[s]});
    }
  }
  return out;
}

void HullIceCoupling::setTangentialHistory(std::span<const TangentialHistoryEntry> entries) {
  Impl& m = *impl_;
  std::uint32_t n = static_cast<std::uint32_t>(m.hist_count.size());
  for (const auto& e : entries) n = std::max(n, e.particle + 1);
  if (n > m.hist_count.size()) m.ensureParticles(n);
  for (auto& s : m.hist_stamp)
    if (s == m.call) s = -1;
  for (const auto& e : entries) {
    if (m.hist_stamp[e.particle] != m.call) {
      m.hist_stamp[e.particle] = m.call;
      m.hist_count[e.particle] = 0;
    }
    const int j = m.hist_count[e.particle];
    if (j == kMaxContacts) continue;
    const std::size_t s = std::size_t(e.particle) * kMaxContacts + j;
    m.hist_key[s] = e.key;
    m.hist_spring[s] = e.spring;
    m.hist_count[e.particle] = static_cast<std::uint8_t>(j + 1);
  }
}

}  // namespace icedem::coupling
