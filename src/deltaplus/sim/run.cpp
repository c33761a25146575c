// `deltaplus run` and `deltaplus check`: a Simulation plus everything it writes.
#include "deltaplus/sim/run.hpp"

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string_view>

#include "deltaplus/bodies/coupling.hpp"
#include "deltaplus/case/case_error.hpp"
#include "deltaplus/case/case_reader.hpp"
#include "deltaplus/core/parallel.hpp"
#include "deltaplus/fluid/vorticity.hpp"
#include "deltaplus/io/atomic_file.hpp"
#include "deltaplus/io/checkpoint.hpp"
#include "deltaplus/io/csv.hpp"
#include "deltaplus/io/pvd.hpp"
#include "deltaplus/io/snapshot.hpp"
#include "deltaplus/io/vtk.hpp"
#include "deltaplus/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace dp {
namespace {

double output_interval(const Case& c) {
  return c.time.output_interval > 0.0 ? c.time.output_interval : c.time.end / 50.0;
}

template <int D>
std::int64_t estimate_steps(const Case& c, double dt) {
  return static_cast<std::int64_t>(std::ceil(c.time.end / dt));
}

/// bodies.csv's columns per body (each prefixed by the body's name); docs/cases.md.
template <int D>
std::vector<const char*> body_columns() {
  if constexpr (D == 2)
    return {"x", "y", "theta", "u", "v", "omega", "Fx", "Fy", "Fpx", "Fpy", "Fvx", "Fvy", "torque", "power"};
  else
    return {"x",  "y",  "z",  "u",   "v",   "w",   "qw",  "qx",  "qy",  "qz", "omega_x", "omega_y", "omega_z",
            "Fx", "Fy", "Fz", "Fpx", "Fpy", "Fpz", "Fvx", "Fvy", "Fvz", "Tx", "Ty",      "Tz",      "power"};
}

/// Everything a run writes into its output folder. Resumed (cursor given), it continues the
/// series of the run it resumes: CSV rows and frames after the checkpoint's time are dropped.
template <int D>
class RunOutput {
 public:
  RunOutput(const Case& c, fs::path dir, const Simulation<D>& sim, const RunCursor* resume)
      : case_(c), dir_(std::move(dir)), pvd_(dir_ / "particles.pvd") {
    const auto& s = sim.body_state();  // its time is every level's
    const bool resuming = resume != nullptr;
    std::vector<std::string> cols = {"time",       "step",         "dt",        "kinetic_energy",   "potential_energy",
                                     "total_mass", "fluid_volume", "max_speed", "max_density_error"};
    for (int k = 0; k < D; ++k) cols.push_back(fmt::format("momentum_{}", "xyz"[k]));
    for (const char* extra : {"surface_fraction", "max_shift", "mean_shift", "shift_capped", "singular_L"})
      cols.emplace_back(extra);
    if (!s.bodies.empty())  // the no-leak check
      for (const char* extra : {"fluid_in_bodies", "deepest_in_body"}) cols.emplace_back(extra);
    diagnostics_ = std::make_unique<CsvSeries>(dir_ / "diagnostics.csv", cols, resuming, s.time);
    if (!c.probes.empty() || !c.gauges.empty()) {
      std::vector<std::string> pc = {"time"};
      for (const auto& p : c.probes) pc.push_back("p_" + p.name);
      for (const auto& g : c.gauges) pc.push_back("eta_" + g.name);
      probes_ = std::make_unique<CsvSeries>(dir_ / "probes.csv", pc, resuming, s.time);
    }
    if (!s.bodies.empty()) {
      std::vector<std::string> bc = {"time"};
      for (std::size_t k = 0; k < s.bodies.size(); ++k) {
        for (const char* q : body_columns<D>()) bc.push_back(s.bodies[k].name + "_" + q);
        if (c.bodies[k].reference_speed > 0.0)
          for (const char* q : {"CD", "CL", "CDp", "CLp", "CDv", "CLv"}) bc.push_back(s.bodies[k].name + "_" + q);
      }
      bodies_ = std::make_unique<CsvSeries>(dir_ / "bodies.csv", bc, resuming, s.time);
    }
    if (resuming) {
      frame_ = static_cast<int>(resume->frame);
      if (c.output.vtk) {
        pvd_.load_existing();
        pvd_.truncate_after(s.time);
        if (!pvd_.entries().empty()) last_frame_time_ = pvd_.entries().back().time;
      }
    }
  }

  void write_frame(Simulation<D>& sim) {
    const auto& s = sim.state();
    if (case_.output.vtk) {
      const std::string name = fmt::format("particles_{:06d}.vtp", frame_);
      const auto& levels = sim.levels();
      auto level_vorticity = [](const State<D>& l) {
        return vorticity<D>(l.params.kernel, l.fluid_grid, l.fluid.pos, l.fluid.vel, l.fluid.vol);
      };
      std::vector<VtkArray> extra;
      if (levels.count() == 1) {
        extra.push_back({"vorticity", 1, level_vorticity(s)});
        write_particles_vtp<D>(dir_ / name, s.fluid, case_.output.ghosts ? &s.ghosts : nullptr, s.time, extra);
      } else {  // every level in one point set, with its level, h, mass and passive state
        FluidParticles<D> fluid = s.fluid;
        GhostParticles<D> ghosts = s.ghosts;
        std::vector<double> vort = level_vorticity(s), h(s.fluid.size(), s.params.h), mass = s.fluid.mass;
        std::vector<std::uint8_t> level(s.fluid.size(), 0), passive = s.fluid.passive;
        for (int k = 1; k < levels.count(); ++k) {
          const auto& l = levels.level(k);
          append(fluid, l.fluid);
          append(ghosts, l.ghosts);
          const auto w = level_vorticity(l);
          vort.insert(vort.end(), w.begin(), w.end());
          h.insert(h.end(), l.fluid.size(), l.params.h);
          mass.insert(mass.end(), l.fluid.mass.begin(), l.fluid.mass.end());
          level.insert(level.end(), l.fluid.size(), static_cast<std::uint8_t>(k));
          passive.insert(passive.end(), l.fluid.passive.begin(), l.fluid.passive.end());
        }
        extra.push_back({"vorticity", 1, std::move(vort)});
        extra.push_back({"level", 1, std::move(level)});
        extra.push_back({"h", 1, std::move(h)});
        extra.push_back({"mass", 1, std::move(mass)});
        extra.push_back({"passive", 1, std::move(passive)});
        write_particles_vtp<D>(dir_ / name, fluid, case_.output.ghosts ? &ghosts : nullptr, s.time, extra);
      }
      pvd_.add(s.time, name);
    }
    ++frame_;
    last_frame_time_ = s.time;
    auto d = compute_diagnostics(s);
    for (int k = 1; k < sim.levels().count(); ++k) d.add(compute_diagnostics(sim.levels().level(k)));
    const auto& st = sim.integrator().stats();
    std::vector<double> row = {s.time,
                               static_cast<double>(s.step),
                               s.dt,
                               d.kinetic_energy,
                               d.potential_energy,
                               d.total_mass,
                               d.fluid_volume,
                               d.max_speed,
                               d.max_density_error};
    for (int k = 0; k < D; ++k) row.push_back(d.momentum[k]);
    row.push_back(static_cast<double>(st.surface.surface) / static_cast<double>(s.fluid.size()));
    row.push_back(st.shift.max_shift);
    row.push_back(st.shift.mean_shift);
    row.push_back(static_cast<double>(st.shift.capped));
    row.push_back(static_cast<double>(st.singular_L));
    if (const auto& bs = sim.body_state(); !bs.bodies.empty()) {
      const Leaks leaks = fluid_inside_bodies(bs);
      row.push_back(static_cast<double>(leaks.inside));
      row.push_back(leaks.deepest);
    }
    diagnostics_->row(row);
  }

  /// probes.csv and bodies.csv, at the probe rate.
  void write_probes(const Simulation<D>& sim) {
    const auto& s = sim.state();
    if (bodies_) {
      std::vector<double> row = {s.time};
      const auto& bodies = sim.body_state().bodies;
      for (std::size_t k = 0; k < bodies.size(); ++k) {
        const auto& b = bodies[k];
        const auto& l = b.step_loads;  // the last step's mean: cycle means add up to impulses
        const Vec<D> F = l.force();
        const std::array<double, 6> forces = {F[0], F[1], l.pressure[0], l.pressure[1], l.viscous[0], l.viscous[1]};
        if constexpr (D == 2) {
          for (double v : {b.motion.x[0], b.motion.x[1], b.motion.theta, b.motion.v[0], b.motion.v[1], b.motion.omega})
            row.push_back(v);
          row.insert(row.end(), forces.begin(), forces.end());
          row.push_back(l.torque);
        } else {  // the order of body_columns()
          for (const Vec<3>& v : {b.motion.x, b.motion.v}) row.insert(row.end(), v.begin(), v.end());
          row.insert(row.end(), b.motion.orientation.begin(), b.motion.orientation.end());
          for (const Vec<3>& v : {b.motion.omega_vec, F, l.pressure, l.viscous, l.torque_vec})
            row.insert(row.end(), v.begin(), v.end());
        }
        row.push_back(l.deformation_power);
        // Drag along x, lift along y: C = F / (½ ρ0 U² L) (per unit span in 2D; L → A in 3D).
        if (const double q = case_.bodies[k].dynamic_force_scale(case_.physics.rho0, D); q > 0.0)
          for (double f : forces) row.push_back(f / q);
      }
      bodies_->row(row);
    }
    if (!probes_) return;
    std::vector<double> row = {s.time};
    for (const auto& p : case_.probes) {
      Vec<D> x;
      for (int k = 0; k < D; ++k) x[k] = p.position.at(k);
      row.push_back(probe_pressure(sim.levels().level(sim.levels().finest_level_at(x)), x));
    }
    for (const auto& g : case_.gauges) row.push_back(gauge_elevation(s, g.position));
    probes_->row(row);
  }

  [[nodiscard]] int frames() const { return frame_; }
  /// Whether the last frame written shows time t (the guard then writes no second one).
  [[nodiscard]] bool has_frame_at(double t) const { return last_frame_time_ && *last_frame_time_ == t; }

 private:
  const Case& case_;
  fs::path dir_;
  PvdSeries pvd_;
  std::unique_ptr<CsvSeries> diagnostics_, probes_, bodies_;
  int frame_ = 0;
  std::optional<double> last_frame_time_;
};

/// The frame number of "particles_NNNNNN.vtp", or -1 for any other name.
long frame_number(const std::string& name) {
  if (name.rfind("particles_", 0) != 0 || !name.ends_with(".vtp")) return -1;
  const std::string digits = name.substr(10, name.size() - 14);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}

/// Create the output folder and make sure it can be written, before anything is written.
/// A fresh run removes a previous run's frames and checkpoints (they would mix with its
/// own); a resumed one only the frames after the checkpoint (`first_stale_frame` on) and
/// the temporary files a killed run may have left.
void prepare_output_dir(const fs::path& dir, bool resume, long first_stale_frame) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw CaseErrors({{"--out", 0, dir.string(), fmt::format("cannot create the output folder: {}", ec.message())}});
  const fs::path probe = dir / fmt::format(".deltaplus_write_test.{}", ::getpid());
  {
    std::ofstream t(probe);
    if (!t) throw CaseErrors({{"--out", 0, dir.string(), "the output folder is not writable"}});
  }
  fs::remove(probe, ec);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    const long frame = frame_number(n);
    const bool ours_tmp =
        n.find(".tmp.") != std::string::npos &&
        (n.rfind("particles", 0) == 0 || n.rfind("checkpoint", 0) == 0 || n.rfind("diagnostics.csv", 0) == 0 ||
         n.rfind("probes.csv", 0) == 0 || n.rfind("case.toml", 0) == 0);
    const bool stale = resume ? (frame >= first_stale_frame || ours_tmp)
                              : (frame >= 0 || n == checkpoint_file_name || n == checkpoint_prev_name);
    if (stale) fs::remove(e.path(), ec);
  }
}

/// run.log: every line reaches the kernel in one write() (O_APPEND), so a crash leaves whole
/// lines; a resumed run appends to it.
class LogFile {
 public:
  LogFile(const fs::path& path, bool append)
      : path_(path),
        fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (append ? 0 : O_TRUNC), 0644)) {
    if (fd_ < 0) throw_io_error("cannot open", path_, errno);
  }
  ~LogFile() { ::close(fd_); }
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  void line(const std::string& text) {
    const std::string l = text + '\n';
    for (std::size_t done = 0; done < l.size();) {
      const ssize_t w = ::write(fd_, l.data() + done, l.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) throw_io_error("cannot append to", path_, errno);
      done += static_cast<std::size_t>(w);
    }
  }

 private:
  fs::path path_;
  int fd_;
};

/// SIGINT / SIGTERM: the handler only records the signal; the run loop finishes the step,
/// writes a checkpoint and stops. A second signal ends the process at once — safe, as every
/// file is written atomically or a whole line at a time.
volatile std::sig_atomic_t stop_signal = 0;

void on_stop_signal(int sig) {
  if (stop_signal != 0) ::_exit(128 + sig);
  stop_signal = sig;
}

/// Installs the handlers for the lifetime of a run and restores the previous ones after.
class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  [[nodiscard]] static int received() { return stop_signal; }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// The checkpoint of the run in `dir`: checkpoint.bin, or checkpoint.prev.bin when that one
/// is damaged (a warning says so). Throws CaseErrors when neither can be used.
CheckpointFile open_checkpoint(const fs::path& dir) {
  std::vector<CaseProblem> problems;
  for (const char* name : {checkpoint_file_name, checkpoint_prev_name}) {
    const fs::path p = dir / name;
    std::error_code ec;
    if (!fs::exists(p, ec)) continue;
    try {
      CheckpointFile f = CheckpointFile::read(p);
      for (const auto& pr : problems) fmt::print(stderr, "warning: {}; using {}\n", pr.message, p.string());
      return f;
    } catch (const CheckpointError& e) {
      problems.push_back({"--resume", 0, "", e.what()});
    }
  }
  if (problems.empty())
    problems.push_back({"--resume", 0, "",
                        fmt::format("no {} in {} (was the run started with --out {}?)", checkpoint_file_name,
                                    dir.string(), dir.string())});
  throw CaseErrors(std::move(problems));
}

/// Levels of the case's run (1: unrefined).
int case_levels(const Case& c) {
  int L = 0;
  for (const auto& z : c.refinement) L = std::max(L, z.level);
  return L + 1;
}

/// A change of the refinement zones (geometry, level, new zones) that keeps every level of the
/// checkpoint's run: the resumed run brings the levels to the new zones (Levels::regrid_resumed).
bool changes_zones(const CaseChange& ch, const Case& c, int stored_levels) {
  return ch.key.rfind("refinement[", 0) == 0 && case_levels(c) >= stored_levels;
}

/// Refuse a checkpoint whose case differs from `case_text`, naming every changed key, unless
/// `force` and every change is safe (change_is_safe) or changes the zones (changes_zones);
/// warn about the accepted ones. Returns whether the zones changed.
bool check_resumable(const CheckpointFile& f, const Case& c, const std::string& case_text, bool force) {
  if (f.meta("program_version") != DELTAPLUS_VERSION)
    fmt::print(stderr, "warning: {} was written by deltaplus {}, this is {}: the run continues, but not bit for bit\n",
               f.source(), f.meta("program_version"), DELTAPLUS_VERSION);
  const auto changes = case_changes(f.case_toml(), case_text);
  if (changes.empty()) return false;
  const int stored = checkpoint_levels(f);
  auto safe = [&](const CaseChange& ch) { return change_is_safe(ch.key) || changes_zones(ch, c, stored); };
  const bool all_safe = std::all_of(changes.begin(), changes.end(), safe);
  auto value = [](const std::string& v) { return v.empty() ? std::string("(absent)") : v; };
  if (force && all_safe) {
    for (const auto& ch : changes)
      fmt::print(stderr, "warning: resuming with {} = {} (the checkpoint's case has {})\n", ch.key, value(ch.new_value),
                 value(ch.old_value));
    return std::any_of(changes.begin(), changes.end(), [&](const CaseChange& ch) { return changes_zones(ch, c, stored); });
  }
  std::vector<CaseProblem> problems;
  for (const auto& ch : changes) {
    std::string why = safe(ch) ? (force ? "" : " (--force accepts this change)")
                               : " (a resumed run cannot change it, even with --force)";
    if (!safe(ch) && ch.key.rfind("refinement", 0) == 0)
      why = fmt::format(
          " (a resumed run keeps every level of the checkpoint's run, {}; the case has {}: even --force cannot "
          "remove one)",
          stored, case_levels(c));
    problems.push_back({f.source(), 0, ch.key,
                        fmt::format("the case differs from the checkpoint's: {} here, {} in the checkpoint{}",
                                    value(ch.new_value), value(ch.old_value), why)});
  }
  throw CaseErrors(std::move(problems));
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
    std::fprintf(stderr, "\r  t = %.4g / %.4g s  %5.1f%%  step %lld  %.1f steps/s  ETA %02d:%02d   ", t, t_end_,
                 100 * frac, static_cast<long long>(steps), rate, static_cast<int>(eta) / 60,
                 static_cast<int>(eta) % 60);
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

/// s's particles and walls, and the bodies of `bodies` (the level that holds them).
template <int D>
std::string particle_summary(const State<D>& s, const State<D>& bodies) {
  std::string walls;
  for (const auto& w : s.walls)
    walls += fmt::format("\n    wall {:<12} {:>8} ghosts  {}", w.name, w.ghosts,
                         word(w.no_slip ? Slip::no_slip : Slip::free_slip));
  for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
    const auto owner = -static_cast<std::int32_t>(b) - 1;
    const auto n = std::count(bodies.ghosts.owner.begin(), bodies.ghosts.owner.end(), owner);
    std::string motion;
    for (auto m : bodies.bodies[b].mode) motion += m == DofMode::free ? 'F' : m == DofMode::prescribed ? 'P' : '-';
    walls += fmt::format(
        "\n    body {:<12} {:>8} ghosts  mass {:.4g}, inertia {:.4g}, motion {} (x y θ: F free, P prescribed, - fixed)",
        bodies.bodies[b].name, n, bodies.bodies[b].mass, bodies.bodies[b].inertia, motion);
  }
  for (const auto& note : s.setup_notes) walls += "\n    " + note;
  return fmt::format("  fluid particles {:>9}\n  ghost particles {:>9}{}", s.fluid.size(), s.ghosts.size(), walls);
}

/// The levels of a refined run: particles per level and what they cost against a uniform run at
/// the finest spacing (every level steps at the finest level's Δt).
template <int D>
std::string refinement_summary(const Levels<D>& levels) {
  if (levels.count() == 1) return {};
  const int L = levels.count() - 1;
  std::string text = levels.refinement().per_level_dt
                         ? "  refinement (each level its own Δt: level k takes 2^k steps per step of level 0; experimental: "
                           "its error grows with time on a refined Taylor–Green band, docs/theory.md — time.refinement = "
                           "\"global\" for results):"
                         : "  refinement (one Δt for every level):";
  double particles = 0.0, uniform = 0.0;
  for (int k = 0; k <= L; ++k) {
    const auto& l = levels.level(k);
    const auto& n = levels.stats().counts[static_cast<std::size_t>(k)];
    text += fmt::format("\n    level {}: dx = {:.4g}, h = {:.4g}, {:>9} particles ({} active, {} passive)", k,
                        l.fluid.spacing, l.params.h, l.fluid.size(), n.active, n.from_coarser + n.from_finer);
    // Particle-steps per step of the finest level (a coarser level's step spans 2^(L−k) of
    // them with per-level Δt).
    particles += static_cast<double>(l.fluid.size() * levels.steps_per_step(k)) /
                 static_cast<double>(levels.steps_per_step(L));
    uniform += static_cast<double>(n.active) * std::pow(2.0, D * (L - k));
  }
  text += fmt::format(
      "\n    {:.4g} particle-steps per step of the finest level; a uniform run at dx = {:.4g} would take about {:.4g} "
      "({:.3g} times as many)",
      particles, levels.level(L).fluid.spacing, uniform, uniform / std::max(particles, 1.0));
  return text;
}

template <int D>
int run_case_d(const Case& c, const RunOptions& opts) {
  set_threads(opts.threads);
  const bool resume = !opts.resume_dir.empty();
  const std::string case_text = case_to_toml(c);
  std::optional<CheckpointFile> checkpoint;
  bool regrid_zones = false;
  if (resume) {
    checkpoint = open_checkpoint(opts.resume_dir);
    regrid_zones = check_resumable(*checkpoint, c, case_text, opts.force);
  }
  Simulation<D> sim(c);  // geometry errors surface here, before anything is written
  auto& s = sim.state();
  RunCursor cursor;
  std::size_t refined_on_resume = 0;  // daughters made for the new zones and levels
  int stored_levels = 0;
  if (checkpoint) {
    auto& levels = sim.levels();
    stored_levels = checkpoint_levels(*checkpoint);
    // Zones changed or levels added on resume: the levels brought to the case's zones.
    const bool regrid = regrid_zones || stored_levels < levels.count();
    StepStats stats;
    RestoredLevels<D> finer;
    for (int k = 1; k < std::min(stored_levels, levels.count()); ++k) finer.states.push_back(&levels.level(k));
    finer.fluid_only = regrid;
    finer.bodies_to = regrid ? &levels.body_state().bodies : nullptr;
    try {
      decode_checkpoint(*checkpoint, s, stats, cursor, regrid, regrid && stored_levels == 1 ? finer.bodies_to : nullptr);
      decode_finer_levels(*checkpoint, finer);
    } catch (const CheckpointError& e) {
      throw CaseErrors({{"--resume", 0, "", e.what()}});
    }
    if (regrid) {
      refined_on_resume = levels.regrid_resumed(stored_levels, finer.next_id);
    } else {
      sim.integrator().restore(s, stats);
      for (int k = 1; k < levels.count(); ++k) {
        auto& l = levels.level(k);
        l.time = s.time;
        l.dt = levels.level_dt(k, s.dt);
        l.step = s.step * levels.steps_per_step(k);
        l.dt_initial = s.dt_initial;
        levels.integrator(k).restore(l, finer.stats[static_cast<std::size_t>(k - 1)]);
      }
      levels.resume(finer.next_id);
    }
  }
  const fs::path dir = opts.out_dir;
  prepare_output_dir(dir, resume, static_cast<long>(cursor.frame));
  write_file_atomic(dir / "case.toml", [&](std::ostream& o) { o << case_text; });
  LogFile log(dir / "run.log", resume);
  auto say = [&](const std::string& line) {
    log.line(line);
    if (!opts.quiet) fmt::print("{}\n", line);
  };

  say(fmt::format("deltaplus {} — case '{}' ({}D) from {}", DELTAPLUS_VERSION, c.info.name, D, c.file));
  if (checkpoint) say(fmt::format("  resumed from {} at t = {:.6g} s, step {}", checkpoint->source(), s.time, s.step));
  if (stored_levels > 0 && (regrid_zones || stored_levels < sim.levels().count()))
    say(fmt::format("  refinement zones changed on resume ({} levels, the checkpoint's run {}): {} daughters made",
                    sim.levels().count(), stored_levels, refined_on_resume));
  say(particle_summary(s, sim.body_state()));
  if (const std::string r = refinement_summary(sim.levels()); !r.empty()) say(r);
  say(
      fmt::format("  dx = {:g}, h = {:g}, c0 = {:g}, rho0 = {:g}, nu = {:g}, alpha = {:g}, delta = {:g}, viscous term "
                  "{}, shifting = {}, TIC = {}",
                  c.resolution.dx, c.h(), c.physics.c0, c.physics.rho0, c.physics.nu, c.physics.alpha, c.physics.delta,
                  word(c.physics.viscous_term), word(c.shifting.mode), c.physics.tic ? "on" : "off"));
  say(fmt::format("  initial dt = {:.4g} s, about {} steps to t = {:g} s, {} threads", s.dt_initial,
                  estimate_steps<D>(c, s.dt_initial), c.time.end, max_threads()));
  say(fmt::format("  output: {}", fs::absolute(dir).string()));

  RunOutput<D> out(c, dir, sim, checkpoint ? &cursor : nullptr);
  const double interval = output_interval(c);
  if (!checkpoint) {
    out.write_frame(sim);
    out.write_probes(sim);
    cursor.next_output = interval;
    cursor.next_probe = c.time.probe_interval;
  }
  checkpoint.reset();  // its bytes are not needed any more

  const auto wall_start = std::chrono::steady_clock::now();
  auto last_save_wall = wall_start;
  std::int64_t last_save_step = resume ? s.step : -1;
  const std::int64_t first_step = s.step;
  // The checkpoint only reads the state: writing one (or not) never changes the run.
  auto save_checkpoint = [&] {
    ScopedTimer t(sim.integrator().timers(), Stage::output);
    cursor.frame = out.frames();
    const auto& levels = sim.levels();
    CheckpointLevels<D> finer;
    for (int k = 1; k < levels.count(); ++k) {
      finer.states.push_back(&levels.level(k));
      finer.stats.push_back(levels.integrator(k).stats());
    }
    finer.next_id = levels.next_ids();
    write_checkpoint(dir, s, sim.integrator().stats(), cursor, case_text, &finer);
    last_save_step = s.step;
    last_save_wall = std::chrono::steady_clock::now();
  };
  const double save_seconds = 60.0 * c.checkpoint.every_minutes;

  StopSignals signals;
  Progress progress(!opts.quiet, c.time.end);
  int code = exit_ok;
  while (s.time < c.time.end - 1e-12) {
    const bool asked = opts.stop_at_step > 0 && s.step >= opts.stop_at_step;
    if (const int sig = StopSignals::received(); sig != 0 || asked) {
      progress.finish();
      if (last_save_step != s.step) save_checkpoint();
      const std::string why = sig ? fmt::format("interrupted ({})", sig == SIGINT ? "SIGINT" : "SIGTERM")
                                  : std::string("stopped as asked (--stop-at-step)");
      const std::string msg = fmt::format("{} at t = {:.6g} s, step {}: checkpoint written to {}", why, s.time, s.step,
                                          (dir / checkpoint_file_name).string());
      log.line("  " + msg);
      fmt::print(stderr, "{}\n  resume with: deltaplus run --resume {}\n", msg, dir.string());
      code = exit_interrupted;
      break;
    }
    const std::string problem = sim.advance(std::min(c.time.end, cursor.next_output));
    if (!problem.empty()) {
      progress.finish();
      if (!out.has_frame_at(s.time)) out.write_frame(sim);
      save_checkpoint();
      // The frame is a VTK file only with output.vtk on.
      const std::string frame = c.output.vtk ? fmt::format(", particles_{:06d}.vtp", out.frames() - 1) : "";
      fmt::print(stderr, "error: {}\n  the last good state (t = {:.6g} s, step {}) is in {} ({}{})\n", problem, s.time,
                 s.step, dir.string(), checkpoint_file_name, frame);
      log.line("error: " + problem);
      code = exit_unstable;
      break;
    }
    if (s.time >= cursor.next_probe - 1e-12 || s.time >= c.time.end - 1e-12) {  // the end time too
      out.write_probes(sim);
      cursor.next_probe = s.time + c.time.probe_interval;
    }
    if (s.time >= cursor.next_output - 1e-12 || s.time >= c.time.end - 1e-12) {
      ScopedTimer t(sim.integrator().timers(), Stage::output);
      out.write_frame(sim);
      cursor.next_output += interval;
    }
    const bool by_steps = c.checkpoint.every_steps > 0 && s.step % c.checkpoint.every_steps == 0;
    const bool by_time =
        save_seconds > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_save_wall).count() >= save_seconds;
    if (by_steps || by_time) save_checkpoint();
    progress.update(s.time, s.step);
  }
  if (code == exit_ok && last_save_step != s.step) save_checkpoint();
  progress.update(s.time, s.step, true);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const auto steps = static_cast<double>(s.step - first_step);
  // Every level's particles (a refined run steps them all) and pairs.
  double particles = 0.0, pairs = 0.0;
  for (int k = 0; k < sim.levels().count(); ++k) {
    particles += static_cast<double>(sim.levels().level(k).fluid.size() * sim.levels().steps_per_step(k));
    pairs += static_cast<double>(sim.levels().integrator(k).pairs_visited(sim.levels().level(k)));
  }
  say(fmt::format("  {} steps{} in {:.2f} s wall clock ({:.1f} steps/s, {:.3g} particle-steps/s), {} frames",
                  s.step - first_step, resume ? fmt::format(" (to step {})", s.step) : std::string(), wall,
                  steps / std::max(wall, 1e-9), steps * particles / std::max(wall, 1e-9), out.frames()));
  // Pairs within the support (2h) visited by every sweep of every stage (neighbour-list counters).
  say(fmt::format("  neighbour pairs visited: {:.4g} ({:.1f} per particle-step, {:.3g} pairs/s)", pairs,
                  pairs / std::max(1.0, steps * particles), pairs / std::max(wall, 1e-9)));
  if (sim.levels().count() > 1) {
    const auto& counts = sim.levels().stats().counts;
    std::string text = "  refinement at the end:";
    for (std::size_t k = 0; k < counts.size(); ++k)
      text += fmt::format(" level {} {} active, {} passive;", k, counts[k].active,
                          counts[k].from_coarser + counts[k].from_finer);
    say(text);
  }
  if (s.open.enabled)
    say(fmt::format(
        "  open boundary: {} particles entered at the inlet, {} left at the outlet, {} flowed back upstream (removed)",
        s.open.entered, s.open.left, s.open.backflow));
  StageTimers timers = sim.integrator().timers();  // every level's (the interpolation is in the RK4 update's)
  for (int k = 1; k < sim.levels().count(); ++k)
    for (int j = 0; j < static_cast<int>(Stage::count); ++j) timers.seconds[j] += sim.levels().integrator(k).timers().seconds[j];
  say("  time per stage:");
  for (int k = 0; k < static_cast<int>(Stage::count); ++k)
    say(fmt::format("    {:<28} {:9.3f} s  {:5.1f} %", stage_names[k], timers.seconds[k],
                    100.0 * timers.seconds[k] / std::max(timers.total(), 1e-12)));

  if (code != exit_interrupted && c.output.vtk && c.output.snapshots != SnapshotMode::none) {
    std::string err;
    if (render_snapshots(dir, std::string(word(c.output.snapshot_field)), std::string(word(c.output.snapshots)), &err))
      say(fmt::format("  snapshots: {}", (fs::absolute(dir) / "snapshots").string()));
    else
      say(fmt::format("  no PNG snapshot: {}", err));
  }
  return code;
}

/// `check`'s warnings on the refinement zones: a fixed box zone whose face lies on a row of the
/// coarser level's lattice or of its own (sites at origin + (i + ½) Δx_k, Δx_k = dx / 2^k) puts
/// that row's particles on the zone's edge, where round-off turns them active and passive from
/// step to step (seen on the 3D tank with a refined corner: the active mass jumped by a row).
std::string zone_edge_warnings(const Case& c) {
  static constexpr const char* axes = "xyz";
  std::string text;
  for (std::size_t z = 0; z < c.refinement.size(); ++z) {
    const auto& r = c.refinement[z];
    if (r.shape != ZoneShape::box || !r.body.empty()) continue;
    for (int a = 0; a < c.info.dimension; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      for (const double face : {r.min[ua] - r.distance, r.max[ua] + r.distance}) {
        for (const int k : {r.level - 1, r.level}) {
          const double dx_k = c.resolution.dx / std::pow(2.0, k);
          const double sites = (face - c.resolution.origin[ua]) / dx_k - 0.5;
          if (std::abs(sites - std::round(sites)) > 1e-6) continue;
          text += fmt::format(
              "\n  warning: refinement[{}]{}: its face {} = {:g} lies on a row of level {}'s lattice (dx = {:g}): that "
              "row's particles sit on the zone's edge and can turn active and passive from step to step; move the "
              "face by a quarter of that spacing",
              z, r.name.empty() ? "" : " (" + r.name + ")", axes[a], face, k, dx_k);
          break;
        }
      }
    }
  }
  return text;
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
  r.text = fmt::format(
      "case '{}' ({}D) from {}: OK\n{}\n  dx = {:g}, h = {:g} (h/dx = {:g}), kernel support 2h = {:g}\n"
      "  initial dt = {:.4g} s (CFL {:g}), about {} steps to t = {:g} s, {} outputs",
      c.info.name, D, c.file, particle_summary(s, sim.body_state()) + (sim.levels().count() > 1 ? "\n" : "") +
      refinement_summary(sim.levels()), c.resolution.dx, r.h, c.resolution.h_over_dx, 2 * r.h, r.dt,
      c.time.cfl, r.steps, c.time.end, static_cast<long>(std::ceil(c.time.end / output_interval(c))));
  r.text += zone_edge_warnings(c);
  return r;
}

}  // namespace

CheckReport check_case(const Case& c) { return c.info.dimension == 3 ? check_case_d<3>(c) : check_case_d<2>(c); }

std::string checkpoint_case_text(const std::string& dir, std::string* source) {
  const CheckpointFile f = open_checkpoint(dir);
  if (source) *source = f.source();
  try {
    return f.case_toml();
  } catch (const CheckpointError& e) {
    throw CaseErrors({{"--resume", 0, "", e.what()}});
  }
}

int run_case(const Case& c, const RunOptions& opts) {
  return c.info.dimension == 3 ? run_case_d<3>(c, opts) : run_case_d<2>(c, opts);
}

}  // namespace dp
