// Forces on bodies against theory: the added mass of a cylinder oscillating in a closed tank
// (potential flow), the heave decay of a floating cylinder (linear potential theory of
// Ursell 1949).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "deltaplus/case/case_reader.hpp"
#include "deltaplus/time/state_views.hpp"

using namespace dp;

// tier: verification
TEST(BodyForces, OscillatingCylinderAddedMassMatchesPotentialTheory) {
  // cases/oscillating_cylinder.toml at a/Δx = 5: a cylinder driven x = A sin ωt in a closed
  // square tank of resting water. Least squares over the periodic cycles (after the 1 s start
  // and half a period), F = −m_a ẍ − c ẋ + F0: C_a = m_a / (ρ0 π a²) must match potential
  // flow for a circle centred in a square (validation/data, a/b = 1/3: 1.2111) within 6 %
  // (measured +4.1 % here, +3.2 % at a/Δx = 10, docs/validation.md). The surfaces are free-slip,
  // so there is no viscous force; c is the irrotational dissipation of the artificial
  // viscosity ν_α = α h c0 / 8 (8π ρ0 ν_α for a cylinder in unbounded fluid), small
  // against the inertia m_a ω.
  const double a = 0.1, A = 0.02, w = 2 * std::numbers::pi, dx = 0.02;
  const Case oscillating = dp::testing::shipped_case(
      "oscillating_cylinder", {fmt::format("resolution.dx={}", dx), "time.end=3.0", "output.vtk=false"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(oscillating);
  Simulation<2> sim(oscillating);
  std::vector<std::array<double, 4>> rows;  // ẍ, ẋ, 1, F
  double worst_viscous = 0.0;
  while (sim.state().time < 3.0 - 1e-12) {
    ASSERT_EQ(sim.advance(3.0), "");
    const auto& b = sim.state().bodies[0];
    const double t = sim.state().time;
    if (t >= 1.0)
      ASSERT_NEAR(b.motion.x.x(), 0.3 + A * std::sin(w * t), 1e-14) << "the prescribed motion after its start";
    worst_viscous = std::max(worst_viscous, std::abs(b.loads.viscous.x()));
    if (t >= 1.5) rows.push_back({-A * w * w * std::sin(w * t), A * w * std::cos(w * t), 1.0, b.force().x()});
  }
  const auto fit = dp::testing::fit_harmonic_force(rows);
  const double area = std::numbers::pi * a * a, Ca = fit.added_mass / (1000.0 * area), c = fit.damping;
  const double Ca_theory =
      dp::testing::interpolate(dp::testing::reference_table("added_mass_circle_in_square.txt"), a / 0.3);
  const double nu_alpha = 0.02 * 2 * dx * 20.0 / 8;
  const double residual = fit.residual;
  std::cout << "  C_a = " << Ca << " (potential flow " << Ca_theory << "), c = " << c
            << " N s/m² = " << c / (8 * std::numbers::pi * 1000.0 * nu_alpha) << " × 8π ρ0 ν_α = " << c / (fit.added_mass * w)
            << " m_a ω, F0 = " << fit.offset << " N/m, rms residual " << residual << " of max |F|\n";
  EXPECT_NEAR(Ca / Ca_theory, 1.0, 0.06);
  EXPECT_EQ(worst_viscous, 0.0) << "free-slip: no viscous force";
  EXPECT_GT(c, 0.0) << "the fluid dissipates energy";
  EXPECT_LT(c / (fit.added_mass * w), 0.4);
  EXPECT_LT(residual, 0.05) << "the force is harmonic, in phase with the acceleration";
}

namespace {

/// The first trough, the next crest and the next trough of y(t) (time, value): each the
/// extremum within (0.2, 0.8) periods after the one before, so that noise cannot pose as one.
std::array<std::pair<double, double>, 3> heave_extrema(const std::vector<double>& t, const std::vector<double>& y,
                                                       double period) {
  std::array<std::pair<double, double>, 3> ext{};
  double from = 0.2 * period;
  for (int k = 0; k < 3; ++k) {
    const bool trough = k != 1;
    std::pair<double, double> best{0.0, trough ? 1e300 : -1e300};
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > from && t[i] < from + 0.6 * period && (trough ? y[i] < best.second : y[i] > best.second))
        best = {t[i], y[i]};
    ext[k] = best;
    from = best.first + 0.2 * period;
  }
  return ext;
}

}  // namespace

// tier: verification
TEST(BodyForces, HeaveDecayOfAFloatingCylinderFollowsLinearTheory) {
  // cases/heave_decay.toml at a/Δx = 5: a half-density cylinder released 0.3 a above its
  // floating equilibrium, the free surface cutting it. Linear potential theory (Ursell 1949
  // radiation damping, free decay by the impulse response: validation/data) gives the period
  // (first trough to second, 6.87 sqrt(a/g)), the ratio of the second swing to the first
  // (0.548) and the first trough (−0.641 y0). The SPH run must oscillate with that period
  // within 6 % (measured +3.5 % here, −0.1 % at a/Δx = 8), decay by the radiated waves (swing
  // ratio within 0.1; 0.513 here), reach its first trough within 0.2 y0 of theory, keep every
  // fluid particle out of the body and keep its fluid particles all. The tank is 30 a wide:
  // in a narrow one the heave locks onto a sloshing mode (cases/heave_decay.toml).
  const double a = 0.1, scale = std::sqrt(9.81 / a), end = 1.2, y_eq = 0.5;
  double period = 0.0, swing_ratio = 0.0;
  {
    std::ifstream in(std::string(DELTAPLUS_SOURCE_DIR) + "/validation/data/heave_decay_linear_theory.txt");
    for (std::string line; std::getline(in, line);) {
      std::istringstream ls(line);
      std::string hash, key;
      double v = 0.0;
      if (ls >> hash >> key >> v && hash == "#") {
        if (key == "period") period = v;
        if (key == "swing_ratio") swing_ratio = v;
      }
    }
  }
  ASSERT_GT(period, 0.0);
  const Case c = dp::testing::shipped_case("heave_decay",
                                           {"resolution.dx=0.02", fmt::format("time.end={}", end), "output.vtk=false"});
  if (dp::testing::tiny()) return dp::testing::expect_sane_run(c);
  Simulation<2> sim(c);
  const auto& s = sim.state();
  const std::size_t fluid0 = s.fluid.size();
  std::vector<double> t, y;
  double closest = 1e300;
  while (s.time < end - 1e-12) {
    ASSERT_EQ(sim.advance(end), "");
    t.push_back(s.time * scale);
    y.push_back(s.bodies[0].motion.x.y());
    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      closest = std::min(closest, (s.fluid.pos[i] - s.bodies[0].motion.x).norm());
  }
  const auto ext = heave_extrema(t, y, period);
  const double T = ext[2].first - ext[0].first;
  const double ratio = (ext[1].second - ext[2].second) / (ext[1].second - ext[0].second);
  std::cout << "  extrema at t sqrt(g/a) = " << ext[0].first << ", " << ext[1].first << ", " << ext[2].first
            << " (y = " << ext[0].second << ", " << ext[1].second << ", " << ext[2].second << "): period " << T
            << " (theory " << period << "), swing ratio " << ratio << " (theory " << swing_ratio
            << "); closest fluid particle " << closest / a << " a from the centre\n";
  EXPECT_NEAR(T / period, 1.0, 0.06);
  EXPECT_NEAR(ratio, swing_ratio, 0.1);
  EXPECT_NEAR((ext[0].second - y_eq) / 0.03, -0.641, 0.2) << "the first trough, in units of the release height";
  EXPECT_GT(closest, a - 0.5 * 0.02) << "no fluid particle inside the body";
  EXPECT_EQ(s.fluid.size(), fluid0);
}

namespace {

/// cases/oscillating_plate.toml at dx = 0.02 (a/Δx = 5) with the plate k Δx thick, sealed or
/// not: C_a and c/(m_a ω) fitted as for the cylinder (F = −m_a ÿ − c ẏ + F0 after the start).
struct PlateFit {
  double Ca = 0.0, damping = 0.0, Ca_theory = 0.0;
  std::size_t inside = 0;  ///< fluid particles inside the plate at the end
  double deepest = 0.0;    ///< the deepest of them below its surface
};
PlateFit oscillating_plate(int k, bool one_sided) {
  const double a = 0.1, A = 0.01, w = 2 * std::numbers::pi, dx = 0.02, t_end = 3.0;
  const Case c = dp::testing::shipped_case(
      "oscillating_plate",
      {fmt::format("resolution.dx={}", dx), fmt::format("time.end={}", t_end), "output.vtk=false",
       fmt::format("bodies.0.size=[0.2, {}]", k * dx), fmt::format("bodies.0.center=[0.3, {}]", k % 2 ? 0.31 : 0.3),
       fmt::format("bodies.0.one_sided={}", one_sided)});
  Simulation<2> sim(c);
  std::vector<std::array<double, 4>> rows;
  while (sim.state().time < t_end - 1e-12) {
    EXPECT_EQ(sim.advance(t_end), "");
    const double t = sim.state().time;
    if (t >= 1.5)
      rows.push_back({-A * w * w * std::sin(w * t), A * w * std::cos(w * t), 1.0, sim.state().bodies[0].force().y()});
  }
  const auto fit = dp::testing::fit_harmonic_force(rows);
  PlateFit f;
  f.Ca = fit.added_mass / (1000.0 * std::numbers::pi * a * a);
  f.damping = fit.damping / (fit.added_mass * w);
  f.Ca_theory = dp::testing::interpolate(
      dp::testing::reference_table("added_mass_rectangle_in_square.txt", "[a/B = 0.3333]"), 0.5 * k * dx / a);
  const auto leaks = dp::fluid_inside_bodies(sim.state());
  f.inside = leaks.inside;
  f.deepest = leaks.deepest;
  std::printf("  plate %d dx, %s: C_a = %.4f (potential flow %.4f, %+.1f %%), c/(m_a w) = %.3f, %zu fluid inside\n", k,
              one_sided ? "sealed" : "seen from both sides", f.Ca, f.Ca_theory, 100 * (f.Ca / f.Ca_theory - 1),
              f.damping, f.inside);
  return f;
}

}  // namespace

// tier: validation
TEST(BodyForces, SealedPlateAddedMassAndDissipation) {
  // A plate heaving normal to itself in a closed tank (free-slip, potential flow: the force is
  // −C_a ρ0 π a² ÿ with C_a from boundary elements for the same rectangle in the same tank,
  // validation/data/added_mass_rectangle_in_square.txt). At a/Δx = 5:
  //  * 6Δx thick (b/a = 0.6, C_a = 1.650): within 5 % sealed (measured −1.3 %);
  //  * 2Δx thick (C_a = 1.330), thinner than the kernel support: sealed, within 5 % (measured
  //    +4.6 %); seen from both sides the fluid on one face sums over the other through it, a
  //    leak that dissipates — the force out of phase with the acceleration, c/(m_a ω) = 0.45 —
  //    and sealed (one_sided) it must fall below 0.75 of that (measured 0.29), with no fluid
  //    in the plate deeper than Δx/2.
  if (dp::testing::tiny())
    return dp::testing::expect_sane_run(dp::testing::shipped_case("oscillating_plate", {"resolution.dx=0.02"}));
  const PlateFit thick = oscillating_plate(6, true);
  EXPECT_NEAR(thick.Ca / thick.Ca_theory, 1.0, 0.05);
  const PlateFit open = oscillating_plate(2, false), sealed = oscillating_plate(2, true);
  EXPECT_NEAR(sealed.Ca / sealed.Ca_theory, 1.0, 0.05);
  EXPECT_LT(sealed.damping, 0.75 * open.damping);
  // A particle a fraction of Δx inside the outline is the lattice's (docs/theory.md, "the
  // no-leak check": the ghosts' own surface is Δx/2 beyond their last row); deeper, it got in.
  EXPECT_LT(sealed.deepest, 0.5 * 0.02) << "no fluid crosses into the sealed plate";
}
