#pragma once
// Whole-run quantities (energies, mass, momentum, extremes) and point probes.
#include <algorithm>
#include <string>
#include <vector>

#include "deltaplus/model/state.hpp"

namespace dp {

template <int D>
struct Diagnostics {
  double kinetic_energy = 0.0;    ///< Σ ½ m |u|²
  double potential_energy = 0.0;  ///< −Σ m g·r
  double total_mass = 0.0;        ///< Σ m
  double fluid_volume = 0.0;      ///< Σ m/ρ
  double max_speed = 0.0;
  double max_density_error = 0.0;  ///< max |ρ − ρ0|/ρ0
  Vec<D> momentum = Vec<D>::Zero();

  /// Another level's (a refined run: each level's sums are over its active particles).
  void add(const Diagnostics& o) {
    kinetic_energy += o.kinetic_energy;
    potential_energy += o.potential_energy;
    total_mass += o.total_mass;
    fluid_volume += o.fluid_volume;
    max_speed = std::max(max_speed, o.max_speed);
    max_density_error = std::max(max_density_error, o.max_density_error);
    momentum += o.momentum;
  }
};

/// Deterministic (thread-count independent) reductions over the fluid (its active particles:
/// a refined run's passive particles stand for fluid another level holds).
template <int D>
Diagnostics<D> compute_diagnostics(const State<D>& s);

/// Pressure at x by a Shepard interpolation over fluid neighbours only:
/// p(x) = Σ_j p_j W V_j / Σ_j W V_j; NaN where no fluid is within the kernel support.
template <int D>
double probe_pressure(const State<D>& s, const Vec<D>& x);

/// Velocity at x by the same Shepard interpolation over fluid neighbours (NaN: no fluid).
template <int D>
Vec<D> probe_velocity(const State<D>& s, const Vec<D>& x);

/// Free-surface elevation at the horizontal position `where` (D−1 coordinates, the last axis
/// is vertical): the highest point of the vertical line at which the fluid's kernel sum
/// Σ_j W V_j reaches ½. NaN where the line meets no fluid.
template <int D>
double gauge_elevation(const State<D>& s, const std::vector<double>& where);

/// What an unstable state looks like — how many particles are not finite, outside the domain
/// or off ρ0 by more than max_density_error, and the first few of them (id, position, what) —
/// or an empty string if the state is sound.
template <int D>
std::string check_sanity(const State<D>& s, double max_density_error);

/// Which kind of density error the guard saw, in a sentence for its message: a transient of the
/// weakly compressible model (|ρ − ρ0|/ρ0 within U/c0 + |g| H/c0², what an impact or the
/// hydrostatic column at the flow's speed U — the 16th fastest particle's — and the domain's
/// height H can ask of the equation of state: c0 is too low for this flow) or an instability
/// (beyond that).
template <int D>
std::string density_error_diagnosis(const State<D>& s);

}  // namespace dp
