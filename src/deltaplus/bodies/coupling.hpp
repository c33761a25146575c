#pragma once
// The two-way coupling of bodies and fluid: body ghosts follow their body, and the fluid's
// force and torque on each body come from the ghost–fluid pair forces (Bouscasse, Colagrossi,
// Marrone & Antuono 2013, "ghost-fluid technique"; formulation.md "Force and torque").
#include "deltaplus/sim/state.hpp"

namespace dp {

/// Body ghosts at r = x_c + R(θ) r_body, with the rigid velocity v + ω × r' and acceleration
/// a + α × r' − ω² r' (r' = r − x_c) of their body (wall_vel, wall_acc).
template <int D>
void place_body_ghosts(State<D>& s);

/// F_{f→s} = −Σ_i Σ_g f_ig and T = −Σ_i Σ_g (r_g − r_c) × f_ig over fluid i and the body's
/// ghosts g, with f_ig = m_i × (the acceleration the fluid's momentum equation gives i
/// from g): exactly the reaction of what the fluid feels, so Newton's third law holds.
/// Needs the ghosts' pressures (update_ghosts) and the fluid's surface flags (TIC).
template <int D>
void body_forces(State<D>& s);

}  // namespace dp
