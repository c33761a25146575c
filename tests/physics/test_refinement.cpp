// Adaptive particle refinement (time/levels.hpp, refinement/apr.hpp) on flows whose answer
// is known: a tank at rest with a refined box, a uniform stream through a refined zone, a dam
// break whose surge enters a refined zone at the far wall; the same bits on one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "case_runner.hpp"
#include "deltaplus/case/case_reader.hpp"
#include "deltaplus/core/parallel.hpp"
#include "deltaplus/sim/diagnostics.hpp"
#include "deltaplus/sim/simulation.hpp"

using namespace dp;
using dp::testing::shipped_case;

namespace {

constexpr double g = 9.81;

/// Over the active particles of every level: the rms of (p − ρ0 g (H − y)) / (ρ0 g H) and the
/// largest speed.
std::pair<double, double> hydrostatic_error(Simulation<2>& sim, double H) {
  double sum = 0.0, n = 0.0, u_max = 0.0;
  for (int k = 0; k < sim.levels().count(); ++k) {
    const auto& s = sim.levels().level(k);
    const auto& f = s.fluid;
    const double rho0 = s.params.rho0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.is_passive(i)) continue;
      const double e = (f.p[i] - rho0 * g * (H - f.pos[i].y())) / (rho0 * g * H);
      sum += e * e;
      n += 1.0;
      u_max = std::max(u_max, f.vel[i].norm());
    }
  }
  return {std::sqrt(sum / n), u_max};
}

/// Σ over the levels of compute_diagnostics (active particles).
Diagnostics<2> all_levels(const Simulation<2>& sim) {
  auto d = compute_diagnostics(sim.state());
  for (int k = 1; k < sim.levels().count(); ++k) d.add(compute_diagnostics(sim.levels().level(k)));
  return d;
}

const char* const refined_box = R"(refinement=[{shape="box", min=[0.3, -0.1], max=[0.7, 0.5]}])";

}  // namespace

// tier: verification
TEST(Refinement, HydrostaticTankWithARefinedBoxIsNoWorseThanUniform) {
  // H/Δx = 20 with a box of Δx/2 standing on the floor (its walls' ghosts at both spacings),
  // t sqrt(g/H) = 10. The fine level's own discretisation error is the smaller one, so the
  // refined run's pressure error and spurious speed must not exceed the uniform coarse run's:
  // the interface may not add noise of its own (measured: 0.52 % against 0.62 % of ρ0 g H,
  // 3.9 against 4.1 mm/s).
  const std::vector<std::string> base = {"resolution.dx=0.05"};
  Case refined = shipped_case("hydrostatic", {"resolution.dx=0.05", refined_box});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined);
  Simulation<2> uniform(shipped_case("hydrostatic", base));
  uniform.run_until(uniform.config().time.end);
  Simulation<2> sim(refined);
  ASSERT_EQ(sim.levels().count(), 2);
  EXPECT_GT(sim.levels().level(1).ghosts.size(), 0u) << "the fine level has the floor's ghosts at its spacing";
  const double m0 = all_levels(sim).total_mass;
  sim.run_until(refined.time.end);
  const auto [e_uniform, u_uniform] = hydrostatic_error(uniform, 1.0);
  const auto [e_refined, u_refined] = hydrostatic_error(sim, 1.0);
  std::cout << "  pressure rms error: uniform " << 100 * e_uniform << " %, refined " << 100 * e_refined
            << " % of ρ0 g H; largest speed " << u_uniform << " / " << u_refined << " m/s\n";
  EXPECT_LE(e_refined, 1.05 * e_uniform);
  EXPECT_LE(u_refined, 1.05 * u_uniform);
  EXPECT_LT(u_refined, 0.01 * std::sqrt(g * 1.0)) << "the fluid must come to rest";
  // Still water: no particle crosses the interface, no split, no removal; the active mass stays.
  EXPECT_EQ(sim.levels().stats().splits, 0u);
  EXPECT_NEAR(all_levels(sim).total_mass, m0, 1e-9 * m0);
}

// tier: verification
TEST(Refinement, UniformStreamThroughARefinedZone) {
  // A periodic box at U = 1 m/s (c0 = 10 U) through a refined box at its middle: the exact
  // solution is the stream itself. Every particle crosses the zone once by t = L/U. The
  // interface must generate no density noise: bound 10⁻³ (U/c0)², a thousandth of the
  // dynamic pressure's density scale — far below what a split with a pressure jump would make.
  // The fluid represented by active particles (coarse outside, fine inside) equals the box's to
  // within the particles the interface cuts: half a coarse particle's mass per Δx of its
  // perimeter (the particles are active by their centres).
  const std::string text = R"(
[case]
name = "stream"
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.02
[physics]
c0 = 10.0
alpha = 0.02
[time]
end = 1.0
[[fluid]]
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
velocity = [1.0, 0.0]
[[refinement]]
shape = "box"
min = [0.35, 0.35]
max = [0.65, 0.65]
)";
  const Case c = read_case_text(text, "stream.toml");
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  const double mass0 = 1000.0, m_coarse = 1000.0 * 0.02 * 0.02, perimeter = 4 * 0.3;
  double worst_mass = 0.0, worst_rho = 0.0;
  std::size_t splits = 0;
  double level0_all = 0.0;
  while (sim.state().time < c.time.end - 1e-12) {
    const std::string problem = sim.advance(c.time.end);
    ASSERT_TRUE(problem.empty()) << problem;
    splits += sim.levels().stats().splits;
    const auto d = all_levels(sim);
    worst_mass = std::max(worst_mass, std::abs(d.total_mass - mass0));
    worst_rho = std::max(worst_rho, d.max_density_error);
  }
  const auto& f0 = sim.state().fluid;
  for (std::size_t i = 0; i < f0.size(); ++i) level0_all += f0.mass[i];
  std::cout << "  splits " << splits << ", worst |ΔM| " << worst_mass << " kg (bound "
            << 0.5 * m_coarse * perimeter / 0.02 << "), worst |ρ − ρ0|/ρ0 " << worst_rho << "\n";
  EXPECT_GT(splits, 100u) << "the stream must carry particles into the zone";
  EXPECT_LT(worst_mass, 0.5 * m_coarse * perimeter / 0.02);
  EXPECT_LT(worst_rho, 1e-3 * 0.01);
  EXPECT_NEAR(level0_all, 2500 * m_coarse, 1e-9) << "the coarse level keeps every mother";
}

// tier: validation
TEST(Refinement, DamBreakSurgeEntersARefinedZoneAtTheFarWall) {
  // The Colagrossi–Landrini dam break at H/Δx = 20 with the far wall's corner refined to
  // H/Δx = 40: the surge's free surface crosses the level boundary, hits the wall inside the
  // fine zone and runs up it. The wall pressure at P1 (y = 0.01 H), averaged over the impact
  // and run-up (t = 0.6–1.2 s), must come nearer the uniform H/Δx = 40 run's than the uniform
  // H/Δx = 20 run's (the probe reads the finest level at its position). Measured: 7113 Pa
  // against 7046 (fine) and 6549 (coarse).
  const std::vector<std::string> common = {"time.end=1.2", "output.vtk=false"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), common.begin(), common.end());
    return shipped_case("dambreak", more);
  };
  const Case refined =
      with({"resolution.dx=0.03", R"(refinement=[{shape="box", min=[2.5, -0.5], max=[3.6, 1.2]}])"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined);
  auto mean_p1 = [](const Case& c) {
    Simulation<2> sim(c);
    const Vec<2> x(c.probes[0].position[0], c.probes[0].position[1]);
    double sum = 0.0;
    int n = 0;
    for (double t = 0.6; t <= 1.2 + 1e-9; t += 0.01) {
      sim.run_until(t);
      const double p = probe_pressure(sim.levels().level(sim.levels().finest_level_at(x)), x);
      if (std::isfinite(p)) sum += p;
      ++n;
    }
    const auto d = all_levels(sim);
    return std::pair{sum / n, d.total_mass};
  };
  const auto [p_refined, m_refined] = mean_p1(refined);
  const auto [p_coarse, m_coarse] = mean_p1(with({"resolution.dx=0.03"}));
  const auto [p_fine, m_fine] = mean_p1(with({"resolution.dx=0.015"}));
  std::cout << "  mean p(P1), t = 0.6–1.2 s: coarse " << p_coarse << ", refined " << p_refined << ", fine " << p_fine
            << " Pa; mass " << m_coarse << " / " << m_refined << " / " << m_fine << " kg\n";
  EXPECT_LT(std::abs(p_refined - p_fine), 0.5 * std::abs(p_coarse - p_fine));
  EXPECT_NEAR(m_refined, m_coarse, 0.01 * m_coarse) << "the fluid the active particles hold";
}

// tier: verification
TEST(Refinement, OneAndTwoThreadsGiveTheSameBits) {
  // A refined dam break through the splits of its first steps: every transfer is a gather or a
  // serial pass in a fixed order.
  const Case c = shipped_case("dambreak", {"resolution.dx=0.05", "output.vtk=false",
                                           R"(refinement=[{shape="box", min=[0.9, -0.5], max=[2.0, 1.0]}])"});
  auto run = [&](int threads) {
    const int before = max_threads();
    set_threads(threads);
    Simulation<2> sim(c);
    for (int k = 0; k < (dp::testing::tiny() ? 5 : 60); ++k) EXPECT_TRUE(sim.advance(10.0).empty());
    set_threads(before);
    std::vector<double> x;
    std::size_t splits = 0;
    for (int k = 0; k < sim.levels().count(); ++k)
      for (const auto& p : sim.levels().level(k).fluid.pos) x.insert(x.end(), {p.x(), p.y()});
    splits = sim.levels().level(1).fluid.size();
    return std::pair{x, splits};
  };
  const auto [one, n1] = run(1);
  const auto [two, n2] = run(2);
  EXPECT_GT(n1, 0u) << "the column must reach the zone's band";
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
}
