#include "deltaplus/case/builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <functional>
#include <map>
#include <numbers>
#include <optional>

#include "deltaplus/bodies/rigid_body.hpp"
#include "deltaplus/case/body_geometry.hpp"
#include "deltaplus/case/case_error.hpp"
#include "deltaplus/fluid/relaxation.hpp"
#include "deltaplus/geometry/body_layers.hpp"
#include "deltaplus/geometry/outline.hpp"
#include "deltaplus/geometry/shapes.hpp"
#include "deltaplus/refinement/apr.hpp"
#include "deltaplus/refinement/zones.hpp"

namespace dp {

template <int D>
FluidParams<D> make_params(const Case& c) {
  FluidParams<D> p;
  p.dx = c.resolution.dx;
  p.h = c.h();
  p.kernel = WendlandC2<D>(p.h);
  p.rho0 = c.physics.rho0;
  p.c0 = c.physics.c0;
  p.background_pressure = c.physics.background_pressure;
  p.delta = c.physics.delta;
  p.nu = c.physics.nu;
  p.artificial_viscosity = c.physics.alpha;
  // K μ with K = 2(d+2): the physical part K ρ0 ν, the artificial part α h c0 ρ0.
  p.K_mu = 2.0 * (D + 2) * p.rho0 * p.nu + p.artificial_viscosity * p.h * p.c0 * p.rho0;
  p.morris_viscosity = c.physics.viscous_term == ViscousTerm::morris;
  p.tic = c.physics.tic;
  p.ghost_pressure_clamp = c.physics.ghost_pressure_clamp;
  p.gravity = to_vec<D>(c.physics.gravity);
  return p;
}

namespace {

using Index = std::array<long, 3>;

/// A body's placed shape seen from its frame (centre of mass x, rotation Rᵀ).
template <int D>
Shape<D> shape_in_body_frame(const Shape<D>& shape, const Vec<D>& x, const Mat<D>& Rt) {
  using Kind = typename Shape<D>::Kind;
  if (shape.kind == Kind::circle) return Shape<D>::make_circle(Rt * (shape.center - x), shape.radius);
  if (shape.kind == Kind::box) return Shape<D>::make_box(shape.lo - x, shape.hi - x);  // 3D: no rotation
  std::vector<Eigen::Vector2d> v;
  for (const auto& p : shape.vertices) {
    Vec<D> q = Vec<D>::Zero();
    q[0] = p.x();
    q[1] = p.y();
    const Vec<D> r = Rt * (q - x);
    v.emplace_back(r[0], r[1]);
  }
  return Shape<D>::make_polygon(v);
}

template <int D>
struct Lattice {
  Vec<D> origin;
  double dx;

  [[nodiscard]] Vec<D> point(const Index& i) const {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = origin[k] + (static_cast<double>(i[k]) + 0.5) * dx;
    return x;
  }

  /// Call f(index, x) for every lattice point in [lo, hi].
  template <class F>
  void for_each_in(const Vec<D>& lo, const Vec<D>& hi, F&& f) const {
    Index a{}, b{}, i{};
    for (int k = 0; k < D; ++k) {
      a[k] = static_cast<long>(std::ceil((lo[k] - origin[k]) / dx - 0.5 - 1e-9));
      b[k] = static_cast<long>(std::floor((hi[k] - origin[k]) / dx - 0.5 + 1e-9));
      if (b[k] < a[k]) return;
    }
    i = a;
    while (true) {
      f(i, point(i));
      int k = 0;
      while (k < D && ++i[k] > b[k]) {
        i[k] = a[k];
        ++k;
      }
      if (k == D) break;
    }
  }
};

template <int D>
Shape<D> fluid_shape(const FluidSpec& f) {
  if (f.shape == FluidShape::circle) return Shape<D>::make_circle(to_vec<D>(f.center), f.radius);
  if (f.shape == FluidShape::polygon) {
    std::vector<Eigen::Vector2d> v;
    for (const auto& p : f.vertices) v.emplace_back(p.at(0), p.at(1));
    return Shape<D>::make_polygon(v);
  }
  return Shape<D>::make_box(to_vec<D>(f.min), to_vec<D>(f.max));
}

/// A wall's solid region and the part of it that holds ghosts.
template <int D>
struct WallGeometry {
  const WallSpec* spec = nullptr;
  Shape<D> solid;  ///< box / polygon; for a tank: the inner (fluid) box
  bool tank = false;
  double depth = 0.0;  ///< ghost layer depth: the kernel support 2h

  [[nodiscard]] Vec<D> lo() const { return tank ? Vec<D>(solid.lo.array() - depth) : solid.lo; }
  [[nodiscard]] Vec<D> hi() const {
    if (!tank) return solid.hi;
    Vec<D> h = solid.hi.array() + depth;
    if (!spec->top) h[D - 1] = solid.hi[D - 1];
    return h;
  }
  [[nodiscard]] bool in_solid(const Vec<D>& x) const {
    if (!tank) return solid.contains(x);
    const bool in_outer = (x.array() >= lo().array()).all() && (x.array() <= hi().array()).all();
    return in_outer && !solid.contains(x);
  }
  /// Ghost positions: inside the solid, within the kernel support of its surface.
  [[nodiscard]] bool holds_ghost(const Vec<D>& x) const { return in_solid(x) && solid.distance_to_surface(x) < depth; }
};

template <int D>
WallGeometry<D> wall_geometry(const WallSpec& w, double depth) {
  WallGeometry<D> g;
  g.spec = &w;
  g.depth = depth;
  if (w.shape == WallShape::polygon) {
    std::vector<Eigen::Vector2d> v;
    for (const auto& p : w.vertices) v.emplace_back(p.at(0), p.at(1));
    g.solid = Shape<D>::make_polygon(v);
  } else {
    g.solid = Shape<D>::make_box(to_vec<D>(w.min), to_vec<D>(w.max));
    g.tank = (w.shape == WallShape::tank);
  }
  return g;
}

/// One ghost at rest pressure (p_b, ρ0), moving with `velocity` (a wall's, or a body's,
/// placed at every stage), owned by a wall (owner ≥ 0) or body (owner < 0).
template <int D>
void add_ghost(GhostParticles<D>& g, const FluidParams<D>& par, const Vec<D>& x, const Vec<D>& velocity, bool no_slip,
               std::int32_t owner, const Vec<D>& body_pos) {
  g.pos.push_back(x);
  g.wall_vel.push_back(velocity);
  g.wall_acc.push_back(Vec<D>::Zero());
  g.p.push_back(par.background_pressure);
  g.rho.push_back(par.rho0);
  g.visc_vel.push_back(velocity);
  g.no_slip.push_back(no_slip ? 1 : 0);
  g.owner.push_back(owner);
  g.id.push_back(static_cast<std::int64_t>(g.pos.size() - 1));
  g.body_pos.push_back(body_pos);
  g.body_normal.push_back(Vec<D>::Zero());
  g.normal.push_back(Vec<D>::Zero());
  g.beyond.push_back(0);
}

template <int D>
bool inside_periodic_range(const Box<D>& b, const Vec<D>& x) {
  for (int k = 0; k < D; ++k)
    if (b.periodic[k] && (x[k] < b.lo[k] || x[k] >= b.hi[k])) return false;
  return true;
}

template <int D>
void set_initial_fluid_state(const FluidSpec& f, const Shape<D>& shape, const FluidParams<D>& par, const Vec<D>& x,
                             Vec<D>& u, double& rho) {
  u = to_vec<D>(f.velocity);
  const Vec<D> centre = f.center.empty() ? Vec<D>(0.5 * (shape.lo + shape.hi)) : to_vec<D>(f.center);
  if (!f.velocity_gradient.empty()) {
    Mat<D> G = Mat<D>::Zero();
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) G(a, b) = f.velocity_gradient.at(a).at(b);
    u += G * (x - centre);
  }
  double p = par.background_pressure;
  if (f.profile == Profile::taylor_green) {
    // Taylor & Green (1937): u = U sin kx cos ky, v = −U cos kx sin ky,
    // p = ρ0 U²/4 (cos 2kx + cos 2ky), k = 2π/L.
    const double k = 2.0 * std::numbers::pi / f.wavelength, U = f.amplitude;
    u[0] += U * std::sin(k * x[0]) * std::cos(k * x[1]);
    u[1] += -U * std::cos(k * x[0]) * std::sin(k * x[1]);
    p += 0.25 * par.rho0 * U * U * (std::cos(2 * k * x[0]) + std::cos(2 * k * x[1]));
  }
  if (f.hydrostatic) {
    const double surface = std::isnan(f.surface) ? shape.hi[D - 1] : f.surface;
    p += par.rho0 * par.gravity.norm() * (surface - x[D - 1]);
  }
  rho = par.density(p);
}

/// Whether x lies in the domain (on its open axes) and in no wall's solid and no body: where a
/// relaxed particle may go.
template <int D>
bool free_of_solids(const Box<D>& domain, const std::vector<WallGeometry<D>>& walls,
                    const std::vector<Shape<D>>& body_shapes, const Vec<D>& x) {
  for (int k = 0; k < D; ++k)
    if (!domain.periodic[k] && (x[k] < domain.lo[k] || x[k] > domain.hi[k])) return false;
  for (const auto& w : walls)
    if (w.in_solid(x)) return false;
  for (const auto& b : body_shapes)
    if (b.contains(x)) return false;
  return true;
}

/// arrangement = "relaxed": particles [first, last) of block `spec` are perturbed and relaxed
/// (fluid/relaxation.hpp) among the frozen lattice sites around the block (one kernel
/// support deep: other blocks, wall and body sites, empty space), kept inside the block and
/// out of walls and bodies; velocity, pressure and density are then set at the new positions.
template <int D>
void relax_fluid_block(const FluidSpec& spec, const std::string& key, const Lattice<D>& lattice,
                       const std::vector<WallGeometry<D>>& walls, const std::vector<Shape<D>>& body_shapes,
                       const std::map<Index, std::size_t>& fluid_site, std::size_t first, std::size_t last,
                       State<D>& s) {
  auto& f = s.fluid;
  const double support = 2.0 * s.params.h;
  const Shape<D> shape = fluid_shape<D>(spec);
  VecField<D> fixed;
  lattice.for_each_in(Vec<D>(shape.lo.array() - support), Vec<D>(shape.hi.array() + support),
                      [&](const Index& idx, const Vec<D>& x) {
                        const auto it = fluid_site.find(idx);
                        if (it != fluid_site.end() && it->second >= first && it->second < last) return;
                        if (inside_periodic_range(s.domain, x)) fixed.push_back(x);  // else an image
                      });
  auto allowed = [&](const Vec<D>& x) { return shape.contains(x) && free_of_solids(s.domain, walls, body_shapes, x); };
  VecField<D> pos(f.pos.begin() + static_cast<std::ptrdiff_t>(first),
                  f.pos.begin() + static_cast<std::ptrdiff_t>(last));
  const RelaxSettings settings{spec.relax_noise, spec.relax_iterations, spec.relax_tolerance,
                               static_cast<std::uint64_t>(spec.relax_seed)};
  const auto r = relax_particles<D>(pos, fixed, s.domain, s.params.dx, s.params.h, settings, allowed);
  s.setup_notes.push_back(
      fmt::format("{} relaxed: {} iterations{}, last move {:.3g} dx, spread of sum W V {:.3g} (noisy) -> {:.3g}", key,
                  r.iterations, r.last_move < spec.relax_tolerance ? "" : " (the limit: not converged)", r.last_move,
                  r.spread_noisy, r.spread_relaxed));
  for (std::size_t i = first; i < last; ++i) {
    f.pos[i] = pos[i - first];
    set_initial_fluid_state(spec, shape, s.params, f.pos[i], f.vel[i], f.rho[i]);
  }
}

/// The fluid lattice beside a body-fitted body: lattice points lie at any distance from a curved
/// surface, some nearly on it, half a spacing from the body's first layer. The fluid within
/// three spacings of the surface is relaxed (fluid/relaxation.hpp, no noise) among the body's
/// layers and the fluid and wall ghosts around it, kept out of bodies and walls; velocity,
/// pressure and density are then set at the new positions.
template <int D>
void relax_beside_fitted_body(const Case& c, std::size_t bi, const Shape<D>& body, const VecField<D>& sites,
                              const std::vector<WallGeometry<D>>& walls, const std::vector<Shape<D>>& body_shapes,
                              const Lattice<D>& lattice, const std::map<Index, std::size_t>& fluid_site,
                              const std::vector<std::size_t>& block_start, State<D>& s) {
  auto& f = s.fluid;
  const double dx = s.params.dx, band = 3.0 * dx, support = 2.0 * s.params.h, reach = band + support;
  auto near_body = [&](const Vec<D>& x, double d) {
    if ((x.array() < body.lo.array() - d).any() || (x.array() > body.hi.array() + d).any()) return false;
    return body.contains(x) || body.distance_to_surface(x) < d;
  };
  // A particle within a support of a free surface (an empty lattice site clear of every solid)
  // stays on its site: the relaxation evens Σ W V, which a free surface cannot have, and would
  // push the fluid off the body where its surface meets the water.
  auto at_free_surface = [&](const Vec<D>& x) {
    bool air = false;
    lattice.for_each_in(Vec<D>(x.array() - support), Vec<D>(x.array() + support), [&](const Index& idx, const Vec<D>& y) {
      if (air || (y - x).norm() >= support || fluid_site.count(idx) > 0) return;
      air = free_of_solids(s.domain, walls, body_shapes, y);
    });
    return air;
  };
  std::vector<std::size_t> moving;
  VecField<D> pos, fixed = sites;
  for (std::size_t i = 0; i < f.pos.size(); ++i) {
    if (near_body(f.pos[i], band) && !at_free_surface(f.pos[i])) {
      moving.push_back(i);
      pos.push_back(f.pos[i]);
    } else if (near_body(f.pos[i], reach)) {
      fixed.push_back(f.pos[i]);
    }
  }
  for (std::size_t k = 0; k < s.ghosts.size(); ++k)
    if (s.ghosts.owner[k] >= 0 && near_body(s.ghosts.pos[k], reach)) fixed.push_back(s.ghosts.pos[k]);
  if (moving.empty()) return;
  auto allowed = [&](const Vec<D>& x) { return free_of_solids(s.domain, walls, body_shapes, x); };
  const RelaxSettings settings{0.0, defaults::relax_iterations, defaults::relax_tolerance, 0};
  const auto r = relax_particles<D>(pos, fixed, s.domain, dx, s.params.h, settings, allowed);
  s.setup_notes.push_back(fmt::format(
      "bodies[{}]: the fluid within 3 dx of its fitted surface relaxed ({} particles): {} iterations{}, "
      "spread of sum W V {:.3g} -> {:.3g}",
      bi, moving.size(), r.iterations, r.last_move < defaults::relax_tolerance ? "" : " (the limit: not converged)",
      r.spread_noisy, r.spread_relaxed));
  for (std::size_t q = 0; q < moving.size(); ++q) {
    const std::size_t i = moving[q];
    const auto block =
        static_cast<std::size_t>(std::upper_bound(block_start.begin(), block_start.end(), i) - block_start.begin() - 1);
    f.pos[i] = pos[q];
    const auto& spec = c.fluids.at(block);
    set_initial_fluid_state(spec, fluid_shape<D>(spec), s.params, f.pos[i], f.vel[i], f.rho[i]);
  }
}

/// A set-up note when c0 is below ten times the fastest speed the case itself sets. The weakly
/// compressible model wants c0 ≥ 10 × the flow's fastest speed (docs/theory.md); the case sets
/// some speeds itself — a body's prescribed or initial motion, a moving wall, the inflow, a fluid
/// block's velocity and √(g H) of its deepest water — and a slam or a jet runs faster than those.
template <int D>
void note_low_speed_of_sound(const Case& c, State<D>& s) {
  double speed = 0.0;
  std::string what;
  auto consider = [&](double u, const std::string& from) {
    if (u > speed) {
      speed = u;
      what = from;
    }
  };
  auto norm = [](const Vector& v, std::size_t n) {
    double sum = 0.0;
    for (std::size_t k = 0; k < std::min(n, v.size()); ++k) sum += v[k] * v[k];
    return std::sqrt(sum);
  };
  for (std::size_t bi = 0; bi < c.bodies.size(); ++bi) {
    const auto& b = c.bodies[bi];
    Vector u(D, 0.0);
    for (std::size_t k = 0; k < static_cast<std::size_t>(D) && k < b.motion.size(); ++k) {
      if (k < b.velocity.size()) u[k] += std::abs(b.velocity[k]);
      if (b.motion[k] == Motion::prescribed && k < b.amplitude.size())
        u[k] += 2.0 * std::numbers::pi * b.frequency * std::abs(b.amplitude[k]);
    }
    consider(norm(u, D), fmt::format("bodies[{}]'s motion", bi));
  }
  for (std::size_t wi = 0; wi < c.walls.size(); ++wi)
    consider(norm(c.walls[wi].velocity, D), fmt::format("walls[{}]'s velocity", wi));
  if (c.open_boundary.enabled) consider(norm(c.open_boundary.velocity, D), "the inflow");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t fi = 0; fi < c.fluids.size(); ++fi) consider(norm(c.fluids[fi].velocity, D), fmt::format("fluid[{}]'s velocity", fi));
  for (const auto& fl : c.fluids) {  // any shape: its bounding box
    const Shape<D> shape = fluid_shape<D>(fl);
    lo = std::min(lo, shape.lo[D - 1]);
    hi = std::max(hi, shape.hi[D - 1]);
  }
  if (hi > lo) consider(std::sqrt(s.params.gravity.norm() * (hi - lo)), "√(g H) of the water");
  if (speed > 0.0 && s.params.c0 < 9.9 * speed)  // 10 √(g H) rounded down is the usual choice
    s.setup_notes.push_back(fmt::format(
        "note: c0 = {:.3g} m/s is {:.2g} times the fastest speed the case sets ({:.3g} m/s, {}); the weakly "
        "compressible model wants c0 ≥ 10 times the flow's fastest speed, and slams and jets can run faster "
        "than what drives them",
        s.params.c0, s.params.c0 / speed, speed, what));
}

}  // namespace

/// The inlet and outlet buffers of an [open_boundary]: `layers` lattice rows upstream of
/// domain.min[0] and downstream of domain.max[0], across the domain, outside walls and bodies.
namespace {
template <int D>
void seed_open_boundary(const Case& c, const Lattice<D>& lattice, const std::vector<WallGeometry<D>>& walls,
                        const std::vector<Shape<D>>& body_shapes, State<D>& s) {
  const auto& spec = c.open_boundary;
  const double dx = lattice.dx;
  const double support = 2.0 * s.params.h;
  // The reader checked that x is not periodic and that both planes lie on lattice lines.
  auto& ob = s.open;
  ob.enabled = true;
  ob.x_in = s.domain.lo[0];
  ob.x_out = s.domain.hi[0];
  const int layers = spec.layers > 0 ? spec.layers : static_cast<int>(std::ceil(support / dx - 1e-9));
  ob.width = layers * dx;
  ob.velocity = to_vec<D>(spec.velocity);
  ob.ramp_time = spec.ramp_time;
  ob.outlet_min_speed = spec.outlet_min_speed;

  auto& f = s.fluid;
  const double rho0 = s.params.rho0;
  const Vec<D> u_in = ob.inflow_velocity(0.0);
  Vec<D> u_out = u_in;
  u_out[0] = std::max(u_out[0], ob.outlet_min_speed * ob.velocity[0]);
  auto seed = [&](double x_lo, ParticleKind kind, const Vec<D>& u) {
    Vec<D> lo = s.domain.lo, hi = s.domain.hi;
    lo[0] = x_lo + 0.25 * dx;
    hi[0] = x_lo + ob.width - 0.25 * dx;
    lattice.for_each_in(lo, hi, [&](const Index&, const Vec<D>& x) {
      for (const auto& w : walls)
        if (w.in_solid(x)) return;
      for (const auto& b : body_shapes)
        if (b.contains(x)) return;
      f.pos.push_back(x);
      f.vel.push_back(u);
      f.rho.push_back(rho0);
      f.id.push_back(static_cast<std::int64_t>(f.pos.size() - 1));
      f.kind.push_back(static_cast<std::uint8_t>(kind));
    });
  };
  seed(ob.x_in - ob.width, ParticleKind::inlet, u_in);
  seed(ob.x_out, ParticleKind::outlet, u_out);
  ob.next_id = static_cast<std::int64_t>(f.pos.size());
}
}  // namespace

namespace {
/// A refined level's share of the case (build_levels): the fluid sites `keep_fluid` accepts,
/// wall ghosts within [lo, hi] only.
template <int D>
struct LevelClip {
  std::function<bool(const Vec<D>&)> keep_fluid;
  Vec<D> lo, hi;
};

template <int D>
State<D> build_level(const Case& c, const LevelClip<D>* clip);
}  // namespace

template <int D>
State<D> build_state(const Case& c) {
  return build_level<D>(c, nullptr);
}

namespace {
template <int D>
State<D> build_level(const Case& c, const LevelClip<D>* clip) {
  State<D> s;
  s.params = make_params<D>(c);
  const double dx = c.resolution.dx;
  const double support = 2.0 * s.params.h;
  std::vector<CaseProblem> problems;
  auto problem = [&](const SourceRef& src, std::string key, std::string msg) {
    problems.push_back({src.file.empty() ? c.file : src.file, src.line, std::move(key), std::move(msg)});
  };

  s.domain.lo = to_vec<D>(c.domain.min);
  s.domain.hi = to_vec<D>(c.domain.max);
  for (int k = 0; k < D; ++k)
    s.domain.periodic[k] = k < static_cast<int>(c.domain.periodic.size()) && c.domain.periodic[k];

  const Lattice<D> lattice{to_vec<D>(c.resolution.origin), dx};
  for (int k = 0; k < D; ++k) {
    if (!s.domain.periodic[k]) continue;
    const double n = (s.domain.hi[k] - s.domain.lo[k]) / dx;
    const double shift = (s.domain.lo[k] - lattice.origin[k]) / dx;
    if (std::abs(n - std::round(n)) > 1e-6 || std::abs(shift - std::round(shift)) > 1e-6)
      problem(c.domain.src, "domain",
              fmt::format("periodic axis {}: the domain length {} and its start must be whole multiples of "
                          "resolution.dx = {} from resolution.origin",
                          k, s.domain.hi[k] - s.domain.lo[k], dx));
    if (s.domain.hi[k] - s.domain.lo[k] < 3.0 * support)
      problem(
          c.domain.src, "domain",
          fmt::format("periodic axis {} must be at least three kernel supports (3·2h = {}) long", k, 3.0 * support));
  }
  if (!problems.empty()) throw CaseErrors(problems);

  // Ghosts: one per lattice site, the first wall that claims a site owns it.
  std::vector<WallGeometry<D>> walls;
  for (const auto& w : c.walls) walls.push_back(wall_geometry<D>(w, support));
  std::map<Index, std::size_t> ghost_site;
  auto& g = s.ghosts;
  g.volume = std::pow(dx, D);
  for (std::size_t wi = 0; wi < walls.size(); ++wi) {
    const auto& wg = walls[wi];
    WallInfo info{c.walls[wi].name.empty() ? fmt::format("wall{}", wi) : c.walls[wi].name,
                  c.walls[wi].slip == Slip::no_slip, 0};
    const Vec<D> uw = to_vec<D>(c.walls[wi].velocity);
    lattice.for_each_in(wg.lo(), wg.hi(), [&](const Index& idx, const Vec<D>& x) {
      if (!wg.holds_ghost(x) || !inside_periodic_range(s.domain, x)) return;
      if (clip != nullptr && ((x.array() < clip->lo.array()).any() || (x.array() > clip->hi.array()).any())) return;
      if (!ghost_site.emplace(idx, g.pos.size()).second) return;
      add_ghost<D>(g, s.params, x, uw, info.no_slip, static_cast<std::int32_t>(wi), Vec<D>::Zero());
      ++info.ghosts;
    });
    s.walls.push_back(info);
  }

  // Bodies: ghosts on the lattice inside each body, within one kernel support of its surface;
  // their positions are kept in the body frame. Fluid lattice points inside a body are dropped.
  std::vector<Shape<D>> body_shapes;
  std::vector<std::pair<std::size_t, VecField<D>>> fitted_sites;  // body index, its fitted particles (world)
  for (std::size_t bi = 0; bi < c.bodies.size(); ++bi) {
    BodySpec spec = c.bodies[bi];
    if (D == 2 && spec.shape == BodyShape::naca && spec.h_max > 0.0 && spec.angle == 0.0) {
      // An undulating profile's chord line is moved (by at most Δx/2) onto the nearest lattice
      // row, so that its thin tail holds a row of ghosts out to the trailing edge.
      const double o = lattice.origin[1];
      spec.leading_edge.at(1) = o + (std::round((spec.leading_edge.at(1) - o) / dx - 0.5) + 0.5) * dx;
    }
    const auto geom = body_geometry<D>(spec);
    body_shapes.push_back(geom.shape);
    // A body must start at least one spacing clear of every wall's solid, or there is no
    // fluid between them (a foil whose tail touched the tank's end wall was pushed off at
    // 1.5 m/s by the overlapping ghosts).
    {
      const std::string key = fmt::format("bodies[{}]", bi);
      Vec<D> pad = Vec<D>::Constant(dx);
      std::vector<std::size_t> touching(walls.size(), 0);
      lattice.for_each_in(geom.shape.lo - pad, geom.shape.hi + pad, [&](const Index&, const Vec<D>& x) {
        if (geom.shape.distance_to_surface(x) > dx && !geom.shape.contains(x)) return;
        for (std::size_t wi = 0; wi < walls.size(); ++wi)
          if (walls[wi].in_solid(x)) ++touching[wi];
      });
      for (std::size_t wi = 0; wi < walls.size(); ++wi)
        if (touching[wi] > 0)
          problem(spec.src, key,
                  fmt::format("reaches into wall '{}': {} lattice points inside the body or within one spacing of it "
                              "lie in the wall's solid",
                              s.walls[wi].name, touching[wi]));
    }
    RigidBody<D> body;
    body.name = spec.name;
    const double density = spec.density > 0.0 ? spec.density : s.params.rho0;
    body.mass = spec.mass > 0.0 ? spec.mass : density * geom.props.measure;
    body.inertia = spec.inertia > 0.0 ? spec.inertia : body.mass * geom.props.polar_moment / geom.props.measure;
    body.motion.x = geom.props.centroid;
    if constexpr (D == 2) body.motion.theta = spec.angle;
    for (int k = 0; k < RigidBody<D>::dofs; ++k) {
      const Motion m = spec.motion.at(k);
      body.mode[k] = m == Motion::free ? DofMode::free : m == Motion::prescribed ? DofMode::prescribed : DofMode::fixed;
      body.prescribed[k] = {spec.velocity.at(k), spec.amplitude.at(k), spec.frequency, spec.phase.at(k),
                            spec.ramp_time};
    }
    if constexpr (D == 3) {
      // A prescribed rotation turns the body about one world axis: the other two are fixed.
      for (int k = 3; k < 6; ++k)
        for (int j = 3; j < 6; ++j)
          if (j != k && body.mode[k] == DofMode::prescribed && body.mode[j] != DofMode::fixed)
            problem(
                spec.src, fmt::format("bodies[{}].motion", bi),
                fmt::format(
                    "a prescribed rotation (element {}) needs the other two rotations \"fixed\", element {} is \"{}\"",
                    k, j, word(spec.motion.at(j))));
      // The body-frame inertia tensor, diagonal: the shape's, or `inertia` as isotropic.
      for (int k = 0; k < 3; ++k)
        body.inertia_body[k] =
            spec.inertia > 0.0 ? spec.inertia
                               : body.mass * geom.props.axis_moments[static_cast<std::size_t>(k)] / geom.props.measure;
      for (int k = 0; k < 3; ++k)
        if (body.mode[3 + k] == DofMode::free) body.motion.omega_vec[k] = spec.velocity.at(3 + k);
    }
    for (int k = 0; k < D; ++k) {
      body.q0[k] = body.motion.x[k];
      if (body.mode[k] == DofMode::free) body.motion.v[k] = spec.velocity.at(k);
    }
    if constexpr (D == 2) {
      body.q0[2] = body.motion.theta;
      if (body.mode[2] == DofMode::free) body.motion.omega = spec.velocity.at(2);
    }
    apply_prescribed(body, 0.0);
    const Mat<D> Rt = rotation(body.motion).transpose();
    if (spec.shape == BodyShape::naca && spec.h_max > 0.0) {
      body.deformation.emplace();
      body.deformation->wave = Undulation{spec.chord, spec.h_max, spec.wavelength, spec.period, spec.ramp_time, 0.2};
      // The midline is inextensible with sin θ = ∂h/∂x (bodies/undulation.hpp): |∂h/∂x| < 1.
      if (const double slope = body.deformation->wave.largest_slope(); !(slope < 1.0))
        problem(spec.src, fmt::format("bodies[{}].h_max", bi),
                fmt::format("the travelling wave's largest slope h_max sqrt((2/(0.8 L))² + (2π/λ)²) = {:.4g} at the "
                            "tail must be below 1: an inextensible midline cannot move sideways by h(x, t) there "
                            "(h_max < {:.4g} for this chord and wavelength)",
                            slope, spec.h_max / slope));
      // The profile was laid with its leading edge at `leading_edge`, chord along +x, then
      // turned about its centroid: in the body frame the leading edge is where it was laid.
      const Vec<D> le = to_vec<D>(spec.leading_edge) - body.motion.x;
      body.leading_edge = {le[0], le[1]};
      body.deformation->thickness = std::stoi(spec.naca.substr(2)) / 100.0;
    }
    body.outline = shape_in_body_frame<D>(geom.shape, body.motion.x, Rt);
    const bool no_slip = spec.slip == Slip::no_slip;
    const auto owner = static_cast<std::int32_t>(-static_cast<long>(bi) - 1);
    auto add_body_ghost = [&](const Vec<D>& x, const Vec<D>& normal) {
      add_ghost<D>(g, s.params, x, Vec<D>::Zero(), no_slip, owner, Vec<D>(Rt * (x - body.motion.x)));
      g.body_normal.back() = Rt * normal;
    };
    std::size_t count = 0;
    const std::size_t first_ghost = g.pos.size();
    if constexpr (D == 2) {
      // The surface as a polygon; each ghost carries the normal of the face it belongs to.
      const auto surface = geom.shape.kind == Shape<D>::Kind::circle
                               ? circle_polygon(geom.shape.center, geom.shape.radius, dx / 8.0)
                               : geom.shape.vertices;
      if (spec.particles == Placement::fitted) {
        const auto layers = fitted_layers(surface, dx, support);
        VecField<D> sites;
        for (const auto& p : layers) {
          add_body_ghost(p.pos, p.normal);
          sites.push_back(p.pos);
        }
        fitted_sites.emplace_back(bi, std::move(sites));
        count = layers.size();
      } else {
        lattice.for_each_in(geom.shape.lo, geom.shape.hi, [&](const Index& idx, const Vec<D>& x) {
          if (!geom.shape.contains(x) || geom.shape.distance_to_surface(x) >= support) return;
          if (!ghost_site.emplace(idx, g.pos.size()).second) return;
          add_body_ghost(x, nearest_face_normal(surface, x));
          ++count;
        });
      }
      // Where the body is thinner than the kernel support, each face's ghosts continue through
      // it (geometry/body_layers.hpp) and the body is seen from one side (bodies/visibility.hpp),
      // but at its tips, where the faces meet: there its ghosts have no side and it is
      // transparent.
      const int layers = static_cast<int>(std::ceil(support / dx - 1e-9));
      const auto columns = spec.one_sided ? one_sided_columns(surface, dx, layers) : std::vector<BodyParticle>{};
      if (spec.one_sided && columns.empty())
        s.setup_notes.push_back(
            fmt::format("bodies[{}] ({}): one_sided, but nowhere thinner than the kernel support: seen from every side",
                        bi, body.name));
      if (!columns.empty()) {
        const auto silhouette = resample_polygon(surface, 0.25 * dx);
        const auto tips = tip_vertices(silhouette, tip_half_window * dx);
        auto at_tip = [&](const Eigen::Vector2d& x) {
          std::size_t best = 0;
          double d2 = std::numeric_limits<double>::infinity();
          for (std::size_t q = 0; q < silhouette.size(); ++q)
            if ((silhouette[q] - x).squaredNorm() < d2) {
              d2 = (silhouette[q] - x).squaredNorm();
              best = q;
            }
          return tips[best] != 0;
        };
        for (std::size_t k = first_ghost; k < g.pos.size(); ++k)
          if (at_tip(g.pos[k])) g.body_normal[k].setZero();
        std::size_t kept = 0;
        if (spec.particles == Placement::fitted) {
          for (const auto& p : columns) {
            if (at_tip(p.anchor)) continue;
            add_body_ghost(p.pos, p.normal);
            g.beyond.back() = p.outside ? 1 : 0;
            ++kept;
          }
        } else {
          // On the lattice, like the fluid and the body's own ghosts: at every lattice point
          // nearer an opposite face than one support, in the body or beyond it, a ghost of that face.
          const Vec<D> pad = Vec<D>::Constant(support);
          lattice.for_each_in(geom.shape.lo - pad, geom.shape.hi + pad, [&](const Index&, const Vec<D>& x) {
            double d = 0.0;
            const Eigen::Vector2d own = nearest_face_normal(surface, x, &d);
            if (own.squaredNorm() == 0.0 || d >= support || at_tip(x)) return;
            const auto far = nearest_opposite_face(surface, x, own);
            if (far.distance >= support) return;
            add_body_ghost(x, far.normal);
            g.beyond.back() = geom.shape.contains(x) ? 0 : 1;
            ++kept;
          });
        }
        for (std::size_t q = 0; q < silhouette.size(); ++q) {
          const Vec<D> r = Rt * (silhouette[q] - body.motion.x);
          body.silhouette.emplace_back(r[0], r[1]);
        }
        body.silhouette_tips = tips;
        s.setup_notes.push_back(fmt::format(
            "bodies[{}] ({}): thinner than the kernel support somewhere: seen from one side, with {} one-sided "
            "ghosts; {} of its outline's {} points at a tip",
            bi, body.name, kept, std::count(tips.begin(), tips.end(), std::uint8_t{1}), tips.size()));
      }
    } else {
      lattice.for_each_in(geom.shape.lo, geom.shape.hi, [&](const Index& idx, const Vec<D>& x) {
        if (!geom.shape.contains(x) || geom.shape.distance_to_surface(x) >= support) return;
        if (!ghost_site.emplace(idx, g.pos.size()).second) return;
        add_body_ghost(x, Vec<D>::Zero());
        ++count;
      });
    }
    if (count == 0)
      problem(spec.src, fmt::format("bodies[{}]", bi),
              fmt::format("holds no lattice point: the body is smaller than resolution.dx = {}", dx));
    s.bodies.push_back(body);
  }
  if (!problems.empty()) throw CaseErrors(problems);

  // Fluid: lattice points inside each block; overlapping blocks share a site once.
  auto& f = s.fluid;
  f.spacing = dx;
  std::map<Index, std::size_t> fluid_site;
  std::vector<std::size_t> block_start;  // block bi's particles are [block_start[bi], block_start[bi + 1])
  for (std::size_t bi = 0; bi < c.fluids.size(); ++bi) {
    const auto& spec = c.fluids[bi];
    const std::string key = fmt::format("fluid[{}]", bi);
    const Shape<D> shape = fluid_shape<D>(spec);
    block_start.push_back(f.pos.size());
    std::size_t outside = 0, placed = 0;
    std::vector<std::size_t> overlaps(walls.size(), 0);
    lattice.for_each_in(shape.lo, shape.hi, [&](const Index& idx, const Vec<D>& x) {
      if (!shape.contains(x)) return;
      bool out = false;
      for (int k = 0; k < D; ++k) out = out || x[k] < s.domain.lo[k] || x[k] > s.domain.hi[k];
      if (out) {
        ++outside;
        return;
      }
      bool in_wall = false;
      for (std::size_t wi = 0; wi < walls.size(); ++wi)
        if (walls[wi].in_solid(x)) {
          ++overlaps[wi];
          in_wall = true;
        }
      if (in_wall) return;
      for (const auto& bs : body_shapes)
        if (bs.contains(x)) return;  // the body displaces the fluid
      if (clip != nullptr && !clip->keep_fluid(x)) {
        ++placed;  // placed on another level
        return;
      }
      if (!fluid_site.emplace(idx, f.pos.size()).second) return;
      Vec<D> u;
      double rho;
      set_initial_fluid_state(spec, shape, s.params, x, u, rho);
      f.pos.push_back(x);
      f.vel.push_back(u);
      f.rho.push_back(rho);
      f.id.push_back(static_cast<std::int64_t>(f.pos.size() - 1));
      ++placed;
    });
    if (outside > 0)
      problem(spec.src, key,
              fmt::format("{} lattice points of this block lie outside the domain [{}] .. [{}]", outside,
                          fmt::join(c.domain.min, ", "), fmt::join(c.domain.max, ", ")));
    for (std::size_t wi = 0; wi < walls.size(); ++wi)
      if (overlaps[wi] > 0)
        problem(
            spec.src, key,
            fmt::format("overlaps wall '{}' ({}): {} particles would lie inside the solid", s.walls[wi].name,
                        c.walls[wi].src.line > 0 ? fmt::format("line {}", c.walls[wi].src.line) : std::string("walls"),
                        overlaps[wi]));
    if (placed == 0 && outside == 0)
      problem(spec.src, key, fmt::format("holds no lattice point: the block is smaller than resolution.dx = {}", dx));
  }
  if (!problems.empty()) throw CaseErrors(problems);
  if (f.pos.empty() && clip == nullptr) throw CaseErrors({{c.file, 0, "fluid", "the case has no fluid particle"}});
  block_start.push_back(f.pos.size());
  for (std::size_t bi = 0; bi < c.fluids.size(); ++bi)
    if (c.fluids[bi].arrangement == Arrangement::relaxed)
      relax_fluid_block<D>(c.fluids[bi], fmt::format("fluid[{}]", bi), lattice, walls, body_shapes, fluid_site,
                           block_start[bi], block_start[bi + 1], s);
  for (const auto& [bi, sites] : fitted_sites)
    relax_beside_fitted_body<D>(c, bi, body_shapes[bi], sites, walls, body_shapes, lattice, fluid_site, block_start, s);
  f.kind.assign(f.pos.size(), static_cast<std::uint8_t>(ParticleKind::fluid));
  if (c.open_boundary.enabled) seed_open_boundary<D>(c, lattice, walls, body_shapes, s);

  const std::size_t n = f.pos.size();
  f.p.resize(n);
  f.mass.resize(n);
  f.vol.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.p[i] = s.params.pressure(f.rho[i]);
    f.mass[i] = f.rho[i] * std::pow(dx, D);
    f.vol[i] = std::pow(dx, D);
  }
  f.drho.assign(n, 0.0);
  f.acc.assign(n, Vec<D>::Zero());
  f.lambda.assign(n, 1.0);
  f.surface.assign(n, static_cast<std::uint8_t>(SurfaceKind::interior));
  f.normal.assign(n, Vec<D>::Zero());
  f.shift.assign(n, Vec<D>::Zero());
  f.shift_normal.assign(n, Vec<D>::Zero());

  note_low_speed_of_sound<D>(c, s);

  // The grids cover the domain and every ghost, with one support of margin on open axes.
  s.grid_box = s.domain;
  for (const auto& x : g.pos)
    for (int k = 0; k < D; ++k)
      if (!s.domain.periodic[k]) {
        s.grid_box.lo[k] = std::min(s.grid_box.lo[k], x[k]);
        s.grid_box.hi[k] = std::max(s.grid_box.hi[k], x[k]);
      }
  for (int k = 0; k < D; ++k)
    if (!s.domain.periodic[k]) {
      s.grid_box.lo[k] -= support;
      s.grid_box.hi[k] += support;
    }
  if (s.open.enabled) {  // the buffers lie outside the domain along x
    s.grid_box.lo[0] -= s.open.width;
    s.grid_box.hi[0] += s.open.width;
  }
  return s;
}
}  // namespace


namespace {
/// The shape moved by d.
template <int D>
Shape<D> translated(Shape<D> shape, const Vec<D>& d) {
  shape.lo += d;
  shape.hi += d;
  shape.center += d;
  if constexpr (D == 2)
    for (auto& v : shape.vertices) v += d;
  return shape;
}

template <int D>
Shape<D> zone_shape(const RefinementSpec& z) {
  switch (z.shape) {
    case ZoneShape::box:
      return Shape<D>::make_box(to_vec<D>(z.min), to_vec<D>(z.max));
    case ZoneShape::circle:
      return Shape<D>::make_circle(to_vec<D>(z.center), z.radius);
    case ZoneShape::polygon: {
      std::vector<Eigen::Vector2d> v;
      for (const auto& p : z.vertices) v.emplace_back(p.at(0), p.at(1));
      return Shape<D>::make_polygon(v);
    }
    case ZoneShape::body:
      break;
  }
  return {};
}

/// Level k's zones from the specs, attached ones in the frames of `bodies` at t = 0.
template <int D>
void place_zones(const Case& c, const std::vector<RigidBody<D>>& bodies, Refinement<D>& r,
                 std::vector<CaseProblem>& problems) {
  r.zones.clear();
  for (std::size_t i = 0; i < c.refinement.size(); ++i) {
    const auto& spec = c.refinement[i];
    RefinementZone<D> z;
    z.name = spec.name;
    z.level = spec.level;
    z.grow = spec.distance;
    if (spec.shape != ZoneShape::body) z.shape = zone_shape<D>(spec);
    if (!spec.body.empty()) {
      const auto it =
          std::find_if(bodies.begin(), bodies.end(), [&](const RigidBody<D>& b) { return b.name == spec.body; });
      if (it == bodies.end()) {
        std::vector<std::string> names;
        for (const auto& b : bodies) names.push_back(b.name);
        problems.push_back({spec.src.file.empty() ? c.file : spec.src.file, spec.src.line, "body",
                            fmt::format("no body named '{}' (bodies: {})", spec.body,
                                        names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", ")))});
        continue;
      }
      z.body = static_cast<int>(it - bodies.begin());
      if (spec.shape == ZoneShape::body) {
        z.shape = it->outline;
        z.outline = true;
        z.bends = it->undulates();
      } else {
        z.shape = shape_in_body_frame<D>(z.shape, it->motion.x, rotation(it->motion).transpose());
      }
    }
    r.zones.push_back(std::move(z));
  }
}
}  // namespace

template <int D>
LevelSet<D> build_levels(const Case& c) {
  LevelSet<D> out;
  if (c.refinement.empty()) {
    out.states.push_back(build_state<D>(c));
    return out;
  }
  std::vector<CaseProblem> problems;
  auto problem = [&](const SourceRef& src, std::string key, std::string msg) {
    problems.push_back({src.file.empty() ? c.file : src.file, src.line, std::move(key), std::move(msg)});
  };
  int L = 0;
  for (const auto& z : c.refinement) L = std::max(L, z.level);
  for (int k = 1; k < L; ++k)
    if (std::none_of(c.refinement.begin(), c.refinement.end(), [k](const RefinementSpec& z) { return z.level == k; }))
      for (const auto& z : c.refinement)
        if (z.level > k)
          problem(z.src, "level",
                  fmt::format("a zone of level {} lies inside zones of level {}, and the case has none", z.level, k));
  if (!problems.empty()) throw CaseErrors(problems);

  auto& ref = out.refinement;
  const double dx0 = c.resolution.dx;
  auto dx_of = [&](int k) { return dx0 / std::pow(2.0, k); };
  for (int k = 1; k <= L; ++k) ref.bands.push_back(refinement_bands(dx_of(k - 1), c.resolution.h_over_dx * dx_of(k)));
  ref.body_level = c.bodies.empty() ? 0 : L;
  ref.per_level_dt = c.time.refinement == RefinedDt::per_level;
  for (int k = 0; k < D; ++k)
    if (k < static_cast<int>(c.domain.periodic.size()) && c.domain.periodic[k])
      ref.period[k] = c.domain.max[static_cast<std::size_t>(k)] - c.domain.min[static_cast<std::size_t>(k)];

  out.states.push_back(build_state<D>(c));
  place_zones<D>(c, out.states[0].bodies, ref, problems);
  if (!problems.empty()) throw CaseErrors(problems);
  for (int k = 1; k <= L; ++k) {
    const auto& bands = ref.bands[static_cast<std::size_t>(k - 1)];
    Case ck = c;
    ck.resolution.dx = dx_of(k);
    ck.open_boundary.enabled = false;
    const ZoneDistance<D> phi(ref, k, out.states[0].bodies, 0.0, bands.unsplit + dx_of(k - 1));
    LevelClip<D> clip;
    // The level's particles: its lattice sites whose cell of the coarser lattice lies within
    // the split band or a coarse spacing beyond it; keep_daughters_of_split_mothers below then
    // keeps those whose nearest coarser particle is marked split, wherever those particles lie.
    const Vec<D> origin = to_vec<D>(c.resolution.origin);
    const double dx_coarse = dx_of(k - 1);
    clip.keep_fluid = [&phi, &bands, origin, dx_coarse](const Vec<D>& x) {
      Vec<D> mother;
      for (int a = 0; a < D; ++a)
        mother[a] = origin[a] + (std::floor((x[a] - origin[a]) / dx_coarse) + 0.5) * dx_coarse;
      return phi(mother) < bands.split + dx_coarse;
    };
    // Walls' ghosts near the zones only (everywhere if a zone moves with a body).
    clip.lo = Vec<D>::Constant(-std::numeric_limits<double>::infinity());
    clip.hi = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    bool fixed = true;
    Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& z : ref.zones) {
      if (z.level != k) continue;
      fixed = fixed && z.body < 0;
      lo = lo.cwiseMin(Vec<D>(z.shape.lo.array() - z.grow));
      hi = hi.cwiseMax(Vec<D>(z.shape.hi.array() + z.grow));
    }
    if (fixed) {
      const double reach = bands.unsplit + 2.0 * c.resolution.h_over_dx * dx_of(k) + dx_of(k - 1);
      clip.lo = lo.array() - reach;
      clip.hi = hi.array() + reach;
    }
    out.states.push_back(build_level<D>(ck, &clip));
  }
  // The bodies live on the finest level: zones attached to them follow its bodies' frames (an
  // undulating profile is moved onto its level's lattice rows, by less than a spacing).
  if (ref.body_level > 0) {
    const auto& fine_bodies = out.states[static_cast<std::size_t>(L)].bodies;
    const auto& coarse_bodies = out.states[0].bodies;
    for (auto& z : ref.zones) {
      if (z.body < 0) continue;
      const auto& b = fine_bodies[static_cast<std::size_t>(z.body)];
      const auto& b0 = coarse_bodies[static_cast<std::size_t>(z.body)];
      if (z.outline)
        z.shape = b.outline;
      else
        z.shape = translated<D>(z.shape, Vec<D>(rotation(b.motion).transpose() * (b0.motion.x - b.motion.x)));
    }
    for (int k = 0; k < L; ++k) {  // the coarser levels keep no body: their particles there are passive
      auto& s = out.states[static_cast<std::size_t>(k)];
      std::vector<std::uint32_t> keep;
      for (std::size_t g = 0; g < s.ghosts.size(); ++g)
        if (s.ghosts.owner[g] >= 0) keep.push_back(static_cast<std::uint32_t>(g));
      gather(s.ghosts, s.ghosts.size(), keep);
      s.bodies.clear();
    }
  }
  const auto& body_state = out.states[static_cast<std::size_t>(ref.body_level)];
  std::vector<ZoneDistance<D>> phi;
  for (int k = 1; k <= L; ++k)
    phi.emplace_back(ref, k, body_state.bodies, 0.0, ref.bands[static_cast<std::size_t>(k - 1)].unsplit + dx_of(k - 1));
  auto first_zone = [&](int k) -> const RefinementSpec& {
    return *std::find_if(c.refinement.begin(), c.refinement.end(), [k](const RefinementSpec& z) { return z.level == k; });
  };
  for (int k = 0; k <= L; ++k) {
    auto& f = out.states[static_cast<std::size_t>(k)].fluid;
    if (k >= 1)  // level k − 1's marks are set (the previous pass)
      keep_daughters_of_split_mothers<D>(f, out.states[static_cast<std::size_t>(k - 1)].fluid,
                                         out.states[static_cast<std::size_t>(k)].domain);
    f.split.assign(f.size(), 0);
    if (k < L) {
      const auto& next = phi[static_cast<std::size_t>(k)];
      const double split = ref.bands[static_cast<std::size_t>(k)].split;
      for (std::size_t i = 0; i < f.size(); ++i) f.split[i] = next(f.pos[i]) < split ? 1 : 0;
    }
    update_activity<D>(f, k >= 1 ? &phi[static_cast<std::size_t>(k - 1)] : nullptr,
                       k >= 1 ? ref.bands[static_cast<std::size_t>(k - 1)].guard : 0.0,
                       k < L ? &phi[static_cast<std::size_t>(k)] : nullptr,
                       k < L ? ref.bands[static_cast<std::size_t>(k)].deep : 0.0);
    // Nested deeply enough: a level-k particle's sources on level k − 1 must be active there.
    if (k >= 2) {
      const double h_coarse = c.resolution.h_over_dx * dx_of(k - 1);
      double worst = -std::numeric_limits<double>::infinity();
      for (const auto& x : f.pos) worst = std::max(worst, phi[static_cast<std::size_t>(k - 2)](x) + 2.0 * h_coarse);
      if (worst > 0.0)
        problem(first_zone(k).src, "level",
                fmt::format("the level-{} zones must lie inside the level-{} zones by at least {:.4g} (their band "
                            "{:.4g} and one kernel support of level {}, 2h = {:.4g}); they come {:.4g} too near",
                            k, k - 1, ref.bands[static_cast<std::size_t>(k - 1)].split + 2.0 * h_coarse,
                            ref.bands[static_cast<std::size_t>(k - 1)].split, k - 1, 2.0 * h_coarse, worst));
    }
  }
  if (ref.body_level > 0) {  // no active particle of a coarser level may see a body
    const auto& s = body_state;
    const double reach = 2.0 * c.resolution.h_over_dx * dx_of(L - 1) + dx_of(L);
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      double worst = -std::numeric_limits<double>::infinity();
      for (std::size_t g = 0; g < s.ghosts.size(); ++g)
        if (s.ghosts.owner[g] == -static_cast<std::int32_t>(b) - 1)
          worst = std::max(worst, phi[static_cast<std::size_t>(L - 1)](s.ghosts.pos[g]) + reach);
      if (worst > 0.0)
        problem(c.bodies[b].src, "bodies",
                fmt::format("body '{}' must lie inside the finest refinement zones (level {}) by at least {:.4g} "
                            "(a kernel support of level {} and a spacing); it comes {:.4g} too near their edge",
                            s.bodies[b].name, L, reach, L - 1, worst));
    }
  }
  {  // the open boundaries' buffers stay on level 0, clear of the zones
    const auto& f0 = out.states[0].fluid;
    const double unsplit = ref.bands[0].unsplit;
    for (std::size_t i = 0; i < f0.size(); ++i)
      if (f0.is_buffer(i) && phi[0](f0.pos[i]) < unsplit) {
        problem(first_zone(1).src, "refinement",
                fmt::format("reaches the open boundary's buffers: keep the level-1 zones {:.4g} from the inlet and "
                            "outlet planes",
                            unsplit));
        break;
      }
  }
  if (!problems.empty()) throw CaseErrors(problems);
  for (int k = 1; k <= L; ++k) out.states[static_cast<std::size_t>(k)].setup_notes.clear();
  return out;
}

template LevelSet<2> build_levels<2>(const Case&);
template LevelSet<3> build_levels<3>(const Case&);
template State<2> build_state<2>(const Case&);
template State<3> build_state<3>(const Case&);
template FluidParams<2> make_params<2>(const Case&);
template FluidParams<3> make_params<3>(const Case&);

}  // namespace dp
