#pragma once
// Turns a validated Case into the initial State: fluid particles on the lattice inside the
// fluid blocks, ghost particles filling the kernel support inside the walls.
#include <vector>

#include "deltaplus/case/case.hpp"
#include "deltaplus/model/refinement.hpp"
#include "deltaplus/model/state.hpp"

namespace dp {

/// Throws CaseErrors for geometry problems: fluid outside the domain, fluid overlapping a
/// wall, a periodic length that is not a multiple of Δx, a case with no fluid particle.
template <int D>
State<D> build_state(const Case& c);

/// The levels of a run (model/refinement.hpp) and its refinement: without [[refinement]] one
/// level, build_state(c). With it level 0 is the case at resolution.dx and level k the case at
/// dx/2^k, holding the fluid within its zones' split band and the walls' ghosts near them; the
/// bodies are on the finest level only; every particle's active/passive state and the mothers'
/// split marks are set. Throws CaseErrors also for zones not nested deep enough in the zones
/// around them, a body too near the edge of the finest zones, a zone reaching an open boundary.
template <int D>
struct LevelSet {
  std::vector<State<D>> states;
  Refinement<D> refinement;
};
template <int D>
LevelSet<D> build_levels(const Case& c);

/// The fluid parameters of a case (kernel, EOS, viscosities, gravity).
template <int D>
FluidParams<D> make_params(const Case& c);

template <int D>
Vec<D> to_vec(const Vector& v, double fill = 0.0) {
  Vec<D> r = Vec<D>::Constant(fill);
  for (int k = 0; k < D && k < static_cast<int>(v.size()); ++k) r[k] = v[k];
  return r;
}

}  // namespace dp
