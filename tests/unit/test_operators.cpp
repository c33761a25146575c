// SPH operators against analytic fields: renormalized gradient, velocity divergence, viscous
// Laplacian, δ-diffusion, equation of state, ghost-pressure extrapolation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deltaplus/boundary/ghost_update.hpp"
#include "deltaplus/fluid/free_surface.hpp"
#include "deltaplus/fluid/rates.hpp"
#include "fixtures.hpp"

using namespace dp;
using dp::testing::box_case;
using dp::testing::built_state;

namespace {
constexpr double pi = std::numbers::pi;

/// Particles at least `margin` from every face of [0, L]^D.
template <int D>
bool deep_inside(const Vec<D>& x, double L, double margin) {
  return (x.array() > margin).all() && (x.array() < L - margin).all();
}
}  // namespace

TEST(Operators, EquationOfStateRoundTrip) {
  Case c = box_case(2, 1.0, 0.1, false, false);
  c.physics.c0 = 20.0;
  c.physics.background_pressure = 300.0;
  const auto p = make_params<2>(c);
  EXPECT_DOUBLE_EQ(p.pressure(1000.0), 300.0);
  EXPECT_DOUBLE_EQ(p.pressure(1001.0), 400.0 + 300.0);
  EXPECT_NEAR(p.density(p.pressure(987.6)), 987.6, 1e-10);
}

TEST(Operators, RenormalizedGradientExactForLinearField) {
  // ⟨∇ρ⟩^L is exact for a linear field even at the edges of the particle cloud.
  Case c = box_case(2, 1.0, 0.05, false, false);
  auto s = built_state<2>(c);
  const Vec<2> a(3.0, -2.0);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.rho[i] = 1000.0 + a.dot(s.fluid.pos[i]);
  VecField<2> grad;
  const auto singular = renormalized_density_gradient(s, grad);
  EXPECT_EQ(singular, 0u);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) EXPECT_LT((grad[i] - a).norm(), 1e-9) << "at " << s.fluid.pos[i].transpose();
}

TEST(Operators, RenormalizedGradientExactForLinearField3D) {
  Case c = box_case(3, 1.0, 0.1, false, false);
  auto s = built_state<3>(c);
  const Vec<3> a(1.0, 2.0, -0.5);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.rho[i] = 1000.0 + a.dot(s.fluid.pos[i]);
  VecField<3> grad;
  renormalized_density_gradient(s, grad);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) EXPECT_LT((grad[i] - a).norm(), 1e-9);
}

TEST(Operators, VelocityDivergenceAndViscousLaplacian) {
  // Periodic box, u = (U sin 2πy, 0) + (0, V sin 2πx)... checked per term:
  // continuity: Dρ/Dt = −ρ ∇·u for u = (U sin 2πx, 0); momentum: ν ∇²u for u = (U sin 2πy, 0).
  Case c = box_case(2, 1.0, 0.02, false, true);
  c.physics.nu = 0.01;
  c.physics.delta = 0.0;
  c.physics.tic = false;
  auto s = built_state<2>(c);
  const double U = 0.5;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.vel[i] = Vec<2>(U * std::sin(2 * pi * s.fluid.pos[i].x()), 0.0);
  update_pressure(s);
  VecField<2> none;
  fluid_rates(s, none);
  double err = 0.0, scale = 2 * pi * U * 1000.0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double expect = -s.fluid.rho[i] * 2 * pi * U * std::cos(2 * pi * s.fluid.pos[i].x());
    err = std::max(err, std::abs(s.fluid.drho[i] - expect));
  }
  EXPECT_LT(err / scale, 0.01);

  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.vel[i] = Vec<2>(U * std::sin(2 * pi * s.fluid.pos[i].y()), 0.0);
  fluid_rates(s, none);
  double verr = 0.0;
  const double vscale = c.physics.nu * 4 * pi * pi * U;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double expect = -c.physics.nu * 4 * pi * pi * U * std::sin(2 * pi * s.fluid.pos[i].y());
    verr = std::max(verr, std::abs(s.fluid.acc[i].x() - expect));
    EXPECT_NEAR(s.fluid.acc[i].y(), 0.0, 1e-3 * vscale);
  }
  EXPECT_LT(verr / vscale, 0.02);
}

TEST(Operators, DeltaDiffusionVanishesForLinearDensity) {
  // ψ_ij = 2(ρ_j − ρ_i) − (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·r_ij = 0 for a linear field: no diffusion flux,
  // which keeps a hydrostatic column hydrostatic.
  Case c = box_case(2, 1.0, 0.05, false, false);
  c.physics.c0 = 20.0;
  auto s = built_state<2>(c);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    s.fluid.rho[i] = 1000.0 + 5.0 * s.fluid.pos[i].y();
    s.fluid.vel[i].setZero();
  }
  update_pressure(s);
  VecField<2> grad;
  renormalized_density_gradient(s, grad);
  fluid_rates(s, grad);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) EXPECT_NEAR(s.fluid.drho[i], 0.0, 1e-8);

  // A sinusoidal density is smoothed: diffusion has the sign of ∇²ρ.
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.rho[i] = 1000.0 + std::sin(2 * pi * s.fluid.pos[i].x());
  renormalized_density_gradient(s, grad);
  fluid_rates(s, grad);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    if (!deep_inside<2>(s.fluid.pos[i], 1.0, 0.25)) continue;
    const double lap = -4 * pi * pi * std::sin(2 * pi * s.fluid.pos[i].x());
    if (std::abs(lap) > 10.0) EXPECT_GT(s.fluid.drho[i] * lap, 0.0);
  }
}

TEST(Operators, GhostPressureReproducesHydrostatics) {
  // Adami's extrapolation gives p_g = ρ0 g (H − y_g) for a hydrostatic fluid, and a fluid
  // at rest then feels no net acceleration, walls included.
  Case c = box_case(2, 1.0, 0.025, true, false);
  c.physics.gravity = {0.0, -9.81};
  c.physics.c0 = 31.3;
  c.fluids[0].hydrostatic = true;
  auto s = built_state<2>(c);
  const double g = 9.81, H = 1.0, rho0 = 1000.0;
  update_pressure(s);
  update_ghosts(s);
  double worst = 0.0;
  for (std::size_t k = 0; k < s.ghosts.size(); ++k) {
    const Vec<2> x = s.ghosts.pos[k];
    if (x.y() > 0.9 * H || s.ghosts.p[k] == 0.0) continue;  // near the surface the support is cut
    worst = std::max(worst, std::abs(s.ghosts.p[k] - rho0 * g * (H - x.y())));
  }
  EXPECT_LT(worst / (rho0 * g * H), 0.005);

  VecField<2> grad;
  renormalized_density_gradient(s, grad);
  fluid_rates(s, grad);
  for (std::size_t i = 0; i < s.fluid.size(); ++i)
    if (s.fluid.pos[i].y() < 0.85 * H) EXPECT_LT(s.fluid.acc[i].norm(), 0.05 * g) << "at " << s.fluid.pos[i].transpose();
}

TEST(Operators, RenormalizationEigenvalue) {
  // λ ≈ 1 inside and next to walls (ghosts count), λ small at the free surface.
  Case c = box_case(2, 1.0, 0.025, true, false);
  auto s = built_state<2>(c);
  renormalization_eigenvalues(s);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const Vec<2> x = s.fluid.pos[i];
    if (x.y() < 0.8) EXPECT_NEAR(s.fluid.lambda[i], 1.0, 0.02) << "at " << x.transpose();
    if (x.y() > 1.0 - 0.5 * c.resolution.dx - 1e-9) EXPECT_LT(s.fluid.lambda[i], 0.6);
  }
  EXPECT_NEAR(smallest_eigenvalue<2>((Mat<2>() << 2, 1, 1, 2).finished()), 1.0, 1e-14);
  EXPECT_NEAR(smallest_eigenvalue<3>(Vec<3>(3, 0.5, 2).asDiagonal().toDenseMatrix()), 0.5, 1e-12);
}
