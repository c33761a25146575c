#include "deltaplus/refinement/apr.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <utility>
#include <vector>
#include <limits>

namespace dp {

template <int D>
LevelCounts update_activity(FluidParticles<D>& f, const ZoneDistance<D>* own, double guard,
                            const ZoneDistance<D>* finer, double deep) {
  const std::size_t n = f.size();
  f.passive.resize(n);
  std::size_t from_coarser = 0, from_finer = 0;
#pragma omp parallel for schedule(static) reduction(+ : from_coarser, from_finer)
  for (std::size_t i = 0; i < n; ++i) {
    auto code = Passive::active;
    const double d = own != nullptr ? (*own)(f.pos[i]) : -1.0;
    if (d >= 0.0)
      code = d < guard ? Passive::from_coarser : Passive::band_edge;
    else if (const double e = finer != nullptr ? (*finer)(f.pos[i]) : 0.0; e < 0.0)
      code = e < -deep ? Passive::from_finer_deep : Passive::from_finer;
    f.passive[i] = static_cast<std::uint8_t>(code);
    from_coarser += code == Passive::from_coarser || code == Passive::band_edge;
    from_finer += code == Passive::from_finer || code == Passive::from_finer_deep;
  }
  return {n - from_coarser - from_finer, from_coarser, from_finer};
}

template <int D>
std::size_t split_mothers(FluidParticles<D>& coarse, FluidParticles<D>& fine, const ZoneDistance<D>& phi,
                          const RefinementBands& bands, const Box<D>& domain, std::int64_t& next_id) {
  const std::size_t nc = coarse.size();
  coarse.split.resize(nc);
  std::vector<double> distance(nc);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nc; ++i) distance[i] = phi(coarse.pos[i]);
  std::vector<std::uint32_t> mothers;
  for (std::size_t i = 0; i < nc; ++i) {  // serial: the daughters' order (and ids) must not depend on threads
    if (coarse.is_buffer(i)) continue;
    const double d = distance[i];
    if (coarse.split[i] != 0) {
      if (d >= bands.unsplit) coarse.split[i] = 0;
    } else if (d < bands.split) {
      coarse.split[i] = 1;
      mothers.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (mothers.empty()) return 0;
  constexpr std::size_t daughters = std::size_t{1} << D;
  const std::size_t n0 = fine.size();
  fine.resize(n0 + daughters * mothers.size());
  const double quarter = 0.25 * coarse.spacing;
  for (std::size_t m = 0; m < mothers.size(); ++m) {
    const std::uint32_t i = mothers[m];
    for (std::size_t d = 0; d < daughters; ++d) {
      const std::size_t k = n0 + daughters * m + d;
      Vec<D> x = coarse.pos[i];
      for (int a = 0; a < D; ++a) x[a] += (d >> a & 1U) != 0 ? quarter : -quarter;
      wrap_periodic(domain, x);
      fine.pos[k] = x;
      fine.vel[k] = coarse.vel[i];
      fine.rho[k] = coarse.rho[i];
      fine.p[k] = coarse.p[i];
      fine.mass[k] = coarse.mass[i] / static_cast<double>(daughters);  // exact: a power of two
      fine.vol[k] = fine.mass[k] / fine.rho[k];
      fine.id[k] = next_id++;
      fine.drho[k] = coarse.drho[i];
      fine.acc[k] = coarse.acc[i];
      fine.lambda[k] = coarse.lambda[i];
      fine.surface[k] = coarse.surface[i];
      fine.normal[k] = coarse.normal[i];
      fine.shift[k] = Vec<D>::Zero();
      fine.shift_normal[k] = Vec<D>::Zero();
      fine.kind[k] = static_cast<std::uint8_t>(ParticleKind::fluid);
      fine.passive[k] = static_cast<std::uint8_t>(Passive::from_coarser);
      fine.split[k] = 0;
    }
  }
  return mothers.size();
}

template <int D>
std::size_t keep_daughters_of_split_mothers(FluidParticles<D>& fine, const FluidParticles<D>& coarse,
                                            const Box<D>& domain) {
  const std::size_t n = fine.size(), nc = coarse.size();
  if (n == 0) return 0;
  const double reach = 2.0 * coarse.spacing;
  // The grid: the domain on periodic axes, the particles' extent elsewhere.
  Box<D> gb = domain;
  for (int a = 0; a < D; ++a) {
    if (domain.periodic[a]) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const VecField<D>* set : {static_cast<const VecField<D>*>(&fine.pos), &coarse.pos})
      for (const auto& x : *set) {
        lo = std::min(lo, x[a]);
        hi = std::max(hi, x[a]);
      }
    gb.lo[a] = lo - reach;
    gb.hi[a] = hi + reach;
  }
  CellGrid<D> grid;
  grid.setup(gb, reach, 0.0);
  const auto perm = grid.sort(coarse.pos);
  VecField<D> sorted(nc);
  for (std::size_t k = 0; k < nc; ++k) sorted[k] = coarse.pos[perm[k]];
  std::vector<std::uint8_t> keep_it(n, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t nearest = 0;
    bool found = false;
    grid.for_each_within(sorted, fine.pos[i], reach * reach, [&](std::uint32_t j, const Vec<D>&, double r2) {
      const std::uint32_t m = perm[j];
      if (r2 < best || (r2 == best && m < nearest)) {  // ties to the lower index: the same on any thread count
        best = r2;
        nearest = m;
        found = true;
      }
    });
    keep_it[i] = !found || coarse.split[nearest] != 0 ? 1 : 0;
  }
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (keep_it[i] != 0) keep.push_back(static_cast<std::uint32_t>(i));
  if (keep.size() == n) return 0;
  gather(fine, n, keep);
  return n - keep.size();
}

template <int D>
std::size_t remove_beyond_band(FluidParticles<D>& fine, const ZoneDistance<D>& phi, const RefinementBands& bands) {
  const std::size_t n = fine.size();
  std::vector<std::uint8_t> gone(n, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) gone[i] = phi(fine.pos[i]) >= bands.remove ? 1 : 0;
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (gone[i] == 0) keep.push_back(static_cast<std::uint32_t>(i));
  if (keep.size() == n) return 0;
  gather(fine, n, keep);
  return n - keep.size();
}

namespace {
/// The quadratic Taylor basis at r (scaled by h): 1, r_a, r_a r_b (a ≤ b).
template <int D>
constexpr int quadratic_size = 1 + D + D * (D + 1) / 2;

template <int D>
Eigen::Vector<double, quadratic_size<D>> quadratic_basis(const Vec<D>& r) {
  Eigen::Vector<double, quadratic_size<D>> c;
  c[0] = 1.0;
  int k = 1;
  for (int a = 0; a < D; ++a) c[k++] = r[a];
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) c[k++] = r[a] * r[b];
  return c;
}
}  // namespace

namespace {
/// The largest amplification Σ_j |a_j| a passive particle's fit may have (fit_at): the
/// quadratic fit falls back to the linear one above it, the linear one to Shepard's. Measured:
/// the refined corner of the 3D tank (test Refinement.HydrostaticTankInThreeDimensionsWithARefinedBox)
/// did not come to rest with quadratic fits of amplification 2 to 3 (a third of its fits, at
/// walls and at the other level's edge; 0.046 m/s against the uniform run's 0.0065 m/s), and
/// does with those fits linear (0.0066 m/s); with a bound of 3 it did not. In 2D the dam break
/// refined at its far wall (test Refinement.DamBreakRefinedAtTheFarWallRunsThroughTheImpact)
/// stopped in 4 of 12 runs (zones and ways of stepping) after the impact, passive particles at
/// the splashing surface fitted to densities 40–50 % off ρ0; with a bound of 3 in 1, with 2 in
/// none.
constexpr double max_fit_amplification = 2.0;

/// A thread's sources of the fit in progress, their weights and bases (the amplification).
template <int D>
std::vector<std::pair<double, Eigen::Vector<double, quadratic_size<D>>>>& fit_terms() {
  thread_local std::vector<std::pair<double, Eigen::Vector<double, quadratic_size<D>>>> terms;
  return terms;
}

/// One passive particle's fit (interpolate_passive): ρ, u, Dρ/Dt, Du/Dt, λ and the normal sum.
template <int D>
struct PassiveFit {
  enum Kind { orphan, mls, shepard } kind = orphan;
  Eigen::Vector<double, 2 * (D + 1)> value;  // ρ, u, Dρ/Dt, Du/Dt
  double lambda = 0.0;
  Vec<D> normal = Vec<D>::Zero();
};

template <int D, bool with_rates>
PassiveFit<D> fit_at(const Vec<D>& x, const FluidParticles<D>& source, PassiveSet sources, const CellGrid<D>& grid,
                     const WendlandC2<D>& kernel, bool with_surface) {
  constexpr int M = quadratic_size<D>, M1 = D + 1, C = with_rates ? 2 * (D + 1) : D + 1;
  using Moments = Eigen::Matrix<double, M, M>;
  using Values = Eigen::Matrix<double, M, C>;
  const double inv_h = 1.0 / kernel.h;
  Moments A = Moments::Zero();
  Values B = Values::Zero();
  PassiveFit<D> fit;
  // Each source's weight and basis, for the fit's amplification below.
  auto& terms = fit_terms<D>();
  terms.clear();
  grid.for_each_neighbor(source.pos, x, [&](std::uint32_t j, const Vec<D>& rij, double r2) {
    if (!source.passive.empty() && !in_set(sources, source.passive[j])) return;
    const double w = kernel.W(std::sqrt(r2)) * source.vol[j];
    const auto c = quadratic_basis<D>(Vec<D>(rij * inv_h));
    terms.emplace_back(w, c);
    Eigen::Vector<double, C> phi = Eigen::Vector<double, C>::Zero();
    phi[0] = source.rho[j];
    phi.template segment<D>(1) = source.vel[j];
    if constexpr (with_rates) {
      phi[D + 1] = source.drho[j];
      phi.template tail<D>() = source.acc[j];
    }
    A.noalias() += (w * c) * c.transpose();
    B.noalias() += w * c * phi.transpose();
    if (with_surface) {
      fit.lambda += w * source.lambda[j];
      fit.normal += w * source.normal[j];
    }
  });
  const double sw = A(0, 0);
  if (!(sw > 0.0)) return fit;
  fit.lambda /= sw;
  // The quadratic fit where its moments are well conditioned, else the linear one, else
  // Shepard (one-sided or sparse sources: a free surface, a wall, the edge of a level). The
  // test: the smallest eigenvalue of the normalised moments A/Σw above a bound, ensured by
  // ‖(A/Σw)⁻¹‖_F ≥ ‖(A/Σw)⁻¹‖_2 = 1/λ_min below its inverse, after every pivot of the LDLᵀ
  // factorisation above the bound (each pivot is ≥ λ_min; on a zero pivot the solve returns a
  // pseudo-inverse, whose norm says nothing: with one or two sources it made ρ = 0).
  fit.value.setZero();
  fit.value.template head<C>() = B.row(0).transpose() / sw;
  fit.kind = PassiveFit<D>::shepard;
  auto solve_row0 = [&](const auto& An, const auto& Bn, double lambda_min, auto& value) {
    using Mat = std::decay_t<decltype(An)>;
    constexpr int K = Mat::RowsAtCompileTime;
    const Eigen::LDLT<Mat> ldlt(An);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > lambda_min)) return false;
    const Mat inv = ldlt.solve(Mat::Identity());
    if (!(inv.norm() < 1.0 / lambda_min)) return false;
    // The fit is φ(x) = Σ_j a_j φ_j, a_j = (w_j/Σw) gᵀc_j with g the first row of (A/Σw)⁻¹:
    // its amplification Σ_j |a_j| (a Lebesgue constant; 1 for Shepard's average) bounds how
    // much of the sources' noise reaches the passive particle.
    const Eigen::Vector<double, K> g = inv.row(0).transpose();
    double amplification = 0.0;
    for (const auto& [w, c] : terms) amplification += w * std::abs(g.dot(c.template head<K>()));
    if (!(amplification <= max_fit_amplification * sw)) return false;
    value.template head<C>() = (inv.row(0) * Bn).transpose();
    return true;
  };
  const Moments An = A / sw;
  const Values Bn = B / sw;
  if (solve_row0(An, Bn, 1e-4, fit.value)) {
    fit.kind = PassiveFit<D>::mls;
  } else {
    const Eigen::Matrix<double, M1, M1> A1 = An.template topLeftCorner<M1, M1>();
    const Eigen::Matrix<double, M1, C> B1 = Bn.template topRows<M1>();
    if (solve_row0(A1, B1, 1e-3, fit.value)) fit.kind = PassiveFit<D>::mls;
  }
  return fit;
}
}  // namespace

template <int D>
InterpolationStats interpolate_passive(FluidParticles<D>& target, PassiveSet codes, const FluidParticles<D>& source,
                                       const CellGrid<D>& source_grid, const WendlandC2<D>& source_kernel,
                                       bool with_surface, const InterpolationInTime<D>* in_time,
                                       FluidRates<D>* rates) {
  const std::size_t n = target.size();
  const bool with_rates = rates != nullptr;
  // From a finer level: its active particles and, where it is itself passive inside a zone
  // finer still, its particles that already took that level's fields (finest level first).
  const PassiveSet sources = in_set(codes, static_cast<std::uint8_t>(Passive::from_finer))
                                 ? passive_set({Passive::active, Passive::from_finer, Passive::from_finer_deep})
                                 : passive_set({Passive::active});
  std::size_t interpolated = 0, shepard = 0, orphans = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : interpolated, shepard, orphans)
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_set(codes, target.passive[i])) continue;
    const Vec<D> x = target.pos[i];
    auto fit_here = [&](const FluidParticles<D>& src, const CellGrid<D>& grid) {
      return with_rates ? fit_at<D, true>(x, src, sources, grid, source_kernel, with_surface)
                        : fit_at<D, false>(x, src, sources, grid, source_kernel, with_surface);
    };
    PassiveFit<D> fit = fit_here(source, source_grid);
    if (in_time != nullptr && in_time->theta < 1.0) {
      // Linear in time between the source's state at the start of its step and now; where
      // one of the two has no source in reach, the other alone.
      const auto& e = in_time->earlier;
      const PassiveFit<D> old = fit_here(*e.fluid, *e.grid);
      if (fit.kind == PassiveFit<D>::orphan) {
        fit = old;
      } else if (old.kind != PassiveFit<D>::orphan) {
        const double th = in_time->theta;
        fit.value = (1.0 - th) * old.value + th * fit.value;
        fit.lambda = (1.0 - th) * old.lambda + th * fit.lambda;
        fit.normal = (1.0 - th) * old.normal + th * fit.normal;
      }
    }
    if (fit.kind == PassiveFit<D>::orphan) {
      ++orphans;
      continue;
    }
    (fit.kind == PassiveFit<D>::mls ? interpolated : shepard) += 1;
    target.rho[i] = fit.value[0];
    target.vel[i] = fit.value.template segment<D>(1);
    if (with_rates) {
      rates->drho[i] = fit.value[D + 1];
      rates->acc[i] = fit.value.template tail<D>();
    }
    if (with_surface) {
      target.lambda[i] = fit.lambda;
      const double nn = fit.normal.norm();
      target.normal[i] = nn > 0.0 ? Vec<D>(fit.normal / nn) : Vec<D>::Zero();
    }
  }
  return {interpolated, shepard, orphans};
}

template <int D>
std::size_t keep_passive_off_walls(FluidParticles<D>& f, const GhostParticles<D>& ghosts,
                                   const CellGrid<D>& ghost_grid, std::size_t first) {
  if (ghosts.size() == 0 || f.passive.empty()) return 0;
  const double dx = f.spacing, closest = 0.8 * dx;
  const std::size_t n = f.size();
  std::size_t moved = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
  for (std::size_t i = first; i < n; ++i) {
    if (f.passive[i] == 0) continue;
    bool was_moved = false;
    for (int it = 0; it < 8; ++it) {
      double d2 = closest * closest;
      Vec<D> nearest = Vec<D>::Zero();
      ghost_grid.for_each_within(ghosts.pos, f.pos[i], d2, [&](std::uint32_t, const Vec<D>& rij, double r2) {
        if (r2 < d2) {
          d2 = r2;
          nearest = rij;
        }
      });
      if (!(nearest.squaredNorm() > 0.0)) break;  // no ghost nearer than 0.8 Δx
      f.pos[i] -= 0.125 * dx * nearest / std::sqrt(d2);
      was_moved = true;
    }
    moved += was_moved ? 1 : 0;
  }
  return moved;
}

#define DELTAPLUS_INSTANTIATE(D)                                                                                    \
  template LevelCounts update_activity<D>(FluidParticles<D>&, const ZoneDistance<D>*, double,                     \
                                          const ZoneDistance<D>*, double);                                          \
  template std::size_t split_mothers<D>(FluidParticles<D>&, FluidParticles<D>&, const ZoneDistance<D>&,            \
                                        const RefinementBands&, const Box<D>&, std::int64_t&);                     \
  template std::size_t keep_daughters_of_split_mothers<D>(FluidParticles<D>&, const FluidParticles<D>&,          \
                                                         const Box<D>&);                                          \
  template std::size_t remove_beyond_band<D>(FluidParticles<D>&, const ZoneDistance<D>&, const RefinementBands&); \
  template std::size_t keep_passive_off_walls<D>(FluidParticles<D>&, const GhostParticles<D>&,                    \
                                                 const CellGrid<D>&, std::size_t);                            \
  template InterpolationStats interpolate_passive<D>(FluidParticles<D>&, PassiveSet, const FluidParticles<D>&,          \
                                                     const CellGrid<D>&, const WendlandC2<D>&, bool,                \
                                                     const InterpolationInTime<D>*, FluidRates<D>*);
DELTAPLUS_INSTANTIATE(2)
DELTAPLUS_INSTANTIATE(3)
#undef DELTAPLUS_INSTANTIATE

}  // namespace dp
