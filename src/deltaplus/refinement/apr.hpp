#pragma once
// The transfers between two levels of the overlapping adaptive particle refinement
// (model/refinement.hpp; docs/theory.md, "Adaptive particle refinement"): which particles are
// passive, the split of mothers into daughters, the removal of daughters that left the band,
// and the interpolation of the passive particles' fields from the other level.
#include <cstddef>
#include <cstdint>

#include "deltaplus/core/kernel.hpp"
#include "deltaplus/geometry/box.hpp"
#include "deltaplus/model/particles.hpp"
#include "deltaplus/model/refinement.hpp"
#include "deltaplus/neighbors/cell_grid.hpp"
#include "deltaplus/refinement/zones.hpp"

namespace dp {

/// How many particles of a level are active and passive (from the coarser level: in the guard
/// band or beyond it; from the finer one).
struct LevelCounts {
  std::size_t active = 0, from_coarser = 0, from_finer = 0;
};

/// FluidParticles::passive of every particle of level k: from_coarser where 0 ≤ φ_k < guard
/// and band_edge beyond (own: the level's zones, null on level 0), from_finer where φ_{k+1} < 0
/// and from_finer_deep where φ_{k+1} < −deep (finer: the next level's zones, null on the finest
/// level), active elsewhere.
template <int D>
LevelCounts update_activity(FluidParticles<D>& f, const ZoneDistance<D>* own, double guard,
                            const ZoneDistance<D>* finer, double deep);

/// Split (Barcarolo et al. 2014): every particle of `coarse` not yet split with φ_k < split gets
/// 2^D daughters in `fine`, at x ± Δx_{k−1}/4 on each axis (the centres of its cell's quarters —
/// the sites of level k's lattice), each of mass m/2^D, with the mother's velocity, density and
/// surface state, passive (from coarser); the mother is marked split and stays (it becomes
/// passive once inside Ω_k). A split mother with φ_k ≥ unsplit is unmarked. New ids from
/// next_id on. Returns the number of mothers split.
template <int D>
std::size_t split_mothers(FluidParticles<D>& coarse, FluidParticles<D>& fine, const ZoneDistance<D>& phi,
                          const RefinementBands& bands, const Box<D>& domain, std::int64_t& next_id);

/// The set-up's level k made to agree with the split marks of level k − 1: a level-k particle
/// belongs to the level-(k−1) particle nearest it (a split lays its daughters at its quarters,
/// within Δx_{k−1}/2 of it, so a mother's share is the nearest-mother cell) and is dropped if
/// that particle is not marked split (kept if none lies within 2Δx_{k−1}). The level is built on its own lattice (its walls and bodies at its spacing) a
/// coarse cell beyond the split band; where the coarser particles are off their lattice (a
/// relaxed arrangement) a mother outside the band whose lattice cell lay inside it would
/// otherwise split later on top of the daughters already there, doubling the fluid (a
/// stream carried them into the zone as a density pulse of 0.78 %), and one inside whose cell
/// lay outside would leave a hole. On the lattice the nearest mother is the one whose cell
/// holds the particle: nothing changes. Returns how many were dropped.
template <int D>
std::size_t keep_daughters_of_split_mothers(FluidParticles<D>& fine, const FluidParticles<D>& coarse,
                                            const Box<D>& domain);

/// Removes the particles of level k with φ_k ≥ remove (left the band). Returns how many.
template <int D>
std::size_t remove_beyond_band(FluidParticles<D>& fine, const ZoneDistance<D>& phi, const RefinementBands& bands);

/// Passive particles feel no wall: moving with the velocity of another level, and placed as
/// daughters at the quarters of a mother that may lie nearer a wall than Δx_{k−1}/2 (a surge's
/// tip rides along a floor), they can come nearer a wall than a fluid particle would, and go
/// through it once active. Each passive particle from `first` on nearer a ghost than 0.8 Δx (on the lattice the first fluid row lies Δx
/// from the first ghost row, at a corner too) is moved away from that ghost in steps of Δx/8
/// until none is. Returns how many were moved.
template <int D>
std::size_t keep_passive_off_walls(FluidParticles<D>& f, const GhostParticles<D>& ghosts,
                                   const CellGrid<D>& ghost_grid, std::size_t first);

/// Dρ/Dt and Du/Dt of a set of particles (interpolate_passive's optional output).
template <int D>
struct FluidRates {
  ScalarField drho;
  VecField<D> acc;
};

struct InterpolationStats {
  std::size_t interpolated = 0;  ///< by the first-order (linear-exact) moving least squares
  std::size_t shepard = 0;       ///< by the Shepard fallback (too few or one-sided sources)
  std::size_t orphans = 0;       ///< no active source within the support: fields kept
  void add(const InterpolationStats& o) {
    interpolated += o.interpolated;
    shepard += o.shepard;
    orphans += o.orphans;
  }
};

/// A level as the source of the interpolation: its particles (the active ones are used) over
/// a cell grid of their positions.
template <int D>
struct InterpolationSource {
  const FluidParticles<D>* fluid = nullptr;
  const CellGrid<D>* grid = nullptr;
};

/// Per-level Δt (time/levels.hpp): the source level's state at the start of its step, and where
/// the target's time lies in that step, θ = (t − t_start)/Δt_source ∈ [0, 1]: the fields are
/// (1 − θ) f(earlier) + θ f(source), linear in time between the source's two states.
template <int D>
struct InterpolationInTime {
  InterpolationSource<D> earlier;
  double theta = 1.0;
};

/// The passive particles of `target` whose code is in `codes` take ρ and u from the active
/// particles of `source` (over `source_grid`, with the source level's kernel; from a finer
/// level also from its particles of codes 2 and 4, which hold the fields of a level finer
/// still where they lie — interpolate the finest level first): the moving least
/// squares φ(x) = a_0 of Σ_j V_j W_j c_j c_jᵀ a = Σ_j V_j W_j c_j φ_j with the quadratic basis
/// c_j = (1, r_j, r_j ⊗ r_j), r_j = (x_j − x)/h — exact for quadratic fields: a linear fit
/// (first order) leaves the field's curvature times the kernel's second moment, and the
/// viscous and pressure terms of the active particles
/// beside the band amplify such a jump by 1/Δx² — falling back to the linear basis, then to
/// Shepard's Σ φ_j V_j W_j / Σ V_j W_j, where the moment matrix is near singular (a free
/// surface, a wall, few sources). with_surface:
/// λ and the normal too (Shepard; the normal renormalised), the detection's inputs of particles
/// whose own support is cut by the edge of their band. in_time: blended with the source's
/// earlier state (per-level Δt). rates (size of target, or null): the source's Dρ/Dt and Du/Dt
/// fitted the same way, written for the particles interpolated (the others' left).
template <int D>
InterpolationStats interpolate_passive(FluidParticles<D>& target, PassiveSet codes, const FluidParticles<D>& source,
                                       const CellGrid<D>& source_grid, const WendlandC2<D>& source_kernel,
                                       bool with_surface, const InterpolationInTime<D>* in_time = nullptr,
                                       FluidRates<D>* rates = nullptr);

}  // namespace dp
