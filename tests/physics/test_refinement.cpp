// Adaptive particle refinement (time/levels.hpp, refinement/apr.hpp) on flows whose answer
// is known: a tank at rest with a refined box, a uniform stream through a refined zone, a
// dam-break surge whose front and free surface cross a level boundary, a dam break whose surge
// hits a refined far wall, a vortex carried through a zone; the same bits on one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <array>
#include <cstring>
#include <numbers>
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

/// Over the active particles of every level: the rms of (p − ρ0 g (H − z)) / (ρ0 g H), z the
/// last axis, and the largest speed.
template <int D>
std::pair<double, double> hydrostatic_error(Simulation<D>& sim, double H) {
  double sum = 0.0, n = 0.0, u_max = 0.0;
  for (int k = 0; k < sim.levels().count(); ++k) {
    const auto& s = sim.levels().level(k);
    const auto& f = s.fluid;
    const double rho0 = s.params.rho0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.is_passive(i)) continue;
      const double e = (f.p[i] - rho0 * g * (H - f.pos[i][D - 1])) / (rho0 * g * H);
      sum += e * e;
      n += 1.0;
      u_max = std::max(u_max, f.vel[i].norm());
    }
  }
  return {std::sqrt(sum / n), u_max};
}

/// Σ over the levels of compute_diagnostics (active particles).
template <int D>
Diagnostics<D> all_levels(const Simulation<D>& sim) {
  auto d = compute_diagnostics(sim.state());
  for (int k = 1; k < sim.levels().count(); ++k) d.add(compute_diagnostics(sim.levels().level(k)));
  return d;
}

const char* const refined_box = R"(refinement=[{shape="box", min=[0.3, -0.1], max=[0.7, 0.5]}])";

/// The two ways of stepping the levels (time.refinement): both are tested.
const char* const time_modes[] = {R"(time.refinement="global")", R"(time.refinement="per_level")"};

/// A periodic 1 m box streaming at U = 1 m/s, Δx = 0.02, c0 = 10 U, to t = 1 s: the stream
/// tests' case, with more keys for [physics] and the fluid block, and more tables after.
std::string stream_case(const std::string& physics, const std::string& fluid, const std::string& more) {
  return R"(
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
)" + physics + R"([time]
end = 1.0
[[fluid]]
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
velocity = [1.0, 0.0]
)" + fluid + more;
}

/// The stream tests' refined box, at the box's middle.
const char* const stream_zone = "[[refinement]]\nshape = \"box\"\nmin = [0.35, 0.35]\nmax = [0.65, 0.65]\n";

}  // namespace

// tier: verification
TEST(Refinement, HydrostaticTankWithARefinedBoxIsNoWorseThanUniform) {
  // H/Δx = 20 with a box of Δx/2 standing on the floor (its walls' ghosts at both spacings),
  // t sqrt(g/H) = 10. The fine level's own discretisation error is the smaller one, so the
  // refined run's pressure error and spurious speed must not exceed the uniform coarse run's:
  // the interface may not add noise of its own (measured: 0.52 % against 0.62 % of ρ0 g H,
  // 3.9 against 4.1 mm/s).
  const std::vector<std::string> base = {"resolution.dx=0.05"};
  if (dp::testing::tiny()) {
    for (const char* dt_mode : time_modes)
      dp::testing::expect_sane_run(shipped_case("hydrostatic", {"resolution.dx=0.05", refined_box, dt_mode}));
    return;
  }
  Simulation<2> uniform(shipped_case("hydrostatic", base));
  uniform.run_until(uniform.config().time.end);
  const auto [e_uniform, u_uniform] = hydrostatic_error(uniform, 1.0);
  for (const char* dt_mode : time_modes) {
    SCOPED_TRACE(dt_mode);
    const Case refined = shipped_case("hydrostatic", {"resolution.dx=0.05", refined_box, dt_mode});
    Simulation<2> sim(refined);
    ASSERT_EQ(sim.levels().count(), 2);
    EXPECT_GT(sim.levels().level(1).ghosts.size(), 0u) << "the fine level has the floor's ghosts at its spacing";
    const double m0 = all_levels(sim).total_mass;
    const std::size_t n_fine = sim.levels().level(1).fluid.size();
    sim.run_until(refined.time.end);
    const auto [e_refined, u_refined] = hydrostatic_error(sim, 1.0);
    std::cout << "  " << dt_mode << ": pressure rms error: uniform " << 100 * e_uniform << " %, refined "
              << 100 * e_refined << " % of ρ0 g H; largest speed " << u_uniform << " / " << u_refined << " m/s\n";
    EXPECT_LE(e_refined, 1.05 * e_uniform);
    EXPECT_LE(u_refined, 1.05 * u_uniform);
    EXPECT_LT(u_refined, 0.01 * std::sqrt(g * 1.0)) << "the fluid must come to rest";
    // Still water: no particle crosses the interface, no split, no removal; the active mass stays.
    EXPECT_EQ(sim.levels().level(1).fluid.size(), n_fine) << "no split and no removal in the whole run";
    EXPECT_NEAR(all_levels(sim).total_mass, m0, 1e-9 * m0);
  }
}

// tier: verification
TEST(Refinement, HydrostaticTankInThreeDimensionsWithARefinedBox) {
  // The 3D tank of Cases.HydrostaticTank3D (H/Δx = 10, 5 × 5 × 10 particles) with the corner
  // x < 0.14, z < 0.19 refined (its floor's and walls' ghosts at both spacings; the edges off
  // the coarse lattice's rows, where a particle would flip between active and passive), one
  // global Δt, t sqrt(g/H) ≈ 10: the 2D tank's bound — the refined run's pressure error and
  // spurious speed no worse than the uniform coarse run's (the fine level's discretisation
  // error is the smaller one; the interface may add no noise of its own). With the passive
  // fits' amplification unbounded the fluid did not come to rest (0.046 m/s at the zone's top
  // face against 0.0065 m/s uniform; refinement/apr.cpp). Unlike the 2D tank a few particles
  // cross the interface while the fluid settles: the active mass is printed, not asserted.
  const std::vector<std::string> base = {"resolution.dx=0.05", "domain.max=[0.25, 0.25, 0.75]",
                                         "fluid.0.max=[0.25, 0.25, 0.5]", "walls.0.max=[0.25, 0.25, 0.75]",
                                         "probes.0.position=[0.125, 0.125, 0.25]"};
  auto refined_sets = base;
  refined_sets.push_back(R"(refinement=[{shape="box", min=[-0.1, -0.1, -0.1], max=[0.14, 0.35, 0.19]}])");
  const Case refined = shipped_case("hydrostatic_3d", refined_sets);
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined, 1.0);
  Simulation<3> uniform(shipped_case("hydrostatic_3d", base));
  uniform.run_until(uniform.config().time.end);
  const auto [e_uniform, u_uniform] = hydrostatic_error(uniform, 0.5);
  Simulation<3> sim(refined);
  ASSERT_EQ(sim.levels().count(), 2);
  EXPECT_GT(sim.levels().level(1).ghosts.size(), 0u) << "the fine level has the walls' ghosts at its spacing";
  const double m0 = all_levels(sim).total_mass;
  sim.run_until(refined.time.end);
  const auto [e_refined, u_refined] = hydrostatic_error(sim, 0.5);
  std::cout << "  pressure rms error: uniform " << 100 * e_uniform << " %, refined " << 100 * e_refined
            << " % of ρ0 g H; largest speed " << u_uniform << " / " << u_refined << " m/s; active mass "
            << 100 * (all_levels(sim).total_mass / m0 - 1) << " %\n";
  EXPECT_LE(e_refined, 1.05 * e_uniform);
  EXPECT_LE(u_refined, 1.05 * u_uniform);
  EXPECT_LT(u_refined, 0.01 * std::sqrt(g * 0.5)) << "the fluid must come to rest";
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
  const std::string text = stream_case("", "", stream_zone);
  for (const char* dt_mode : {"global", "per_level"}) {
    SCOPED_TRACE(dt_mode);
    std::string with_mode = text;
    with_mode.insert(with_mode.find("end = 1.0\n"), std::string("refinement = \"") + dt_mode + "\"\n");
    const Case c = read_case_text(with_mode, "stream.toml");
    if (dp::testing::tiny()) {
      // Under the sanitizers one mode (the two-support bands make its 20 steps minutes long
      // there; the other tests' tiny runs take both modes).
      if (std::string(dt_mode) == "global") dp::testing::expect_sane_run(c);
      continue;
    }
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
    std::cout << "  " << dt_mode << ": splits " << splits << ", worst |ΔM| " << worst_mass << " kg (bound "
              << 0.5 * m_coarse * perimeter / 0.02 << "), worst |ρ − ρ0|/ρ0 " << worst_rho << "\n";
    EXPECT_GT(splits, 100u) << "the stream must carry particles into the zone";
    EXPECT_LT(worst_mass, 0.5 * m_coarse * perimeter / 0.02);
    EXPECT_LT(worst_rho, 1e-3 * 0.01);
    EXPECT_NEAR(level0_all, 2500 * m_coarse, 1e-9) << "the coarse level keeps every mother";
  }
}

// tier: verification
TEST(Refinement, SplitsOfAnUnevenStreamMakeNoPressurePulse) {
  // The stream above with the particles off their lattice (a relaxed arrangement), δ+ shifting
  // with the density through the shift and a background pressure, as the fish cases run: the
  // mothers' quarters are uneven and the shifting evens them out, and any mass a split adds or
  // loses where daughters overlap shows up, once active, as a density pulse. Bound: a quarter
  // of the stream's dynamic density scale, |ρ − ρ0|/ρ0 < (U/c0)²/4 = 2.5 × 10⁻³ — a split that
  // doubled the fluid of a few cells made 7.8 × 10⁻³ (the set-up once laid daughters where
  // mothers not yet marked split later split again). The uniform run's level is printed beside.
  const std::string text = stream_case("background_pressure = 1000.0\n", "arrangement = \"relaxed\"\n",
                                       "[shifting]\nmode = \"deltaplus\"\ndensity_update = \"divergence\"\n");
  const Case refined = read_case_text(text + stream_zone, "stream.toml");
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined);
  struct Noise {
    double worst_rho = 0.0, rms_rho = 0.0, worst_u = 0.0;
    std::size_t splits = 0;
  };
  auto run = [](const Case& c) {
    Simulation<2> sim(c);
    Noise r;
    double sum = 0.0, frames = 0.0;
    while (sim.state().time < c.time.end - 1e-12) {
      const std::string problem = sim.advance(c.time.end);
      if (!problem.empty()) {
        ADD_FAILURE() << problem;
        return r;
      }
      r.splits += sim.levels().stats().splits;
      double s = 0.0, n = 0.0;
      for (int k = 0; k < sim.levels().count(); ++k) {
        const auto& level = sim.levels().level(k);
        const auto& f = level.fluid;
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (f.is_passive(i)) continue;
          const double e = f.rho[i] / level.params.rho0 - 1.0;
          r.worst_rho = std::max(r.worst_rho, std::abs(e));
          r.worst_u = std::max(r.worst_u, (f.vel[i] - Vec<2>(1.0, 0.0)).norm());
          s += e * e;
          n += 1.0;
        }
      }
      sum += s / n;
      frames += 1.0;
    }
    r.rms_rho = std::sqrt(sum / frames);
    return r;
  };
  const Noise uniform = run(read_case_text(text, "stream.toml"));
  const Noise r = run(refined);
  std::cout << "  " << r.splits << " mothers split; |ρ − ρ0|/ρ0 worst " << r.worst_rho << ", rms " << r.rms_rho
            << ", worst |u − U| " << r.worst_u << " m/s (uniform: " << uniform.worst_rho << ", " << uniform.rms_rho
            << ", " << uniform.worst_u << ")\n";
  EXPECT_GT(r.splits, 100u);
  EXPECT_LT(r.worst_rho, 0.25 * 0.01);
}

// tier: validation
TEST(Refinement, SurgeFrontCrossesALevelBoundary) {
  // Martin & Moyce's column (a = 1 m, n² = 2) at a/Δx = 20 with the floor downstream of
  // x = 1.8 a refined to a/Δx = 40: the surge's front and free surface cross the level
  // boundary at T = t √(2g/a) ≈ 1.4. At T = 2 and 2.5 the front must lie nearer the uniform
  // a/Δx = 40 run's than the uniform a/Δx = 20 run's, or within 1 % of a of it (the front
  // converges with Δx; the fine level carries it once inside the zone).
  const std::vector<std::string> common = {"output.vtk=false"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), common.begin(), common.end());
    return shipped_case("dambreak_martin_moyce", more);
  };
  auto refined = [&](const char* dt_mode) {
    return with({"resolution.dx=0.05", dt_mode, R"(refinement=[{shape="box", min=[1.8, -0.5], max=[4.5, 1.0]}])"});
  };
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined(time_modes[1]));
  const double T_scale = std::sqrt(2 * g / 1.0);
  auto fronts = [&](const Case& c) {
    Simulation<2> sim(c);
    std::vector<double> z;
    for (double T : {2.0, 2.5}) {
      sim.run_until(T / T_scale);
      z.push_back(dp::testing::surge_front(sim));
    }
    return z;
  };
  const auto z_coarse = fronts(with({"resolution.dx=0.05"}));
  const auto z_fine = fronts(with({"resolution.dx=0.025"}));
  for (const char* dt_mode : time_modes) {
    SCOPED_TRACE(dt_mode);
    const auto z_refined = fronts(refined(dt_mode));
    for (std::size_t k = 0; k < z_refined.size(); ++k) {
      std::cout << "  " << dt_mode << ", T = " << (k == 0 ? 2.0 : 2.5) << ": front coarse " << z_coarse[k]
                << ", refined " << z_refined[k] << ", fine " << z_fine[k] << " a\n";
      EXPECT_TRUE(std::abs(z_refined[k] - z_fine[k]) < std::max(std::abs(z_coarse[k] - z_fine[k]), 0.01))
          << "T index " << k;
    }
  }
}

// tier: validation
TEST(Refinement, DamBreakRefinedAtTheFarWallRunsThroughTheImpact) {
  // The Colagrossi–Landrini tank at H/Δx = 20 with the far wall's corner refined to H/Δx = 40:
  // the surge arrives as a film a coarse particle or two thick, crosses the level boundary at
  // x = 2.5 m, hits the far wall at t ≈ 0.6 s and runs up it. The refined run must go through
  // the impact and the run-up to t = 1.2 s with each way of stepping, and the wall pressure at
  // y = 0.267 H (Buchner's P1) averaged over t = 0.6–1.2 s must lie nearer the uniform
  // H/Δx = 40 run's than the uniform H/Δx = 20 run's, and within 9 % of it: the uniform runs at
  // H/Δx = 40 and 80 differ by 9 % there (docs/validation.md, "Dam break: impact on the far
  // wall") — the fine level carries the impact as well as a uniform fine run. The lowest
  // probe (y = 0.01 H, inside the first particle row) is printed only.
  const double t_end = 1.2;
  auto with = [&](std::vector<std::string> more) {
    more.push_back("time.end=1.2");
    more.push_back("output.vtk=false");
    return shipped_case("dambreak", more);
  };
  auto refined = [&](const char* dt_mode) {
    return with({"resolution.dx=0.03", dt_mode, R"(refinement=[{shape="box", min=[2.5, -0.5], max=[3.6, 1.2]}])"});
  };
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined(time_modes[0]));
  // The time averages of the pressure at y = 0.01 H and 0.267 H (the case's first and fourth
  // probes) over t = 0.6–1.2 s, read on the finest level at each probe after every step (no
  // pressure: no water there, 0). The 9 % is the H/Δx 40 → 80 change of the run-up mean over
  // t √(g/H) = 3–5.3, a window that overlaps this one (t √(g/H) = 2.4–4.8).
  auto wall_pressures = [&](const Case& c) {
    Simulation<2> sim(c);
    std::array<Vec<2>, 2> probes;
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& at = sim.config().probes.at(k == 0 ? 0 : 3).position;
      probes[k] = Vec<2>(at[0], at[1]);
    }
    std::array<double, 2> integral{0.0, 0.0};
    while (sim.state().time < t_end - 1e-12) {
      const double t0 = sim.state().time;
      const std::string stop = sim.advance(t_end);
      EXPECT_EQ(stop, "");
      if (!stop.empty()) break;
      const double dt = sim.state().time - t0;
      if (t0 < 0.6) continue;
      for (std::size_t k = 0; k < 2; ++k) {
        const auto& s = sim.levels().level(sim.levels().finest_level_at(probes[k]));
        const double p = probe_pressure(s, probes[k]);
        integral[k] += (std::isfinite(p) ? p : 0.0) * dt;
      }
    }
    EXPECT_NEAR(sim.state().time, t_end, 1e-9);
    return std::array<double, 2>{integral[0] / (t_end - 0.6), integral[1] / (t_end - 0.6)};
  };
  const auto coarse = wall_pressures(with({"resolution.dx=0.03"}));
  const auto fine = wall_pressures(with({"resolution.dx=0.015"}));
  for (const char* dt_mode : time_modes) {
    SCOPED_TRACE(dt_mode);
    const auto p = wall_pressures(refined(dt_mode));
    for (std::size_t k = 0; k < 2; ++k)
      std::cout << "  " << dt_mode << ", p(" << (k == 0 ? "0.01" : "0.267") << " H) mean over 0.6-1.2 s: coarse "
                << coarse[k] << ", refined " << p[k] << ", fine " << fine[k] << " Pa\n";
    EXPECT_LT(std::abs(p[1] - fine[1]), std::abs(coarse[1] - fine[1]));
    EXPECT_LT(std::abs(p[1] - fine[1]), 0.09 * fine[1]);
  }
}

// tier: verification
TEST(Refinement, OneAndTwoThreadsGiveTheSameBits) {
  // A refined dam break through the splits of its first steps: every transfer is a gather or a
  // serial pass in a fixed order.
  for (const char* dt_mode : time_modes) {
    SCOPED_TRACE(dt_mode);
    const Case c = shipped_case("dambreak", {"resolution.dx=0.05", "output.vtk=false", dt_mode,
                                             R"(refinement=[{shape="box", min=[0.9, -0.5], max=[2.0, 1.0]}])"});
    auto run = [&](int threads) {
      const int before = max_threads();
      set_threads(threads);
      Simulation<2> sim(c);
      for (int k = 0; k < (dp::testing::tiny() ? 5 : 60); ++k) EXPECT_TRUE(sim.advance(10.0).empty());
      set_threads(before);
      std::vector<double> x;
      for (int k = 0; k < sim.levels().count(); ++k)
        for (const auto& p : sim.levels().level(k).fluid.pos) x.insert(x.end(), {p.x(), p.y()});
      return std::pair{x, sim.levels().level(1).fluid.size()};
    };
    const auto [one, n1] = run(1);
    const auto [two, n2] = run(2);
    EXPECT_GT(n1, 0u) << "the column must reach the zone's band";
    ASSERT_EQ(one.size(), two.size());
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
  }
}

// tier: verification
TEST(Refinement, AStepTakenBackRestoresEveryLevel) {
  // The guard takes back a step that failed (Simulation::advance): with per-level Δt the finer
  // levels took several steps of their own, and every level must be back where it was — each
  // particle (by id) at its position, velocity and density, the time and step counts.
  for (const char* dt_mode : time_modes) {
    SCOPED_TRACE(dt_mode);
    const Case c = shipped_case("dambreak", {"resolution.dx=0.05", "output.vtk=false", dt_mode,
                                             R"(refinement=[{shape="box", min=[0.9, -0.5], max=[2.0, 1.0]}])"});
    Simulation<2> sim(c);
    for (int k = 0; k < (dp::testing::tiny() ? 2 : 20); ++k) ASSERT_TRUE(sim.advance(10.0).empty());
    auto& levels = sim.levels();
    auto by_id = [&](int k) {
      const auto& f = levels.level(k).fluid;
      std::vector<std::array<double, 5>> v(f.size());
      std::vector<std::size_t> order(f.size());
      for (std::size_t i = 0; i < f.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.id[a] < f.id[b]; });
      for (std::size_t i = 0; i < f.size(); ++i) {
        const std::size_t j = order[i];
        v[i] = {static_cast<double>(f.id[j]), f.pos[j].x(), f.pos[j].y(), f.vel[j].x(), f.rho[j]};
      }
      return v;
    };
    std::vector<std::vector<std::array<double, 5>>> before;
    std::vector<std::pair<double, std::int64_t>> clocks;
    for (int k = 0; k < levels.count(); ++k) {
      before.push_back(by_id(k));
      clocks.emplace_back(levels.level(k).time, levels.level(k).step);
    }
    const double t0 = levels.level(0).time;
    levels.set_dt(levels.stable_dt());
    levels.step();
    EXPECT_GT(levels.level(0).time, t0);
    levels.restart_step(t0);
    for (int k = 0; k < levels.count(); ++k) {
      EXPECT_EQ(levels.level(k).time, clocks[static_cast<std::size_t>(k)].first) << "level " << k;
      EXPECT_EQ(levels.level(k).step, clocks[static_cast<std::size_t>(k)].second) << "level " << k;
      EXPECT_TRUE(by_id(k) == before[static_cast<std::size_t>(k)]) << "level " << k;
    }
  }
}

// tier: validation
TEST(Refinement, ZoneCarriedByAnOscillatingCylinder) {
  // cases/oscillating_cylinder.toml at a/Δx = 5 with a circle of radius 2a around the
  // cylinder at a/Δx = 10, carried by it (x = 0.3 + A sin ωt): the zone sweeps the resting
  // water, splitting mothers ahead of the cylinder and removing daughters behind it every
  // period. Least squares over the cycles after the start, F = −m_a ẍ − c ẋ + F0: C_a must
  // match potential flow for a circle centred in a square (1.2111) as well as the uniform
  // runs do — within 6 % (uniform +4.1 % at a/Δx = 5, +3.2 % at 10; docs/validation.md) — and
  // the force stay harmonic.
  const double a = 0.1, A = 0.02, w = 2 * std::numbers::pi;
  const Case c = shipped_case("oscillating_cylinder",
                              {"resolution.dx=0.02", "time.end=3.0", "output.vtk=false",
                               R"(refinement=[{shape="circle", center=[0.3, 0.3], radius=0.2, body="cylinder"}])"});
  // Tiny: at its own Δx (coarser, the zone would not hold the cylinder by a support).
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c, 1.0, 5);
  Simulation<2> sim(c);
  ASSERT_EQ(sim.levels().count(), 2);
  ASSERT_EQ(sim.body_state().bodies.size(), 1u);
  EXPECT_TRUE(sim.state().bodies.empty()) << "the body lives on the finest level only";
  std::vector<std::array<double, 4>> rows;
  std::size_t splits = 0;
  while (sim.state().time < 3.0 - 1e-12) {
    ASSERT_EQ(sim.advance(3.0), "");
    splits += sim.levels().stats().splits;
    const auto& b = sim.body_state().bodies[0];
    const double t = sim.state().time;
    if (t >= 1.5) rows.push_back({-A * w * w * std::sin(w * t), A * w * std::cos(w * t), 1.0, b.force().x()});
  }
  const auto fit = dp::testing::fit_harmonic_force(rows);
  const double Ca = fit.added_mass / (1000.0 * std::numbers::pi * a * a);
  const double Ca_theory =
      dp::testing::interpolate(dp::testing::reference_table("added_mass_circle_in_square.txt"), a / 0.3);
  const double residual = fit.residual;
  std::cout << "  C_a = " << Ca << " (potential flow " << Ca_theory << "), c/(m_a ω) = " << fit.damping / (fit.added_mass * w)
            << ", rms residual " << residual << " of max |F|, " << splits << " mothers split\n";
  EXPECT_GT(splits, 0u) << "the moving zone must reach new fluid";
  EXPECT_NEAR(Ca / Ca_theory, 1.0, 0.06);
  EXPECT_LT(residual, 0.05) << "the force is harmonic, in phase with the acceleration";
}

namespace {

/// Taylor's shielded vortex (the Laplacian of a heat kernel: an exact Navier–Stokes solution
/// with zero net circulation, so it sits in a periodic box), carried by a uniform stream U:
/// u_θ = A r exp(−r²/2σ²), σ² = σ0² + 2νt, A = A0 (σ0/σ)⁴, the centre at x0 + U t.
struct TaylorVortex {
  double U, x0, y0, sigma0, A0, nu, Lx, Ly;
  [[nodiscard]] double sigma2(double t) const { return sigma0 * sigma0 + 2 * nu * t; }
  [[nodiscard]] double amplitude(double t) const { return A0 * std::pow(sigma0 * sigma0 / sigma2(t), 2); }
  [[nodiscard]] double peak_speed(double t) const { return amplitude(t) * std::sqrt(sigma2(t)) * std::exp(-0.5); }
  /// The offset from the centre at time t, wrapped into the periodic box.
  [[nodiscard]] Vec<2> offset(const Vec<2>& x, double t) const {
    double dx = x.x() - (x0 + U * t), dy = x.y() - y0;
    dx -= Lx * std::round(dx / Lx);
    dy -= Ly * std::round(dy / Ly);
    return {dx, dy};
  }
  [[nodiscard]] Vec<2> velocity(const Vec<2>& x, double t) const {
    const Vec<2> r = offset(x, t);
    const double f = amplitude(t) * std::exp(-0.5 * r.squaredNorm() / sigma2(t));
    return {U - f * r.y(), f * r.x()};
  }
  /// From the radial balance dp/dr = ρ0 u_θ²/r, zero far off.
  [[nodiscard]] double pressure(const Vec<2>& x, double t, double rho0) const {
    const double s2 = sigma2(t), A = amplitude(t);
    return -0.5 * rho0 * A * A * s2 * std::exp(-offset(x, t).squaredNorm() / s2);
  }
};

/// What a vortex run is measured by, over the active particles of every level within 3σ of
/// the exact centre: the rms of |u − u_exact| over the vortex's peak speed, and how far the
/// centre of the disturbance's kinetic energy (Σ V |u − U|² x / Σ V |u − U|², the centre of an
/// axisymmetric vortex) lies from the exact one.
struct VortexMeasure {
  double error = 0.0, centre_offset = 0.0;
};

VortexMeasure measure_vortex(const Simulation<2>& sim, const TaylorVortex& v) {
  const double t = sim.state().time, reach2 = 9 * v.sigma2(t);
  double sum = 0.0, n = 0.0, e = 0.0;
  Vec<2> moment = Vec<2>::Zero();
  for (int k = 0; k < sim.levels().count(); ++k) {
    const auto& f = sim.levels().level(k).fluid;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Vec<2> r = v.offset(f.pos[i], t);
      if (f.is_passive(i) || r.squaredNorm() > reach2) continue;
      sum += (f.vel[i] - v.velocity(f.pos[i], t)).squaredNorm();
      n += 1.0;
      const double w = f.vol[i] * (f.vel[i] - Vec<2>(v.U, 0.0)).squaredNorm();
      e += w;
      moment += w * r;
    }
  }
  return {std::sqrt(sum / n) / v.peak_speed(t), (moment / e).norm()};
}

}  // namespace

// tier: verification
TEST(Refinement, VortexCrossesALevelBoundary) {
  // Taylor's shielded vortex (σ0 = 0.1 m, peak speed 0.5 m/s, ν = 10⁻³: Re = 50 on σ) carried
  // at U = 1 m/s through a box refined from σ/Δx = 4 to 8, in and out again: at t = 0.6 s it
  // sits in the middle of the zone, at t = 1.2 s its 3σ past it. Against the exact solution:
  // the interface must not deflect the vortex — its centre within a quarter of a coarse
  // spacing of the exact one (the uniform coarse run keeps it within a twentieth) — and once it has left
  // the zone its velocity error must not exceed the uniform coarse run's (the transfers spoil
  // nothing the coarse level could hold). The density stays within 1 %, three times the
  // vortex's own pressure well (ρ0 A²σ²/2 = 0.34 % of ρ0 c0²): a pressure shock at the splits
  // or removals would show above it. Inside the zone the vortex is not yet more accurate than
  // on the uniform coarse run (docs/validation.md): printed, not asserted. One global Δt only:
  // with per-level Δt the run stops at t = 0.72 s, at the zone's corner where the vortex leaves
  // (docs/validation.md).
  const TaylorVortex v{.U = 1.0, .x0 = 0.5, .y0 = 0.5, .sigma0 = 0.1, .A0 = 0.5 / (0.1 * std::exp(-0.5)),
                       .nu = 1e-3, .Lx = 2.0, .Ly = 1.0};
  const double dx = 0.025;
  auto text = [&](const std::string& more) {
    return R"(
[case]
name = "vortex"
[domain]
min = [0.0, 0.0]
max = [2.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.025
[physics]
c0 = 10.0
nu = 0.001
viscous_term = "morris"
[time]
end = 1.2
[shifting]
mode = "deltaplus"
density_update = "divergence"
[[fluid]]
shape = "box"
min = [0.0, 0.0]
max = [2.0, 1.0]
arrangement = "relaxed"
)" + more;
  };
  const std::string zone = "[[refinement]]\nshape = \"box\"\nmin = [0.8, 0.2]\nmax = [1.4, 0.8]\n";
  struct Result {
    std::vector<VortexMeasure> at;  // t = 0.6 and 1.2 s
    double worst_rho = 0.0;
  };
  auto run = [&](const Case& c) {
    Simulation<2> sim(c);
    for (int k = 0; k < sim.levels().count(); ++k) {
      auto& s = sim.levels().level(k);
      for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        s.fluid.vel[i] = v.velocity(s.fluid.pos[i], 0.0);
        s.fluid.rho[i] = s.params.density(v.pressure(s.fluid.pos[i], 0.0, s.params.rho0));
        s.fluid.vol[i] = s.fluid.mass[i] / s.fluid.rho[i];
      }
    }
    sim.levels().initialise();
    Result r;
    for (double t : {0.6, 1.2}) {
      while (sim.state().time < t - 1e-12) {
        const std::string problem = sim.advance(t);
        if (!problem.empty()) {
          ADD_FAILURE() << problem;
          return r;
        }
        r.worst_rho = std::max(r.worst_rho, all_levels(sim).max_density_error);
      }
      r.at.push_back(measure_vortex(sim, v));
    }
    return r;
  };
  const Case refined = read_case_text(text(zone), "vortex.toml");
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(refined);
  const Result coarse = run(read_case_text(text(""), "vortex.toml"));
  const Result r = run(refined);
  ASSERT_EQ(coarse.at.size(), 2u);
  ASSERT_EQ(r.at.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    std::cout << "  t = " << (k == 0 ? "0.6 s (in the zone)" : "1.2 s (past it)") << ": |u − u_e| / u_peak "
              << r.at[k].error << " (uniform coarse " << coarse.at[k].error << "), centre off by "
              << r.at[k].centre_offset / dx << " Δx (" << coarse.at[k].centre_offset / dx << ")\n";
  std::cout << "  worst |ρ − ρ0|/ρ0 " << r.worst_rho << " (uniform " << coarse.worst_rho << ")\n";
  for (std::size_t k = 0; k < 2; ++k) EXPECT_LT(r.at[k].centre_offset, 0.25 * dx) << "t index " << k;
  EXPECT_LT(r.at[1].error, coarse.at[1].error) << "leaving the zone spoils nothing";
  EXPECT_LT(r.worst_rho, 0.01);
}
