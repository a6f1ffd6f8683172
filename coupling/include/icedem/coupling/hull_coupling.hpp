// Hull-ice coupling (docs/model.md#hull-ice-coupling, paper §2.2 and §3): contacts between the
// rigid triangle-mesh hull and the ice spheres, their forces on the spheres, and the reaction
// summed into the global hull load.
//
// One apply() call, in three timed phases (CouplingTimes):
//
//   query   spheres whose centre lies in the hull's world AABB grown by (r_i + skin) become
//           candidates; each candidate's centre is moved into the body frame and Bullet's
//           BVH (btBvhTriangleMeshShape) lists the triangles overlapping its AABB grown by
//           the skin. The list is cached while the sphere has moved less than `skin`
//           relative to the hull (body frame), so most steps skip the BVH walk.
//   narrow  exact closest point and Voronoi feature (face / edge / vertex, paper Fig. 3b)
//           per candidate triangle; duplicates merged so that ONE force acts per touching
//           hull feature (see "feature rule" in hull_coupling.cpp).
//   force   linear spring-dashpot + Coulomb law (contact_law.hpp) with tangential history
//           per (particle, feature); forces and torques added into ParticleState; then a
//           serial, fixed-order reduction into the hull load (thread-count independent)
//           and, with setPanels, into the force on each hull panel.
//
// Panel rule (docs/local-pressure.md#assignment-of-a-contact-to-a-panel): a contact's force goes to
// the panel under its contact point on the triangle the contact is booked on
// (ship::HullPanels::panelAt). A face contact is booked on its triangle. An edge or vertex contact
// (a point shared by several triangles, possibly of different panels) is booked on the incident
// triangle the sphere leans on most: the largest face-normal . contact-normal; within 1e-9 of each
// other (coplanar triangles: flat plating) the lowest triangle index.
//
// Bullet (double precision) stays behind the pimpl: no Bullet type in this header.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "icedem/coupling/geometry.hpp"
#include "icedem/ice/params.hpp"
#include "icedem/ice/particles.hpp"
#include "icedem/ship/mesh.hpp"
#include "icedem/ship/motion.hpp"
#include "icedem/ship/panels.hpp"

namespace icedem::coupling {

/// Identity of a hull feature after vertex welding. Face: a = triangle index, b = 0.
/// Edge: a < b, the welded vertex indices. Vertex: a = welded vertex index, b = 0.
struct FeatureKey {
  Feature kind = Feature::Face;
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  friend bool operator==(const FeatureKey&, const FeatureKey&) = default;
};

/// One sphere-hull feature contact of the current step (world frame).
struct ContactRecord {
  std::uint32_t particle;  ///< sphere index
  std::uint32_t triangle;  ///< lowest-index triangle that reported the feature (pressure maps)
  Feature feature;         ///< face, edge or vertex (paper Fig. 3b)
  Eigen::Vector3d point;   ///< m, world, closest point on the hull
  Eigen::Vector3d normal;  ///< unit, world, from the hull towards the sphere centre
  double depth;            ///< m, overlap r - |c - point| (> 0)
  Eigen::Vector3d force;   ///< N, on the sphere (the hull receives -force)
  FeatureKey key;          ///< welded feature identity (tangential-history key)
  /// Panel the force is booked on (setPanels; ship::HullPanels::kNoPanel without panels).
  std::uint32_t panel = ship::HullPanels::kNoPanel;
};

/// Accumulated wall-clock seconds per phase and number of candidate spheres (summed over calls).
struct CouplingTimes {
  double query = 0, narrow = 0, force = 0;
  std::int64_t candidates = 0;   ///< sum over calls of the candidate spheres
  std::int64_t bvh_queries = 0;  ///< BVH walks (cache misses)
  std::int64_t overflows = 0;    ///< contacts dropped because a sphere exceeded kMaxContacts
  std::int64_t calls = 0;        ///< apply() calls
};

/// One stored tangential spring (for checkpoints).
struct TangentialHistoryEntry {
  std::uint32_t particle;  ///< sphere index
  FeatureKey key;          ///< feature of the contact
  Eigen::Vector3d spring;  ///< m, world frame, tangential spring displacement
};

class HullIceCoupling {
 public:
  /// Most feature contacts one sphere can have in one step (a sphere in a concave corner has 3).
  static constexpr int kMaxContacts = 8;

  /// body_mesh: closed, outward-wound hull in the body frame (docs/model.md#conventions); triangles
  /// are used one-sided: a sphere whose centre is behind a face it overlaps is pushed out along the
  /// outward normal. hull_law: K_n, K_n/K_s, mu_wp, e_wp. skin (m, >= 0): cache margin of the
  /// per-sphere triangle lists (0 = query the BVH every step).
  /// Throws std::invalid_argument for an empty mesh, bad indices or a negative skin.
  HullIceCoupling(const ship::TriangleMesh& body_mesh, const ice::ContactLaw& hull_law,
                  double skin /*m*/);
  ~HullIceCoupling();
  HullIceCoupling(const HullIceCoupling&) = delete;
  HullIceCoupling& operator=(const HullIceCoupling&) = delete;

  /// Adds the hull contact force and torque on every touching sphere into state.force/torque
  /// (docs/model.md#hull-ice-coupling) and returns the ice load on the hull: F = -Σ f_i,
  /// M = Σ (x_c - x_ref) × (-f_i), x_ref = pose.position. Reads state.position, velocity,
  /// angular_velocity and particles.radius, mass. Advances the tangential springs by dt (s).
  /// Allocates only while its buffers grow to their high-water mark.
  ship::HullLoad apply(const ship::Pose& pose, const ice::ParticleModel& particles,
                       ice::ParticleState& state, double dt);

  /// As above, with the dashpot fed by predicted full-step velocities ([N] m/s and rad/s,
  /// e.g. ice::IceSolver::dampVelocity() / dampAngularVelocity()) while the tangential spring
  /// increments with state.velocity (leapfrog half-step, exact displacement). Without this
  /// the leapfrog dashpot lags half a step and the restitution e_wp is missed at the [5] step.
  /// Empty spans fall back to state.velocity / angular_velocity.
  ship::HullLoad apply(const ship::Pose& pose, const ice::ParticleModel& particles,
                       ice::ParticleState& state, double dt,
                       std::span<const Eigen::Vector3d> damp_velocity,
                       std::span<const Eigen::Vector3d> damp_angular_velocity);

  std::span<const ContactRecord> contacts() const;  ///< this step's contacts, by particle
  const CouplingTimes& times() const;
  void resetTimes();
  void setThreads(int n);  ///< threads of the per-sphere loops (<= 0: ice::defaultThreads())
  static constexpr std::int64_t kDefaultParallelThreshold = 1024;  ///< candidates
  /// The per-sphere loops run in parallel only from this many candidate spheres on (default
  /// kDefaultParallelThreshold): the serial cost is ~0.05 us per candidate, so a smaller loop does
  /// not repay the three fork/joins of a few us each (and on an oversubscribed machine a barrier
  /// can cost a scheduler time slice). The candidate scan over all spheres is parallel from 32 x
  /// this many spheres.
  void setParallelThreshold(std::int64_t candidates);

  /// Accumulated |f|·dt per triangle since the last reset (N s), for local-pressure maps; an
  /// edge or vertex contact is booked on its reporting triangle. Length = triangle count.
  std::span<const double> triangleImpulse() const;
  void resetTriangleImpulse();

  /// Books every contact force on a hull panel from now on (panel rule above). The panels
  /// must be of this coupling's body mesh (same triangle order).
  void setPanels(std::shared_ptr<const ship::HullPanels> panels);
  /// Panels with a contact in the last apply(), in the order of their first contact.
  std::span<const std::uint32_t> touchedPanels() const;
  /// [P] N, world frame: the ice force on each panel in the last apply() (0 where untouched).
  /// Σ over panels = the returned hull load's force.
  std::span<const Eigen::Vector3d> panelForce() const;
  /// [P] N: the normal force pressing on each panel, -panelForce() . n (n its outward
  /// normal in the world frame); pressure = this / area.
  std::span<const double> panelNormalForce() const;

  /// Tangential springs of the contacts of the last step (checkpoints).
  std::vector<TangentialHistoryEntry> tangentialHistory() const;
  /// Restores springs saved by tangentialHistory(); they are matched to the next apply().
  void setTangentialHistory(std::span<const TangentialHistoryEntry> entries);

  std::uint32_t triangleCount() const;
  /// Welded vertex index of every triangle corner ([T] triangles, body-mesh order).
  std::span<const std::array<std::uint32_t, 3>> weldedTriangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace icedem::coupling
