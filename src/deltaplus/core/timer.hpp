#pragma once
// Wall-clock timers per solver stage, reported in every run's log.
#include <array>
#include <chrono>
#include <string_view>

namespace dp {

enum class Stage : int {
  neighbors,
  ghosts,
  density_gradient,
  rates,
  bodies,
  integrate,
  free_surface,
  shifting,
  refinement,
  output,
  count
};

inline constexpr std::array<std::string_view, static_cast<int>(Stage::count)> stage_names = {
    "neighbour search + sort", "ghost extrapolation", "density gradient (L, ∇ρ)",
    "continuity + momentum",   "body forces",         "RK4 update",
    "free-surface detection",  "particle shifting",   "refinement transfers",
    "output"};

struct StageTimers {
  std::array<double, static_cast<int>(Stage::count)> seconds{};
  double& operator[](Stage s) { return seconds[static_cast<int>(s)]; }
  [[nodiscard]] double total() const {
    double t = 0.0;
    for (double s : seconds) t += s;
    return t;
  }
};

/// Adds the lifetime of the scope to one timer.
class ScopedTimer {
 public:
  ScopedTimer(StageTimers& t, Stage s) : slot_(t[s]), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& slot_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace dp
