// `deltaplus run` and `deltaplus check`: a Simulation plus everything it writes.
#include "deltaplus/sim/run.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "deltaplus/case/case_error.hpp"
#include "deltaplus/case/case_reader.hpp"
#include "deltaplus/core/parallel.hpp"
#include "deltaplus/fluid/vorticity.hpp"
#include "deltaplus/io/atomic_file.hpp"
#include "deltaplus/io/csv.hpp"
#include "deltaplus/io/pvd.hpp"
#include "deltaplus/io/snapshot.hpp"
#include "deltaplus/io/vtk.hpp"
#include "deltaplus/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace dp {
namespace {

double output_interval(const Case& c) { return c.time.output_interval > 0.0 ? c.time.output_interval : c.time.end / 50.0; }

template <int D>
std::int64_t estimate_steps(const Case& c, double dt) {
  return static_cast<std::int64_t>(std::ceil(c.time.end / dt));
}

/// Everything a run writes into its output folder.
template <int D>
class RunOutput {
 public:
  RunOutput(const Case& c, fs::path dir) : case_(c), dir_(std::move(dir)), pvd_(dir_ / "particles.pvd") {
    std::vector<std::string> cols = {"time", "step", "dt", "kinetic_energy", "potential_energy", "total_mass",
                                     "fluid_volume", "max_speed", "max_density_error"};
    for (int k = 0; k < D; ++k) cols.push_back(fmt::format("momentum_{}", "xyz"[k]));
    for (const char* extra : {"surface_fraction", "max_shift", "mean_shift", "shift_capped", "singular_L"}) cols.emplace_back(extra);
    diagnostics_ = std::make_unique<CsvSeries>(dir_ / "diagnostics.csv", cols);
    if (!c.probes.empty() || !c.gauges.empty()) {
      std::vector<std::string> pc = {"time"};
      for (const auto& p : c.probes) pc.push_back("p_" + p.name);
      for (const auto& g : c.gauges) pc.push_back("eta_" + g.name);
      probes_ = std::make_unique<CsvSeries>(dir_ / "probes.csv", pc);
    }
  }

  void write_frame(Simulation<D>& sim) {
    const auto& s = sim.state();
    if (case_.output.vtk) {
      const std::string name = fmt::format("particles_{:06d}.vtp", frame_);
      std::vector<VtkArray> extra;
      extra.push_back({"vorticity", 1, vorticity(s)});
      write_particles_vtp<D>(dir_ / name, s.fluid, case_.output.ghosts ? &s.ghosts : nullptr, s.time, extra);
      pvd_.add(s.time, name);
    }
    ++frame_;
    const auto d = compute_diagnostics(s);
    const auto& st = sim.integrator().stats();
    std::vector<double> row = {s.time, static_cast<double>(s.step), s.dt, d.kinetic_energy, d.potential_energy,
                               d.total_mass, d.fluid_volume, d.max_speed, d.max_density_error};
    for (int k = 0; k < D; ++k) row.push_back(d.momentum[k]);
    row.push_back(static_cast<double>(st.surface.surface) / static_cast<double>(s.fluid.size()));
    row.push_back(st.shift.max_shift);
    row.push_back(st.shift.mean_shift);
    row.push_back(static_cast<double>(st.shift.capped));
    row.push_back(static_cast<double>(st.singular_L));
    diagnostics_->row(row);
  }

  void write_probes(const State<D>& s) {
    if (!probes_) return;
    std::vector<double> row = {s.time};
    for (const auto& p : case_.probes) {
      Vec<D> x;
      for (int k = 0; k < D; ++k) x[k] = p.position.at(k);
      row.push_back(probe_pressure(s, x));
    }
    for (const auto& g : case_.gauges) row.push_back(gauge_elevation(s, g.position));
    probes_->row(row);
  }

  [[nodiscard]] int frames() const { return frame_; }

 private:
  const Case& case_;
  fs::path dir_;
  PvdSeries pvd_;
  std::unique_ptr<CsvSeries> diagnostics_, probes_;
  int frame_ = 0;
};

/// Create the output folder and make sure it can be written, before anything is written.
void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw CaseErrors({{"--out", 0, dir.string(), fmt::format("cannot create the output folder: {}", ec.message())}});
  const fs::path probe = dir / fmt::format(".deltaplus_write_test.{}", ::getpid());
  {
    std::ofstream t(probe);
    if (!t) throw CaseErrors({{"--out", 0, dir.string(), "the output folder is not writable"}});
  }
  fs::remove(probe, ec);
  // A previous run's frames would mix with this run's in a viewer: remove ours only.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("particles_", 0) == 0 && e.path().extension() == ".vtp") fs::remove(e.path(), ec);
  }
}

class Progress {
 public:
  Progress(bool enabled, double t_end) : enabled_(enabled && ::isatty(STDERR_FILENO)), t_end_(t_end) {}

  void update(double t, std::int64_t steps, bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double frac = std::min(1.0, t / t_end_);
    const double rate = elapsed > 0 ? static_cast<double>(steps) / elapsed : 0.0;
    const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "\r  t = %.4g / %.4g s  %5.1f%%  step %lld  %.1f steps/s  ETA %02d:%02d   ", t, t_end_, 100 * frac,
                 static_cast<long long>(steps), rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  double t_end_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

template <int D>
std::string particle_summary(const State<D>& s) {
  std::string walls;
  for (const auto& w : s.walls) walls += fmt::format("\n    wall {:<12} {:>8} ghosts  {}", w.name, w.ghosts, w.no_slip ? "no-slip" : "free-slip");
  return fmt::format("  fluid particles {:>9}\n  ghost particles {:>9}{}", s.fluid.size(), s.ghosts.size(), walls);
}

template <int D>
int run_case_d(const Case& c, const RunOptions& opts) {
  set_threads(opts.threads);
  Simulation<D> sim(c);  // geometry errors surface here, before anything is written
  const fs::path dir = opts.out_dir;
  prepare_output_dir(dir);
  write_file_atomic(dir / "case.toml", [&](std::ostream& o) { o << case_to_toml(c); });
  std::ofstream log(dir / "run.log");
  auto say = [&](const std::string& line) {
    log << line << '\n';
    log.flush();
    if (!opts.quiet) fmt::print("{}\n", line);
  };

  auto& s = sim.state();
  say(fmt::format("deltaplus {} — case '{}' ({}D) from {}", DELTAPLUS_VERSION, c.info.name, D, c.file));
  say(particle_summary(s));
  say(fmt::format("  dx = {:g}, h = {:g}, c0 = {:g}, rho0 = {:g}, nu = {:g}, alpha = {:g}, delta = {:g}, shifting = {}, TIC = {}",
                  c.resolution.dx, c.h(), c.physics.c0, c.physics.rho0, c.physics.nu, c.physics.alpha, c.physics.delta,
                  c.shifting.mode, c.physics.tic ? "on" : "off"));
  say(fmt::format("  initial dt = {:.4g} s, about {} steps to t = {:g} s, {} threads", s.dt, estimate_steps<D>(c, s.dt), c.time.end,
                  max_threads()));
  say(fmt::format("  output: {}", fs::absolute(dir).string()));

  RunOutput<D> out(c, dir);
  out.write_frame(sim);
  out.write_probes(s);
  const double interval = output_interval(c);
  double next_output = interval;
  double next_probe = c.time.probe_interval;
  Progress progress(!opts.quiet, c.time.end);
  const auto wall_start = std::chrono::steady_clock::now();
  int code = exit_ok;
  while (s.time < c.time.end - 1e-12) {
    const std::string problem = sim.advance(std::min(c.time.end, next_output));
    if (!problem.empty()) {
      progress.finish();
      out.write_frame(sim);
      fmt::print(stderr, "error: {}\n  the last good state (t = {:.6g} s) is in {}\n", problem, s.time, dir.string());
      log << "error: " << problem << '\n';
      code = exit_unstable;
      break;
    }
    if (s.time >= next_probe - 1e-12) {
      out.write_probes(s);
      next_probe = s.time + c.time.probe_interval;
    }
    if (s.time >= next_output - 1e-12 || s.time >= c.time.end - 1e-12) {
      ScopedTimer t(sim.integrator().timers(), Stage::output);
      out.write_frame(sim);
      next_output += interval;
    }
    progress.update(s.time, s.step);
  }
  progress.update(s.time, s.step, true);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  say(fmt::format("  {} steps in {:.2f} s wall clock ({:.1f} steps/s, {:.3g} particle-steps/s), {} frames", s.step, wall,
                  s.step / std::max(wall, 1e-9), s.step * static_cast<double>(s.fluid.size()) / std::max(wall, 1e-9), out.frames()));
  // Pairs within the support (2h) visited by every sweep of every stage (neighbour-list counters).
  const double pairs = static_cast<double>(sim.integrator().pairs_visited(s));
  say(fmt::format("  neighbour pairs visited: {:.4g} ({:.1f} per particle-step, {:.3g} pairs/s)", pairs,
                  pairs / std::max(1.0, s.step * static_cast<double>(s.fluid.size())), pairs / std::max(wall, 1e-9)));
  auto& timers = sim.integrator().timers();
  say("  time per stage:");
  for (int k = 0; k < static_cast<int>(Stage::count); ++k)
    say(fmt::format("    {:<28} {:9.3f} s  {:5.1f} %", stage_names[k], timers.seconds[k],
                    100.0 * timers.seconds[k] / std::max(timers.total(), 1e-12)));

  if (c.output.vtk && c.output.snapshots != "none") {
    std::string err;
    if (render_snapshots(dir, c.output.snapshot_field, c.output.snapshots, &err))
      say(fmt::format("  snapshots: {}", (fs::absolute(dir) / "snapshots").string()));
    else
      say(fmt::format("  no PNG snapshot: {}", err));
  }
  return code;
}

template <int D>
CheckReport check_case_d(const Case& c) {
  Simulation<D> sim(c);
  const auto& s = sim.state();
  CheckReport r;
  r.fluid_particles = s.fluid.size();
  r.ghost_particles = s.ghosts.size();
  r.h = c.h();
  r.dt = s.dt;
  r.steps = estimate_steps<D>(c, s.dt);
  r.text = fmt::format("case '{}' ({}D) from {}: OK\n{}\n  dx = {:g}, h = {:g} (h/dx = {:g}), kernel support 2h = {:g}\n"
                       "  initial dt = {:.4g} s (CFL {:g}), about {} steps to t = {:g} s, {} outputs",
                       c.info.name, D, c.file, particle_summary(s), c.resolution.dx, r.h, c.resolution.h_over_dx, 2 * r.h, r.dt,
                       c.time.cfl, r.steps, c.time.end, static_cast<long>(std::ceil(c.time.end / output_interval(c))));
  return r;
}

}  // namespace

CheckReport check_case(const Case& c) { return c.info.dimension == 3 ? check_case_d<3>(c) : check_case_d<2>(c); }

int run_case(const Case& c, const RunOptions& opts) {
  return c.info.dimension == 3 ? run_case_d<3>(c, opts) : run_case_d<2>(c, opts);
}

}  // namespace dp
