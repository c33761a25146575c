#pragma once
// The δ+ particle shifting technique (Sun, Colagrossi, Marrone & Zhang 2017, CMAME 315:25;
// docs/theory.md, "Particle shifting").
#include <cstddef>
#include <cstdint>
#include <span>

#include "deltaplus/core/vec.hpp"
#include "deltaplus/model/params.hpp"
#include "deltaplus/model/stats.hpp"
#include "deltaplus/neighbors/pairs.hpp"

namespace dp {

/// What the shift reads, besides the positions its pairs carry.
template <int D>
struct ShiftIn {
  const FluidParams<D>& par;
  FluidPairs<D> pairs;
  std::span<const double> mass, vol;
  std::span<const double> lambda;         ///< free-surface detection
  std::span<const std::uint8_t> surface;  ///< SurfaceKind
  std::span<const Vec<D>> normal;         ///< the detection's normal (fallback direction)
  std::span<const std::uint8_t> kind;     ///< ParticleKind (empty: all fluid)
  std::span<const double> ghost_rho;
  double ghost_volume = 0.0;
  double dt = 0.0;     ///< the step just taken
  double u_max = 0.0;  ///< the largest fluid speed
  std::span<const std::uint8_t> passive;  ///< refinement: passive particles are not shifted (empty: none)
};

/// What the shift writes: the positions it moves, the densities (density_update only), the
/// shift δr̂ applied and the λ-gradient normal it projected on (0 where none).
template <int D>
struct ShiftOut {
  std::span<Vec<D>> pos;
  std::span<double> rho;
  std::span<Vec<D>> shift, shift_normal;
};

/// δr_i = −(Δt U_max / (2Δx)) (2h)² Σ_j [1 + R (W_ij / W(Δx))^n] ∇_iW_ij m_j / (ρ_i + ρ_j)
/// (Sun2017Shift) over fluid and ghost neighbours; in the free-surface region δr̂ = 0 where
/// λ < λ_t and (I − n⊗n) δr with n from ⟨∇λ⟩_i = Σ_j (λ_j − λ_i) L_i ∇_iW_ij V_j elsewhere
/// (Sun et al. 2017, §3.1); the full δr inside. At the wall contact line (a region particle
/// with a ghost and a surface particle within 2Δx) δr̂ is also normal to the wall normal's
/// part m ⊥ n: δr̂ = 0 in 2D. Moves the positions by δr̂. `pos` is what in.pairs carries:
/// every δr̂ is computed before any particle moves.
template <int D>
ShiftStats apply_shifting(const ShiftIn<D>& in, const ShiftParams& p, const ShiftOut<D>& out);

}  // namespace dp
