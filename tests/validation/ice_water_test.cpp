// Validation: a free floating sphere (docs/model.md#buoyancy) — equilibrium immersion and heave
// period.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "icedem/ice/laws.hpp"
#include "icedem/ice/solver.hpp"

using namespace icedem::ice;

namespace {

Scene oneSphere(const IceParams& p, double z) {
  Scene s;
  addSphere(s, Vec3(0, 0, z), 0.3, p.density);
  return s;
}

}  // namespace

TEST(IceWater, SphereAtTheAnalyticImmersionStaysThere) {
  IceParams p;
  const double s_eq = law::equilibriumImmersion(0.3, p.density, p.water.density);
  IceSolver ice(p, oneSphere(p, floatingCentreHeight(p, 0.3)));
  ice.setThreads(1);
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  for (int k = 0; k < 10000; ++k) ice.step(dt, k * dt, br);
  const double s = law::immersedDepth(ice.state().position[0].z(), 0.3, 0.0);
  std::printf("[measured] immersion after 1e4 steps: relative error %.3e\n",
              std::abs(s - s_eq) / s_eq);
  EXPECT_LT(std::abs(s - s_eq) / s_eq, 1e-6);
  EXPECT_LT(ice.state().velocity[0].norm(), 1e-9);
}

TEST(IceWater, QuadraticDragDampsTheHeaveAsTheAnalyticEnvelope) {
  // Released 5 mm above equilibrium. Vertical drag [3]: F = -c |ż| ż with
  // c = 1/2 C_d rho_w A_bottom (A_bottom = pi r^2: the equator stays under water). Per cycle
  // it removes (8/3) c ω² A³ of the energy ½ k A², so 1/A grows linearly:
  // 1/A_n = 1/A_0 + n (8/3) c/m. The measured slope must match within 5 %, and the heave
  // must stay centred on the analytic immersion (mean over the last cycle within 1e-4).
  IceParams p;
  p.water.rotational_drag_coefficient = 0.0;
  const double r = 0.3;
  const double s_eq = law::equilibriumImmersion(r, p.density, p.water.density);
  const double z_eq = floatingCentreHeight(p, r);
  IceSolver ice(p, oneSphere(p, z_eq + 0.005));
  ice.setThreads(1);
  const double m = ice.particles().mass[0];
  const double c = 0.5 * p.water.drag_coefficient * p.water.density * M_PI * r * r;
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  std::vector<double> amplitude, mean_s;
  double prev = ice.state().position[0].z() - z_eq, hi = prev, lo = prev, sum = 0.0;
  long count = 0;
  bool started = false;
  for (long k = 0; amplitude.size() < 80 && k < 20000000; ++k) {
    ice.step(dt, k * dt, br);
    const double cur = ice.state().position[0].z() - z_eq;
    if (prev < 0.0 && cur >= 0.0) {  // upward crossing closes a cycle
      if (started) {
        amplitude.push_back(0.5 * (hi - lo));
        mean_s.push_back(sum / count);
      }
      started = true;
      hi = lo = cur;
      sum = 0.0;
      count = 0;
    }
    hi = std::max(hi, cur);
    lo = std::min(lo, cur);
    sum += law::immersedDepth(ice.state().position[0].z(), r, 0.0);
    ++count;
    prev = cur;
  }
  ASSERT_EQ(amplitude.size(), 80u);
  // Least-squares slope of 1/A_n against n.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double nn = amplitude.size();
  for (size_t k = 0; k < amplitude.size(); ++k) {
    sx += k;
    sy += 1.0 / amplitude[k];
    sxx += double(k) * k;
    sxy += k / amplitude[k];
  }
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  std::printf("[measured] drag decay slope %.5f 1/m per cycle, analytic %.5f\n", slope,
              8.0 / 3.0 * c / m);
  EXPECT_NEAR(slope / (8.0 / 3.0 * c / m), 1.0, 0.05) << "slope " << slope << " 1/m per cycle";
  EXPECT_LT(amplitude.back(), 0.9 * amplitude.front());
  EXPECT_LT(std::abs(mean_s.back() - s_eq) / s_eq, 1e-4);
}

TEST(IceWater, HeavePeriodWithoutDrag) {
  // T = 2 pi sqrt(m / (rho_w g A_wp)), A_wp the waterplane area at equilibrium; within 2 %.
  IceParams p;
  p.water.drag_coefficient = 0.0;
  p.water.rotational_drag_coefficient = 0.0;
  const double r = 0.3;
  const double s_eq = law::equilibriumImmersion(r, p.density, p.water.density);
  const double z_eq = floatingCentreHeight(p, r);
  IceSolver ice(p, oneSphere(p, z_eq + 0.002));
  ice.setThreads(1);
  const double m = ice.particles().mass[0];
  const double a_wp = M_PI * (2 * r * s_eq - s_eq * s_eq);
  const double t_ref = 2 * M_PI * std::sqrt(m / (p.water.density * p.gravity * a_wp));
  const double dt = ice.stableTimeStep().dt;
  std::vector<BondBreak> br;
  std::vector<double> crossings;  // upward zero crossings of z - z_eq
  double prev = ice.state().position[0].z() - z_eq;
  for (int k = 0; crossings.size() < 6 && k < 1000000; ++k) {
    ice.step(dt, k * dt, br);
    const double cur = ice.state().position[0].z() - z_eq;
    if (prev < 0.0 && cur >= 0.0) crossings.push_back((k + prev / (prev - cur)) * dt);
    prev = cur;
  }
  ASSERT_EQ(crossings.size(), 6u);
  const double period = (crossings.back() - crossings.front()) / 5.0;
  std::printf("[measured] heave period %.5f s, analytic %.5f s\n", period, t_ref);
  EXPECT_NEAR(period / t_ref, 1.0, 0.02) << "period " << period << " s, analytic " << t_ref;
}
