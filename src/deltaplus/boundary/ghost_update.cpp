#include "deltaplus/boundary/ghost_update.hpp"

#include <algorithm>

namespace dp {

template <int D>
void update_ghosts(State<D>& s) {
  auto& g = s.ghosts;
  const auto& f = s.fluid;
  const auto& par = s.params;
  const auto& kernel = par.kernel;
  const std::size_t ng = g.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k) {
    const Vec<D> xg = g.pos[k];
    const Vec<D> f_minus_a = par.gravity - g.wall_acc[k];
    double sw = 0.0, sp = 0.0;
    Vec<D> su = Vec<D>::Zero();
    s.fluid_grid.for_each_neighbor_of_ghost(k, f.pos, xg, [&](std::uint32_t i, const Vec<D>& r_gi, double r2) {
      const double w = kernel.W(std::sqrt(r2));
      sw += w;
      // r_g − r_i = −r_gi
      sp += (f.p[i] - f.rho[i] * f_minus_a.dot(r_gi)) * w;
      su += f.vel[i] * w;
    });
    if (sw > 0.0) {
      double p = sp / sw;
      if (par.ghost_pressure_clamp) p = std::max(p, par.background_pressure);
      g.p[k] = p;
      g.rho[k] = par.density(p);
      g.visc_vel[k] = g.no_slip[k] ? Vec<D>(2.0 * g.wall_vel[k] - su / sw) : g.wall_vel[k];
    } else {
      g.p[k] = par.background_pressure;
      g.rho[k] = par.rho0;
      g.visc_vel[k] = g.wall_vel[k];
    }
  }
}

template void update_ghosts<2>(State<2>&);
template void update_ghosts<3>(State<3>&);

}  // namespace dp
