#include "deltaplus/refinement/apr.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace dp {

template <int D>
LevelCounts update_activity(FluidParticles<D>& f, const ZoneDistance<D>* own, double guard,
                            const ZoneDistance<D>* finer) {
  const std::size_t n = f.size();
  f.passive.resize(n);
  std::size_t from_coarser = 0, from_finer = 0;
#pragma omp parallel for schedule(static) reduction(+ : from_coarser, from_finer)
  for (std::size_t i = 0; i < n; ++i) {
    auto code = Passive::active;
    const double d = own != nullptr ? (*own)(f.pos[i]) : -1.0;
    if (d >= 0.0)
      code = d < guard ? Passive::from_coarser : Passive::band_edge;
    else if (finer != nullptr && (*finer)(f.pos[i]) < 0.0)
      code = Passive::from_finer;
    f.passive[i] = static_cast<std::uint8_t>(code);
    from_coarser += code == Passive::from_coarser || code == Passive::band_edge;
    from_finer += code == Passive::from_finer;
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

template <int D>
InterpolationStats interpolate_passive(FluidParticles<D>& target, bool from_finer, const FluidParticles<D>& source,
                                       const CellGrid<D>& source_grid, const WendlandC2<D>& source_kernel,
                                       bool with_surface) {
  constexpr int M = quadratic_size<D>, M1 = D + 1;
  using Moments = Eigen::Matrix<double, M, M>;
  using Values = Eigen::Matrix<double, M, D + 1>;  // columns: ρ, u
  const std::size_t n = target.size();
  const double inv_h = 1.0 / source_kernel.h;
  std::size_t interpolated = 0, shepard = 0, orphans = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : interpolated, shepard, orphans)
  for (std::size_t i = 0; i < n; ++i) {
    const auto code = static_cast<Passive>(target.passive[i]);
    if (from_finer ? code != Passive::from_finer : code != Passive::from_coarser && code != Passive::band_edge) continue;
    const Vec<D> x = target.pos[i];
    Moments A = Moments::Zero();
    Values B = Values::Zero();
    double lambda_sum = 0.0;
    Vec<D> normal_sum = Vec<D>::Zero();
    source_grid.for_each_neighbor(source.pos, x, [&](std::uint32_t j, const Vec<D>& rij, double r2) {
      if (source.is_passive(j)) return;
      const double w = source_kernel.W(std::sqrt(r2)) * source.vol[j];
      const auto c = quadratic_basis<D>(Vec<D>(rij * inv_h));
      Eigen::Vector<double, D + 1> phi;
      phi[0] = source.rho[j];
      phi.template tail<D>() = source.vel[j];
      A.template selfadjointView<Eigen::Lower>().rankUpdate(c, w);
      B.noalias() += w * c * phi.transpose();
      if (with_surface) {
        lambda_sum += w * source.lambda[j];
        normal_sum += w * source.normal[j];
      }
    });
    const double sw = A(0, 0);
    if (!(sw > 0.0)) {
      ++orphans;
      continue;
    }
    A = A.template selfadjointView<Eigen::Lower>();
    // The quadratic fit where its moments are well conditioned, else the linear one, else
    // Shepard (one-sided or sparse sources: a free surface, a wall, the edge of a level).
    Eigen::Vector<double, D + 1> value = B.row(0).transpose() / sw;
    const Eigen::SelfAdjointEigenSolver<Moments> eig2(A / sw, Eigen::EigenvaluesOnly);
    if (eig2.eigenvalues()[0] > 1e-4) {
      value = A.ldlt().solve(B).row(0).transpose();
      ++interpolated;
    } else {
      const Eigen::Matrix<double, M1, M1> A1 = A.template topLeftCorner<M1, M1>();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, M1, M1>> eig1(A1 / sw, Eigen::EigenvaluesOnly);
      if (eig1.eigenvalues()[0] > 1e-3) {
        value = A1.ldlt().solve(B.template topRows<M1>()).row(0).transpose();
        ++interpolated;
      } else {
        ++shepard;
      }
    }
    target.rho[i] = value[0];
    target.vel[i] = value.template tail<D>();
    if (with_surface) {
      target.lambda[i] = lambda_sum / sw;
      const double nn = normal_sum.norm();
      target.normal[i] = nn > 0.0 ? Vec<D>(normal_sum / nn) : Vec<D>::Zero();
    }
  }
  return {interpolated, shepard, orphans};
}

template <int D>
std::size_t keep_passive_off_walls(FluidParticles<D>& f, const GhostParticles<D>& ghosts,
                                   const CellGrid<D>& ghost_grid, std::size_t first, bool from_finer_only) {
  if (ghosts.size() == 0 || f.passive.empty()) return 0;
  const double dx = f.spacing, closest = 0.8 * dx;
  const std::size_t n = f.size();
  std::size_t moved = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
  for (std::size_t i = first; i < n; ++i) {
    if (f.passive[i] == 0 || (from_finer_only && f.passive[i] != static_cast<std::uint8_t>(Passive::from_finer)))
      continue;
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
                                          const ZoneDistance<D>*);                                                  \
  template std::size_t split_mothers<D>(FluidParticles<D>&, FluidParticles<D>&, const ZoneDistance<D>&,            \
                                        const RefinementBands&, const Box<D>&, std::int64_t&);                     \
  template std::size_t remove_beyond_band<D>(FluidParticles<D>&, const ZoneDistance<D>&, const RefinementBands&); \
  template std::size_t keep_passive_off_walls<D>(FluidParticles<D>&, const GhostParticles<D>&,                    \
                                                 const CellGrid<D>&, std::size_t, bool);                            \
  template InterpolationStats interpolate_passive<D>(FluidParticles<D>&, bool, const FluidParticles<D>&,          \
                                                     const CellGrid<D>&, const WendlandC2<D>&, bool);
DELTAPLUS_INSTANTIATE(2)
DELTAPLUS_INSTANTIATE(3)
#undef DELTAPLUS_INSTANTIATE

}  // namespace dp
