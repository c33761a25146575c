#pragma once
// A run without its files: the state, the integrator and the instability guard. Tests drive
// it directly; run.cpp adds the output.
#include <string>

#include "deltaplus/case/case.hpp"
#include "deltaplus/model/state.hpp"
#include "deltaplus/sim/diagnostics.hpp"
#include "deltaplus/time/integrator.hpp"
#include "deltaplus/time/levels.hpp"

namespace dp {

/// The integrator's settings from a case.
StepControl step_control(const Case& c);

template <int D>
class Simulation {
 public:
  /// Builds the particles (throws CaseErrors) and evaluates the initial state.
  explicit Simulation(const Case& c);

  /// One time step (Δt chosen by the stability limits, never past `t_stop`). Returns an
  /// empty string, or what went wrong — the state is then back at the last good one.
  std::string advance(double t_stop);

  /// Advance to t_end; throws std::runtime_error if the run goes unstable.
  void run_until(double t_end);

  /// Level 0: the whole run without refinement, the coarsest level with it.
  [[nodiscard]] State<D>& state() { return levels_.level(0); }
  [[nodiscard]] const State<D>& state() const { return levels_.level(0); }
  [[nodiscard]] Integrator<D>& integrator() { return levels_.integrator(0); }
  /// Every level of a refined run (time/levels.hpp); one without refinement.
  [[nodiscard]] Levels<D>& levels() { return levels_; }
  [[nodiscard]] const Levels<D>& levels() const { return levels_; }
  /// The level that holds the bodies (level 0 without refinement).
  [[nodiscard]] State<D>& body_state() { return levels_.body_state(); }
  [[nodiscard]] const State<D>& body_state() const { return levels_.body_state(); }
  [[nodiscard]] const Case& config() const { return case_; }

 private:
  Case case_;
  Levels<D> levels_;
};

}  // namespace dp
