#include "deltaplus/bodies/coupling.hpp"

#include <cmath>

#include "deltaplus/fluid/ghost_pair.hpp"

namespace dp {

namespace {
/// ω × r' in 2D.
inline Vec<2> cross_z(double w, const Vec<2>& r) { return Vec<2>(-w * r.y(), w * r.x()); }
}  // namespace

template <int D>
void place_body_ghosts(State<D>& s) {
  if (s.bodies.empty()) return;
  auto& g = s.ghosts;
  std::vector<Mat<D>> R;
  for (const auto& b : s.bodies) R.push_back(b.rotation());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g.owner[k] >= 0) continue;
    const auto bi = static_cast<std::size_t>(-g.owner[k] - 1);
    const auto& b = s.bodies[bi];
    Vec<D> local = g.body_pos[k], local_vel = Vec<D>::Zero(), local_acc = Vec<D>::Zero();
    if (b.undulates) {  // the travelling wave shifts the body-frame point laterally
      const auto h = b.undulation.displacement(local[0] - b.leading_edge_x, s.time);
      local[1] += h[0];
      local_vel[1] = h[1];
      local_acc[1] = h[2];
    }
    const Vec<D> r = R[bi] * local;
    g.pos[k] = b.x + r;
    if constexpr (D == 2) {
      // Rigid motion of the frame plus the deformation seen from it (with its Coriolis term).
      const Vec<D> w = R[bi] * local_vel, aw = R[bi] * local_acc;
      g.wall_vel[k] = b.v + cross_z(b.omega, r) + w;
      g.wall_acc[k] = b.a + cross_z(b.alpha, r) - b.omega * b.omega * r + 2.0 * cross_z(b.omega, w) + aw;
    } else {
      g.wall_vel[k] = b.v;
      g.wall_acc[k] = b.a;
    }
  }
}

template <int D>
void body_forces(State<D>& s) {
  if (s.bodies.empty()) return;
  const auto& f = s.fluid;
  const auto& g = s.ghosts;
  const auto& par = s.params;
  const auto& kernel = par.kernel;
  const std::size_t ng = g.size();
  VecField<D> fp(ng, Vec<D>::Zero()), fv(ng, Vec<D>::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k) {
    if (g.owner[k] >= 0) continue;
    Vec<D> press = Vec<D>::Zero(), visc = Vec<D>::Zero();
    s.fluid_grid.for_each_neighbor(f.pos, g.pos[k], [&](std::uint32_t i, const Vec<D>& r_ki, double r2) {
      // The pair as fluid_rates sees it: r_ik = −r_ki, ∇_iW_ik V_k = F V_k r_ik; the force on
      // fluid particle i is m_i a_i = V_i ρ_i a_i = −V_i (Σ press) + K μ V_i (Σ visc).
      const Vec<D> rik = -r_ki;
      const Vec<D> gradW_V = (kernel.grad_factor(std::sqrt(r2)) * g.volume) * rik;
      Vec<D> pp = Vec<D>::Zero(), pv = Vec<D>::Zero();
      add_ghost_pair<D>(f.p[i], f.vel[i], g.p[k], g.visc_vel[k], g.no_slip[k], gradW_V, rik, r2, pp, pv);
      press += -f.vol[i] * pp;
      visc += (par.K_mu * f.vol[i]) * pv;
    });
    fp[k] = -press;  // the reaction on the body
    fv[k] = -visc;
  }
  for (auto& b : s.bodies) {
    b.force_pressure.setZero();
    b.force_viscous.setZero();
    b.torque = 0.0;
  }
  for (std::size_t k = 0; k < ng; ++k) {  // in ghost order: the same sums for any thread count
    if (g.owner[k] >= 0) continue;
    auto& b = s.bodies[static_cast<std::size_t>(-g.owner[k] - 1)];
    b.force_pressure += fp[k];
    b.force_viscous += fv[k];
    if constexpr (D == 2) {
      const Vec<D> r = g.pos[k] - b.x;
      const Vec<D> fk = fp[k] + fv[k];
      b.torque += r.x() * fk.y() - r.y() * fk.x();
    }
  }
}

template void place_body_ghosts<2>(State<2>&);
template void place_body_ghosts<3>(State<3>&);
template void body_forces<2>(State<2>&);
template void body_forces<3>(State<3>&);

}  // namespace dp
