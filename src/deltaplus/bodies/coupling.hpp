#pragma once
// The two-way coupling of bodies and fluid: body ghosts follow their body, and the fluid's
// force and torque on each body come from the ghost–fluid pair forces (Bouscasse, Colagrossi,
// Marrone & Antuono 2013, "ghost-fluid technique"; docs/theory.md "Force and torque").
#include <array>
#include <cstdint>
#include <span>

#include "deltaplus/model/body.hpp"
#include "deltaplus/model/params.hpp"
#include "deltaplus/neighbors/cell_grid.hpp"

namespace dp {

/// What placing the bodies' ghosts reads of the ghosts: their owner and their body-frame position.
template <int D>
struct BodyGhostsIn {
  std::span<const std::int32_t> owner;  ///< wall index, or −(body + 1)
  std::span<const Vec<D>> body_pos;
  std::span<const Vec<D>> body_normal;  ///< the face normal in the body frame (0: none)
};

template <int D>
struct BodyGhostsOut {
  std::span<Vec<D>> pos, wall_vel, wall_acc;
  std::span<Vec<D>> normal;  ///< the face normal in the world (turned and bent with the body)
};

/// Body ghosts at r = x_c + R r_body (R = R(θ) in 2D, R(q) in 3D; an undulating body's r_body
/// bent by its midline at time t), with the rigid velocity v + ω × r' and acceleration
/// a + ω̇ × r' + ω × (ω × r') (r' = r − x_c) of their body plus the deformation's, and their
/// face normal turned with the body (and, bent, carried by the map's inverse transpose).
template <int D>
void place_body_ghosts(std::span<const RigidBody<D>> bodies, double t, const BodyGhostsIn<D>& in,
                       const BodyGhostsOut<D>& out);

/// What the loads on the bodies read: the fluid and ghost fields of the fluid–ghost pairs.
template <int D>
struct BodyForcesIn {
  const FluidParams<D>& par;
  const CellGrid<D>& fluid_grid;
  const VecField<D>& pos;          ///< fluid (over fluid_grid)
  std::span<const Vec<D>> vel;     ///< fluid
  std::span<const double> p, vol;  ///< fluid
  std::span<const Vec<D>> ghost_pos, wall_vel, visc_vel;
  std::span<const double> ghost_p;
  std::span<const std::uint8_t> no_slip;
  std::span<const std::int32_t> owner;
  double ghost_volume = 0.0;
};

/// F_{f→s} = −Σ_i Σ_g f_ig and T = −Σ_i Σ_g (r_g − r_c) × f_ig (2D: `torque`, its z
/// component; 3D: `torque_vec`) over fluid i and the body's ghosts g, with f_ig = m_i × (the
/// acceleration the fluid's momentum equation gives i from g, fluid/pair_terms.hpp): exactly
/// the reaction of what the fluid feels — for a body seen from one side (bodies/visibility.hpp)
/// but for the background pressure p_b, which exerts no force on a closed body (docs/theory.md,
/// "Force and torque"). Writes each body's loads.
template <int D>
void body_forces(const BodyForcesIn<D>& in, std::span<RigidBody<D>> bodies);

/// The no-leak check: how many fluid particles lie inside a body's present shape (an
/// undulating body's outline bent by its midline at time t), and the deepest of them below the
/// surface. A body never holds fluid; a count above zero says fluid has crossed its surface.
struct Leaks {
  std::size_t inside = 0;
  double deepest = 0.0;
  std::array<double, 2> where{};  ///< the deepest one's chord coordinate and offset (body frame, from the leading edge)
};
template <int D>
Leaks fluid_inside_bodies(std::span<const RigidBody<D>> bodies, std::span<const Vec<D>> fluid_pos, double t);

/// A refined run's passive particles of a level coarser than the bodies' (time/levels.hpp):
/// that level has no body ghosts, and their shifting, which moves particles towards where
/// their level has fewer, carries them into the empty body (a cylinder's wake run to
/// t = 80 s put a level-0 particle 0.33 D inside it, whose interpolated density then tripped
/// the guard). Each particle i with move[i] != 0 inside a body's present shape or nearer its
/// surface than `clearance` is put at `clearance` from it along the outward normal (the
/// gradient of the signed distance, by central differences). Returns how many were moved.
template <int D>
std::size_t keep_out_of_bodies(std::span<const RigidBody<D>> bodies, double t, std::span<Vec<D>> pos,
                               std::span<const std::uint8_t> move, double clearance);

}  // namespace dp
