// Every shipped case at a CI-sized resolution, checked against physics: hydrostatics, the
// dam-break surge front (Martin & Moyce 1952) and wall impact, the Taylor–Green decay rate,
// the lid-driven cavity (Ghia et al. 1982).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "case_runner.hpp"

using namespace dp;
using dp::testing::interpolate;
using dp::testing::reference_table;
using dp::testing::shipped_case;

namespace {
constexpr double g = 9.81;

template <int D>
void expect_hydrostatic(Simulation<D>& sim, double H, double tolerance) {
  const auto& s = sim.state();
  const double rho0 = s.params.rho0;
  const auto d = compute_diagnostics(s);
  EXPECT_LT(d.max_speed, 0.01 * std::sqrt(g * H)) << "the fluid must come to rest";
  for (const auto& probe : sim.config().probes) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = probe.position[k];
    const double p = probe_pressure(s, x);
    const double exact = rho0 * g * (H - x[D - 1]);
    std::cout << "  probe " << probe.name << ": p = " << p << " Pa, ρ0 g (H − y) = " << exact << " Pa, error "
              << 100 * (p - exact) / (rho0 * g * H) << " % of ρ0 g H\n";
    EXPECT_NEAR(p, exact, tolerance * rho0 * g * H) << probe.name;
  }
}

}  // namespace

// tier: verification
TEST(Cases, HydrostaticTank2D) {
  // H/Δx = 20, t sqrt(g/H) = 10.
  const Case c = shipped_case("hydrostatic", {"resolution.dx=0.05"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  sim.run_until(sim.config().time.end);
  expect_hydrostatic(sim, 1.0, 0.02);
}

// tier: verification
TEST(Cases, HydrostaticTank3D) {
  // A narrower tank than the shipped case (5 × 5 × 10 particles) keeps the 3D run short.
  const Case c = shipped_case("hydrostatic_3d",
                              {"resolution.dx=0.05", "domain.max=[0.25, 0.25, 0.75]", "fluid.0.max=[0.25, 0.25, 0.5]",
                               "walls.0.max=[0.25, 0.25, 0.75]", "probes.0.position=[0.125, 0.125, 0.25]"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c, 1.0);  // 5 × 5 × 10 particles already
  Simulation<3> sim(c);
  EXPECT_GT(sim.state().ghosts.size(), 0u);
  sim.run_until(sim.config().time.end);
  expect_hydrostatic(sim, 0.5, 0.02);
}

// tier: validation
TEST(Cases, DamBreakSurgeFrontMartinMoyce) {
  // a/Δx = 20; Martin & Moyce's T = t sqrt(2g/a), Z = x_front/a, column n² = 2.
  const Case c = shipped_case("dambreak_martin_moyce", {"resolution.dx=0.05", "time.end=0.6"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  const auto mm = reference_table("dambreak_front_martin_moyce_1952.txt", "mm_data_2");
  ASSERT_GT(mm.size(), 5u);
  const double a = 1.0, T_scale = std::sqrt(2 * g / a);
  double worst = 0.0;
  for (double T : {1.0, 1.5, 2.0, 2.5}) {
    sim.run_until(T / T_scale);
    const double Z = dp::testing::surge_front(sim.state()) / a;
    const double Z_exp = interpolate(mm, T);
    std::cout << "  T = " << T << ": Z = " << Z << ", Martin & Moyce " << Z_exp << "\n";
    worst = std::max(worst, std::abs(Z - Z_exp) / Z_exp);
    EXPECT_GT(Z, 1.0) << "the front must advance";
  }
  // SPH fronts run a little ahead of the experiment (the gate of the experiment, no air).
  EXPECT_LT(worst, 0.15);
}

// tier: validation
TEST(Cases, DamBreakWallImpact) {
  // Colagrossi–Landrini tank at H/Δx = 20: the surge reaches the far wall at
  // t sqrt(g/H) ≈ 2.4–2.7 and the lowest probe then feels a pressure of order ρ0 g H.
  const Case c = shipped_case("dambreak", {"resolution.dx=0.03", "time.end=1.16"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  const double H = 0.6, rho0 = 1000.0, t_scale = std::sqrt(g / H);
  Vec<2> probe(sim.config().probes.at(0).position[0], sim.config().probes.at(0).position[1]);
  double t_arrival = -1.0, p_peak = 0.0, p_sum = 0.0;
  int n_window = 0;
  while (sim.state().time < sim.config().time.end - 1e-12) {
    ASSERT_EQ(sim.advance(sim.config().time.end), "");
    const double p = probe_pressure(sim.state(), probe);
    const double t = sim.state().time * t_scale;
    if (std::isfinite(p) && p > 0.05 * rho0 * g * H && t_arrival < 0) t_arrival = t;
    if (std::isfinite(p)) p_peak = std::max(p_peak, p);
    if (t > 3.0 && t < 4.5) {  // the run-up along the wall after the first impact
      p_sum += std::isfinite(p) ? p : 0.0;
      ++n_window;
    }
  }
  const double p_mean = p_sum / std::max(n_window, 1) / (rho0 * g * H);
  std::cout << "  arrival t sqrt(g/H) = " << t_arrival << ", peak p/(ρ0 g H) = " << p_peak / (rho0 * g * H)
            << ", mean over t sqrt(g/H) in [3, 4.5] = " << p_mean << "\n";
  EXPECT_GT(t_arrival, 2.2);
  EXPECT_LT(t_arrival, 2.8);
  EXPECT_GT(p_mean, 0.3);
  EXPECT_LT(p_mean, 2.0);
  // Impact peaks at this resolution are single-step acoustic spikes; bound them loosely.
  EXPECT_LT(p_peak / (rho0 * g * H), 10.0);
}

// tier: verification
TEST(Cases, TaylorGreenDecayRate) {
  // Re = 100, L/Δx = 50, the shipped case (relaxed start, Morris viscous term, density through
  // the shift): E(t)/E(0) = exp(−16 π² ν t / L²). Measured −0.0 / +0.4 / +1.1 % at t = 0.5 / 1 /
  // 1.5 s (+0.9 / +1.8 / +2.4 % without the density update; docs/validation.md).
  const Case c = shipped_case("taylor_green", {"resolution.dx=0.02"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  const double E0 = compute_diagnostics(sim.state()).kinetic_energy;
  const double nu = sim.config().physics.nu;
  for (double t : {0.5, 1.0, 1.5}) {
    sim.run_until(t);
    const double ratio = compute_diagnostics(sim.state()).kinetic_energy / E0;
    const double exact = std::exp(-16 * std::numbers::pi * std::numbers::pi * nu * sim.state().time);
    std::cout << "  t = " << t << ": E/E0 = " << ratio << ", exact " << exact << "\n";
    EXPECT_NEAR(ratio / exact, 1.0, 0.02) << "t = " << t;
  }
}

// tier: validation
TEST(Cases, LidDrivenCavityGhia) {
  // Re = 100, L/Δx = 25, t = 5 s (≈ steady): u on the vertical centre line versus Ghia et al.
  const Case c = shipped_case("cavity", {"resolution.dx=0.04", "time.end=5"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c, 1.0);  // coarser, the fluid would reach into the lid
  Simulation<2> sim(c);
  sim.run_until(sim.config().time.end);
  const auto ghia_u = reference_table("ghia1982_re100.txt", "u_vertical");
  const auto ghia_v = reference_table("ghia1982_re100.txt", "v_horizontal");
  ASSERT_EQ(ghia_u.size(), 17u);
  double su = 0.0, sv = 0.0;
  int nu = 0, nv = 0;
  for (const auto& [y, u] : ghia_u) {
    if (y < 0.05 || y > 0.95) continue;  // the wall layers are a kernel support thick
    const double us = probe_velocity(sim.state(), Vec<2>(0.5, y)).x();
    su += (us - u) * (us - u);
    ++nu;
  }
  for (const auto& [x, v] : ghia_v) {
    if (x < 0.05 || x > 0.95) continue;
    const double vs = probe_velocity(sim.state(), Vec<2>(x, 0.5)).y();
    sv += (vs - v) * (vs - v);
    ++nv;
  }
  const double rms_u = std::sqrt(su / nu), rms_v = std::sqrt(sv / nv);
  std::cout << "  RMS error against Ghia: u " << rms_u << ", v " << rms_v << " (lid speed 1)\n";
  EXPECT_LT(rms_u, 0.05);
  EXPECT_LT(rms_v, 0.05);
  // The primary vortex turns clockwise: u < 0 below the centre, v > 0 left of it.
  EXPECT_LT(probe_velocity(sim.state(), Vec<2>(0.5, 0.3)).x(), -0.05);
  EXPECT_GT(probe_velocity(sim.state(), Vec<2>(0.2, 0.5)).y(), 0.05);
}
