#pragma once
// The levels of a refined run (docs/theory.md, "Adaptive particle refinement"), stepped
// either in lockstep — one global Δt (the finest level's limits), each RK4 stage evaluated on
// every level, then the passive particles' fields interpolated from the other level's active
// ones — or each at its own Δt_k = Δt_0/2^k: level k takes one step, then level k + 1 two, its
// guard band interpolated in time between level k's two states, and level k's particles inside
// the finer zone, which meanwhile keep the finer level's rates of the step's start, take the
// finer level's fields when both are at the same time again. After a step of level 0 (every
// level at the same time) the mothers are split, the daughters beyond their band removed and
// every particle's active/passive state renewed (refinement/apr.hpp). Without refinement there
// is one level and a step is exactly Integrator::step.
#include <cstdint>
#include <vector>

#include "deltaplus/fluid/relaxation.hpp"
#include "deltaplus/model/refinement.hpp"
#include "deltaplus/model/state.hpp"
#include "deltaplus/refinement/apr.hpp"
#include "deltaplus/refinement/zones.hpp"
#include "deltaplus/time/integrator.hpp"

namespace dp {

/// What the refinement did in the last step, and where the particles are.
struct RefinementStats {
  std::vector<LevelCounts> counts;  ///< per level, after the step
  std::size_t splits = 0;           ///< mothers split in the last step
  std::size_t removed = 0;          ///< daughters removed in the last step
  InterpolationStats interpolation;  ///< the passive particles of the last stage, all levels
  std::size_t kept_off_walls = 0;     ///< passive particles moved off a wall or out of a body after the last step
};

template <int D>
class Levels {
 public:
  /// states[0] the coarsest level; the bodies on states[refinement.body_level].
  Levels(std::vector<State<D>> states, Refinement<D> refinement, const StepControl& control);

  /// Every level's initial rates, free surface and the passive particles' fields.
  void initialise();

  /// Level 0's Δt for the next step: the smallest stable Δt of the levels (each
  /// Integrator::stable_dt), with per-level Δt the smallest of 2^k times level k's.
  [[nodiscard]] double stable_dt() const;
  /// Level 0's Δt of the next step, and every other level's from it (level_dt).
  void set_dt(double dt);
  /// Level k's Δt when level 0 takes dt0: dt0/2^k with per-level Δt, else dt0.
  [[nodiscard]] double level_dt(int k, double dt0) const;
  /// Steps level k takes per step of level 0: 2^k with per-level Δt, else 1.
  [[nodiscard]] std::int64_t steps_per_step(int k) const;

  /// One step of level 0 and the steps of every other level that bring it to the same time
  /// (one in lockstep, 2^k with per-level Δt), with the interpolations between them. The guard
  /// may take it back (restart_step) before adapt() changes the particle sets.
  void step();
  /// Back to the start of the step that began at t_start, on every level.
  void restart_step(double t_start);
  /// After an accepted step: splits, removals, the active/passive state (refinement only).
  void adapt();

  /// The ids the next daughters of each level k ≥ 1 take (index k − 1): a checkpoint keeps them.
  [[nodiscard]] std::vector<std::int64_t> next_ids() const { return {next_id_.begin() + 1, next_id_.end()}; }
  /// After every level was loaded from a checkpoint and its integrator restored: the next ids
  /// and the counts of the loaded particles.
  void resume(const std::vector<std::int64_t>& next_ids);

  /// A run resumed with other refinement zones than its checkpoint's, or more levels
  /// (deltaplus run --resume --force with zones changed or added): levels 0 … stored − 1 were
  /// loaded (their integrators not restored), the others are empty. Each level k ≥ 1, coarse
  /// to fine, is brought to its zones as a moving zone would be, at once: its particles
  /// beyond the removal band go; every level-(k−1) particle within the split band that has no
  /// daughters yet gets 2^D (a quarter of its mass each, exact); the new daughters are relaxed
  /// (relax_daughters) and take ρ and u from level k − 1 by the fit of the passive particles
  /// (interpolate_passive: exact for quadratic fields) instead of their mother's values. Then
  /// every level is initialised as at t = 0 (rates, free surface, active/passive state, the
  /// passive fields, Δt). The bodies (already on the body level) and their ghosts are placed at
  /// the loaded time. Returns the daughters made.
  std::size_t regrid_resumed(int stored, const std::vector<std::int64_t>& next_ids);

  [[nodiscard]] int count() const { return static_cast<int>(states_.size()); }
  [[nodiscard]] State<D>& level(int k) { return states_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const State<D>& level(int k) const { return states_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] Integrator<D>& integrator(int k) { return integrators_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const Integrator<D>& integrator(int k) const { return integrators_[static_cast<std::size_t>(k)]; }
  /// The level that holds the bodies (level 0 without refinement).
  [[nodiscard]] State<D>& body_state() { return level(refinement_.body_level); }
  [[nodiscard]] const State<D>& body_state() const { return level(refinement_.body_level); }
  [[nodiscard]] const Refinement<D>& refinement() const { return refinement_; }
  [[nodiscard]] const RefinementStats& stats() const { return stats_; }

  /// The finest level whose zones hold x (0 outside every zone): where a probe reads.
  [[nodiscard]] int finest_level_at(const Vec<D>& x) const;

  /// Level k's zones (k ≥ 1) at the present state.
  [[nodiscard]] ZoneDistance<D> zone_distance(int k) const;

 private:
  /// The passive particles' fields from the other levels' active particles: those an active
  /// particle reaches (codes 1 and 2) after every stage, all of them (codes 3 and 4 too) when
  /// `all` (the last stage).
  void interpolate(bool with_surface, bool all);
  void count_levels();
  /// The passive particles of the levels coarser than the bodies' out of the bodies and half
  /// their spacing off them (bodies/coupling.hpp, keep_out_of_bodies). Returns how many moved.
  std::size_t keep_passive_out_of_bodies();
  /// regrid_resumed: level k's new daughters (from `first` on) inside its zones, placed at the quarters of
  /// mothers that the flow and the shifting moved off their lattice (two daughters of
  /// neighbouring mothers can lie much nearer than Δx_k), relaxed to an even distribution
  /// (fluid/relaxation.hpp, no noise) among its other particles and ghosts, which stay put,
  /// as do daughters at a free surface. Unrelaxed they make a field of density noise that
  /// tears the flow within tens of steps (a Taylor–Green band: 12 % velocity error after 0.01 s).
  RelaxResult relax_daughters(int k, std::size_t first);
  /// Per-level Δt: one step of level k, then two of level k + 1 (recursively).
  void step_level(int k);

  /// A level at the start of its step (per-level Δt): the source of the next finer level's
  /// guard band in time, and (whole macro step) what restart_step goes back to.
  struct LevelStart {
    FluidParticles<D> fluid;
    CellGrid<D> grid;  ///< the cell ranges of fluid's order (no neighbour lists)
    std::vector<RigidBody<D>> bodies;
    double time = 0.0;
    std::int64_t step = 0;
  };

  std::vector<State<D>> states_;
  std::vector<Integrator<D>> integrators_;
  Refinement<D> refinement_;
  std::vector<std::int64_t> next_id_;
  RefinementStats stats_;
  std::vector<LevelStart> step_start_;   ///< per level: at the start of its last step (per-level Δt)
  std::vector<LevelStart> macro_start_;  ///< per level: at the start of level 0's step (per-level Δt)
};

}  // namespace dp
