#include "deltaplus/time/levels.hpp"

#include <algorithm>

#include "deltaplus/bodies/coupling.hpp"
#include "deltaplus/core/rk4.hpp"
#include "deltaplus/fluid/relaxation.hpp"
#include "deltaplus/time/state_views.hpp"

namespace dp {

template <int D>
Levels<D>::Levels(std::vector<State<D>> states, Refinement<D> refinement, const StepControl& control)
    : states_(std::move(states)), refinement_(std::move(refinement)) {
  StepControl c = control;
  c.refined = refinement_.enabled();
  for (std::size_t k = 0; k < states_.size(); ++k) {
    // shifting.at_walls = "tangential" on the coarsest level only: a finer level's particles
    // are daughters, placed by their mothers (not on a lattice row off the wall), and a thin
    // film of them along a wall must be able to shift off it — with the tangential shift the
    // dam break refined at its far wall lost its film through the floor and the far wall at
    // the impact for every zone that began downstream of the falling column (docs/theory.md,
    // "Shifting at walls").
    StepControl level_control = c;
    if (k > 0) level_control.shift.tangential_at_walls = false;
    integrators_.emplace_back(level_control);
  }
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
    const double deep = k + 1 < L ? refinement_.bands[static_cast<std::size_t>(k)].deep : 0.0;
    stats_.counts[static_cast<std::size_t>(k)] = update_activity(level(k).fluid, own, guard, finer, deep);
  }
}

template <int D>
void Levels<D>::interpolate(bool with_surface, bool all) {
  const int L = count();
  stats_.interpolation = {};
  auto add = [&](const InterpolationStats& s) { stats_.interpolation.add(s); };
  for (int k = 0; k < L; ++k) integrator(k).refresh_grids(level(k), false);  // the sources' grids at their stage state
  ScopedTimer t(integrator(0).timers(), Stage::refinement);
  // Inside the finer zones from the finer level, finest first (its own sources are active).
  for (int k = L - 2; k >= 0; --k) {
    const auto& src = level(k + 1);
    add(interpolate_passive(level(k).fluid, from_finer_after_stage(all), src.fluid, src.fluid_grid, src.params.kernel,
                            false));
  }
  // In the band outside each zone from the level around it.
  for (int k = 1; k < L; ++k) {
    const auto& src = level(k - 1);
    add(interpolate_passive(level(k).fluid, from_coarser_after_stage(all), src.fluid, src.fluid_grid,
                            src.params.kernel, with_surface));
  }
}

template <int D>
void Levels<D>::initialise() {
  if (refinement_.enabled()) {
    count_levels();
    keep_passive_out_of_bodies();
  }
  for (int k = 0; k < count(); ++k) integrators_[static_cast<std::size_t>(k)].initialise(level(k));
  if (!refinement_.enabled()) return;
  interpolate(true, true);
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
std::int64_t Levels<D>::steps_per_step(int k) const {
  return refinement_.per_level_dt ? std::int64_t{1} << k : 1;
}

template <int D>
double Levels<D>::level_dt(int k, double dt0) const {
  return dt0 / static_cast<double>(steps_per_step(k));
}

template <int D>
double Levels<D>::stable_dt() const {
  double dt = integrator(0).stable_dt(level(0));
  for (int k = 1; k < count(); ++k)
    dt = std::min(dt, static_cast<double>(steps_per_step(k)) * integrator(k).stable_dt(level(k)));
  return dt;
}

template <int D>
void Levels<D>::set_dt(double dt) {
  for (int k = 0; k < count(); ++k) level(k).dt = level_dt(k, dt);
}

namespace {
/// A cell grid's cell ranges without its neighbour lists (a source of the interpolation).
template <int D>
void copy_cells(const CellGrid<D>& from, CellGrid<D>& to) {
  to.box = from.box;
  to.cell = from.cell;
  to.radius = from.radius;
  to.cell_size = from.cell_size;
  to.n = from.n;
  to.start = from.start;
}
}  // namespace

template <int D>
void Levels<D>::step_level(int k) {
  const int L = count();
  auto& s = level(k);
  auto& in = integrator(k);
  const bool surface = in.control().detect_surface;
  const double t0 = s.time, dt = s.dt;
  in.begin_step(s);
  if (k + 1 < L) {
    // The start of this step: the finer level's guard band interpolates in time from it.
    in.refresh_grids(s, false);
    auto& start = step_start_[static_cast<std::size_t>(k)];
    start.fluid = s.fluid;
    copy_cells(s.fluid_grid, start.grid);
    start.time = t0;
    if (k == 0) {  // level 0's step start is the macro step's (restart_step)
      start.bodies = s.bodies;
      start.step = s.step;
    }
    // The particles inside the finer zone keep the finer level's rates (and take its fields)
    // of this instant: the finer level is still here.
    auto& fine = level(k + 1);
    integrator(k + 1).refresh_grids(fine, false);
    // None where no finer particle with fields is in reach.
    FluidRates<D> rates{ScalarField(s.fluid.size(), 0.0), VecField<D>(s.fluid.size(), Vec<D>::Zero())};
    ScopedTimer t(integrator(0).timers(), Stage::refinement);
    stats_.interpolation.add(interpolate_passive<D>(s.fluid, from_finer_after_stage(false), fine.fluid,
                                                    fine.fluid_grid, fine.params.kernel, false, nullptr, &rates));
    in.hold_rates_from_finer(s, std::move(rates));
  }
  for (int stage = 0; stage < 4; ++stage) {
    in.run_stage(s, stage);
    if (k == 0) continue;
    // The guard band from level k − 1, linear in time between its step's start and end.
    const auto& coarse = level(k - 1);
    const auto& start = step_start_[static_cast<std::size_t>(k - 1)];
    const double t_next = t0 + (stage < 3 ? rk4::c[stage + 1] : 1.0) * dt;
    const InterpolationInTime<D> in_time{{&start.fluid, &start.grid}, (t_next - start.time) / coarse.dt};
    ScopedTimer t(integrator(0).timers(), Stage::refinement);
    stats_.interpolation.add(interpolate_passive<D>(s.fluid, from_coarser_after_stage(stage == 3), coarse.fluid,
                                                    coarse.fluid_grid,
                                                    coarse.params.kernel, surface && stage == 3, &in_time));
  }
  in.end_stages(s);
  in.surface_and_shift(s);
  if (k + 1 == L) return;
  // Two steps of the finer level over this one's, then its fields inside its zone.
  in.refresh_grids(s, false);  // the finer level's source
  step_level(k + 1);
  step_level(k + 1);
  auto& fine = level(k + 1);
  fine.time = s.time;  // t + Δt/2 + Δt/2 may differ from t + Δt by a rounding
  integrator(k + 1).refresh_grids(fine, false);
  ScopedTimer t(integrator(0).timers(), Stage::refinement);
  stats_.interpolation.add(
      interpolate_passive<D>(s.fluid, from_finer_codes, fine.fluid, fine.fluid_grid, fine.params.kernel, false));
}

template <int D>
void Levels<D>::step() {
  if (!refinement_.enabled()) {
    integrator(0).step(level(0));
    return;
  }
  const int L = count();
  if (refinement_.per_level_dt) {
    step_start_.resize(static_cast<std::size_t>(L));
    macro_start_.resize(static_cast<std::size_t>(L));
    for (int k = 1; k < L; ++k) {  // what restart_step goes back to (level 0's: its step start)
      auto& m = macro_start_[static_cast<std::size_t>(k)];
      m.fluid = level(k).fluid;
      m.bodies = level(k).bodies;
      m.time = level(k).time;
      m.step = level(k).step;
    }
    stats_.interpolation = {};
    step_level(0);
    return;
  }
  const bool surface = integrator(0).control().detect_surface;
  for (int k = 0; k < L; ++k) integrator(k).begin_step(level(k));
  for (int stage = 0; stage < 4; ++stage) {
    for (int k = 0; k < L; ++k) integrator(k).run_stage(level(k), stage);
    interpolate(surface && stage == 3, stage == 3);
  }
  for (int k = 0; k < L; ++k) integrator(k).end_stages(level(k));
  for (int k = 0; k < L; ++k) integrator(k).surface_and_shift(level(k));
}

template <int D>
void Levels<D>::restart_step(double t_start) {
  if (!refinement_.enabled() || !refinement_.per_level_dt) {
    for (int k = 0; k < count(); ++k) integrator(k).restart_step(level(k), t_start);
    return;
  }
  // Per-level Δt: the finer levels took several steps; each goes back to its copy.
  for (int k = 0; k < count(); ++k) {
    const auto& m = k == 0 ? step_start_[0] : macro_start_[static_cast<std::size_t>(k)];
    auto& s = level(k);
    s.fluid = m.fluid;
    s.bodies = m.bodies;
    s.time = t_start;
    s.step = m.step;
    integrator(k).particles_changed(s);
    integrator(k).evaluate(s);
  }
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
      stats_.kept_off_walls += keep_passive_off_walls(fine.fluid, fine.ghosts, fine.ghost_grid, born);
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
    // Passive particles follow another level's velocity and feel no wall: off the walls.
    ScopedTimer t(integrator(0).timers(), Stage::refinement);
    stats_.kept_off_walls += keep_passive_off_walls(s.fluid, s.ghosts, s.ghost_grid, 0);
  }
  ScopedTimer t(integrator(0).timers(), Stage::refinement);
  stats_.kept_off_walls += keep_passive_out_of_bodies();
}

template <int D>
std::size_t Levels<D>::keep_passive_out_of_bodies() {
  const auto& bs = body_state();
  std::size_t moved = 0;
  for (int k = 0; k < refinement_.body_level; ++k) {
    auto& f = level(k).fluid;
    moved += keep_out_of_bodies<D>(bs.bodies, bs.time, f.pos, f.passive, 0.5 * f.spacing);
  }
  return moved;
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
      n.from_finer += code == Passive::from_finer || code == Passive::from_finer_deep;
    }
  }
}

template <int D>
RelaxResult Levels<D>::relax_daughters(int k, std::size_t first) {
  auto& fine = level(k);
  auto& f = fine.fluid;
  const ZoneDistance<D> phi = zone_distance(k);
  const double dx = f.spacing;
  std::vector<std::size_t> moving;
  VecField<D> pos, fixed = fine.ghosts.pos;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i >= first && phi(f.pos[i]) < 0.0 && f.surface[i] == static_cast<std::uint8_t>(SurfaceKind::interior)) {
      moving.push_back(i);
      pos.push_back(f.pos[i]);
    } else {
      fixed.push_back(f.pos[i]);
    }
  }
  // Inside the zone, and no nearer a ghost than half a spacing (out of walls and bodies).
  auto allowed = [&](const Vec<D>& x) {
    if (!(phi(x) < 0.0)) return false;
    bool clear = true;
    fine.ghost_grid.for_each_within(fine.ghosts.pos, x, 0.25 * dx * dx,
                                    [&](std::uint32_t, const Vec<D>&, double) { clear = false; });
    return clear;
  };
  const RelaxSettings settings{0.0, defaults::relax_iterations, defaults::relax_tolerance, 0};
  const RelaxResult r = relax_particles<D>(pos, fixed, fine.domain, dx, fine.params.h, settings, allowed);
  for (std::size_t m = 0; m < moving.size(); ++m) f.pos[moving[m]] = pos[m];
  return r;
}

template <int D>
std::size_t Levels<D>::regrid_resumed(int stored, const std::vector<std::int64_t>& next_ids) {
  if (stored < 1 || stored > count()) throw std::logic_error("regrid_resumed: more levels loaded than the run has");
  for (std::size_t k = 0; k + 1 < static_cast<std::size_t>(stored) && k < next_ids.size(); ++k)
    next_id_[k + 1] = next_ids[k];
  const auto& s0 = level(0);
  for (int k = 1; k < count(); ++k) {
    auto& s = level(k);
    s.time = s0.time;
    s.step = s0.step * steps_per_step(k);
    s.dt_initial = s0.dt_initial;
  }
  place_body_ghosts(body_state());
  std::size_t made = 0;
  for (int k = 1; k < count(); ++k) {
    auto& coarse = level(k - 1);
    auto& fine = level(k);
    integrator(k - 1).refresh_grids(coarse, true);  // the daughters' sources
    integrator(k).refresh_grids(fine, false);       // its ghosts' grid (keep_passive_off_walls)
    if (k >= stored) {  // a level the checkpoint lacks: every particle a new daughter
      fine.fluid.resize(0);
      next_id_[static_cast<std::size_t>(k)] = 0;
      coarse.fluid.split.assign(coarse.fluid.size(), 0);
    }
    const ZoneDistance<D> phi = zone_distance(k);
    const auto& bands = refinement_.bands[static_cast<std::size_t>(k - 1)];
    remove_beyond_band(fine.fluid, phi, bands);
    const std::size_t born = fine.fluid.size();
    made += (std::size_t{1} << D) *
            split_mothers(coarse.fluid, fine.fluid, phi, bands, fine.domain, next_id_[static_cast<std::size_t>(k)]);
    keep_passive_off_walls(fine.fluid, fine.ghosts, fine.ghost_grid, born);
    relax_daughters(k, born);
    // The new daughters' mothers lie where level k − 1 was active (outside the checkpoint's
    // zones of level k, or there were none): the fit (and the band's passive particles').
    interpolate_passive(fine.fluid, from_coarser_codes, coarse.fluid,
                        coarse.fluid_grid, coarse.params.kernel, false);
    for (std::size_t i = born; i < fine.fluid.size(); ++i) fine.fluid.vol[i] = fine.fluid.mass[i] / fine.fluid.rho[i];
    // Active inside its zones, as sources of level k + 1's new daughters (finer zones not yet
    // taken into account: initialise() below sets every level's state).
    update_activity<D>(fine.fluid, &phi, bands.guard, nullptr, 0.0);
    // Sorted as a source by the next level's refresh_grids above, and every level by initialise().
  }
  initialise();
  return made;
}

template class Levels<2>;
template class Levels<3>;

}  // namespace dp
