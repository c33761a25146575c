#include "deltaplus/bodies/coupling.hpp"

#include <cmath>
#include <optional>

#include "deltaplus/bodies/rigid_body.hpp"
#include "deltaplus/fluid/pair_terms.hpp"

namespace dp {

namespace {
/// ω × r' in 2D.
inline Vec<2> cross_z(double w, const Vec<2>& r) { return Vec<2>(-w * r.y(), w * r.x()); }
}  // namespace

template <int D>
void place_body_ghosts(std::span<const RigidBody<D>> bodies, double t, const BodyGhostsIn<D>& in,
                       const BodyGhostsOut<D>& out) {
  if (bodies.empty()) return;
  std::vector<Mat<D>> R;
  std::vector<std::optional<Midline>> midline;  // the bent midline of each undulating body, now
  for (const auto& b : bodies) {
    R.push_back(rotation(b.motion));
    midline.emplace_back();
    if (b.undulates()) midline.back().emplace(b.deformation->wave, t);
  }
  const std::size_t ng = in.owner.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k) {
    if (in.owner[k] >= 0) continue;
    const auto bi = static_cast<std::size_t>(-in.owner[k] - 1);
    const auto& b = bodies[bi];
    Vec<D> local = in.body_pos[k], local_vel = Vec<D>::Zero(), local_acc = Vec<D>::Zero();
    Vec<D> local_normal = in.body_normal[k];
    if (midline[bi]) {  // the body-frame point at chord x, offset n from the chord line, bent
      const double x = local[0] - b.leading_edge[0], offset = local[1] - b.leading_edge[1];
      const BodyPoint p = midline[bi]->point(x, offset);
      for (int d = 0; d < 2; ++d) {
        local[d] = b.leading_edge[d] + p.pos[d];
        local_vel[d] = p.vel[d];
        local_acc[d] = p.acc[d];
      }
      // (x, n) → M(x) + n N(x) has the Jacobian (1 − n θ_x) T ⊗ e_x + N ⊗ e_y: a normal goes by
      // its inverse transpose, ν_x/(1 − n θ_x) T + ν_y N (θ_x = 0 beyond the trailing edge).
      const double kappa = x < b.deformation->wave.length ? midline[bi]->curvature(x)[0] : 0.0;
      const auto T = midline[bi]->tangent(x).pos;
      const double nt = local_normal[0] / (1.0 - offset * kappa), nn = local_normal[1];
      local_normal[0] = nt * T[0] - nn * T[1];
      local_normal[1] = nt * T[1] + nn * T[0];
      if (local_normal.squaredNorm() > 0.0) local_normal.normalize();
    }
    out.normal[k] = R[bi] * local_normal;
    const Vec<D> r = R[bi] * local;
    out.pos[k] = b.motion.x + r;
    if constexpr (D == 2) {
      // Rigid motion of the frame plus the deformation seen from it (with its Coriolis term).
      const Vec<D> w = R[bi] * local_vel, aw = R[bi] * local_acc;
      out.wall_vel[k] = b.motion.v + cross_z(b.motion.omega, r) + w;
      out.wall_acc[k] = b.motion.a + cross_z(b.motion.omega_dot, r) - b.motion.omega * b.motion.omega * r +
                        2.0 * cross_z(b.motion.omega, w) + aw;
    } else {
      // v + ω × r, a + ω̇ × r + ω × (ω × r) (world-frame ω, ω̇).
      const Vec<3> w = b.motion.omega_vec.cross(r);
      out.wall_vel[k] = b.motion.v + w;
      out.wall_acc[k] = b.motion.a + b.motion.omega_dot_vec.cross(r) + b.motion.omega_vec.cross(w);
    }
  }
}

namespace {
/// Each body ghost's reaction to its fluid neighbours' momentum terms (pressure, viscous).
template <int D, class Viscosity>
void ghost_pair_forces(const BodyForcesIn<D>& in, std::span<const RigidBody<D>> bodies, VecField<D>& fp,
                       VecField<D>& fv) {
  const auto& par = in.par;
  const auto& kernel = par.kernel;
  const double pb = par.background_pressure;
  const std::size_t ng = in.owner.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < ng; ++k) {
    if (in.owner[k] >= 0) continue;
    const double gauge = bodies[static_cast<std::size_t>(-in.owner[k] - 1)].silhouette.empty() ? 0.0 : pb;
    Vec<D> press = Vec<D>::Zero(), visc = Vec<D>::Zero();
    auto pair = [&](std::uint32_t i, const Vec<D>& r_ki, double r2) {
      // The pair as fluid_rates sees it: r_ik = −r_ki, ∇_iW_ik V_k = F V_k r_ik; the force on
      // fluid particle i is m_i a_i = V_i ρ_i a_i = −V_i (Σ press) + K μ V_i (Σ visc).
      const Vec<D> rik = -r_ki;
      const Vec<D> gradW_V = (kernel.grad_factor(std::sqrt(r2)) * in.ghost_volume) * rik;
      Vec<D> pp = Vec<D>::Zero(), pv = Vec<D>::Zero();
      // A one-sided body's loads from gauge pressures: a uniform background pressure p_b
      // exerts no force on a closed body (∮ p_b n dS = 0), and on the symmetric lattice of
      // fluid and ghosts the discrete 2 p_b Σ ∇W V vanishes too, but not where the visibility
      // rule changes what each particle sees (one-sided ghosts, a transparent tip).
      add_ghost_momentum<D, Viscosity>(in.p[i] - gauge, in.vel[i], in.ghost_p[k] - gauge, in.visc_vel[k], in.no_slip[k],
                                       gradW_V, rik, r2, pp, pv);
      press += -in.vol[i] * pp;
      visc += (par.K_mu * in.vol[i]) * pv;
    };
    // The ghost's own list where the visibility rule hides some of its pairs (the fluid's
    // sums saw the same pairs), else the cell scan.
    if (in.fluid_grid.ghost_list.hidden.empty())
      in.fluid_grid.for_each_neighbor(in.pos, in.ghost_pos[k], pair);
    else
      in.fluid_grid.for_each_neighbor_of_ghost(k, in.pos, in.ghost_pos[k], pair);
    fp[k] = -press;  // the reaction on the body
    fv[k] = -visc;
  }
}
}  // namespace

template <int D>
void body_forces(const BodyForcesIn<D>& in, std::span<RigidBody<D>> bodies) {
  if (bodies.empty()) return;
  const std::size_t ng = in.owner.size();
  VecField<D> fp(ng, Vec<D>::Zero()), fv(ng, Vec<D>::Zero());
  if (in.par.morris_viscosity)
    ghost_pair_forces<D, MorrisViscosity>(in, bodies, fp, fv);
  else
    ghost_pair_forces<D, MonaghanClearyViscosity>(in, bodies, fp, fv);
  for (auto& b : bodies) {
    b.loads = {};
  }
  for (std::size_t k = 0; k < ng; ++k) {  // in ghost order: the same sums for any thread count
    if (in.owner[k] >= 0) continue;
    auto& b = bodies[static_cast<std::size_t>(-in.owner[k] - 1)];
    b.loads.pressure += fp[k];
    b.loads.viscous += fv[k];
    if constexpr (D == 2) {
      const Vec<D> r = in.ghost_pos[k] - b.motion.x;
      const Vec<D> fk = fp[k] + fv[k];
      b.loads.torque += r.x() * fk.y() - r.y() * fk.x();
      if (b.undulates()) {  // the deformation velocity: the ghost's less the frame's rigid motion
        const Vec<D> u_def = in.wall_vel[k] - b.motion.v - cross_z(b.motion.omega, r);
        b.loads.deformation_power -= fk.dot(u_def);
      }
    } else {
      b.loads.torque_vec += (in.ghost_pos[k] - b.motion.x).cross(fp[k] + fv[k]);
    }
  }
}

namespace {
/// A body's shape in its own frame at time t: its outline, an undulating one's vertices
/// carried by the bent midline.
template <int D>
Shape<D> present_outline(const RigidBody<D>& b, double t) {
  if constexpr (D == 2) {
    if (b.undulates())
      return Shape<D>::make_polygon(bend_points(Midline(b.deformation->wave, t), b.leading_edge, b.outline.vertices));
  }
  return b.outline;
}
}  // namespace

template <int D>
std::size_t keep_out_of_bodies(std::span<const RigidBody<D>> bodies, double t, std::span<Vec<D>> pos,
                               std::span<const std::uint8_t> move, double clearance) {
  std::size_t moved = 0;
  for (const auto& b : bodies) {
    const Shape<D> shape = present_outline(b, t);
    const Mat<D> R = rotation(b.motion);
    const Mat<D> Rt = R.transpose();
    auto signed_distance = [&](const Vec<D>& r) {
      const double d = shape.distance_to_surface(r);
      return shape.contains(r) ? -d : d;
    };
    const double eps = 1e-3 * clearance;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
    for (std::size_t i = 0; i < pos.size(); ++i) {
      if (move[i] == 0) continue;
      Vec<D> r = Rt * (pos[i] - b.motion.x);
      if ((r.array() < shape.lo.array() - clearance).any() || (r.array() > shape.hi.array() + clearance).any())
        continue;
      double sd = signed_distance(r);
      if (sd >= clearance) continue;
      for (int it = 0; it < 4 && sd < clearance; ++it) {
        Vec<D> n;
        for (int a = 0; a < D; ++a) {
          Vec<D> e = Vec<D>::Zero();
          e[a] = eps;
          n[a] = signed_distance(r + e) - signed_distance(r - e);
        }
        if (!(n.norm() > 0.0)) break;  // on a ridge of the distance (a body's medial axis)
        r += (clearance - sd) * n / n.norm();
        sd = signed_distance(r);
      }
      pos[i] = b.motion.x + R * r;
      ++moved;
    }
  }
  return moved;
}

template <int D>
Leaks fluid_inside_bodies(std::span<const RigidBody<D>> bodies, std::span<const Vec<D>> fluid_pos, double t) {
  Leaks leaks;
  for (const auto& b : bodies) {
    const Shape<D> shape = present_outline(b, t);
    const Mat<D> Rt = rotation(b.motion).transpose();
    for (std::size_t i = 0; i < fluid_pos.size(); ++i) {  // serial: rare hits, deterministic order
      const Vec<D> r = Rt * (fluid_pos[i] - b.motion.x);
      if ((r.array() < shape.lo.array()).any() || (r.array() > shape.hi.array()).any() || !shape.contains(r)) continue;
      ++leaks.inside;
      const double depth = shape.distance_to_surface(r);
      if (depth > leaks.deepest) {
        leaks.deepest = depth;
        leaks.where = {r[0] - b.leading_edge[0], r[1] - b.leading_edge[1]};
      }
    }
  }
  return leaks;
}

#define DELTAPLUS_INSTANTIATE(D)                                                                    \
  template void place_body_ghosts<D>(std::span<const RigidBody<D>>, double, const BodyGhostsIn<D>&, \
                                     const BodyGhostsOut<D>&);                                      \
  template void body_forces<D>(const BodyForcesIn<D>&, std::span<RigidBody<D>>);                    \
  template Leaks fluid_inside_bodies<D>(std::span<const RigidBody<D>>, std::span<const Vec<D>>, double);        \
  template std::size_t keep_out_of_bodies<D>(std::span<const RigidBody<D>>, double, std::span<Vec<D>>,           \
                                             std::span<const std::uint8_t>, double);
DELTAPLUS_INSTANTIATE(2)
DELTAPLUS_INSTANTIATE(3)
#undef DELTAPLUS_INSTANTIATE

}  // namespace dp
