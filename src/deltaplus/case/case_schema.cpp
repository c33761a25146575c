// The key lists of the case schema (case_schema.hpp) and what is derived from them alone:
// TOML values, comparisons and the reference tables of docs/cases.md.
#include "deltaplus/case/case_schema.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace dp {

bool Range::contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }

bool Range::bounded() const { return !std::isinf(lo) || !std::isinf(hi); }

std::string Range::describe() const {
  if (std::isinf(hi)) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (std::isinf(lo)) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return fmt::format("in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

namespace schema {

int elements(Count count, int dim) {
  switch (count) {
    case Count::axes:
      return dim;
    case Count::horizontal:
      return dim > 0 ? dim - 1 : 0;
    case Count::dofs:
      return dim == 3 ? 6 : 3;
    case Count::points:
      return 2;
    case Count::matrix:
      return dim;
  }
  return dim;
}

bool Context::ok(std::string_view key) const { return std::find(failed.begin(), failed.end(), key) == failed.end(); }

namespace {

// ---- rules: when a key applies -------------------------------------------------------------

Use required(std::string why = {}) { return {Use::required, std::move(why)}; }
Use reject(std::string why) { return {Use::reject, std::move(why)}; }
const Use optional{};
const Use skip{Use::skip, {}};

Use must(const auto&, const Context&) { return required(); }

// [[fluid]]: the geometry keys of each shape.
std::string fluid_takes(FluidShape shape) {
  switch (shape) {
    case FluidShape::box:
      return "does not apply to a box (a box takes min and max)";
    case FluidShape::polygon:
      return "does not apply to a polygon (a polygon takes vertices)";
    case FluidShape::circle:
      return "does not apply to a circle (a circle takes center and radius)";
  }
  return {};
}
template <FluidShape S>
Use fluid_geometry(const FluidSpec& f, const Context& c) {
  if (!c.ok("shape")) return skip;
  if (f.shape != S) return reject(fluid_takes(f.shape));
  if (S == FluidShape::box) return required(" (a box needs min and max)");
  if (S == FluidShape::circle) return required(" (a circle needs center and radius)");
  return c.dim == 3 ? skip : required(" (a polygon needs vertices)");  // 3D: refused after the pass
}
Use fluid_center(const FluidSpec& f, const Context& c) {
  return c.ok("shape") && f.shape == FluidShape::circle ? required(" (a circle needs center and radius)") : optional;
}
Use taylor_green_only(const FluidSpec& f, const Context&) {
  return f.profile == Profile::taylor_green ? optional : reject("applies only to profile = \"taylor_green\"");
}
Use hydrostatic_only(const FluidSpec& f, const Context&) {
  return f.hydrostatic ? optional : reject("applies only with hydrostatic = true");
}
Use relaxed_only(const FluidSpec& f, const Context&) {
  return f.arrangement == Arrangement::relaxed ? optional : reject("applies only to arrangement = \"relaxed\"");
}

// [[walls]]
Use wall_min_max(const WallSpec& w, const Context& c) {
  if (!c.ok("shape")) return skip;
  if (w.shape == WallShape::polygon) return reject("does not apply to a polygon (a polygon takes vertices)");
  return required(fmt::format(" (a {} needs min and max)", word(w.shape)));
}
Use wall_vertices(const WallSpec& w, const Context& c) {
  if (!c.ok("shape")) return skip;
  if (w.shape != WallShape::polygon)
    return reject(fmt::format("does not apply to a {} (it takes min and max)", word(w.shape)));
  return c.dim == 3 ? skip : required(" (a polygon needs vertices)");
}
Use tank_only(const WallSpec& w, const Context& c) {
  if (w.shape == WallShape::tank) return optional;
  return c.ok("shape") ? reject("applies only to shape = \"tank\"") : skip;
}

// [[bodies]]
template <BodyShape S>
Use body_only(const BodySpec& b, const Context& c) {
  if (!c.ok("shape")) return skip;
  return b.shape == S ? optional : reject(fmt::format("applies only to shape = \"{}\"", word(S)));
}
template <BodyShape S>
Use body_needs(const BodySpec& b, const Context& c) {
  const Use use = body_only<S>(b, c);
  if (use.kind != Use::optional) return use;
  switch (S) {
    case BodyShape::circle:
      return required(" (a circle needs center and radius)");
    case BodyShape::box:
      return required(" (a box needs center and size)");
    case BodyShape::polygon:
      return c.dim == 3 ? skip : required(" (a polygon needs vertices)");
    case BodyShape::naca:
      return required(" (a NACA profile needs chord and leading_edge)");
  }
  return use;
}
Use body_center(const BodySpec& b, const Context& c) {
  if (!c.ok("shape")) return skip;
  if (b.shape == BodyShape::circle) return required(" (a circle needs center and radius)");
  if (b.shape == BodyShape::box) return required(" (a box needs center and size)");
  return reject("applies to circles and boxes (the other shapes' reference point is their centroid)");
}
Use undulation(const BodySpec& b, const Context& c) {
  const Use use = body_only<BodyShape::naca>(b, c);
  if (use.kind != Use::optional) return use;
  // The travelling wave of the fish (Sun et al. 2018): h_max > 0 switches it on.
  return b.h_max > 0.0 ? required(" (an undulating profile needs h_max, wavelength and period)") : skip;
}
Use two_d_only(const BodySpec&, const Context& c) {
  return c.dim == 3 ? reject("does not apply to a 3D body (it takes reference_area)") : optional;
}
Use two_d_only_quiet(const BodySpec&, const Context& c) { return c.dim == 3 ? reject("is for 2D bodies") : optional; }
Use fitted_2d_only(const BodySpec& b, const Context& c) {
  return c.dim == 3 && b.particles == Placement::fitted
             ? reject("\"fitted\" is for 2D bodies (3D bodies are laid on the lattice)")
             : optional;
}
Use three_d_only(const BodySpec&, const Context& c) {
  return c.dim == 3 ? optional
                    : reject("does not apply to a 2D body (it takes reference_length: forces are per unit span)");
}

}  // namespace

// ---- the keys ------------------------------------------------------------------------------

template <>
const std::vector<Key<CaseInfo>>& keys<CaseInfo>() {
  static const std::vector<Key<CaseInfo>> k = {
      {.name = "name",
       .field = &CaseInfo::name,
       .doc = "the case's name; the default output folder is `output/<name>`",
       .default_note = "the file name without `.toml` (`case` when that is not a folder name)",
       .allowed_note = "letters, digits, `_`, `-`, `.`; not starting with `.`"},
      {.name = "description", .field = &CaseInfo::description, .doc = "one line, shown by `deltaplus cases`"},
      {.name = "dimension",
       .field = &CaseInfo::dimension,
       .doc = "number of space dimensions; sets the length of every vector",
       .allowed_note = "`2` or `3`"},
  };
  return k;
}

template <>
const std::vector<Key<DomainSpec>>& keys<DomainSpec>() {
  static const std::vector<Key<DomainSpec>> k = {
      {.name = "min",
       .field = &DomainSpec::min,
       .doc = "lower corner of the region the fluid may occupy",
       .rule = must,
       .default_note = "**required**",
       .allowed_note = "`min < max` on every axis"},
      {.name = "max", .field = &DomainSpec::max, .doc = "upper corner", .rule = must, .default_note = "**required**"},
      {.name = "periodic",
       .field = &DomainSpec::periodic,
       .doc = "which axes are periodic (`[true, false]`: periodic in x)",
       .zeros = true},
  };
  return k;
}

template <>
const std::vector<Key<ResolutionSpec>>& keys<ResolutionSpec>() {
  static const std::vector<Key<ResolutionSpec>> k = {
      {.name = "dx",
       .field = &ResolutionSpec::dx,
       .doc = "particle spacing Δx",
       .range = positive,
       .rule = must,
       .default_note = "**required**"},
      {.name = "h_over_dx",
       .field = &ResolutionSpec::h_over_dx,
       .doc = "smoothing length h = `h_over_dx`·Δx (kernel support 2h)",
       .range = {1.0, 4.0}},
      {.name = "origin",
       .field = &ResolutionSpec::origin,
       .doc = "lattice origin: particles sit at `origin + (k + ½)Δx`",
       .zeros = true},
  };
  return k;
}

template <>
const std::vector<Key<PhysicsSpec>>& keys<PhysicsSpec>() {
  static const std::vector<Key<PhysicsSpec>> k = {
      {.name = "rho0", .field = &PhysicsSpec::rho0, .doc = "reference density ρ0", .range = positive},
      {.name = "c0",
       .field = &PhysicsSpec::c0,
       .doc = "artificial speed of sound; ≥ 10× the largest velocity (and ≥ 10·√(gH) with a free surface)",
       .range = positive,
       .rule = must,
       .default_note = "**required**"},
      {.name = "nu", .field = &PhysicsSpec::nu, .doc = "physical kinematic viscosity ν", .range = non_negative},
      {.name = "alpha",
       .field = &PhysicsSpec::alpha,
       .doc = "artificial viscosity coefficient α (0.01–0.05 for inviscid runs)",
       .range = non_negative},
      {.name = "delta",
       .field = &PhysicsSpec::delta,
       .doc = "δ of the δ-SPH diffusive term (Antuono et al. 2010); `0` switches it off",
       .range = non_negative},
      {.name = "gravity",
       .field = &PhysicsSpec::gravity,
       .doc = "body force per unit mass, e.g. `[0.0, -9.81]`",
       .zeros = true},
      {.name = "background_pressure",
       .field = &PhysicsSpec::background_pressure,
       .doc = "p_b added in the equation of state (confined flows)",
       .range = non_negative},
      {.name = "viscous_term",
       .field = word_ref<&PhysicsSpec::viscous_term>(),
       .doc = "form of the viscous term (docs/theory.md, \"Momentum\"): Monaghan–Cleary `Σ π_ij ∇W V` conserves "
              "angular momentum but is anisotropic on a lattice (+3.9 % dissipation of a Taylor–Green mode on the "
              "square lattice at h = 2Δx); Morris `2ν Σ (u_j − u_i) F V` needs only second moments of the "
              "distribution (the Taylor–Green case uses it)"},
      {.name = "tic", .field = &PhysicsSpec::tic, .doc = "tensile-instability control in the pressure term"},
      {.name = "ghost_pressure_clamp",
       .field = &PhysicsSpec::ghost_pressure_clamp,
       .doc = "clamp extrapolated wall (ghost) pressures at ≥ p_b; recommended where a free surface meets a wall "
              "(the shipped free-surface cases set it): without it a particle in tension at a wall can drag the "
              "ghost pressures negative and run into the wall"},
  };
  return k;
}

template <>
const std::vector<Key<TimeSpec>>& keys<TimeSpec>() {
  static const std::vector<Key<TimeSpec>> k = {
      {.name = "end",
       .field = &TimeSpec::end,
       .doc = "end time",
       .range = positive,
       .rule = must,
       .default_note = "**required**"},
      {.name = "cfl",
       .field = &TimeSpec::cfl,
       .doc = "acoustic CFL number: Δt = `cfl`·h/(c0 + U_max) (also force and viscous limits)",
       .range = {0.0, 3.0, true, false}},
      {.name = "dt_max", .field = &TimeSpec::dt_max, .doc = "upper bound on Δt; `0`: none", .range = non_negative},
      {.name = "output_interval",
       .field = &TimeSpec::output_interval,
       .doc = "interval of VTK frames and diagnostics; `0`: `end`/50",
       .range = non_negative},
      {.name = "probe_interval",
       .field = &TimeSpec::probe_interval,
       .doc = "interval of `probes.csv` rows; `0`: every step",
       .range = non_negative},
      {.name = "refinement",
       .field = word_ref<&TimeSpec::refinement>(),
       .doc = "the Δt of a refined run's levels: `\"global\"`, the finest level's for every level; "
              "`\"per_level\"`, each level its own (a level takes two steps per step of the level around it; "
              "experimental: 1.4× faster on the refined cylinder, its error grows with time on a refined Taylor–Green band, "
              "a vortex carried out of a zone stops it)"},
  };
  return k;
}

template <>
const std::vector<Key<ShiftingSpec>>& keys<ShiftingSpec>() {
  static const std::vector<Key<ShiftingSpec>> k = {
      {.name = "mode", .field = word_ref<&ShiftingSpec::mode>(), .doc = "`\"none\"` switches shifting off"},
      {.name = "R",
       .field = &ShiftingSpec::R,
       .doc = "anti-clustering coefficient (Sun et al. 2017)",
       .range = non_negative},
      {.name = "n", .field = &ShiftingSpec::n, .doc = "its exponent", .range = positive},
      {.name = "lambda_surface",
       .field = &ShiftingSpec::lambda_surface,
       .doc = "λ ≤ this: free-surface particle (Marrone et al. 2010)",
       .range = unit_interval,
       .allowed_note = "`< lambda_interior`"},
      {.name = "lambda_interior",
       .field = &ShiftingSpec::lambda_interior,
       .doc = "λ > this: interior particle; in between, the scan-region test decides",
       .range = unit_interval},
      {.name = "lambda_tangential",
       .field = &ShiftingSpec::lambda_tangential,
       .doc = "in the free-surface region: no shift below, shift along the surface above",
       .range = unit_interval},
      {.name = "max_shift",
       .field = &ShiftingSpec::max_shift,
       .doc = "cap on the shift as a fraction of Δx (a safety limiter; counted when it acts)",
       .range = {0.0, 1.0, true, false}},
      {.name = "density_update",
       .field = word_ref<&ShiftingSpec::density_update>(),
       .doc = "`\"divergence\"`: an interior particle's density follows its volume through the shift, ρ ← ρ (1 − "
              "∇·δr) (docs/theory.md, \"The density through the shift\"); use it in closed volumes without a free "
              "surface (the fish cases do), where nothing else holds the mean density: without it a swimming "
              "fish's tank lost 0.46 % of its fluid volume in 10 periods and the whole fluid drifted with the fish"},
      {.name = "pin_contact_line",
       .field = &ShiftingSpec::pin_contact_line,
       .doc = "where the free surface meets a wall (a free-surface-region particle with a ghost and a surface "
              "particle within 2Δx), no shift along the wall either: δr̂ = 0 in 2D, along the contact line in 3D "
              "(docs/theory.md); `false`: Sun et al. 2017's projection alone"},
      {.name = "at_walls",
       .field = word_ref<&ShiftingSpec::at_walls>(),
       .doc = "`\"tangential\"`: a particle with wall or body ghosts in its kernel is shifted only along the wall "
              "(the part along Σ_g ∇W V_g removed) — the dam-break front then stays as close to Martin & Moyce as "
              "without shifting, the field next to walls is no smoother than unshifted (docs/theory.md, \"Shifting "
              "at walls\"); the shipped dam breaks use it; in a refined run it holds on the coarsest level, the finer "
              "levels shift fully (their particles are daughters, not on a lattice row off the wall: docs/theory.md). "
              "`\"full\"`: Sun et al. 2017, for closed and body flows"},
  };
  return k;
}

template <>
const std::vector<Key<FluidSpec>>& keys<FluidSpec>() {
  static const std::vector<Key<FluidSpec>> k = {
      {.name = "name",
       .field = &FluidSpec::name,
       .doc = "",
       .default_note = "`fluid<i>`",
       .allowed_note = "unique among the fluids"},
      {.name = "shape",
       .field = word_ref<&FluidSpec::shape>(),
       .doc = "a circle is a sphere in 3D; polygons are 2D only"},
      {.name = "min",
       .field = &FluidSpec::min,
       .doc = "lower corner of the box",
       .rule = fluid_geometry<FluidShape::box>,
       .default_note = "**required** for a box",
       .allowed_note = "`min < max` on every axis; box only"},
      {.name = "max",
       .field = &FluidSpec::max,
       .doc = "upper corner of the box",
       .rule = fluid_geometry<FluidShape::box>,
       .default_note = "**required** for a box",
       .allowed_note = "box only"},
      {.name = "vertices",
       .field = &FluidSpec::vertices,
       .doc = "the polygon's corners, in order",
       .rule = fluid_geometry<FluidShape::polygon>,
       .count = Count::points,
       .default_note = "**required** for a polygon",
       .allowed_note = "at least 3, enclosing some area; polygon only"},
      {.name = "radius",
       .field = &FluidSpec::radius,
       .doc = "",
       .range = positive,
       .rule = fluid_geometry<FluidShape::circle>,
       .default_note = "**required** for a circle",
       .allowed_note = "circle only"},
      {.name = "center",
       .field = &FluidSpec::center,
       .doc = "the circle's centre; for every shape the origin of `velocity_gradient`",
       .rule = fluid_center,
       .default_note = "**required** for a circle; otherwise the middle of the block's bounding box"},
      {.name = "velocity", .field = &FluidSpec::velocity, .doc = "uniform initial velocity", .zeros = true},
      {.name = "velocity_gradient",
       .field = &FluidSpec::velocity_gradient,
       .doc = "adds G·(x − `center`) to the initial velocity; `[[0, -1], [1, 0]]` is a rigid rotation",
       .count = Count::matrix,
       .zeros = true},
      {.name = "profile",
       .field = word_ref<&FluidSpec::profile>(),
       .doc = "an initial velocity (and pressure) field added on top"},
      {.name = "amplitude",
       .field = &FluidSpec::amplitude,
       .doc = "U in u = U sin(2πx/L) cos(2πy/L), v = −U cos(2πx/L) sin(2πy/L)",
       .rule = taylor_green_only,
       .allowed_note = "only with `profile = \"taylor_green\"`"},
      {.name = "wavelength",
       .field = &FluidSpec::wavelength,
       .doc = "L",
       .range = positive,
       .rule = taylor_green_only,
       .allowed_note = "only with `profile = \"taylor_green\"`"},
      {.name = "hydrostatic",
       .field = &FluidSpec::hydrostatic,
       .doc = "initial pressure ρ0 \\|g\\| (`surface` − height)"},
      {.name = "surface",
       .field = &FluidSpec::surface,
       .doc = "free-surface height (along the last axis) for the hydrostatic pressure",
       .rule = hydrostatic_only,
       .omit_default = true,
       .default_note = "the top of the block",
       .allowed_note = "only with `hydrostatic = true`"},
      {.name = "arrangement",
       .field = word_ref<&FluidSpec::arrangement>(),
       .doc = "initial particle positions: the lattice, or the lattice perturbed and then relaxed by pseudo-time "
              "iterations of the δ+ shifting law among the frozen lattice sites around the block (docs/theory.md, "
              "\"Initial particle distribution\"); the initial velocity and pressure are set at the relaxed "
              "positions"},
      {.name = "relax_noise",
       .field = &FluidSpec::relax_noise,
       .doc = "initial perturbation, uniform in ±`relax_noise`·Δx per component",
       .range = {0.0, 0.5},
       .rule = relaxed_only,
       .allowed_note = "only with `arrangement = \"relaxed\"`"},
      {.name = "relax_iterations",
       .field = &FluidSpec::relax_iterations,
       .doc = "at most this many relaxation iterations (the Taylor–Green box converges in 400–800)",
       .range = {1.0, inf},
       .rule = relaxed_only,
       .allowed_note = "only with `\"relaxed\"`"},
      {.name = "relax_tolerance",
       .field = &FluidSpec::relax_tolerance,
       .doc = "stop once the largest move of an iteration is below `relax_tolerance`·Δx",
       .range = positive,
       .rule = relaxed_only,
       .allowed_note = "only with `\"relaxed\"`"},
      {.name = "relax_seed",
       .field = &FluidSpec::relax_seed,
       .doc = "seed of the noise (std::mt19937_64: the same particles on every platform and thread count)",
       .range = non_negative,
       .rule = relaxed_only,
       .allowed_note = "only with `\"relaxed\"`"},
  };
  return k;
}

template <>
const std::vector<Key<WallSpec>>& keys<WallSpec>() {
  static const std::vector<Key<WallSpec>> k = {
      {.name = "name",
       .field = &WallSpec::name,
       .doc = "",
       .default_note = "`wall<i>`",
       .allowed_note = "unique among the walls"},
      {.name = "shape",
       .field = word_ref<&WallSpec::shape>(),
       .doc = "box: a solid block; tank: a container around `min`..`max`; polygon: a solid polygon (2D)"},
      {.name = "min",
       .field = &WallSpec::min,
       .doc = "box: the solid's lower corner; tank: its inner (fluid) side's",
       .rule = wall_min_max,
       .default_note = "**required** for box and tank",
       .allowed_note = "`min < max` on every axis"},
      {.name = "max",
       .field = &WallSpec::max,
       .doc = "the upper corner",
       .rule = wall_min_max,
       .default_note = "**required** for box and tank"},
      {.name = "vertices",
       .field = &WallSpec::vertices,
       .doc = "the solid's corners, in order",
       .rule = wall_vertices,
       .count = Count::points,
       .default_note = "**required** for a polygon",
       .allowed_note = "at least 3, enclosing some area; polygon only"},
      {.name = "top",
       .field = &WallSpec::top,
       .doc = "the tank is closed on top too",
       .rule = tank_only,
       .allowed_note = "tank only"},
      {.name = "velocity",
       .field = &WallSpec::velocity,
       .doc = "prescribed wall velocity (a moving lid)",
       .zeros = true},
      {.name = "slip", .field = word_ref<&WallSpec::slip>(), .doc = "no-slip walls take part in the viscous term"},
  };
  return k;
}

template <>
const std::vector<Key<BodySpec>>& keys<BodySpec>() {
  static const std::vector<Key<BodySpec>> k = {
      {.name = "name",
       .field = &BodySpec::name,
       .doc = "used in the `bodies.csv` column names",
       .default_note = "`body<i>`",
       .allowed_note = "unique among the bodies"},
      {.name = "shape", .field = word_ref<&BodySpec::shape>(), .doc = "3D: circle = sphere, or box"},
      {.name = "center",
       .field = &BodySpec::center,
       .doc = "the centre",
       .rule = body_center,
       .default_note = "**required** for circle and box",
       .allowed_note = "circle and box only"},
      {.name = "radius",
       .field = &BodySpec::radius,
       .doc = "",
       .range = positive,
       .rule = body_needs<BodyShape::circle>,
       .default_note = "**required** for a circle"},
      {.name = "size",
       .field = &BodySpec::size,
       .doc = "side lengths, centred on `center`",
       .rule = body_needs<BodyShape::box>,
       .default_note = "**required** for a box",
       .allowed_note = "every side `> 0`"},
      {.name = "vertices",
       .field = &BodySpec::vertices,
       .doc = "corners in the case's coordinates",
       .rule = body_needs<BodyShape::polygon>,
       .count = Count::points,
       .default_note = "**required** for a polygon",
       .allowed_note = "at least 3, enclosing some area"},
      {.name = "naca",
       .field = &BodySpec::naca,
       .doc = "NACA 4-digit designation (camber, its position, thickness), closed trailing edge",
       .rule = body_only<BodyShape::naca>,
       .allowed_note = "4 digits"},
      {.name = "chord",
       .field = &BodySpec::chord,
       .doc = "chord length",
       .range = positive,
       .rule = body_needs<BodyShape::naca>,
       .default_note = "**required** for naca"},
      {.name = "leading_edge",
       .field = &BodySpec::leading_edge,
       .doc = "where the leading edge is; the chord points along +x before `angle`",
       .rule = body_needs<BodyShape::naca>,
       .default_note = "**required** for naca"},
      {.name = "h_max",
       .field = &BodySpec::h_max,
       .doc = "the fish's undulation: tail amplitude of the travelling wave h(x, t) = h_max a1(x/L) a2(t) sin[2π(x/λ "
              "− t/T)], a1 = ((s − 0.2)/0.8)² behind the rigid first 20 % of the chord, a2 the smooth start of "
              "`ramp_time` (Sun et al. 2018)",
       .range = non_negative,
       .rule = body_only<BodyShape::naca>,
       .default_note = "`0.0` (rigid)",
       .allowed_note = "naca only"},
      {.name = "wavelength",
       .field = &BodySpec::wavelength,
       .doc = "λ",
       .range = positive,
       .rule = undulation,
       .default_note = "**required** when `h_max > 0`"},
      {.name = "period",
       .field = &BodySpec::period,
       .doc = "T",
       .range = positive,
       .rule = undulation,
       .default_note = "**required** when `h_max > 0`"},
      {.name = "angle", .field = &BodySpec::angle, .doc = "initial rotation about the centroid [rad]"},
      {.name = "density",
       .field = &BodySpec::density,
       .doc = "sets mass and moment of inertia from the shape",
       .range = non_negative,
       .default_note = "`0.0` (the fluid's `rho0`)"},
      {.name = "mass",
       .field = &BodySpec::mass,
       .doc = "overrides density × area",
       .range = non_negative,
       .default_note = "`0.0` (from density)"},
      {.name = "inertia",
       .field = &BodySpec::inertia,
       .doc = "overrides the polar moment about the centroid (3D: every principal moment)",
       .range = non_negative,
       .default_note = "`0.0` (from the shape)"},
      {.name = "slip", .field = word_ref<&BodySpec::slip>(), .doc = "viscous interaction with the fluid"},
      {.name = "particles",
       .field = word_ref<&BodySpec::particles>(),
       .doc = "the boundary particles: on the fluid lattice (a staircase), or body-fitted layers parallel to the "
              "surface at spacing dx (docs/theory.md, \"Body particles\")",
       .rule = fitted_2d_only},
      {.name = "one_sided",
       .field = &BodySpec::one_sided,
       .doc = "seal the body where it is thinner than the kernel support: one-sided ghosts through it and the "
              "visibility rule, so that the fluid on one face never sees the other (docs/theory.md, \"Bodies thinner "
              "than the kernel support\")",
       .rule = two_d_only_quiet},
      {.name = "motion",
       .field = word_list_ref<&BodySpec::motion>(),
       .doc = "free: driven by the fluid and gravity; prescribed: follows q(t) below",
       .count = Count::dofs,
       .zeros = true},
      {.name = "velocity",
       .field = &BodySpec::velocity,
       .doc = "free: the initial velocity; prescribed: the constant rate v",
       .count = Count::dofs,
       .zeros = true},
      {.name = "amplitude",
       .field = &BodySpec::amplitude,
       .doc = "A of the prescribed oscillation",
       .count = Count::dofs,
       .zeros = true},
      {.name = "phase", .field = &BodySpec::phase, .doc = "φ [rad]", .count = Count::dofs, .zeros = true},
      {.name = "frequency",
       .field = &BodySpec::frequency,
       .doc = "f [Hz] of the prescribed oscillation",
       .range = non_negative},
      {.name = "ramp_time",
       .field = &BodySpec::ramp_time,
       .doc = "smooth start t0 of the prescribed motion and of the undulation",
       .range = non_negative},
      {.name = "reference_speed",
       .field = &BodySpec::reference_speed,
       .doc = "U of the force coefficients in `bodies.csv`",
       .range = positive,
       .omit_default = true,
       .default_note = "none (no coefficients)",
       .allowed_note = "needs `reference_length` (2D) or `reference_area` (3D)"},
      {.name = "reference_length",
       .field = &BodySpec::reference_length,
       .doc = "L (a cylinder's diameter, a foil's chord)",
       .range = positive,
       .rule = two_d_only,
       .omit_default = true,
       .default_note = "none",
       .allowed_note = "2D only, needs `reference_speed`"},
      {.name = "reference_area",
       .field = &BodySpec::reference_area,
       .doc = "A (a sphere's frontal area π R²)",
       .range = positive,
       .rule = three_d_only,
       .omit_default = true,
       .default_note = "none",
       .allowed_note = "3D only, needs `reference_speed`"},
  };
  return k;
}

template <>
const std::vector<Key<OpenBoundarySpec>>& keys<OpenBoundarySpec>() {
  static const std::vector<Key<OpenBoundarySpec>> k = {
      {.name = "velocity",
       .field = &OpenBoundarySpec::velocity,
       .doc = "the inflow velocity U",
       .rule = [](const OpenBoundarySpec&, const Context&) { return required(" (the inflow velocity)"); },
       .zeros = true,
       .default_note = "**required**",
       .allowed_note = "x component `> 0`"},
      {.name = "ramp_time",
       .field = &OpenBoundarySpec::ramp_time,
       .doc = "smooth start of the inflow, U s(t) with the bodies' s(t); 0: U from t = 0 (start the fluid at U too, "
              "`fluid.velocity`)",
       .range = non_negative},
      {.name = "layers",
       .field = &OpenBoundarySpec::layers,
       .doc = "buffer depth in lattice rows; fewer than ⌈2h/Δx⌉ truncates the fluid's kernel at the boundary",
       .range = non_negative,
       .default_note = "`0` (one kernel support, ⌈2h/Δx⌉)"},
      {.name = "outlet_min_speed",
       .field = &OpenBoundarySpec::outlet_min_speed,
       .doc = "an outlet particle moves downstream at no less than this fraction of U_x (a reversed wake must not "
              "carry buffer particles back)",
       .range = unit_interval},
  };
  return k;
}

// [[refinement]]: the geometry keys of each shape.
template <ZoneShape S>
Use zone_geometry(const RefinementSpec& z, const Context& c) {
  if (!c.ok("shape")) return skip;
  if (z.shape != S) return reject(fmt::format("does not apply to shape = \"{}\"", word(z.shape)));
  if (S == ZoneShape::box) return required(" (a box needs min and max)");
  if (S == ZoneShape::circle) return required(" (a circle needs center and radius)");
  return c.dim == 3 ? skip : required(" (a polygon needs vertices)");
}
Use zone_body(const RefinementSpec& z, const Context& c) {
  return c.ok("shape") && z.shape == ZoneShape::body ? required(" (shape = \"body\" is a band around a body)")
                                                     : optional;
}

template <>
const std::vector<Key<RefinementSpec>>& keys<RefinementSpec>() {
  static const std::vector<Key<RefinementSpec>> k = {
      {.name = "name",
       .field = &RefinementSpec::name,
       .doc = "",
       .default_note = "`zone<i>`",
       .allowed_note = "unique among the zones"},
      {.name = "level",
       .field = &RefinementSpec::level,
       .doc = "the fluid inside has spacing `resolution.dx` / 2^level; a zone of level k lies inside the zones of "
              "level k − 1",
       .range = {1.0, 8.0}},
      {.name = "shape",
       .field = word_ref<&RefinementSpec::shape>(),
       .doc = "a circle is a sphere in 3D; polygons are 2D only; `\"body\"`: a band around the body named by `body`"},
      {.name = "min",
       .field = &RefinementSpec::min,
       .doc = "lower corner of the box",
       .rule = zone_geometry<ZoneShape::box>,
       .default_note = "**required** for a box",
       .allowed_note = "`min < max` on every axis; box only"},
      {.name = "max",
       .field = &RefinementSpec::max,
       .doc = "upper corner of the box",
       .rule = zone_geometry<ZoneShape::box>,
       .default_note = "**required** for a box",
       .allowed_note = "box only"},
      {.name = "center",
       .field = &RefinementSpec::center,
       .doc = "the circle's centre",
       .rule = zone_geometry<ZoneShape::circle>,
       .default_note = "**required** for a circle",
       .allowed_note = "circle only"},
      {.name = "radius",
       .field = &RefinementSpec::radius,
       .doc = "",
       .range = positive,
       .rule = zone_geometry<ZoneShape::circle>,
       .default_note = "**required** for a circle",
       .allowed_note = "circle only"},
      {.name = "vertices",
       .field = &RefinementSpec::vertices,
       .doc = "the polygon's corners, in order",
       .rule = zone_geometry<ZoneShape::polygon>,
       .count = Count::points,
       .default_note = "**required** for a polygon",
       .allowed_note = "at least 3, enclosing some area; polygon only"},
      {.name = "body",
       .field = &RefinementSpec::body,
       .doc = "the zone moves with this body (its geometry is given at t = 0); with `shape = \"body\"` the band "
              "around it",
       .rule = zone_body,
       .default_note = "none: fixed in the world",
       .allowed_note = "the name of a body"},
      {.name = "distance",
       .field = &RefinementSpec::distance,
       .doc = "the zone reaches this far beyond the shape's surface",
       .range = non_negative},
  };
  return k;
}

template <>
const std::vector<Key<ProbeSpec>>& keys<ProbeSpec>() {
  static const std::vector<Key<ProbeSpec>> k = {
      {.name = "name",
       .field = &ProbeSpec::name,
       .doc = "the column `p_<name>` in `probes.csv`",
       .default_note = "`probe<i>`",
       .allowed_note = "unique among the probes"},
      {.name = "position",
       .field = &ProbeSpec::position,
       .doc = "where the pressure is interpolated (from fluid particles only)",
       .rule = must,
       .default_note = "**required**"},
  };
  return k;
}

template <>
const std::vector<Key<GaugeSpec>>& keys<GaugeSpec>() {
  static const std::vector<Key<GaugeSpec>> k = {
      {.name = "name",
       .field = &GaugeSpec::name,
       .doc = "the column `eta_<name>` in `probes.csv`",
       .default_note = "`gauge<i>`",
       .allowed_note = "unique among the gauges"},
      // A wave gauge is a vertical line: it has the horizontal coordinates only.
      {.name = "position",
       .field = &GaugeSpec::position,
       .doc = "the horizontal coordinates of the vertical line along which the free-surface elevation is measured "
              "(`[x]` in 2D, `[x, y]` in 3D)",
       .rule = must,
       .count = Count::horizontal,
       .default_note = "**required**"},
  };
  return k;
}

template <>
const std::vector<Key<OutputSpec>>& keys<OutputSpec>() {
  static const std::vector<Key<OutputSpec>> k = {
      {.name = "vtk",
       .field = &OutputSpec::vtk,
       .doc = "write VTK particle files (`particles_*.vtp`, `particles.pvd`)"},
      {.name = "ghosts",
       .field = &OutputSpec::ghosts,
       .doc = "include the ghost particles in the VTK files (tagged by kind)"},
      {.name = "snapshot_field",
       .field = word_ref<&OutputSpec::snapshot_field>(),
       .doc = "the field drawn in PNG snapshots"},
      {.name = "snapshots",
       .field = word_ref<&OutputSpec::snapshots>(),
       .doc = "which output times get a PNG snapshot"},
  };
  return k;
}

template <>
const std::vector<Key<GuardSpec>>& keys<GuardSpec>() {
  static const std::vector<Key<GuardSpec>> k = {
      {.name = "max_density_error",
       .field = &GuardSpec::max_density_error,
       .doc = "stop when max \\|ρ − ρ0\\|/ρ0 exceeds this",
       .range = positive},
      {.name = "min_dt_ratio",
       .field = &GuardSpec::min_dt_ratio,
       .doc = "stop when Δt falls below this fraction of its initial value",
       .range = {0.0, 1.0, false, true}},
  };
  return k;
}

template <>
const std::vector<Key<CheckpointSpec>>& keys<CheckpointSpec>() {
  static const std::vector<Key<CheckpointSpec>> k = {
      {.name = "every_steps",
       .field = &CheckpointSpec::every_steps,
       .doc = "write a checkpoint every this many steps (0: not by step count)",
       .range = non_negative},
      {.name = "every_minutes",
       .field = &CheckpointSpec::every_minutes,
       .doc = "write a checkpoint every this many minutes of wall clock (0: not by time)",
       .range = non_negative},
  };
  return k;
}

// ---- values --------------------------------------------------------------------------------

namespace {

std::string number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 1 → 1.0: stays a float
  return s;
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const unsigned char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (ch < 0x20 || ch == 0x7f)
          out += fmt::format("\\u{:04X}", ch);
        else
          out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

std::string boolean(bool b) { return b ? "true" : "false"; }

/// "[a, b, …]" of the elements of `v`, each written by `one`.
template <class V, class F>
std::string array(const V& v, F one) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + one(v[i]);
  return s + "]";
}

std::string vector(const Vector& v) { return array(v, number); }

}  // namespace

template <class Spec>
std::string toml_value(const Key<Spec>& key, const Spec& spec) {
  return std::visit(Overloaded{
                        [&](double Spec::*m) { return number(spec.*m); },
                        [&](int Spec::*m) { return std::to_string(spec.*m); },
                        [&](bool Spec::*m) { return boolean(spec.*m); },
                        [&](std::string Spec::*m) { return quoted(spec.*m); },
                        [&](Vector Spec::*m) { return vector(spec.*m); },
                        [&](std::vector<bool> Spec::*m) { return array(spec.*m, [](bool b) { return boolean(b); }); },
                        [&](std::vector<Vector> Spec::*m) { return array(spec.*m, vector); },
                        [&](const WordRef<Spec>& w) { return quoted(w.words[w.get(spec)]); },
                        [&](const WordListRef<Spec>& w) {
                          return array(w.get(spec), [&](std::size_t i) { return quoted(w.words[i]); });
                        },
                    },
                    key.field);
}

template <class Spec>
bool same(const Key<Spec>& key, const Spec& a, const Spec& b) {
  return std::visit(Overloaded{
                        [&](double Spec::*m) { return a.*m == b.*m || (std::isnan(a.*m) && std::isnan(b.*m)); },
                        [&](const WordRef<Spec>& w) { return w.get(a) == w.get(b); },
                        [&](const WordListRef<Spec>& w) { return w.get(a) == w.get(b); },
                        [&](auto m) { return a.*m == b.*m; },
                    },
                    key.field);
}

namespace {

/// Whether the key holds its default: the member's initialiser, or for `zeros` arrays
/// nothing but zeros (false, the first word).
template <class Spec>
bool at_default(const Key<Spec>& key, const Spec& spec) {
  if (!key.zeros) return same(key, spec, Spec{});
  return std::visit(Overloaded{
                        [&](Vector Spec::*m) {
                          return std::all_of((spec.*m).begin(), (spec.*m).end(), [](double x) { return x == 0.0; });
                        },
                        [&](std::vector<bool> Spec::*m) {
                          return std::none_of((spec.*m).begin(), (spec.*m).end(), [](bool b) { return b; });
                        },
                        [&](std::vector<Vector> Spec::*m) {
                          return std::all_of((spec.*m).begin(), (spec.*m).end(), [](const Vector& row) {
                            return std::all_of(row.begin(), row.end(), [](double x) { return x == 0.0; });
                          });
                        },
                        [&](const WordListRef<Spec>& w) {
                          const auto v = w.get(spec);
                          return std::all_of(v.begin(), v.end(), [](std::size_t i) { return i == 0; });
                        },
                        [&](const auto&) { return same(key, spec, Spec{}); },
                    },
                    key.field);
}

/// The items of a table in `c`: the one Spec, or every element of the list.
template <class Spec>
std::vector<const Spec*> items(const TableOf<Spec>& t, const Case& c) {
  std::vector<const Spec*> out;
  if (t.one) out.push_back(&(c.*t.one));
  if (t.list)
    for (const Spec& s : c.*t.list) out.push_back(&s);
  return out;
}

// ---- docs ----------------------------------------------------------------------------------

template <class Spec>
std::string type_of(const Key<Spec>& key) {
  return std::visit(
      Overloaded{
          [](double Spec::*) { return std::string("number"); },
          [](int Spec::*) { return std::string("integer"); },
          [](bool Spec::*) { return std::string("boolean"); },
          [](std::string Spec::*) { return std::string("string"); },
          [](const WordRef<Spec>&) { return std::string("string"); },
          [&](Vector Spec::*) {
            return std::string(key.count == Count::horizontal ? "array of `dimension` − 1 numbers"
                               : key.count == Count::dofs     ? "one number per degree of freedom"
                                                              : "vector");
          },
          [](std::vector<bool> Spec::*) { return std::string("array of `dimension` booleans"); },
          [&](std::vector<Vector> Spec::*) {
            return std::string(key.count == Count::matrix ? "`dimension` × `dimension` array of rows"
                                                          : "array of 2-vectors");
          },
          [](const WordListRef<Spec>&) { return std::string("array of words, one per degree of freedom"); },
      },
      key.field);
}

template <class Spec>
std::string default_of(const Key<Spec>& key) {
  if (!key.default_note.empty()) return std::string(key.default_note);
  if (key.zeros)
    return std::visit(Overloaded{
                          [](std::vector<bool> Spec::*) { return std::string("all `false`"); },
                          [](const WordListRef<Spec>& w) { return fmt::format("all `\"{}\"`", w.words[0]); },
                          [](const auto&) { return std::string("zeros"); },
                      },
                      key.field);
  return fmt::format("`{}`", toml_value(key, Spec{}));
}

template <class Spec>
std::string allowed_of(const Key<Spec>& key) {
  std::vector<std::string> parts;
  if (key.range.bounded()) {
    std::string r = key.range.describe();
    if (r.starts_with("in ")) r.erase(0, 3);
    parts.push_back(fmt::format("`{}`", r));
  }
  const auto words = [](Names all) {
    std::vector<std::string> q;
    for (auto w : all) q.push_back(fmt::format("`\"{}\"`", w));
    return fmt::format("{}", fmt::join(q, ", "));
  };
  if (const auto* w = std::get_if<WordRef<Spec>>(&key.field)) parts.push_back(words(w->words));
  if (const auto* w = std::get_if<WordListRef<Spec>>(&key.field)) parts.push_back(words(w->words));
  if (!key.allowed_note.empty()) parts.emplace_back(key.allowed_note);
  return fmt::format("{}", fmt::join(parts, "; "));
}

}  // namespace

const std::vector<Table>& tables() {
  static const std::vector<Table> all = [] {
    std::vector<Table> out;
    for_each_table([&](const auto& t, const auto& keys) {
      Table table{t.name, t.list != nullptr, {}, {}};
      for (const auto& k : keys) {
        table.keys.push_back(k.name);
        table.docs.push_back({k.name, type_of(k), default_of(k), allowed_of(k), k.doc});
      }
      out.push_back(std::move(table));
    });
    return out;
  }();
  return all;
}

const Table& table(std::string_view name) {
  for (const auto& t : tables())
    if (t.name == name) return t;
  throw std::out_of_range(fmt::format("the case schema has no table [{}]", name));
}

std::vector<std::string> differences(const Case& a, const Case& b) {
  std::vector<std::string> out;
  for_each_table([&](const auto& t, const auto& keys) {
    const auto x = items(t, a), y = items(t, b);
    if (x.size() != y.size()) {
      out.push_back(fmt::format("{} ({} items against {})", t.name, x.size(), y.size()));
      return;
    }
    for (std::size_t i = 0; i < x.size(); ++i)
      for (const auto& k : keys)
        if (!same(k, *x[i], *y[i]))
          out.push_back(t.list ? fmt::format("{}[{}].{}", t.name, i, k.name) : fmt::format("{}.{}", t.name, k.name));
  });
  return out;
}

std::vector<std::string> keys_left_at_default(std::span<const Case> cases) {
  std::vector<std::string> out;
  for_each_table([&](const auto& t, const auto& keys) {
    for (const auto& k : keys) {
      bool changed = false;
      for (const Case& c : cases)
        for (const auto* item : items(t, c)) changed = changed || !at_default(k, *item);
      if (!changed) out.push_back(fmt::format("{}.{}", t.name, k.name));
    }
  });
  return out;
}

std::string markdown_table(std::string_view name) {
  const auto cell = [](std::string_view text) { return text.empty() ? std::string(" ") : fmt::format(" {} ", text); };
  std::string s = "| key | type | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const auto& k : table(name).docs)
    s += fmt::format("| `{}` | {} | {} |{}|{}|\n", k.name, k.type, k.default_value, cell(k.allowed), cell(k.doc));
  return s;
}

std::string regenerate_docs(const std::string& text) {
  const std::string begin = "<!-- BEGIN generated: ", end = "<!-- END generated -->";
  std::string out;
  std::size_t at = 0;
  for (std::size_t b; (b = text.find(begin, at)) != std::string::npos;) {
    const std::size_t close = text.find(" -->", b);
    const std::size_t e = text.find(end, b);
    if (close == std::string::npos || e == std::string::npos)
      throw std::runtime_error(fmt::format("'{}' without '{}'", text.substr(b, text.find('\n', b) - b), end));
    std::string name = text.substr(b + begin.size(), close - b - begin.size());  // "[physics]", "[[fluid]]"
    while (name.starts_with('[')) name.erase(0, 1);
    while (name.ends_with(']')) name.pop_back();
    out += text.substr(at, close + 4 - at) + "\n" + markdown_table(name);
    at = e;
  }
  return out + text.substr(at);
}

#define DP_SCHEMA_INSTANTIATE(Spec)                               \
  template std::string toml_value(const Key<Spec>&, const Spec&); \
  template bool same(const Key<Spec>&, const Spec&, const Spec&);
DP_SCHEMA_INSTANTIATE(CaseInfo)
DP_SCHEMA_INSTANTIATE(DomainSpec)
DP_SCHEMA_INSTANTIATE(ResolutionSpec)
DP_SCHEMA_INSTANTIATE(PhysicsSpec)
DP_SCHEMA_INSTANTIATE(TimeSpec)
DP_SCHEMA_INSTANTIATE(ShiftingSpec)
DP_SCHEMA_INSTANTIATE(FluidSpec)
DP_SCHEMA_INSTANTIATE(WallSpec)
DP_SCHEMA_INSTANTIATE(BodySpec)
DP_SCHEMA_INSTANTIATE(OpenBoundarySpec)
DP_SCHEMA_INSTANTIATE(RefinementSpec)
DP_SCHEMA_INSTANTIATE(ProbeSpec)
DP_SCHEMA_INSTANTIATE(GaugeSpec)
DP_SCHEMA_INSTANTIATE(OutputSpec)
DP_SCHEMA_INSTANTIATE(GuardSpec)
DP_SCHEMA_INSTANTIATE(CheckpointSpec)
#undef DP_SCHEMA_INSTANTIATE

}  // namespace schema
}  // namespace dp
