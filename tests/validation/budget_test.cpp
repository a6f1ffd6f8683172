// Physical budgets of a short ship-in-ice run.
//
// EnergyBudget: the work the ship does on the ice, W = ∫ R v dt (R = −F_x the resistance,
// docs/model.md#global-load), equals the change of the ice's kinetic energy, of its potential
// energy in gravity and buoyancy (docs/model.md#buoyancy), of the elastic energy in the bonds
// (docs/model.md#parallel-bonds), the ice-ice contacts and the hull contacts
// (docs/model.md#contacts), plus what the dashpots (bonds, contacts, hull contacts, held
// edges), the drag and the contact friction dissipate, plus the elastic energy the broken bonds
// held when they broke. It drives the step's phases itself (docs/model.md#one-time-step) to
// measure each law's work on the spheres separately,
//   W_law = Σ_steps Σ_i F_law,i · (v_{n-1/2} + v_{n+1/2})/2 Δt + T_law,i · (ω_{n-1/2} +
//   ω_{n+1/2})/2 Δt,
// whose sum is exactly the change of the half-step kinetic energy (leapfrog,
// docs/model.md#integration). Each law's energy and dissipation are computed independently of
// its work, from its own equations: the bonds' from the reference law of
// tests/ice/bond_law_reference.hpp, the contacts' from ½ K δ², ½ K_s |ξ|², c_n δ̇², the
// Coulomb slip and the cleared springs, the drag's from ½ C_d ρ_w A_p |u|³. What the test
// establishes: every law's work on the spheres is accounted for by its stored energy and its
// dissipation, and all of it by the ship's work, to within the stated tolerances; a wrong
// force, a wrong dashpot, a lost or double-counted force, or a non-conservative buoyancy shows.
//
// The hull's Coulomb friction is off here (ship.contact.friction = 0): its sliding dissipation
// would need the coupling's spring hand-over between neighbouring hull features replicated.
// Ice-ice friction is on and booked.
//
// With the sealed floating sheet (docs/model.md#sealed-floating-sheet) a sealed particle in the
// water displaces its cell's prism, p = max(0, V(s_rest) + A_c (z_rest − z)), and its buoyancy
// potential is ρ_w g p²/(2 A_c) (dU/dz = −ρ_w g p), referred to the sphere's at rest
// (sealedPotential); flooding a displaced sealed particle switches it to the sphere's potential
// without work, the difference booked as `flood_release`.
//
// RunRecords: the run's own output (results.h5, summary.json): every bond break recorded
// exactly once, a broken bond never heals, no NaN or infinity anywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "bond_law_reference.hpp"
#include "case/case_schema.hpp"
#include "icedem/coupling/hull_coupling.hpp"
#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"
#include "icedem/ship/hull_loader.hpp"
#include "icedem/ship/particulars.hpp"
#include "io/h5.hpp"
#include "sim/calibration_cache.hpp"
#include "sim/simulation.hpp"

namespace icedem::app {
namespace {

namespace fs = std::filesystem;
using ice::Vec3;

/// The 12 m demo boat (the 1:4 hull read in feet) entering 8 m x 5 m of 0.6 m ice at 2 m/s for
/// 1.2 m of travel, the default random packing. The sealed prisms carry the sheet pushed down
/// under the hull: booked with the buoyancy (force and potential), not left in the drag.
constexpr const char* kCase = R"(
[ice]
length = 8.0
width = 5.0
size_jitter = 0.02
seed = 5
[ship]
mesh = "../hulls/demo_icebreaker.obj"
mesh_units = "ft"
draught = 0.7
speed = 2.0
start_gap = 0.1
travel = 1.2
[output]
load_interval = 0.02
snapshot_interval = 0.05
[analysis]
steady_start = 0.3
steady_end = 1.2
)";

/// The case with its bonds derived from the sheet's E and sigma_f, as Simulation derives them
/// (calibration_cache.hpp resolveSheetMaterial).
CaseConfig budgetCase(const std::vector<std::string>& overrides) {
  const fs::path origin = fs::path(ICEDEM_SOURCE_DIR) / "assets/cases/budget.toml";
  CaseConfig c = loadCaseFromString(kCase, origin, overrides);
  c.ice = resolveSheetMaterial(c).inverse.params;
  return c;
}

/// Potential energy of the buoyancy of a sphere of radius r whose bottom is b = z_w − (z_c − r)
/// below the still water (J): ρ_w g ∫₀^b V(s) db with V the immersed cap
/// (docs/model.md#buoyancy)
/// (docs/model.md#buoyancy), = ρ_w g π s³ (4r − s)/12 for b in [0, 2r], linear in b beyond.
double buoyancyPotential(double b, double r, double rho_g) {
  const double s = std::clamp(b, 0.0, 2.0 * r);
  double u = rho_g * std::numbers::pi * s * s * s * (4.0 * r - s) / 12.0;
  if (b > 2.0 * r) u += rho_g * 4.0 / 3.0 * std::numbers::pi * r * r * r * (b - 2.0 * r);
  return u;
}

/// A sealed particle's prism (docs/model.md#sealed-floating-sheet), written here from its
/// definition: the volume it displaces at centre height z, m³, p = max(0, V(s_rest) + A_c
/// (z_rest − z)), and its buoyancy potential ρ_w g p²/(2 A_c) + const, the constant making it the
/// sphere's at rest.
struct Prism {
  double v_rest, z_rest, area, r;
  double displaced(double z) const { return std::max(0.0, v_rest + area * (z_rest - z)); }
  double potential(double z, double zw, double rho_g) const {
    const double p = displaced(z);
    return buoyancyPotential(zw - (z_rest - r), r, rho_g) +
           rho_g * (p * p - v_rest * v_rest) / (2.0 * area);
  }
};

/// One hull contact of a step: sphere, welded feature, depth (m), and the depth three steps of
/// its relative speed make (m).
struct HullTouch {
  std::uint32_t particle;
  coupling::FeatureKey key;
  double depth, reach;
};

/// Energy flows of one run, J. `work_*` are the laws' work on the spheres.
struct Budget {
  double ship_work = 0;  // ∫ −F_hull · v_ship dt
  double kinetic0 = 0, kinetic1 = 0;
  double gravity0 = 0, gravity1 = 0, buoyancy0 = 0, buoyancy1 = 0;
  double bond0 = 0, bond1 = 0, released = 0, bond_dashpots = 0;
  double contact0 = 0, contact1 = 0, contact_dashpots = 0, friction = 0, cleared = 0;
  double hull0 = 0, hull1 = 0, hull_dashpots = 0;
  // Hull contacts that appear or vanish at a finite depth (deeper than three steps of approach):
  // ½ K δ² created or lost by the contact detection, not by a force (feature switches).
  double hull_appeared = 0, hull_vanished = 0;
  std::size_t hull_jumps = 0;
  double boundary0 = 0, boundary1 = 0, boundary_dashpots = 0;
  double drag = 0;
  // Sealed columns' potential ρ_w g A_c Δz²/2 that flooding a submerged sealed particle drops
  // without work (the water over its top becomes the particle's own, docs/model.md#flooding).
  double flood_release = 0;
  double work_contacts = 0, work_bonds = 0, work_gravity = 0, work_buoyancy = 0, work_drag = 0,
         work_boundary = 0, work_hull = 0;
  std::size_t breaks = 0, steps = 0;
};

/// Runs the budget case through IceSolver::step with the hull as Simulation adds it, measuring
/// after every stage.
Budget runBudget(const CaseConfig& c) {
  ice::IceSolver ice(c.ice);
  ice.setThreads(1);
  ship::MeshOptions mo;
  mo.units = c.ship.mesh_units;
  mo.up_axis = c.ship.up_axis;
  mo.forward_axis = c.ship.forward_axis;
  mo.draught = c.ship.draught;
  const ship::LoadedHull hull = ship::loadHull(c.ship.mesh, mo);
  const ship::Particulars part =
      ship::computeParticulars(hull.mesh, c.ship.draught, c.ice.water.density);
  const auto& pm = ice.particles();
  const std::uint32_t n = pm.size();
  const double r_max = *std::max_element(pm.radius.begin(), pm.radius.end());
  coupling::HullIceCoupling hull_ice(hull.mesh, c.ship.contact, 0.5 * r_max);
  hull_ice.setThreads(1);
  ship::PrescribedMotion motion(Vec3(-c.ship.start_gap - part.bow_x, 0.0, 0.0), c.ship.speed);
  const double dt = ice.stableTimeStep(c.time.step_fraction).dt;
  const auto steps = static_cast<std::size_t>(std::ceil(*c.ship.travel / c.ship.speed / dt));

  const ice::IceParams& p = c.ice;
  const double g = p.gravity, rho_g = p.water.density * g, zw = p.water.surface_z;
  EXPECT_EQ(p.water.sealed_foundation, ice::SealedFoundation::Winkler);  // booked below
  std::vector<Prism> prism(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double r = pm.radius[i], z_rest = pm.rest_position[i].z();
    prism[i] = {ice::law::capVolume(ice::law::immersedDepth(z_rest, r, zw), r), z_rest,
                ice.cellArea()[i], r};
  }
  const double kn = p.contact.normal_stiffness, ks = kn / p.contact.stiffness_ratio;
  const double zeta = ice::dampingRatio(p.contact.restitution);
  const double kv = std::isnan(p.boundary.vertical_stiffness) ? kn : p.boundary.vertical_stiffness;
  const double hull_kn = c.ship.contact.normal_stiffness;
  const double hull_zeta = ice::dampingRatio(c.ship.contact.restitution);
  const ice::BondModel& bm = ice.bondModel();
  const ice::BondState& bs = ice.bondState();
  const ice::ContactState& cs = ice.contactState();

  auto kinetic = [&] {
    double e = 0;
    for (std::uint32_t i = 0; i < n; ++i)
      e += 0.5 * pm.mass[i] * ice.state().velocity[i].squaredNorm() +
           0.5 * pm.inertia[i] * ice.state().angular_velocity[i].squaredNorm();
    return e;
  };
  auto potentials = [&](double& grav, double& buoy, double& bound) {
    grav = buoy = bound = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec3& x = ice.state().position[i];
      grav += pm.mass[i] * g * x.z();
      buoy += ice.floodState().flooded[i]
                  ? buoyancyPotential(zw - (x.z() - pm.radius[i]), pm.radius[i], rho_g)
                  : prism[i].potential(x.z(), zw, rho_g);
      if (pm.flags[i] & ice::kBoundary) {
        const double dz = x.z() - pm.rest_position[i].z();
        bound += 0.5 * kv * dz * dz;
      }
    }
  };
  auto bondEnergy = [&] {
    double e = 0;
    for (std::uint32_t b = 0; b < bm.size(); ++b)
      if (bs.intact[b]) e += ice::reference::bondElasticEnergy(bm, bs, b);
    return e;
  };
  auto contactEnergy = [&] {
    double e = 0;
    for (std::size_t k = 0; k < cs.pairs.size(); ++k)
      if (cs.overlap[k] > 0)
        e += 0.5 * kn * cs.overlap[k] * cs.overlap[k] + 0.5 * ks * cs.tangential[k].squaredNorm();
    return e;
  };
  auto hullEnergy = [&] {
    double e = 0;
    for (const auto& rec : hull_ice.contacts()) e += 0.5 * hull_kn * rec.depth * rec.depth;
    return e;
  };

  Budget out;
  out.steps = steps;
  std::vector<Vec3> f_prev(n), t_prev(n), v_old(n), w_old(n), xi_old;
  std::vector<double> overlap_old;
  std::vector<ice::BondBreak> breaks;
  std::vector<HullTouch> touches, last_touches;
  // [N] per law: force and torque of this step (the solver sums them into state.force/torque).
  enum Law { kContacts, kBonds, kGravity, kBuoyancy, kDrag, kBoundary, kHull, kLaws };
  std::vector<std::array<Vec3, kLaws>> f_law(n), t_law(n);
  auto grab = [&](Law law) {  // this law's part: the sum now minus the sum before it
    for (std::uint32_t i = 0; i < n; ++i) {
      f_law[i][law] = ice.state().force[i] - f_prev[i];
      t_law[i][law] = ice.state().torque[i] - t_prev[i];
      f_prev[i] = ice.state().force[i];
      t_prev[i] = ice.state().torque[i];
    }
  };
  double time = 0;
  std::size_t step = 0;
  const ice::ParticleState& st = ice.state();
  const auto vd = ice.dampVelocity();  // [N] (the solver's arrays: valid through the run)
  const auto wd = ice.dampAngularVelocity();
  std::vector<std::uint8_t> flooded_before;
  ship::Pose pose;
  ship::HullLoad load;
  // The stages of the step (IceSolver::step) with the budget's measurements after each.
  auto begun = [&] {
    for (std::uint32_t i = 0; i < n; ++i) f_prev[i] = t_prev[i] = Vec3::Zero();
    // The springs as carried into this step (after any Verlet rebuild).
    xi_old.assign(cs.tangential.begin(), cs.tangential.end());
    overlap_old.assign(cs.overlap.begin(), cs.overlap.end());
  };
  auto contacts = [&] {
    grab(kContacts);
    for (std::size_t k = 0; k < cs.pairs.size(); ++k) {
      const auto [i, j] = cs.pairs[k];
      if (!(cs.overlap[k] > 0)) {
        // A contact that ended: its tangential spring is cleared and its energy lost.
        if (overlap_old[k] > 0) out.cleared += 0.5 * ks * xi_old[k].squaredNorm();
        continue;
      }
      const Vec3 d = st.position[j] - st.position[i];
      const Vec3 nrm = d.normalized();
      const double m_eff = 1.0 / (pm.inv_mass[i] + pm.inv_mass[j]);
      const double vn = (vd[j] - vd[i]).dot(nrm);
      out.contact_dashpots += 2.0 * zeta * std::sqrt(m_eff * kn) * vn * vn * dt;
      // Coulomb: the trial spring (the old one turned into the tangent plane, plus the slip of
      // the step) minus what the cap left of it; docs/model.md#contacts.
      const double delta = cs.overlap[k];
      const double li = pm.radius[i] - 0.5 * delta, lj = pm.radius[j] - 0.5 * delta;
      const Vec3 vc = st.velocity[j] - st.velocity[i] -
                      (lj * st.angular_velocity[j] + li * st.angular_velocity[i]).cross(nrm);
      const Vec3 slip = (vc - vc.dot(nrm) * nrm) * ice.lastStep();
      Vec3 turned = xi_old[k] - nrm * nrm.dot(xi_old[k]);
      if (turned.squaredNorm() > 0) turned *= xi_old[k].norm() / turned.norm();
      const Vec3 trial = turned + slip;
      out.friction += 0.5 * ks * (trial.squaredNorm() - cs.tangential[k].squaredNorm());
    }
  };
  auto bonds = [&] {
    grab(kBonds);
    for (std::uint32_t b = 0; b < bm.size(); ++b) {
      if (!bs.intact[b]) continue;
      // The dashpot power depends on the geometry and the predicted rates only, not on the
      // stored loads the input also carries.
      out.bond_dashpots +=
          ice::reference::updateBond(
              ice::reference::bondInput(pm, st, vd.data(), wd.data(), bm, bs, b, ice.lastStep()))
              .dashpot_power *
          dt;
    }
    flooded_before = ice.floodState().flooded;  // as the water stage finds them
  };
  auto water = [&] {
    // Gravity and buoyancy (a sealed particle's prism, the flags as the step began) from their
    // laws; the rest of the water phase is the drag.
    for (std::uint32_t i = 0; i < n; ++i) {
      const double r = pm.radius[i];
      const double s = ice::law::immersedDepth(st.position[i].z(), r, zw);
      const double displaced = s <= 0.0            ? 0.0
                               : flooded_before[i] ? ice::law::capVolume(s, r)
                                                   : prism[i].displaced(st.position[i].z());
      f_law[i][kGravity] = Vec3(0, 0, -pm.mass[i] * g);
      f_law[i][kBuoyancy] = Vec3(0, 0, rho_g * displaced);
      f_law[i][kDrag] = st.force[i] - f_prev[i] - f_law[i][kGravity] - f_law[i][kBuoyancy];
      t_law[i][kGravity] = t_law[i][kBuoyancy] = Vec3::Zero();
      t_law[i][kDrag] = st.torque[i] - t_prev[i];
      f_prev[i] = st.force[i];
      t_prev[i] = st.torque[i];
      if (s <= 0) continue;
      // Dissipation of the drag laws (docs/model.md#drag), predicted velocities.
      const Vec3 u = vd[i] - p.water.current;
      out.drag += 0.5 * p.water.drag_coefficient * p.water.density *
                  ice::law::projectedArea(u, s, r) * std::pow(u.norm(), 3) * dt;
      const double frac = ice::law::capVolume(s, r) / (4.0 / 3.0 * std::numbers::pi * r * r * r);
      out.drag += 0.5 * p.water.rotational_drag_coefficient * p.water.density * std::pow(r, 5) *
                  frac * std::pow(wd[i].norm(), 3) * dt;
    }
  };
  auto boundary = [&] {
    grab(kBoundary);
    for (std::uint32_t i = 0; i < n; ++i)
      if (pm.flags[i] & ice::kBoundary)
        out.boundary_dashpots +=
            2.0 * zeta * std::sqrt(pm.mass[i] * kv) * vd[i].z() * vd[i].z() * dt;
  };
  auto hull_loads = [&](ice::IceSolver& s, double) {  // the hull, as Simulation's step adds it
    pose = motion.pose();
    load = hull_ice.apply(pose, pm, s.state(), dt, s.dampVelocity(), s.dampAngularVelocity());
  };
  auto ship_advance = [&](ice::IceSolver&, double) { motion.advance(dt, load); };
  auto hull_touched = [&] {
    grab(kHull);
    out.ship_work += -load.force.dot(pose.velocity) * dt;
    // A contact is the last step's when the sphere and the welded feature are the same.
    auto same = [](const HullTouch& a, const coupling::ContactRecord& b) {
      return a.particle == b.particle && a.key == b.key;
    };
    const auto records = hull_ice.contacts();
    touches.clear();
    for (const auto& rec : records) {
      const auto i = rec.particle;
      const Vec3 v_rel =
          vd[i] + wd[i].cross(rec.point - st.position[i]) - pose.pointVelocity(rec.point);
      const double vn = v_rel.dot(rec.normal);
      out.hull_dashpots += 2.0 * hull_zeta * std::sqrt(pm.mass[i] * hull_kn) * vn * vn * dt;
      const double reach = 3.0 * v_rel.norm() * dt;  // the depth three steps of approach make
      touches.push_back({i, rec.key, rec.depth, reach});
      const bool was = std::any_of(last_touches.begin(), last_touches.end(),
                                   [&](const HullTouch& t) { return same(t, rec); });
      if (!was && rec.depth > reach) {
        out.hull_appeared += 0.5 * hull_kn * rec.depth * rec.depth;
        ++out.hull_jumps;
      }
    }
    for (const HullTouch& t : last_touches) {
      const bool is = std::any_of(records.begin(), records.end(),
                                  [&](const coupling::ContactRecord& r) { return same(t, r); });
      if (!is && t.depth > t.reach) {
        out.hull_vanished += 0.5 * hull_kn * t.depth * t.depth;
        ++out.hull_jumps;
      }
    }
    std::swap(touches, last_touches);

    if (step == 0) {  // energies at the start: the first step's loads and springs
      out.kinetic0 = kinetic();
      potentials(out.gravity0, out.buoyancy0, out.boundary0);
      out.bond0 = bondEnergy();
      out.contact0 = contactEnergy();
      out.hull0 = hullEnergy();
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      v_old[i] = ice.state().velocity[i];
      w_old[i] = ice.state().angular_velocity[i];
    }
  };
  auto integrated = [&] {
    double* work[kLaws] = {&out.work_contacts, &out.work_bonds, &out.work_gravity,
                           &out.work_buoyancy, &out.work_drag,  &out.work_boundary,
                           &out.work_hull};
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec3 dx = 0.5 * (v_old[i] + ice.state().velocity[i]) * dt;
      const Vec3 dth = 0.5 * (w_old[i] + ice.state().angular_velocity[i]) * dt;
      for (int law = 0; law < kLaws; ++law)
        *work[law] += f_law[i][law].dot(dx) + t_law[i][law].dot(dth);
    }
  };
  auto fractured = [&] {
    for (const auto& br : breaks)
      out.released += ice::reference::bondElasticEnergy(bm, bs, br.bond);
    for (std::uint32_t i = 0; i < n; ++i) {  // flooded in this step: prism -> sphere potential
      if (flooded_before[i] || !ice.floodState().flooded[i]) continue;
      const double z = st.position[i].z();
      out.flood_release += prism[i].potential(z, zw, rho_g) -
                           buoyancyPotential(zw - (z - pm.radius[i]), pm.radius[i], rho_g);
    }
    out.breaks += breaks.size();
  };
  // The measurements after each stage, in ice::Stage order.
  const std::array<std::function<void()>, 8> after_stage = {
      begun, contacts, bonds, water, boundary, hull_touched, integrated, fractured};
  auto observe = [&](ice::Stage done, const ice::IceSolver&) {
    after_stage[static_cast<std::size_t>(done)]();
  };
  ice::CallableHooks hooks{hull_loads, ship_advance, observe};
  for (; step < steps; ++step) {
    breaks.clear();
    ice.step(dt, time, breaks, hooks);
    time += dt;
    if (step + 1 == steps) {  // energies at the end: the last step's loads and springs
      out.kinetic1 = kinetic();
      potentials(out.gravity1, out.buoyancy1, out.boundary1);
      out.bond1 = bondEnergy();
      out.contact1 = contactEnergy();
      out.hull1 = hullEnergy();
    }
  }
  return out;
}

TEST(EnergyBudget, ShipWorkEqualsEnergyChangePlusDissipation) {
  const Budget b = runBudget(budgetCase({"ship.contact.friction=0"}));
  const double kinetic = b.kinetic1 - b.kinetic0;
  const double gravity = b.gravity1 - b.gravity0, buoyancy = b.buoyancy1 - b.buoyancy0;
  const double bonds = b.bond1 - b.bond0 + b.released + b.bond_dashpots;
  const double contacts = b.contact1 - b.contact0 + b.contact_dashpots + b.friction + b.cleared;
  const double hull = b.hull1 - b.hull0 + b.hull_dashpots - (b.hull_appeared - b.hull_vanished);
  const double boundary = b.boundary1 - b.boundary0 + b.boundary_dashpots;
  // Flooding switches a sealed prism's potential to the sphere's without work: booked with the
  // buoyancy.
  const double water = buoyancy + b.flood_release;
  const double total = kinetic + gravity + water + bonds + contacts + hull + boundary + b.drag;
  std::printf(
      "[measured] %zu steps, %zu bonds broken. Ship work %.6g J =\n"
      "  kinetic %.4g + gravity %.4g + buoyancy %.4g\n"
      "  + bonds (elastic %.4g, released by %zu breaks %.4g, dashpots %.4g)\n"
      "  + contacts (elastic %.4g, dashpots %.4g, friction %.4g, cleared springs %.4g)\n"
      "  + hull contacts (elastic %.4g, dashpots %.4g, less %.4g J that appeared and plus %.4g J\n"
      "    that vanished at a finite depth in %zu feature switches)\n"
      "  + held edges (springs %.4g, dashpots %.4g)\n"
      "  + drag %.4g + released by flooding %.4g = %.6g J; residual %.3e of the ship work\n",
      b.steps, b.breaks, b.ship_work, kinetic, gravity, buoyancy, b.bond1 - b.bond0, b.breaks,
      b.released, b.bond_dashpots, b.contact1 - b.contact0, b.contact_dashpots, b.friction,
      b.cleared, b.hull1 - b.hull0, b.hull_dashpots, b.hull_appeared, b.hull_vanished, b.hull_jumps,
      b.boundary1 - b.boundary0, b.boundary_dashpots, b.drag, b.flood_release, total,
      (b.ship_work - total) / b.ship_work);
  std::printf(
      "[measured] work of each law vs its energy and dissipation (J): bonds %.5g vs %.5g, "
      "contacts %.5g vs %.5g, hull %.5g vs ship %.5g - %.5g, gravity %.5g vs %.5g, buoyancy %.5g "
      "vs %.5g, drag %.5g vs %.5g, held edges %.5g vs %.5g\n",
      b.work_bonds, -bonds, b.work_contacts, -contacts, b.work_hull, b.ship_work, hull,
      b.work_gravity, -gravity, b.work_buoyancy, -water, b.work_drag, -b.drag, b.work_boundary,
      -boundary);
  // The run must have loaded the sheet, broken bonds and moved ice, or the budget says nothing.
  ASSERT_GT(b.ship_work, 0.0);
  EXPECT_GT(b.breaks, 0u);
  EXPECT_GT(b.released, 0.0);
  // Each law's budget and the whole. Smooth laws (bonds, gravity, buoyancy, drag, held edges):
  // 0.2 % of the ship's work, the leapfrog's O(Δt²) energy error and the dashpots fed predicted
  // velocities (measured: at most 0.9 J = 8e-5 of it, bonds). Contacts, which begin and end
  // within a step, and the whole: 0.5 % (measured figures: docs/validation.md, the energy
  // budget).
  // Mutations measured to fail it: the bond normal dashpot of the kernel x1.2, the buoyancy of
  // computeWater x1.01 (30 J of extra work shows as drag).
  const double smooth = 2e-3 * b.ship_work, rough = 5e-3 * b.ship_work;
  EXPECT_NEAR(b.work_bonds, -bonds, smooth) << "bonds";
  EXPECT_NEAR(b.work_gravity, -gravity, smooth) << "gravity";
  EXPECT_NEAR(b.work_buoyancy, -water, smooth) << "buoyancy and the sealed columns";
  EXPECT_NEAR(b.work_drag, -b.drag, smooth) << "drag";
  EXPECT_NEAR(b.work_boundary, -boundary, smooth) << "held edges";
  EXPECT_NEAR(b.work_contacts, -contacts, rough) << "ice-ice contacts";
  EXPECT_NEAR(b.ship_work - b.work_hull, hull, rough) << "hull contacts";
  EXPECT_NEAR(total, b.ship_work, rough) << "whole budget";
  // The hull coupling's feature rule creates energy where a sphere's closest point crosses from
  // one face into the next one of a shallow concave crease: the second face contact starts at
  // the full depth of the first, and the normal force doubles in one step (measured on an
  // earlier sheet: a net 4.3 % of the ship's work). A regression guard, to be tightened when
  // the coupling gives that contact a continuous onset.
  EXPECT_LT(b.hull_appeared - b.hull_vanished, 0.1 * b.ship_work) << "hull feature switches";
}

/// Counts the non-finite numbers in a JSON tree (null is not a number and is allowed).
int nonFinite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? 0 : 1;
  int n = 0;
  if (j.is_structured()) {
    for (const auto& v : j) n += nonFinite(v);
  }
  return n;
}

int nonFinite(const std::vector<double>& v) {
  int n = 0;
  for (double x : v) n += std::isfinite(x) ? 0 : 1;
  return n;
}

TEST(RunRecords, EveryBreakIsRecordedOnceNoBondHealsAndNothingIsNaN) {
  const CaseConfig config = budgetCase({});
  RunOptions options;
  options.output_dir =
      fs::temp_directory_path() / ("icedem_budget_" + std::to_string(std::random_device{}()));
  options.threads = 2;
  options.show_progress = false;
  nlohmann::json summary;
  {
    Simulation sim(config, options);
    summary = sim.run().summary;
  }
  ASSERT_TRUE(summary.value("complete", false)) << summary.dump(2);
  const auto n_particles = summary["particles"].get<std::size_t>();
  const auto n_bonds = summary["bonds"].get<std::size_t>();
  {
    h5::File f = h5::File::openReadOnly(options.output_dir / "results.h5");
    h5::Group loads = f.openGroup("loads");
    for (const char* name : {"time", "distance", "force", "moment"}) {
      const auto v = loads.openDataset(name).read<double>();
      EXPECT_FALSE(v.empty()) << name;
      EXPECT_EQ(nonFinite(v), 0) << "/loads/" << name;
    }
    const auto names = f.openGroup("snapshots").members();
    ASSERT_GE(names.size(), 10u);
    std::size_t intact_prev = n_bonds;
    std::vector<std::uint8_t> prev_flags;
    for (const auto& name : names) {
      h5::Group g = f.openGroup("snapshots/" + name);
      const auto x = g.openDataset("position").read<double>();
      const auto v = g.openDataset("velocity").read<double>();
      EXPECT_EQ(x.size(), 3 * n_particles) << "snapshot " << name;
      EXPECT_EQ(nonFinite(x) + nonFinite(v), 0) << "snapshot " << name;
      if (!f.contains("bonds/intact/" + name)) continue;
      const auto flags = f.openDataset("bonds/intact/" + name).read<std::uint8_t>();
      ASSERT_EQ(flags.size(), n_bonds);
      std::size_t intact = 0;
      for (std::size_t b = 0; b < flags.size(); ++b) {
        intact += flags[b] ? 1 : 0;
        if (!prev_flags.empty() && !prev_flags[b]) {
          EXPECT_EQ(flags[b], 0) << "bond " << b << " healed at snapshot " << name;
        }
      }
      EXPECT_LE(intact, intact_prev);
      intact_prev = intact;
      prev_flags = flags;
    }
    h5::Group fracture = f.openGroup("fracture");
    const auto ft = fracture.openDataset("time").read<double>();
    EXPECT_EQ(nonFinite(ft), 0);
    EXPECT_EQ(nonFinite(fracture.openDataset("position").read<double>()), 0);
    const auto broken = summary["fracture"]["broken_bonds"].get<std::size_t>();
    EXPECT_GT(broken, 0u) << "the hull broke nothing: the bond records check nothing";
    EXPECT_EQ(ft.size(), broken);
    ASSERT_FALSE(prev_flags.empty()) << "no bond flags in the snapshots";
    // Breaks after the last snapshot are in /fracture but not yet in its flags.
    std::size_t after_last = 0;
    const double t_last = f.openGroup("snapshots/" + names.back()).doubleAttribute("time");
    for (double t : ft) after_last += t > t_last ? 1 : 0;
    EXPECT_EQ(n_bonds - intact_prev + after_last, broken);
  }
  {
    std::ifstream in(options.output_dir / "summary.json");
    const auto on_disk = nlohmann::json::parse(in);
    EXPECT_EQ(nonFinite(on_disk), 0);
    EXPECT_TRUE(on_disk["steady"]["mean_resistance"].is_number()) << on_disk.dump(2);
  }
  fs::remove_all(options.output_dir);
}

}  // namespace
}  // namespace icedem::app
