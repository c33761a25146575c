#include "deltaplus/sim/simulation.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>

#include "deltaplus/case/builder.hpp"

namespace dp {

StepControl step_control(const Case& c) {
  StepControl sc;
  sc.cfl = c.time.cfl;
  sc.dt_max = c.time.dt_max;
  sc.shifting = c.shifting.mode == ShiftingMode::deltaplus;
  sc.detect_surface = sc.shifting || c.physics.tic;
  sc.surface.lambda_surface = c.shifting.lambda_surface;
  sc.surface.lambda_interior = c.shifting.lambda_interior;
  sc.shift.R = c.shifting.R;
  sc.shift.n = c.shifting.n;
  sc.shift.lambda_tangential = c.shifting.lambda_tangential;
  sc.shift.max_shift = c.shifting.max_shift;
  sc.shift.density_update = c.shifting.density_update == DensityUpdate::divergence;
  sc.shift.pin_contact_line = c.shifting.pin_contact_line;
  sc.shift.tangential_at_walls = c.shifting.at_walls == ShiftAtWalls::tangential;
  return sc;
}

namespace {
template <int D>
Levels<D> make_levels(const Case& c) {
  LevelSet<D> set = build_levels<D>(c);
  return Levels<D>(std::move(set.states), std::move(set.refinement), step_control(c));
}
}  // namespace

template <int D>
Simulation<D>::Simulation(const Case& c) : case_(c), levels_(make_levels<D>(c)) {
  levels_.initialise();
}

template <int D>
std::string Simulation<D>::advance(double t_stop) {
  auto& s = levels_.level(0);
  if (!(t_stop > s.time))  // a negative or zero step would run the scheme backwards
    throw std::invalid_argument(
        fmt::format("advance: t_stop = {} s is not after the current time {} s", t_stop, s.time));
  s.dt = levels_.stable_dt();
  if (s.dt < case_.guard.min_dt_ratio * s.dt_initial)
    return fmt::format("the time step collapsed to {:.3g} s ({:.3g} of the initial {:.3g} s; guard.min_dt_ratio = {})",
                       s.dt, s.dt / s.dt_initial, s.dt_initial, case_.guard.min_dt_ratio);
  const double remaining = t_stop - s.time;
  // Land on t_stop exactly, without leaving a sliver of a step.
  if (remaining <= s.dt)
    s.dt = remaining;
  else if (remaining < 2.0 * s.dt)
    s.dt = 0.5 * remaining;
  levels_.set_dt(s.dt);
  const double t_before = s.time;
  levels_.step();
  for (int k = 0; k < levels_.count(); ++k) {
    std::string problem = check_sanity(levels_.level(k), case_.guard.max_density_error);
    if (problem.empty()) continue;
    levels_.restart_step(t_before);
    const std::string where = levels_.count() > 1 ? fmt::format(" (refinement level {})", k) : std::string();
    return fmt::format("unstable in the step from t = {:.6g} s (step {}){}: {}", t_before, s.step + 1, where, problem);
  }
  levels_.adapt();
  return {};
}

template <int D>
void Simulation<D>::run_until(double t_end) {
  while (state().time < t_end - 1e-12) {
    const std::string problem = advance(t_end);
    if (!problem.empty()) throw std::runtime_error(problem);
  }
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace dp
