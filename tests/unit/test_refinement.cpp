// The transfers of the adaptive particle refinement (refinement/apr.hpp, refinement/zones.hpp)
// against answers known exactly: the zones' signed distances, the split's mass and centre,
// the interpolation of polynomial fields, the active/passive codes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deltaplus/bodies/coupling.hpp"
#include "deltaplus/model/refinement.hpp"
#include "deltaplus/refinement/apr.hpp"
#include "deltaplus/refinement/zones.hpp"

namespace {

using namespace dp;
using V = Vec<2>;

/// A square lattice of spacing dx filling [lo, hi]² with the given fields, every particle active.
FluidParticles<2> lattice(double lo, double hi, double dx, double rho0, auto rho_of, auto vel_of) {
  FluidParticles<2> f;
  f.spacing = dx;
  for (double y = lo + 0.5 * dx; y < hi; y += dx)
    for (double x = lo + 0.5 * dx; x < hi; x += dx) {
      const V p(x, y);
      f.pos.push_back(p);
      f.rho.push_back(rho_of(p));
      f.vel.push_back(vel_of(p));
    }
  const std::size_t n = f.pos.size();
  f.mass.assign(n, rho0 * dx * dx);
  f.vol.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.vol[i] = f.mass[i] / f.rho[i];
  f.p.assign(n, 0.0);
  f.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.id[i] = static_cast<std::int64_t>(i);
  f.drho.assign(n, 0.0);
  f.acc.assign(n, V::Zero());
  f.lambda.assign(n, 1.0);
  f.surface.assign(n, 0);
  f.normal.assign(n, V::Zero());
  f.shift.assign(n, V::Zero());
  f.shift_normal.assign(n, V::Zero());
  f.kind.assign(n, 0);
  f.passive.assign(n, 0);
  f.split.assign(n, 0);
  return f;
}

Refinement<2> box_refinement(const V& lo, const V& hi) {
  Refinement<2> r;
  RefinementZone<2> z;
  z.shape = Shape<2>::make_box(lo, hi);
  r.zones.push_back(z);
  r.bands.push_back(refinement_bands(0.02, 0.02));
  return r;
}

// tier: verification
TEST(Refinement, ZoneDistanceIsTheSignedDistance) {
  // A box [0.3, 0.7]²: −0.2 at its centre, 0.1 beside a face, the corner distance diagonally.
  const auto r = box_refinement(V(0.3, 0.3), V(0.7, 0.7));
  const ZoneDistance<2> phi(r, 1, {}, 0.0, 10.0);
  EXPECT_NEAR(phi(V(0.5, 0.5)), -0.2, 1e-14);
  EXPECT_NEAR(phi(V(0.8, 0.5)), 0.1, 1e-14);
  EXPECT_NEAR(phi(V(0.8, 0.8)), 0.1 * std::sqrt(2.0), 1e-14);
  // A circle grown by 0.05 (a band around a cylinder): |x − c| − R − 0.05.
  Refinement<2> rc;
  RefinementZone<2> z;
  z.shape = Shape<2>::make_circle(V(1.0, 2.0), 0.5);
  z.grow = 0.05;
  rc.zones.push_back(z);
  rc.bands.push_back(refinement_bands(0.02, 0.02));
  const ZoneDistance<2> pc(rc, 1, {}, 0.0, 10.0);
  EXPECT_NEAR(pc(V(1.0, 2.0)), -0.55, 1e-14);
  EXPECT_NEAR(pc(V(1.6, 2.0)), 0.05, 1e-14);
  // Beyond the reach, a lower bound that is still beyond it.
  const ZoneDistance<2> near(rc, 1, {}, 0.0, 0.1);
  EXPECT_GT(near(V(3.0, 2.0)), 0.1);
  EXPECT_LE(near(V(3.0, 2.0)), 1.45 + 1e-14);
  // In a domain periodic in x (period 1): the distance to the nearest image of the box
  // [0.3, 0.7]² — from x = 0.95 the box's image at [−0.7, −0.3] is 1.25 away, the box 0.25;
  // from a box [0.0, 0.2] × [0.3, 0.7] the image [1.0, 1.2] is 0.05 away.
  auto rp = box_refinement(V(0.0, 0.3), V(0.2, 0.7));
  rp.period = V(1.0, 0.0);
  const ZoneDistance<2> pp(rp, 1, {}, 0.0, 10.0);
  EXPECT_NEAR(pp(V(0.95, 0.5)), 0.05, 1e-14);
  EXPECT_NEAR(pp(V(0.1, 0.5)), -0.1, 1e-14);
  EXPECT_NEAR(pp(V(0.95, 0.9)), std::hypot(0.05, 0.2), 1e-14) << "no image on the axis that is not periodic";
  auto rq = box_refinement(V(0.3, 0.3), V(0.7, 0.7));
  rq.period = V(1.0, 0.0);
  EXPECT_NEAR(ZoneDistance<2>(rq, 1, {}, 0.0, 10.0)(V(0.95, 0.5)), 0.25, 1e-14);
}

// tier: verification
TEST(Refinement, SplitConservesMassMomentumAndCentreExactly) {
  // Coarse particles with arbitrary masses and velocities: their daughters sum to them.
  auto coarse = lattice(0.0, 0.4, 0.02, 1000.0, [](const V&) { return 1001.5; }, [](const V& x) {
    return V(std::sin(7.0 * x[1]), x[0] * x[0]);
  });
  for (std::size_t i = 0; i < coarse.size(); ++i) coarse.mass[i] *= 1.0 + 0.01 * std::sin(static_cast<double>(i));
  auto fine = lattice(0.0, 0.0, 0.01, 1000.0, [](const V&) { return 1000.0; }, [](const V&) { return V::Zero(); });
  const auto r = box_refinement(V(0.2, 0.0), V(0.4, 0.4));
  const ZoneDistance<2> phi(r, 1, {}, 0.0, 10.0);
  const auto& bands = r.bands[0];
  Box<2> domain;
  domain.lo = V(0.0, 0.0);
  domain.hi = V(0.4, 0.4);
  std::int64_t next_id = 1000;
  const std::size_t split = split_mothers(coarse, fine, phi, bands, domain, next_id);
  ASSERT_GT(split, 0u);
  EXPECT_EQ(fine.size(), 4 * split);
  EXPECT_EQ(next_id, 1000 + static_cast<std::int64_t>(fine.size()));
  std::size_t m = 0;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    if (coarse.split[i] == 0) {
      EXPECT_GE(phi(coarse.pos[i]), bands.split);
      continue;
    }
    EXPECT_LT(phi(coarse.pos[i]), bands.split);
    double mass = 0.0;
    V centre = V::Zero(), momentum = V::Zero();
    for (std::size_t d = 4 * m; d < 4 * m + 4; ++d) {
      mass += fine.mass[d];
      centre += fine.mass[d] * fine.pos[d];
      momentum += fine.mass[d] * fine.vel[d];
      EXPECT_EQ(fine.passive[d], static_cast<std::uint8_t>(Passive::from_coarser));
      EXPECT_NEAR((fine.pos[d] - coarse.pos[i]).cwiseAbs().maxCoeff(), 0.005, 1e-15);  // ±Δx/4
    }
    EXPECT_EQ(mass, coarse.mass[i]);  // m/4 is exact in binary
    EXPECT_NEAR((centre / mass - coarse.pos[i]).norm(), 0.0, 1e-15);
    EXPECT_NEAR((momentum - coarse.mass[i] * coarse.vel[i]).norm(), 0.0, 1e-15 * coarse.mass[i]);
    ++m;
  }
  EXPECT_EQ(m, split);
  // A second pass splits nothing: every mother near the zone has its daughters.
  EXPECT_EQ(split_mothers(coarse, fine, phi, bands, domain, next_id), 0u);
}

// tier: verification
TEST(Refinement, SetUpDaughtersBelongToTheMothersMarkedSplit) {
  // The set-up's fine level (a lattice over the zone and a cell beyond its split band) against
  // the coarse particles' split marks (set by their positions): a fine particle is kept exactly
  // when the coarse particle nearest it is marked. On the coarse lattice that is the old rule,
  // the coarse site whose cell holds the fine site; off it (a relaxed arrangement, here each
  // coarse particle moved by up to 0.3 Δx) the kept set changes with the marks.
  const auto r = box_refinement(V(0.25, 0.25), V(0.35, 0.35));
  const ZoneDistance<2> phi(r, 1, {}, 0.0, 10.0);
  const double split = r.bands[0].split, dxc = 0.02;
  Box<2> domain;
  domain.lo = V(0.0, 0.0);
  domain.hi = V(0.6, 0.6);
  for (const double jitter : {0.0, 0.3}) {
    SCOPED_TRACE(jitter);
    auto coarse = lattice(0.0, 0.6, dxc, 1000.0, [](const V&) { return 1000.0; }, [](const V&) { return V::Zero(); });
    for (std::size_t i = 0; i < coarse.size(); ++i) {
      const double a = static_cast<double>(i);
      coarse.pos[i] += jitter * dxc * V(std::sin(1.7 * a), std::cos(2.3 * a));
      coarse.split[i] = phi(coarse.pos[i]) < split ? 1 : 0;
    }
    auto fine = lattice(0.0, 0.6, 0.01, 1000.0, [](const V&) { return 1000.0; }, [](const V&) { return V::Zero(); });
    const auto before = fine;
    const std::size_t dropped = keep_daughters_of_split_mothers(fine, coarse, domain);
    EXPECT_EQ(fine.size() + dropped, before.size());
    std::size_t expected = 0, cell_rule = 0;
    for (std::size_t i = 0; i < before.size(); ++i) {
      const V& x = before.pos[i];
      std::size_t nearest = 0;
      for (std::size_t j = 1; j < coarse.size(); ++j)
        if ((coarse.pos[j] - x).squaredNorm() < (coarse.pos[nearest] - x).squaredNorm()) nearest = j;
      if (coarse.split[nearest] == 0) continue;
      ASSERT_LT(expected, fine.size());
      EXPECT_EQ(fine.id[expected], before.id[i]) << "kept in order, each whose nearest mother is marked";
      ++expected;
      const V mother((std::floor(x[0] / dxc) + 0.5) * dxc, (std::floor(x[1] / dxc) + 0.5) * dxc);
      cell_rule += phi(mother) < split ? 1 : 0;
    }
    EXPECT_EQ(expected, fine.size());
    if (jitter == 0.0) EXPECT_EQ(cell_rule, fine.size()) << "on the lattice: the cell of the coarse site";
    else EXPECT_GT(dropped, 0u);
  }
}

// tier: verification
TEST(Refinement, RemovalAndActivityFollowTheBands) {
  auto fine = lattice(0.0, 0.6, 0.01, 1000.0, [](const V&) { return 1000.0; }, [](const V&) { return V::Zero(); });
  const auto r = box_refinement(V(0.2, 0.2), V(0.4, 0.4));
  const ZoneDistance<2> phi(r, 1, {}, 0.0, 10.0);
  const auto& b = r.bands[0];
  const std::size_t removed = remove_beyond_band(fine, phi, b);
  EXPECT_GT(removed, 0u);
  const LevelCounts n = update_activity<2>(fine, &phi, b.guard, nullptr, 0.0);
  EXPECT_EQ(n.active + n.from_coarser + n.from_finer, fine.size());
  EXPECT_EQ(n.from_finer, 0u);
  EXPECT_EQ(n.active, 400u);  // the 20 × 20 sites inside the zone
  for (std::size_t i = 0; i < fine.size(); ++i) {
    const double d = phi(fine.pos[i]);
    EXPECT_LT(d, b.remove);
    const auto code = static_cast<Passive>(fine.passive[i]);
    EXPECT_EQ(code, d < 0.0 ? Passive::active : d < b.guard ? Passive::from_coarser : Passive::band_edge);
  }
}

// tier: verification
TEST(Refinement, InterpolationIsExactForQuadraticFields) {
  // Sources on a coarse lattice, targets anywhere among them — inside, and at one Δx from the
  // sources' edge (a one-sided support): the quadratic moving least squares returns quadratic
  // fields to round-off; a Shepard average would not (its error is the field's curvature times
  // the kernel's second moment).
  auto rho = [](const V& x) { return 1000.0 + 3.0 * x[0] - 2.0 * x[1] + 5.0 * x[0] * x[1] + 4.0 * x[0] * x[0]; };
  auto vel = [](const V& x) { return V(1.0 + x[1] * x[1], -0.5 * x[0] + 2.0 * x[0] * x[1]); };
  const double dx = 0.02;
  auto src = lattice(0.0, 0.6, dx, 1000.0, rho, vel);
  Box<2> box;
  box.lo = V(-0.1, -0.1);
  box.hi = V(0.7, 0.7);
  const WendlandC2<2> kernel(2.0 * dx);
  CellGrid<2> grid;
  grid.setup(box, kernel.support, 0.0);
  apply_permutation(src, grid.sort(src.pos));
  auto target = lattice(0.0, 0.0, dx, 1000.0, rho, vel);
  for (const V x : {V(0.3, 0.3), V(0.317, 0.288), V(0.02, 0.31), V(0.59, 0.59)}) {
    target.resize(target.size() + 1);
    target.pos.back() = x;
    target.rho.back() = 0.0;
    target.vel.back() = V::Zero();
    target.passive.back() = static_cast<std::uint8_t>(Passive::from_coarser);
  }
  const auto stats = interpolate_passive<2>(target, from_coarser_codes, src, grid, kernel, false);
  EXPECT_EQ(stats.interpolated, 4u);
  for (std::size_t i = 0; i < target.size(); ++i) {
    EXPECT_NEAR(target.rho[i], rho(target.pos[i]), 1e-9) << target.pos[i].transpose();
    EXPECT_NEAR((target.vel[i] - vel(target.pos[i])).norm(), 0.0, 1e-11) << target.pos[i].transpose();
  }
  // Passive sources are not used: a target among passive sources only has no source.
  for (auto& p : src.passive) p = static_cast<std::uint8_t>(Passive::from_finer);
  const auto none = interpolate_passive<2>(target, from_coarser_codes, src, grid, kernel, false);
  EXPECT_EQ(none.orphans, 4u);
}

// tier: verification
TEST(Refinement, InterpolationInTimeBlendsTheSourcesTwoStates) {
  // Per-level Δt: a finer level's guard band between its coarser level's step start (field f0,
  // on sources displaced by 0.3 Δx, as a step moves them) and end (f1): at θ the result is
  // (1 − θ) f0 + θ f1 exactly for quadratic fields; the rates (Dρ/Dt, Du/Dt) are fitted the
  // same way.
  auto rho0 = [](const V& x) { return 1000.0 + 3.0 * x[0] + 4.0 * x[0] * x[1]; };
  auto rho1 = [](const V& x) { return 1002.0 - 2.0 * x[1] + 6.0 * x[0] * x[0]; };
  auto vel0 = [](const V& x) { return V(1.0 + x[1] * x[1], -0.5 * x[0]); };
  auto vel1 = [](const V& x) { return V(0.5 - x[0] * x[1], 2.0 * x[0] * x[1]); };
  const double dx = 0.02;
  Box<2> box;
  box.lo = V(-0.1, -0.1);
  box.hi = V(0.7, 0.7);
  const WendlandC2<2> kernel(2.0 * dx);
  auto start = lattice(0.0, 0.6, dx, 1000.0, rho0, vel0);
  auto now = lattice(0.0, 0.6, dx, 1000.0, rho1, vel1);
  for (std::size_t i = 0; i < now.size(); ++i) {
    now.pos[i] += V(0.3 * dx, -0.2 * dx);
    now.rho[i] = rho1(now.pos[i]);
    now.vel[i] = vel1(now.pos[i]);
    now.drho[i] = 7.0 * now.pos[i][0] * now.pos[i][1];
    now.acc[i] = V(now.pos[i][1], -now.pos[i][0] * now.pos[i][0]);
  }
  CellGrid<2> grid_start, grid_now;
  grid_start.setup(box, kernel.support, 0.0);
  grid_now.setup(box, kernel.support, 0.0);
  apply_permutation(start, grid_start.sort(start.pos));
  apply_permutation(now, grid_now.sort(now.pos));
  auto target = lattice(0.2, 0.4, dx, 1000.0, rho0, vel0);
  for (auto& p : target.passive) p = static_cast<std::uint8_t>(Passive::from_coarser);
  const double theta = 0.3;
  const InterpolationInTime<2> in_time{{&start, &grid_start}, theta};
  FluidRates<2> rates{ScalarField(target.size(), 0.0), VecField<2>(target.size(), V::Zero())};
  const auto stats = interpolate_passive<2>(target, from_coarser_codes, now, grid_now, kernel, false, &in_time, &rates);
  EXPECT_EQ(stats.interpolated, target.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    const V x = target.pos[i];
    EXPECT_NEAR(target.rho[i], (1 - theta) * rho0(x) + theta * rho1(x), 1e-9) << x.transpose();
    EXPECT_NEAR((target.vel[i] - ((1 - theta) * vel0(x) + theta * vel1(x))).norm(), 0.0, 1e-11) << x.transpose();
    // Both states' rates: the start's are zero.
    EXPECT_NEAR(rates.drho[i], theta * 7.0 * x[0] * x[1], 1e-11);
    EXPECT_NEAR((rates.acc[i] - theta * V(x[1], -x[0] * x[0])).norm(), 0.0, 1e-11);
  }
}

// tier: verification
TEST(Refinement, InterpolationFromOneOrTwoSourcesIsTheirAverage) {
  // A passive particle with one or two sources in reach (inside a body of a finer level, at a
  // sparse tip): no least-squares fit is determined, Shepard's weighted average is the answer —
  // the sources' values, never what a singular fit's pseudo-inverse gives (accepted as a fit,
  // it set ρ = 0 inside the cylinder of validation/refinement.py).
  const double dx = 0.02;
  Box<2> box;
  box.lo = V(-0.1, -0.1);
  box.hi = V(0.2, 0.2);
  const WendlandC2<2> kernel(2.0 * dx);
  for (const std::size_t sources : {1u, 2u}) {
    auto src = lattice(0.0, 2.0 * dx, dx, 1000.0, [](const V&) { return 1010.0; },
                       [](const V& x) { return V(x[0] / 0.02, 0.0); });
    src.resize(sources);  // (Δx/2, Δx/2), then (3Δx/2, Δx/2): u = 0.5, 1.5 m/s
    CellGrid<2> grid;
    grid.setup(box, kernel.support, 0.0);
    apply_permutation(src, grid.sort(src.pos));
    auto target = lattice(0.0, 0.0, dx, 1000.0, [](const V&) { return 1000.0; }, [](const V&) { return V::Zero(); });
    target.resize(1);
    target.pos[0] = sources == 1 ? V(0.5 * dx, 1.2 * dx) : V(dx, 0.8 * dx);  // 0.7 Δx from the one, midway between two
    target.rho[0] = 0.0;
    target.vel[0] = V::Zero();
    target.passive[0] = static_cast<std::uint8_t>(Passive::from_finer);
    const auto stats = interpolate_passive<2>(target, from_finer_codes, src, grid, kernel, false);
    EXPECT_EQ(stats.shepard, 1u) << sources << " sources";
    EXPECT_NEAR(target.rho[0], 1010.0, 1e-9) << sources << " sources";
    EXPECT_NEAR(target.vel[0].x(), sources == 1 ? 0.5 : 1.0, 1e-12) << sources << " sources";
  }
}

}  // namespace

// The coarse levels have no body ghosts: their passive particles are kept out of the bodies
// (bodies/coupling.hpp, keep_out_of_bodies). A circle of radius 0.5 centred at (1, 2), turned
// by 0.3 rad: a particle inside it (or nearer its surface than the clearance) ends exactly the
// clearance off the surface on its own radius; one beyond, or not marked, stays put.
// tier: verification
TEST(Refinement, PassiveParticlesAreKeptOutOfBodies) {
  RigidBody<2> b;
  b.outline = Shape<2>::make_circle(Vec<2>(0.0, 0.0), 0.5);
  b.motion.x = Vec<2>(1.0, 2.0);
  b.motion.theta = 0.3;
  const double clearance = 0.05;
  std::vector<Vec<2>> pos = {{1.1, 2.2}, {1.0, 2.52}, {1.0, 2.7}, {0.7, 2.0}, {1.2, 2.0}};
  const std::vector<std::uint8_t> move = {1, 1, 1, 1, 0};
  const std::vector<Vec<2>> before = pos;
  const std::vector<RigidBody<2>> bodies = {b};
  const std::size_t moved = keep_out_of_bodies<2>(bodies, 0.0, pos, move, clearance);
  EXPECT_EQ(moved, 3U);
  for (std::size_t i : {0U, 1U, 3U}) {
    const Vec<2> r0 = before[i] - b.motion.x, r = pos[i] - b.motion.x;
    EXPECT_NEAR(r.norm(), 0.5 + clearance, 1e-9) << i;
    EXPECT_NEAR(r.normalized().dot(r0.normalized()), 1.0, 1e-9) << i;  // along the outward normal
  }
  EXPECT_EQ(pos[2], before[2]);  // 0.2 beyond the surface
  EXPECT_EQ(pos[4], before[4]);  // inside, but not to be moved
}
