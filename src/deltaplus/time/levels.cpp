#include "deltaplus/time/levels.hpp"

#include <algorithm>

#include "deltaplus/time/state_views.hpp"

namespace dp {

template <int D>
Levels<D>::Levels(std::vector<State<D>> states, Refinement<D> refinement, const StepControl& control)
    : states_(std::move(states)), refinement_(std::move(refinement)) {
  StepControl c = control;
  c.refined = refinement_.enabled();
  for (std::size_t k = 0; k < states_.size(); ++k) integrators_.emplace_back(c);
  for (const auto& s : states_) {
    std::int64_t next = 0;
    for (const auto id : s.fluid.id) next = std::max(next, id + 1);
    next_id_.push_back(next);
  }
}

template <int D>
ZoneDistance<D> Levels<D>::zone_distance(int k) const {
  const auto& b = refinement_.bands[static_cast<std::size_t>(k - 1)];
  const auto& bs = body_state();
  return ZoneDistance<D>(refinement_, k, bs.bodies, bs.time, b.unsplit + level(k - 1).fluid.spacing);
}

template <int D>
int Levels<D>::finest_level_at(const Vec<D>& x) const {
  for (int k = count() - 1; k >= 1; --k)
    if (zone_distance(k)(x) < 0.0) return k;
  return 0;
}

template <int D>
void Levels<D>::count_levels() {
  const int L = count();
  std::vector<ZoneDistance<D>> phi;
  for (int k = 1; k < L; ++k) phi.push_back(zone_distance(k));
  stats_.counts.assign(static_cast<std::size_t>(L), {});
  for (int k = 0; k < L; ++k) {
    const ZoneDistance<D>* own = k >= 1 ? &phi[static_cast<std::size_t>(k - 1)] : nullptr;
    const ZoneDistance<D>* finer = k + 1 < L ? &phi[static_cast<std::size_t>(k)] : nullptr;
    const double guard = k >= 1 ? refinement_.bands[static_cast<std::size_t>(k - 1)].guard : 0.0;
    stats_.counts[static_cast<std::size_t>(k)] = update_activity(level(k).fluid, own, guard, finer);
  }
}

template <int D>
void Levels<D>::interpolate(bool with_surface) {
  const int L = count();
  stats_.interpolation = {};
  auto add = [&](const InterpolationStats& s) {
    stats_.interpolation.interpolated += s.interpolated;
    stats_.interpolation.shepard += s.shepard;
    stats_.interpolation.orphans += s.orphans;
  };
  for (int k = 0; k < L; ++k) integrator(k).refresh_grids(level(k), false);  // the sources' grids at their stage state
  ScopedTimer t(integrator(0).timers(), Stage::refinement);
  // Inside the finer zones from the finer level, finest first (its own sources are active).
  for (int k = L - 2; k >= 0; --k) {
    const auto& src = level(k + 1);
    add(interpolate_passive(level(k).fluid, true, src.fluid, src.fluid_grid, src.params.kernel, false));
  }
  // In the band outside each zone from the level around it.
  for (int k = 1; k < L; ++k) {
    const auto& src = level(k - 1);
    add(interpolate_passive(level(k).fluid, false, src.fluid, src.fluid_grid, src.params.kernel, with_surface));
  }
}

template <int D>
void Levels<D>::initialise() {
  if (refinement_.enabled()) count_levels();
  for (int k = 0; k < count(); ++k) integrators_[static_cast<std::size_t>(k)].initialise(level(k));
  if (!refinement_.enabled()) return;
  interpolate(true);
  // The detection again, with the passive particles' interpolated λ, and the rates with it.
  const auto& control = integrator(0).control();
  for (int k = 0; k < count(); ++k) {
    if (control.detect_surface) classify_free_surface(level(k), control.surface);
    integrator(k).evaluate(level(k));
  }
  set_dt(stable_dt());
  for (auto& s : states_) s.dt_initial = s.dt;
}

template <int D>
double Levels<D>::stable_dt() const {
  double dt = integrator(0).stable_dt(level(0));
  for (int k = 1; k < count(); ++k) dt = std::min(dt, integrator(k).stable_dt(level(k)));
  return dt;
}

template <int D>
void Levels<D>::set_dt(double dt) {
  for (auto& s : states_) s.dt = dt;
}

template <int D>
void Levels<D>::step() {
  if (!refinement_.enabled()) {
    integrator(0).step(level(0));
    return;
  }
  const int L = count();
  const bool surface = integrator(0).control().detect_surface;
  for (int k = 0; k < L; ++k) integrator(k).begin_step(level(k));
  for (int stage = 0; stage < 4; ++stage) {
    for (int k = 0; k < L; ++k) integrator(k).run_stage(level(k), stage);
    interpolate(surface && stage == 3);
  }
  for (int k = 0; k < L; ++k) integrator(k).end_stages(level(k));
  for (int k = 0; k < L; ++k) integrator(k).surface_and_shift(level(k));
}

template <int D>
void Levels<D>::restart_step(double t_start) {
  for (int k = 0; k < count(); ++k) integrator(k).restart_step(level(k), t_start);
}

template <int D>
void Levels<D>::adapt() {
  if (!refinement_.enabled()) return;
  const int L = count();
  std::vector<std::uint8_t> changed(static_cast<std::size_t>(L), 0);
  {
    ScopedTimer t(integrator(0).timers(), Stage::refinement);
    stats_.splits = stats_.removed = stats_.kept_off_walls = 0;
    for (int k = 1; k < L; ++k) {
      const ZoneDistance<D> phi = zone_distance(k);
      const auto& bands = refinement_.bands[static_cast<std::size_t>(k - 1)];
      auto& fine = level(k);
      const std::size_t born = fine.fluid.size();
      const std::size_t split =
          split_mothers(level(k - 1).fluid, fine.fluid, phi, bands, fine.domain, next_id_[static_cast<std::size_t>(k)]);
      // The new daughters off the walls (the ghosts are fixed: their grid holds).
      stats_.kept_off_walls += keep_passive_off_walls(fine.fluid, fine.ghosts, fine.ghost_grid, born, false);
      const std::size_t removed = remove_beyond_band(fine.fluid, phi, bands);
      stats_.splits += split;
      stats_.removed += removed;
      if (split + removed > 0) changed[static_cast<std::size_t>(k)] = 1;
    }
    count_levels();
  }
  for (int k = 0; k < L; ++k) {
    auto& s = level(k);
    if (changed[static_cast<std::size_t>(k)] != 0) integrator(k).particles_changed(s);  // timed as a sort
    // Inside a finer zone the passive particles follow the finer level's velocity: off the walls.
    ScopedTimer t(integrator(0).timers(), Stage::refinement);
    stats_.kept_off_walls += keep_passive_off_walls(s.fluid, s.ghosts, s.ghost_grid, 0, true);
  }
}

template <int D>
void Levels<D>::resume(const std::vector<std::int64_t>& next_ids) {
  for (std::size_t k = 0; k < next_ids.size() && k + 1 < next_id_.size(); ++k) next_id_[k + 1] = next_ids[k];
  stats_.counts.assign(states_.size(), {});
  for (std::size_t k = 0; k < states_.size(); ++k) {
    const auto& f = states_[k].fluid;
    auto& n = stats_.counts[k];
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto code = f.passive.empty() ? Passive::active : static_cast<Passive>(f.passive[i]);
      n.active += code == Passive::active;
      n.from_coarser += code == Passive::from_coarser || code == Passive::band_edge;
      n.from_finer += code == Passive::from_finer;
    }
  }
}

template class Levels<2>;
template class Levels<3>;

}  // namespace dp
