#pragma once
// Structure-of-arrays storage for fluid particles and for ghost (wall / body) particles: the
// physical fields of each particle and nothing else (the integrator keeps its RK4 scratch).
// Every per-particle array of a set is listed in its for_each_array(), so that a reorder
// (sorting by cell), a change of the particle count (gather) or a checkpoint can never forget
// one. Each array has one writer, named at the array.
//
// Per-particle mass (and, where a set needs them, further per-particle arrays such as a
// smoothing length or a resolution level) live here like any field: a set may gain and lose
// particles at every step through gather(), which keeps every array in step.
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "deltaplus/core/vec.hpp"

namespace dp {

/// Free-surface classification of a fluid particle (Marrone et al. 2010; docs/theory.md, "Free-surface detection").
enum class SurfaceKind : std::uint8_t {
  interior = 0,  ///< inside the fluid, away from any surface
  region = 1,    ///< within 2h of a free-surface particle
  surface = 2,   ///< on the free surface
};

/// What a particle of the fluid set is: fluid proper, or a buffer particle of an open
/// boundary (boundary/open_boundary.hpp). Buffer particles are neighbours like any fluid
/// particle but follow the boundary's rules instead of the SPH equations.
enum class ParticleKind : std::uint8_t {
  fluid = 0,
  inlet = 1,   ///< moves at the prescribed inflow velocity
  outlet = 2,  ///< downstream of the outlet plane, at the reference pressure
};

/// Whether particle i of a fluid set with these kinds is an open-boundary buffer particle
/// (inlet or outlet); an empty kind array: all fluid.
inline bool is_buffer(std::span<const std::uint8_t> kind, std::size_t i) { return !kind.empty() && kind[i] != 0; }

/// Whether particle i of a fluid set with this passive array is passive (refinement); empty:
/// none is.
inline bool is_passive(std::span<const std::uint8_t> passive, std::size_t i) {
  return !passive.empty() && passive[i] != 0;
}

/// for_each_array(f), mutable and const, and resize(n) of a set of per-particle arrays, from the
/// set's static each_array(set, f) that lists them.
template <class Set>
struct ArraySet {
  template <class F>
  void for_each_array(F&& f) {
    Set::each_array(static_cast<Set&>(*this), f);
  }
  template <class F>
  void for_each_array(F&& f) const {
    Set::each_array(static_cast<const Set&>(*this), f);
  }
  void resize(std::size_t n) {
    for_each_array([n](auto& a) { a.resize(n); });
  }
};

template <int D>
struct FluidParticles : ArraySet<FluidParticles<D>> {
  double spacing = 0.0;  ///< the lattice spacing Δx the particles were laid on

  VecField<D> pos, vel;  ///< the integrator (RK4 stages; the shift moves pos, the wrap keeps it in a period)
  ScalarField rho;       ///< the integrator (and the shift's density update)
  ScalarField p;         ///< update_pressure: the equation of state of rho
  /// m_i = ρ_i(0) Δx^D: constant in time; each lattice cell's mass at its initial density, so
  /// that the volumes V_i = m_i/ρ_i start equal to the lattice cell Δx^D (see docs/theory.md).
  ScalarField mass;
  ScalarField vol;               ///< V_i = m_i / ρ_i, refreshed with the pressure (update_pressure)
  std::vector<std::int64_t> id;  ///< stable identity across reorderings

  // Right-hand sides of the last evaluation (fluid_rates, then the open boundaries' rules).
  ScalarField drho;  ///< Dρ/Dt
  VecField<D> acc;   ///< Du/Dt

  // Free-surface detection (Marrone et al. 2010) and particle shifting (δ+, Sun et al. 2017).
  ScalarField lambda;                 ///< free-surface detection: smallest eigenvalue of L^{-1} (fluid + ghosts)
  std::vector<std::uint8_t> surface;  ///< free-surface detection: SurfaceKind
  VecField<D> normal;                 ///< free-surface detection: ñ = −L Σ ∇W V / |…| (0 where undefined)
  VecField<D> shift;                  ///< shifting: the last shift δr̂ applied
  VecField<D> shift_normal;           ///< shifting: the λ-gradient normal it projected on (0 where none)
  std::vector<std::uint8_t> kind;     ///< the open boundaries: ParticleKind (empty: all fluid)
  /// Adaptive particle refinement (refinement/apr.hpp; empty in an unrefined run): 1 for a
  /// passive particle — a neighbour like any other, its velocity and density interpolated from
  /// the active particles of the next level, moved with that velocity, never shifted — written
  /// by update_activity; and 1 for a particle whose daughters are on the next finer level
  /// (refine_levels).
  std::vector<std::uint8_t> passive, split;

  [[nodiscard]] bool is_buffer(std::size_t i) const { return dp::is_buffer(kind, i); }
  [[nodiscard]] bool is_passive(std::size_t i) const { return !passive.empty() && passive[i] != 0; }
  [[nodiscard]] std::size_t size() const { return pos.size(); }

  /// Every array, in a fixed order (ArraySet).
  template <class Self, class F>
  static void each_array(Self& s, F& f) {
    f(s.pos);
    f(s.vel);
    f(s.rho);
    f(s.p);
    f(s.mass);
    f(s.vol);
    f(s.id);
    f(s.drho);
    f(s.acc);
    f(s.lambda);
    f(s.surface);
    f(s.normal);
    f(s.shift);
    f(s.shift_normal);
    f(s.kind);
    f(s.passive);
    f(s.split);
  }
};

/// Ghost particles: fixed layers filling the kernel support behind walls and inside bodies
/// (Adami, Hu & Adams 2012). Each belongs to one wall (owner >= 0) or body (owner < 0,
/// body index = −owner − 1).
template <int D>
struct GhostParticles : ArraySet<GhostParticles<D>> {
  double volume = 0.0;  ///< V_g = Δx^D: ghosts sit, fixed, on the fluid lattice

  VecField<D> pos;       ///< place_body_ghosts (bodies' ghosts); fixed for walls
  VecField<D> wall_vel;  ///< velocity of the wall at the ghost (continuity term, no-slip): place_body_ghosts
  VecField<D> wall_acc;  ///< acceleration of the wall at the ghost (pressure extrapolation): place_body_ghosts
  ScalarField p, rho;    ///< extrapolated pressure and the matching density: update_ghosts
  VecField<D> visc_vel;  ///< u_g = 2u_w − ũ_g for the viscous term (no-slip): update_ghosts
  std::vector<std::uint8_t> no_slip;  ///< 1: viscous interaction with the fluid
  std::vector<std::int32_t> owner;    ///< wall index, or −(body+1)
  std::vector<std::int64_t> id;
  VecField<D> body_pos;  ///< position in the owning body's frame (bodies only)
  /// The outward normal of the body face a body ghost belongs to, in the body's frame (the
  /// builder; 0 for walls) and in the world at the body's present state (place_body_ghosts):
  /// the visibility rule sees a ghost only through that face (bodies/visibility.hpp).
  VecField<D> body_normal, normal;
  /// 1: a one-sided ghost that lies outside its body, beyond a thin part (the builder).
  std::vector<std::uint8_t> beyond;

  [[nodiscard]] std::size_t size() const { return pos.size(); }

  /// Every array, in a fixed order (ArraySet).
  template <class Self, class F>
  static void each_array(Self& s, F& f) {
    f(s.pos);
    f(s.wall_vel);
    f(s.wall_acc);
    f(s.p);
    f(s.rho);
    f(s.visc_vel);
    f(s.no_slip);
    f(s.owner);
    f(s.id);
    f(s.body_pos);
    f(s.body_normal);
    f(s.normal);
    f(s.beyond);
  }
};

/// The new arrays of a particle set of n particles: new particle k takes the old particle
/// source[k] (a reorder, a removal, a duplication: any of them, the count may change).
/// Arrays not in use (empty) stay empty.
template <class Set>
void gather(Set& set, std::size_t n, const std::vector<std::uint32_t>& source) {
  set.for_each_array([&](auto& a) {
    if (a.size() != n) return;
    auto tmp = a;
    a.resize(source.size());
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < source.size(); ++k) a[k] = tmp[source[k]];
  });
}

/// Append the particles of `more` to `set` (the levels of a refined run written as one point
/// set). An array in use in only one of them is padded with default values.
template <class Set>
void append(Set& set, const Set& more) {
  std::vector<const void*> arrays;
  more.for_each_array([&](const auto& a) { arrays.push_back(&a); });
  const std::size_t n = set.size(), m = more.size();
  std::size_t k = 0;
  set.for_each_array([&](auto& a) {
    using A = std::decay_t<decltype(a)>;
    const A& b = *static_cast<const A*>(arrays[k++]);
    if (a.empty() && b.empty()) return;
    a.resize(n);
    if (b.size() == m)
      a.insert(a.end(), b.begin(), b.end());
    else
      a.resize(n + m);
  });
}

/// Reorder every array of a particle set: new index k takes the old particle perm[k].
template <class Set>
void apply_permutation(Set& set, const std::vector<std::uint32_t>& perm) {
  gather(set, perm.size(), perm);
}

}  // namespace dp
