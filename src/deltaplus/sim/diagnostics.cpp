#include "deltaplus/sim/diagnostics.hpp"
#include "deltaplus/fluid/interpolation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "deltaplus/core/parallel.hpp"

namespace dp {

template <int D>
Diagnostics<D> compute_diagnostics(const State<D>& s) {
  const auto& f = s.fluid;
  const std::size_t n = f.size();
  const double rho0 = s.params.rho0;
  Diagnostics<D> d;
  // Over the active particles (a refined run's passive ones are counted on another level).
  const auto on = [&f](std::size_t i) { return f.is_passive(i) ? 0.0 : 1.0; };
  d.kinetic_energy =
      deterministic_sum(n, [&](std::size_t i) { return on(i) * 0.5 * f.mass[i] * f.vel[i].squaredNorm(); });
  d.potential_energy =
      deterministic_sum(n, [&](std::size_t i) { return -on(i) * f.mass[i] * s.params.gravity.dot(f.pos[i]); });
  d.total_mass = deterministic_sum(n, [&](std::size_t i) { return on(i) * f.mass[i]; });
  d.fluid_volume = deterministic_sum(n, [&](std::size_t i) { return on(i) * f.mass[i] / f.rho[i]; });
  d.max_speed = parallel_max(n, [&](std::size_t i) { return on(i) * f.vel[i].norm(); });
  d.max_density_error = parallel_max(n, [&](std::size_t i) { return on(i) * std::abs(f.rho[i] - rho0) / rho0; });
  for (int k = 0; k < D; ++k)
    d.momentum[k] = deterministic_sum(n, [&](std::size_t i) { return on(i) * f.mass[i] * f.vel[i][k]; });
  return d;
}

template <int D>
double probe_pressure(const State<D>& s, const Vec<D>& x) {
  const auto [sp, sw] = shepard(s.params.kernel, s.fluid_grid, s.fluid.pos, s.fluid.vol, x, 0.0,
                                [&](std::uint32_t j) { return s.fluid.p[j]; });
  return sw > 0.0 ? sp / sw : std::numeric_limits<double>::quiet_NaN();
}

template <int D>
Vec<D> probe_velocity(const State<D>& s, const Vec<D>& x) {
  const auto [su, sw] = shepard(s.params.kernel, s.fluid_grid, s.fluid.pos, s.fluid.vol, x, Vec<D>(Vec<D>::Zero()),
                                [&](std::uint32_t j) { return s.fluid.vel[j]; });
  return sw > 0.0 ? Vec<D>(su / sw) : Vec<D>::Constant(std::numeric_limits<double>::quiet_NaN());
}

template <int D>
double gauge_elevation(const State<D>& s, const std::vector<double>& where) {
  const auto& f = s.fluid;
  const auto& kernel = s.params.kernel;
  Vec<D> x;
  for (int k = 0; k < D - 1; ++k) x[k] = where.at(k);
  const double step = 0.25 * s.params.dx;
  const double lo = s.domain.lo[D - 1], hi = s.domain.hi[D - 1];
  auto kernel_sum = [&](double z) {
    x[D - 1] = z;
    double sum = 0.0;
    s.fluid_grid.for_each_neighbor(
        f.pos, x, [&](std::uint32_t j, const Vec<D>&, double r2) { sum += kernel.W(std::sqrt(r2)) * f.vol[j]; });
    return sum;
  };
  // Scan down from the top; refine the crossing by linear interpolation.
  double prev_z = hi, prev = kernel_sum(hi);
  if (prev >= 0.5) return hi;
  for (double z = hi - step; z >= lo - 1e-12; z -= step) {
    const double v = kernel_sum(z);
    if (v >= 0.5) return z + (prev_z - z) * (v - 0.5) / (v - prev);
    prev_z = z;
    prev = v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

template <int D>
std::string check_sanity(const State<D>& s, double max_density_error) {
  const auto& f = s.fluid;
  const double rho0 = s.params.rho0;
  const double margin = s.params.h;
  constexpr std::size_t shown = 5;  // the message names the first few and counts the rest
  std::size_t count = 0;
  std::vector<std::string> first;
  bool dense = false;  // some density beyond the guard: the message states the guard's value
  for (std::size_t i = 0; i < f.size(); ++i) {
    auto where = [&] {
      std::string xs;
      for (int k = 0; k < D; ++k) xs += fmt::format("{}{:.6g}", k ? ", " : "", f.pos[i][k]);
      return fmt::format("particle {} at ({})", f.id[i], xs);
    };
    std::string what;
    const double err = std::abs(f.rho[i] - rho0) / rho0;
    if (!(f.pos[i].allFinite() && f.vel[i].allFinite() && std::isfinite(f.rho[i]))) {
      what = fmt::format("{}: position, velocity or density is not finite", where());
    } else {
      // Tolerance h (half the ghost layer): a thin film sliding along a free-slip wall at near
      // zero pressure can drift into the wall's outer ghost layer without the run being lost;
      // a particle deeper than that has gone through.
      // Along an open boundary's axis the buffers extend the domain by their depth.
      for (int k = 0; k < D && what.empty(); ++k) {
        const double open = s.open.enabled && k == 0 ? s.open.width : 0.0;
        const double lo = s.domain.lo[k] - open, hi = s.domain.hi[k] + open;
        if (!s.domain.periodic[k] && (f.pos[i][k] < lo - margin || f.pos[i][k] > hi + margin))
          what = fmt::format("{} left the domain [{:.6g}, {:.6g}] on axis {}", where(), lo, hi, k);
      }
      if (what.empty() && err > max_density_error)
        what = fmt::format("{}: density {:.6g}, {:.3g}% off ρ0", where(), f.rho[i], 100 * err);
    }
    if (what.empty()) continue;
    dense = dense || err > max_density_error;
    if (count < shown) first.push_back(std::move(what));
    ++count;
  }
  if (count == 0) return {};
  std::string msg =
      count == 1 ? std::string("1 particle failed the guard: ") : fmt::format("{} particles failed the guard: ", count);
  for (std::size_t k = 0; k < first.size(); ++k) msg += (k ? "; " : "") + first[k];
  if (count > shown) msg += fmt::format("; and {} more", count - shown);
  if (dense) {
    msg += fmt::format(" (guard.max_density_error = {:.3g}%)", 100 * max_density_error);
    msg += ". " + density_error_diagnosis(s);
  }
  return msg;
}

template <int D>
std::string density_error_diagnosis(const State<D>& s) {
  const auto& f = s.fluid;
  const double rho0 = s.params.rho0, c0 = s.params.c0;
  double worst = 0.0;
  std::vector<double> speeds;
  speeds.reserve(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!(f.vel[i].allFinite() && std::isfinite(f.rho[i]))) continue;
    speeds.push_back(f.vel[i].norm());
    worst = std::max(worst, std::abs(f.rho[i] - rho0) / rho0);
  }
  // The flow's speed U: the fastest that a few particles reach, so that a handful of particles
  // an instability has flung out do not explain themselves.
  constexpr std::size_t flow_speed_rank = 16;  // the 16th fastest (the message says so)
  double speed = 0.0;
  if (!speeds.empty()) {
    const std::size_t k = std::min(flow_speed_rank, speeds.size()) - 1;
    std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(k), speeds.end(), std::greater<>());
    speed = speeds[k];
  }
  // With p = c0² (ρ − ρ0) + p_b a pressure change Δp moves the density by Δp / (ρ0 c0²). The
  // largest the flow can ask for: an impact, ρ0 c0 U (a water hammer), and the hydrostatic
  // column, ρ0 |g| H — so |ρ − ρ0| / ρ0 ≤ U/c0 + |g| H / c0² from the flow's own speed U and
  // depth H alone, however fine the particles.
  // H: the domain's extent along gravity, |g| H = Σ_k |g_k| (hi_k − lo_k).
  double g_height = 0.0;
  for (int k = 0; k < D; ++k) g_height += std::abs(s.params.gravity[k]) * (s.domain.hi[k] - s.domain.lo[k]);
  const double mach = speed / c0, hydrostatic = g_height / (c0 * c0);
  const double bound = mach + hydrostatic;
  if (worst <= bound)
    return fmt::format(
        "A transient of the weakly compressible model, not an instability: the flow moves at U = "
        "{:.3g} m/s = {:.2g} c0 (the 16th fastest particle), and at that Mach number an impact or a jet turning a corner moves the density "
        "by up to U/c0 + |g| H/c0² = {:.3g}% (the worst here: {:.3g}%). Raise physics.c0 (the density error "
        "falls as 1/c0 to 1/c0²; c0 = {:.3g} m/s, 10 U, keeps the flow's part within 10%) or "
        "guard.max_density_error",
        speed, mach, 100 * bound, 100 * worst, 10 * speed);
  return fmt::format(
      "Not what the flow's speed can explain (U = {:.3g} m/s = {:.2g} c0, the 16th fastest particle, allows at "
      "most {:.3g}%; the worst "
      "here: {:.3g}%): an instability — see the last good state; a smaller time.cfl, more particles or "
      "particle shifting may hold it",
      speed, mach, 100 * bound, 100 * worst);
}

template Diagnostics<2> compute_diagnostics<2>(const State<2>&);
template Diagnostics<3> compute_diagnostics<3>(const State<3>&);
template double probe_pressure<2>(const State<2>&, const Vec<2>&);
template double probe_pressure<3>(const State<3>&, const Vec<3>&);
template Vec<2> probe_velocity<2>(const State<2>&, const Vec<2>&);
template Vec<3> probe_velocity<3>(const State<3>&, const Vec<3>&);
template double gauge_elevation<2>(const State<2>&, const std::vector<double>&);
template double gauge_elevation<3>(const State<3>&, const std::vector<double>&);
template std::string check_sanity<2>(const State<2>&, double);
template std::string check_sanity<3>(const State<3>&, double);
template std::string density_error_diagnosis<2>(const State<2>&);
template std::string density_error_diagnosis<3>(const State<3>&);

}  // namespace dp
