#include "deltaplus/fluid/shifting.hpp"

#include "deltaplus/model/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "deltaplus/core/parallel.hpp"
#include "deltaplus/fluid/pair_terms.hpp"
#include "deltaplus/fluid/renormalization.hpp"
#include "deltaplus/model/particles.hpp"

namespace dp {

template <int D>
ShiftStats apply_shifting(const ShiftIn<D>& in, const ShiftParams& p, const ShiftOut<D>& out) {
  const auto& par = in.par;
  const auto& kernel = par.kernel;
  const auto mass = in.mass, vol = in.vol, lambda = in.lambda, ghost_rho = in.ghost_rho;
  const auto rho = std::span<const double>(out.rho);
  const auto surface_of = in.surface;
  const std::size_t n = mass.size();
  const double dx = par.dx;
  // CFL·Ma·(2h)² with CFL·Ma = Δt U_max / (2Δx) (docs/theory.md, "Particle shifting": keeps the scaling when h/Δx
  // changes).
  const double coeff = in.dt * in.u_max / (2.0 * dx) * 4.0 * par.h * par.h;
  const Sun2017Shift law(p.R, p.n, kernel.W(dx));
  const double cap = p.max_shift * dx;
  constexpr auto interior = static_cast<std::uint8_t>(SurfaceKind::interior);
  constexpr auto surface = static_cast<std::uint8_t>(SurfaceKind::surface);
  // The contact line (docs/theory.md): particles of the free-surface region with a ghost and a
  // free-surface particle (or themselves on the surface) nearer than 2Δx — on the lattice the
  // first fluid layer lies Δx from the first ghost layer, the second 2Δx.
  const double contact2 = 4.0 * dx * dx;

  VecField<D> shift(n, Vec<D>::Zero());
  // Σ_g ∇_iW_ig V_g of each particle, kept for the density update's divergence (its ghost part).
  VecField<D> wall_gradient(p.density_update ? n : 0);
  std::size_t capped = 0;
#pragma omp parallel for schedule(static) reduction(+ : capped)
  for (std::size_t i = 0; i < n; ++i) {
    // Open-boundary buffers follow their own rules; a refined run's passive particles at the
    // edge of their band (model/refinement.hpp) have a truncated support.
    if (is_buffer(in.kind, i) || (!in.passive.empty() && in.passive[i] == static_cast<std::uint8_t>(Passive::band_edge))) continue;
    out.shift_normal[i] = Vec<D>::Zero();
    const double rhoi = rho[i];
    Vec<D> sum = Vec<D>::Zero();
    // Adds a pair's share of the shift law; returns its ∇W factor F (∇_iW_ij = F r_ij) for the
    // other sums of the same traversal.
    auto add = [&](const Vec<D>& rij, double r2, double mj, double rhoj) {
      const double r = std::sqrt(r2);
      const double F = kernel.grad_factor(r);
      sum += law.weight(kernel.W(r)) * F * mj / (rhoi + rhoj) * rij;
      return F;
    };
    double nearest_surface2 = surface_of[i] == surface ? 0.0 : std::numeric_limits<double>::infinity();
    // The λ-gradient, for the free-surface region only, in the same traversal:
    Renormalization<D> L;        // over fluid neighbours
    Vec<D> gl = Vec<D>::Zero();  // Σ (λ_j − λ_i) ∇_iW_ij V_j
    const double lami = lambda[i];
    const bool in_region = surface_of[i] != interior;
    Vec<D> toward_wall = Vec<D>::Zero();  // Σ_g ∇_iW_ig V_g: points into the wall
    double nearest_ghost2 = std::numeric_limits<double>::infinity();
    const double Vg = in.ghost_volume;
    in.pairs.fluid_then_ghosts(
        i,
        [&](std::uint32_t j, const Vec<D>& rij, double r2) {
          const double F = add(rij, r2, mass[j], rho[j]);
          if (surface_of[j] == surface) nearest_surface2 = std::min(nearest_surface2, r2);
          if (in_region) gl += (lambda[j] - lami) * L.add(rij, F * vol[j]);
        },
        [&](std::uint32_t k, const Vec<D>& rik, double r2) {
          toward_wall += add(rik, r2, ghost_rho[k] * Vg, ghost_rho[k]) * Vg * rik;
          nearest_ghost2 = std::min(nearest_ghost2, r2);
        });
    if (p.density_update) wall_gradient[i] = toward_wall;
    Vec<D> dr = -coeff * sum;

    if (in_region) {
      if (lami < p.lambda_tangential) {
        dr.setZero();
      } else {
        // Normal from the renormalized λ-gradient over fluid neighbours (Sun et al. 2017).
        const Vec<D> grad_lambda = L.apply(gl, renormalization_min_det_surface);
        const double gn = grad_lambda.norm();
        // ⟨∇λ⟩ points into the fluid: the outward normal is its opposite.
        const Vec<D> nrm = gn > 1e-12 ? Vec<D>(-grad_lambda / gn) : in.normal[i];
        out.shift_normal[i] = nrm;
        dr -= nrm * nrm.dot(dr);
        // Contact line, where the free surface meets a wall: the shift must not move the
        // surface (Sun 2017's projection) nor the line along the wall, so δr̂ is also made
        // normal to the wall's normal (the part of it not along n): in 2D the contact line is
        // a point and δr̂ = 0; in 3D δr̂ runs along the contact line.
        if (p.pin_contact_line && nearest_surface2 < contact2 && nearest_ghost2 < contact2) {
          Vec<D> m = -toward_wall;
          m -= nrm * nrm.dot(m);  // the wall normal's part not already removed
          const double mn = m.norm();
          if (mn > 1e-12 * toward_wall.norm()) {
            m /= mn;
            dr -= m * m.dot(dr);
          }
        }
      }
    }
    // Shifting at walls (docs/theory.md): a fixed ghost layer is no fluid the shift can even out
    // against; with `tangential_at_walls` the shift's part along the wall normal is removed
    // (the normal is that of Σ_g ∇W V_g, the ghosts' share of the kernel gradient).
    if (p.tangential_at_walls && toward_wall.squaredNorm() > 0.0) {
      const Vec<D> m = toward_wall.normalized();
      dr -= m * m.dot(dr);
    }
    const double len = dr.norm();
    if (len > cap) {
      dr *= cap / len;
      ++capped;
    }
    shift[i] = dr;
  }

  if (p.density_update) {
    // The particle's density follows its volume through the shift, as the continuity equation
    // would had the particle moved by δr̂ with the flow: ρ_i ← ρ_i (1 − ∇·δr̂_i), with
    // ∇·δr̂_i = Σ_j (δr̂_j − δr̂_i)·∇_iW_ij V_j over fluid and ghost neighbours — the ghosts do
    // not shift, so their part is −δr̂_i·Σ_g ∇_iW_ig V_g, summed in the sweep above — evaluated
    // before the move (docs/theory.md, "The density through the shift"). Interior particles
    // only: in the free-surface region the kernel is truncated, the sum is no divergence, and
    // the surface (p ≈ 0) sets the density there anyway. It needs every δr̂_j, hence a second
    // traversal (fluid neighbours only); ρ_i is not read in it, so it is updated in place.
    // Without it a closed volume slowly gains density: each disordering by the flow compresses
    // the carried densities and the shift's re-ordering does not undo it (a swimming fish's
    // tank: −0.46 % of volume in 10 periods, the whole fluid drifting with it).
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (is_buffer(in.kind, i) || is_passive(in.passive, i) || surface_of[i] != interior) continue;
      const Vec<D> dri = shift[i];
      double d = -dri.dot(wall_gradient[i]);
      in.pairs.fluid(i, [&](std::uint32_t j, const Vec<D>& rij, double r2) {
        d += kernel.grad_factor(std::sqrt(r2)) * vol[j] * (shift[j] - dri).dot(rij);
      });
      out.rho[i] *= 1.0 - d;
    }
  }

  ShiftStats st;
  st.capped = capped;
  st.max_shift = parallel_max(n, [&](std::size_t i) { return shift[i].norm(); }) / dx;
  st.mean_shift = deterministic_sum(n, [&](std::size_t i) { return shift[i].norm(); }) / (static_cast<double>(n) * dx);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    out.pos[i] += shift[i];
    out.shift[i] = shift[i];
  }
  return st;
}

template ShiftStats apply_shifting<2>(const ShiftIn<2>&, const ShiftParams&, const ShiftOut<2>&);
template ShiftStats apply_shifting<3>(const ShiftIn<3>&, const ShiftParams&, const ShiftOut<3>&);

}  // namespace dp
