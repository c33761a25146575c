// The case reader: walks the parsed TOML table by table, filling a Case with its defaults
// and recording every problem rather than stopping at the first. Each table is read key by
// key as the schema (case_schema.hpp) describes it, with the typed reads of case_section.hpp;
// the checks that join several keys follow that pass here.
#include "deltaplus/case/case_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "deltaplus/case/case_override.hpp"
#include "deltaplus/case/case_schema.hpp"
#include "deltaplus/case/case_section.hpp"
#include "deltaplus/io/embedded.hpp"

namespace dp {
namespace {

using schema::Context;
using schema::Count;
using schema::Key;
using schema::Overloaded;
using schema::Use;

bool is_folder_name(std::string_view s) {
  return !s.empty() && s[0] != '.' && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
  });
}

/// What a count of numbers means, for "expected 3 components …".
std::string_view count_explained(Count count, int dim) {
  switch (count) {
    case Count::horizontal:
      return " (the horizontal coordinates)";
    case Count::dofs:
      return dim == 3 ? " (one per degree of freedom: x, y, z, rx, ry, rz)"
                      : " (one per degree of freedom: x, y, rotation)";
    default:
      return " (one per axis)";
  }
}

/// Set an array key to `n` zeros (false, the first word): its default.
template <class Spec>
void fill_zeros(const Key<Spec>& k, Spec& spec, int n) {
  const auto count = static_cast<std::size_t>(std::max(n, 0));
  std::visit(Overloaded{
                 [&](Vector Spec::*m) { (spec.*m).assign(count, 0.0); },
                 [&](std::vector<bool> Spec::*m) { (spec.*m).assign(count, false); },
                 [&](std::vector<Vector> Spec::*m) { (spec.*m).assign(count, Vector(count, 0.0)); },
                 [&](const schema::WordListRef<Spec>& w) { w.set(spec, std::vector<std::size_t>(count, 0)); },
                 [](const auto&) {},
             },
             k.field);
}

/// Read one present key by its type; false (and a problem recorded) when it is wrong.
template <class Spec>
bool read_value(Section& s, Reader& r, const Key<Spec>& k, Spec& spec) {
  const int n = schema::elements(k.count, r.dim);
  return std::visit(Overloaded{
                        [&](double Spec::*m) { return s.number(k.name, spec.*m, k.range); },
                        [&](int Spec::*m) { return s.integer(k.name, spec.*m, k.range); },
                        [&](bool Spec::*m) { return s.boolean(k.name, spec.*m); },
                        [&](std::string Spec::*m) { return s.text(k.name, spec.*m); },
                        [&](Vector Spec::*m) { return s.vector(k.name, spec.*m, n, count_explained(k.count, r.dim)); },
                        [&](std::vector<bool> Spec::*m) { return s.flags(k.name, spec.*m, n); },
                        [&](std::vector<Vector> Spec::*m) {
                          return k.count == Count::points ? s.points(k.name, spec.*m, r.dim, 3)
                                                          : s.matrix(k.name, spec.*m, r.dim);
                        },
                        [&](const schema::WordRef<Spec>& w) {
                          std::size_t i = 0;
                          if (!s.choice(k.name, i, w.words)) return false;
                          w.set(spec, i);
                          return true;
                        },
                        [&](const schema::WordListRef<Spec>& w) {
                          std::vector<std::size_t> v;
                          if (!s.choices(k.name, v, w.words, n, count_explained(k.count, r.dim))) return false;
                          w.set(spec, v);
                          return true;
                        },
                    },
                    k.field);
}

/// The per-key pass over one table: unknown keys reported, then every key of the schema in
/// its order, by its rule (required, rejected, skipped) and its type, range and words.
/// Returns what the cross-key checks need: the keys found wrong.
template <class Spec>
Context read_keys(Section& s, Reader& r, std::string_view table, Spec& spec) {
  s.only(schema::table(table).keys);
  Context c{r.dim, {}};
  for (const auto& k : schema::keys<Spec>()) {
    const Use use = k.rule ? k.rule(spec, c) : Use{};
    if (use.kind == Use::skip) continue;
    if (use.kind == Use::reject) {
      s.reject(k.name, use.why);
      continue;
    }
    if (k.zeros) fill_zeros(k, spec, schema::elements(k.count, r.dim));
    if (use.kind == Use::required && !s.require(k.name, use.why)) continue;
    if (s.get(k.name) && !read_value(s, r, k, spec)) c.failed.push_back(k.name);
  }
  return c;
}

/// The key is present and was read.
bool have(const Section& s, const Context& c, std::string_view key) { return s.get(key) && c.ok(key); }

/// min < max on every axis (domain, boxes, tanks); reported on `max`.
void check_ordered(Section& s, const Vector& min, const Vector& max) {
  if (min.empty() || min.size() != max.size()) return;
  for (std::size_t a = 0; a < min.size(); ++a)
    if (!(min[a] < max[a])) {
      s.problem("max", fmt::format("must be greater than min on every axis: on axis {} min is {} "
                                   "and max is {}",
                                   a, min[a], max[a]));
      return;
    }
}

/// A 2D polygon's vertices (read by the per-key pass): 2D only, enclosing some area.
void check_polygon(Section& s, const Context& c, const Reader& r, const std::vector<Vector>& vertices,
                   std::string_view what) {
  if (r.dim == 3) {
    s.problem("vertices", fmt::format("a polygon {} is 2D only, but the case has dimension = 3", what));
    return;
  }
  if (!have(s, c, "vertices") || r.dim != 2) return;
  double twice_area = 0.0, extent = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vector& p = vertices[i];
    const Vector& q = vertices[(i + 1) % vertices.size()];
    twice_area += p[0] * q[1] - q[0] * p[1];
    extent = std::max({extent, std::abs(p[0] - q[0]), std::abs(p[1] - q[1])});
  }
  if (std::abs(twice_area) <= 1e-12 * extent * extent)
    s.problem("vertices", "the vertices enclose no area (all on one line?)");
}

void read_info(Section s, Reader& r, CaseInfo& info) {
  const Context c = read_keys(s, r, "case", info);
  if (have(s, c, "name") && !is_folder_name(info.name))
    s.problem("name", fmt::format("must be usable as a folder name (letters, digits, '_', '-', "
                                  "'.'), got \"{}\"",
                                  info.name));
  if (s.get("dimension")) {
    const bool valid = have(s, c, "dimension") && (info.dimension == 2 || info.dimension == 3);
    if (!valid && s.get("dimension")->is_integer() && c.ok("dimension"))
      s.problem("dimension", fmt::format("must be 2 or 3, got {}", info.dimension));
    r.dim = valid ? info.dimension : 0;
  }
  if (r.dim == 0) info.dimension = 2;
}

void read_domain(Section s, Reader& r, DomainSpec& d) {
  d.src = s.src();
  const Context c = read_keys(s, r, "domain", d);
  if (have(s, c, "min") && have(s, c, "max")) check_ordered(s, d.min, d.max);
}

void read_resolution(Section s, Reader& r, ResolutionSpec& res) {
  res.src = s.src();
  read_keys(s, r, "resolution", res);
}

void read_physics(Section s, Reader& r, PhysicsSpec& p) {
  p.src = s.src();
  read_keys(s, r, "physics", p);
}

void read_time(Section s, Reader& r, TimeSpec& t) {
  t.src = s.src();
  read_keys(s, r, "time", t);
}

void read_shifting(Section s, Reader& r, ShiftingSpec& sh) {
  sh.src = s.src();
  const Context c = read_keys(s, r, "shifting", sh);
  const bool surface = have(s, c, "lambda_surface"), interior = have(s, c, "lambda_interior");
  if ((surface || interior) && !(sh.lambda_surface < sh.lambda_interior))
    s.problem(interior ? "lambda_interior" : "lambda_surface",
              fmt::format("lambda_surface ({}) must be less than lambda_interior ({})", sh.lambda_surface,
                          sh.lambda_interior));
}

/// The height of the top of a fluid block along the last axis (the default free surface).
double top_of(const FluidSpec& f) {
  if (f.shape == FluidShape::box) return f.max.empty() ? 0.0 : f.max.back();
  if (f.shape == FluidShape::circle) return f.center.empty() ? 0.0 : f.center.back() + f.radius;
  double top = -schema::inf;
  for (const auto& v : f.vertices)
    if (!v.empty()) top = std::max(top, v.back());
  return top;
}

/// The middle of a box's or polygon's bounding box.
Vector middle_of(const FluidSpec& f) {
  if (f.shape == FluidShape::box) {
    // min and max may differ in length when [case] dimension is invalid (not checked then).
    Vector mid(std::min(f.min.size(), f.max.size()));
    for (std::size_t a = 0; a < mid.size(); ++a) mid[a] = 0.5 * (f.min[a] + f.max[a]);
    return mid;
  }
  Vector lo = f.vertices.front(), hi = f.vertices.front();
  for (const auto& v : f.vertices)
    for (std::size_t a = 0; a < v.size() && a < lo.size(); ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  for (std::size_t a = 0; a < lo.size(); ++a) lo[a] = 0.5 * (lo[a] + hi[a]);
  return lo;
}

void read_fluid(Section& s, Reader& r, FluidSpec& f) {
  f.src = s.src();
  const Context c = read_keys(s, r, "fluid", f);
  bool geometry_ok = false;
  if (!c.ok("shape")) {
  } else if (f.shape == FluidShape::box) {
    geometry_ok = have(s, c, "min") && have(s, c, "max");
    if (geometry_ok) check_ordered(s, f.min, f.max);
  } else if (f.shape == FluidShape::polygon) {
    check_polygon(s, c, r, f.vertices, "fluid");
    geometry_ok = !f.vertices.empty();
  } else {
    geometry_ok = have(s, c, "center") && have(s, c, "radius");
  }
  // Elsewhere the center is only the origin of velocity_gradient: by default the middle of
  // the block's bounding box.
  if (f.shape != FluidShape::circle && !s.get("center") && geometry_ok) f.center = middle_of(f);
  if (f.hydrostatic && !s.get("surface") && geometry_ok) f.surface = top_of(f);
}

void read_wall(Section& s, Reader& r, WallSpec& w) {
  w.src = s.src();
  const Context c = read_keys(s, r, "walls", w);
  if (!c.ok("shape")) return;
  if (w.shape == WallShape::polygon)
    check_polygon(s, c, r, w.vertices, "wall");
  else if (have(s, c, "min") && have(s, c, "max"))
    check_ordered(s, w.min, w.max);
}

void read_body(Section& s, Reader& r, BodySpec& b) {
  b.src = s.src();
  const Context c = read_keys(s, r, "bodies", b);
  const bool shape_ok = c.ok("shape");
  if (shape_ok && b.shape == BodyShape::box && have(s, c, "size"))
    for (double v : b.size)
      if (!(v > 0)) s.problem("size", "every side length must be > 0");
  if (shape_ok && b.shape == BodyShape::polygon) check_polygon(s, c, r, b.vertices, "body");
  if (shape_ok && b.shape == BodyShape::naca && have(s, c, "naca") &&
      (b.naca.size() != 4 || b.naca.find_first_not_of("0123456789") != std::string::npos))
    s.problem("naca", "expected a 4-digit designation such as \"0012\"");
  if (r.dim == 3 && shape_ok && b.shape != BodyShape::box && b.shape != BodyShape::circle)
    s.problem("shape", "in 3D a body is a box or a sphere (circle)");
  // Drag and lift coefficients: a reference speed and, per unit span in 2D, a length, in 3D
  // an area.
  const char* ref_key = r.dim == 3 ? "reference_area" : "reference_length";
  const bool has_speed = have(s, c, "reference_speed"), has_ref = have(s, c, ref_key);
  if (has_speed && !has_ref) s.require(ref_key, " (force coefficients need reference_speed and it)");
  if (has_ref && !s.get("reference_speed"))
    s.require("reference_speed", fmt::format(" ({} is only used with it)", ref_key));
}

void read_open_boundary(Section s, Reader& r, const toml::node* node, const Case& c, OpenBoundarySpec& o) {
  if (!node) return;
  // The inflow is along x: x must not be periodic, and the inlet and outlet planes must lie on
  // lattice lines so that the buffers continue the fluid's lattice.
  if (!c.domain.periodic.empty() && c.domain.periodic[0])
    r.problem(node, "open_boundary", "the inflow and outflow are along x: domain.periodic[0] must be false");
  const double dx = c.resolution.dx;
  if (dx > 0.0 && c.domain.min.size() == static_cast<std::size_t>(r.dim) &&
      c.domain.max.size() == c.domain.min.size() && !c.resolution.origin.empty()) {
    for (double plane : {c.domain.min[0], c.domain.max[0]}) {
      const double m = (plane - c.resolution.origin[0]) / dx;
      if (std::abs(m - std::round(m)) > 1e-6)
        r.problem(
            node, "open_boundary",
            fmt::format("the inlet and outlet planes domain.min[0] and domain.max[0] must lie on lattice lines (whole "
                        "multiples of resolution.dx = {} from resolution.origin); {} does not",
                        dx, plane));
    }
  }
  o.enabled = true;
  o.src = s.src();
  const Context k = read_keys(s, r, "open_boundary", o);
  if (have(s, k, "velocity") && !o.velocity.empty() && !(o.velocity[0] > 0.0))
    s.problem("velocity", fmt::format("the inflow is along +x: the x component must be > 0, got {}", o.velocity[0]));
}

void read_refinement(Section& s, Reader& r, RefinementSpec& z) {
  z.src = s.src();
  const Context c = read_keys(s, r, "refinement", z);
  if (!c.ok("shape")) return;
  if (z.shape == ZoneShape::box && have(s, c, "min") && have(s, c, "max")) check_ordered(s, z.min, z.max);
  if (z.shape == ZoneShape::polygon) check_polygon(s, c, r, z.vertices, "refinement zone");
}

void read_probe(Section& s, Reader& r, ProbeSpec& p) {
  p.src = s.src();
  read_keys(s, r, "probes", p);
}

void read_gauge(Section& s, Reader& r, GaugeSpec& g) {
  g.src = s.src();
  read_keys(s, r, "gauges", g);
}

void read_output(Section s, Reader& r, OutputSpec& o) {
  o.src = s.src();
  read_keys(s, r, "output", o);
}

void read_guard(Section s, Reader& r, GuardSpec& g) {
  g.src = s.src();
  read_keys(s, r, "guard", g);
}

void read_checkpoint(Section s, Reader& r, CheckpointSpec& k) {
  k.src = s.src();
  read_keys(s, r, "checkpoint", k);
}

/// An array of tables ([[fluid]] …): each element read by `read_one`, named `<prefix><i>`
/// unless it has a name, names unique within the list.
template <class Spec, class ReadOne>
std::vector<Spec> read_list(Reader& r, const toml::table& root, std::string_view key, std::string_view default_prefix,
                            bool required, ReadOne read_one) {
  std::vector<Spec> specs;
  const toml::node* node = root.get(key);
  if (!node) {
    if (required)
      r.problem(nullptr, std::string(key),
                fmt::format("missing required table [[{}]] (the case needs at least one)", key));
    return specs;
  }
  const toml::array* list = node->as_array();
  if (!list || !(list->empty() || list->is_array_of_tables())) {
    r.problem(node, std::string(key),
              node->is_table() ? fmt::format("expected an array of tables: write [[{}]], not [{}]", key, key)
                               : fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*node)));
    return specs;
  }
  if (list->empty() && required)
    r.problem(node, std::string(key), fmt::format("the case needs at least one [[{}]] table", key));
  for (std::size_t i = 0; i < list->size(); ++i) {
    Section s(r, list->get(i), fmt::format("{}[{}]", key, i));
    Spec spec;
    read_one(s, r, spec);
    if (spec.name.empty()) spec.name = fmt::format("{}{}", default_prefix, i);
    for (std::size_t j = 0; j < specs.size(); ++j)
      if (specs[j].name == spec.name)
        s.problem("name", fmt::format("duplicate name \"{}\" (also {}[{}])", spec.name, key, j));
    specs.push_back(std::move(spec));
  }
  return specs;
}

void check_top_level(Reader& r, const toml::table& root) {
  std::vector<std::string_view> known;
  for (const auto& t : schema::tables()) known.push_back(t.name);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const bool is_table = v.is_table() || v.is_array_of_tables();
    std::string hint = did_you_mean(key, known);
    if (hint.empty() && !is_table) hint = belongs_in(key);
    r.problem(&v, key, fmt::format("unknown {} '{}'{}", is_table ? "table" : "key", key, hint));
  }
}

Case read_table(const toml::table& root, Reader& r, const std::string& default_name) {
  Case c;
  c.info.name = default_name;
  check_top_level(r, root);
  // [case] first: its dimension sets the length of every vector below.
  read_info(Section(r, root.get("case"), "case"), r, c.info);
  read_domain(Section(r, root.get("domain"), "domain"), r, c.domain);
  read_resolution(Section(r, root.get("resolution"), "resolution"), r, c.resolution);
  read_physics(Section(r, root.get("physics"), "physics"), r, c.physics);
  read_time(Section(r, root.get("time"), "time"), r, c.time);
  read_shifting(Section(r, root.get("shifting"), "shifting"), r, c.shifting);
  c.fluids = read_list<FluidSpec>(r, root, "fluid", "fluid", true, read_fluid);
  c.walls = read_list<WallSpec>(r, root, "walls", "wall", false, read_wall);
  c.bodies = read_list<BodySpec>(r, root, "bodies", "body", false, read_body);
  read_open_boundary(Section(r, root.get("open_boundary"), "open_boundary"), r, root.get("open_boundary"), c,
                     c.open_boundary);
  c.refinement = read_list<RefinementSpec>(r, root, "refinement", "zone", false, read_refinement);
  c.probes = read_list<ProbeSpec>(r, root, "probes", "probe", false, read_probe);
  c.gauges = read_list<GaugeSpec>(r, root, "gauges", "gauge", false, read_gauge);
  read_output(Section(r, root.get("output"), "output"), r, c.output);
  read_guard(Section(r, root.get("guard"), "guard"), r, c.guard);
  read_checkpoint(Section(r, root.get("checkpoint"), "checkpoint"), r, c.checkpoint);
  return c;
}

/// The case name when [case] gives none: the file's stem if it makes a folder name.
std::string default_case_name(const std::string& source_name) {
  const std::string stem = std::filesystem::path(source_name).stem().string();
  return is_folder_name(stem) ? stem : CaseInfo{}.name;
}

[[noreturn]] void fail(std::vector<CaseProblem> problems) {
  // Problems in file order; the overrides' after the file's.
  std::stable_sort(problems.begin(), problems.end(), [](const CaseProblem& a, const CaseProblem& b) {
    const bool a_set = a.file == "--set", b_set = b.file == "--set";
    return a_set != b_set ? b_set : a.line < b.line;
  });
  throw CaseErrors(std::move(problems));
}

}  // namespace

Case read_case_text(const std::string& text, const std::string& source_name,
                    const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(std::string_view{text}, std::string_view{source_name});
  } catch (const toml::parse_error& e) {
    fail({{source_name, static_cast<int>(e.source().begin.line), "",
           fmt::format("TOML syntax error: {}", std::string(e.description()))}});
  }
  OverrideOrigins origins;
  std::vector<CaseProblem> problems;
  apply_overrides(root, overrides, origins, problems);
  Reader r(source_name, origins);
  Case c = read_table(root, r, default_case_name(source_name));
  c.file = source_name;
  problems.insert(problems.end(), r.problems().begin(), r.problems().end());
  if (!problems.empty()) fail(std::move(problems));
  return c;
}

Case read_case_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail({{path, 0, "", "is a folder, not a case file"}});
  std::ifstream in(path, std::ios::binary);
  if (!in) fail({{path, 0, "", fmt::format("cannot open the case file: {}", std::strerror(errno))}});
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail({{path, 0, "", "cannot read the case file"}});
  return read_case_text(text.str(), path, overrides);
}

std::vector<std::string> builtin_case_names() {
  std::vector<std::string> names;
  for (const auto& f : embedded_cases()) names.push_back(f.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::string builtin_case_text(const std::string& name) {
  for (const auto& f : embedded_cases())
    if (f.name == name) return f.content;
  const auto names = builtin_case_names();
  fail({{name, 0, "",
         names.empty() ? std::string("unknown built-in case (this build has none)")
                       : fmt::format("unknown built-in case (built-in cases: {})", fmt::join(names, ", "))}});
}

Case read_case(const std::string& file_or_builtin, const std::vector<std::string>& overrides) {
  std::error_code ec;
  const auto names = builtin_case_names();
  const bool builtin = std::find(names.begin(), names.end(), file_or_builtin) != names.end();
  // A file wins over a built-in case of the same name; a folder does not (output/ folders
  // are often named after their case).
  if (std::filesystem::is_regular_file(file_or_builtin, ec) ||
      (std::filesystem::exists(file_or_builtin, ec) && !builtin))
    return read_case_file(file_or_builtin, overrides);
  if (builtin)
    return read_case_text(builtin_case_text(file_or_builtin), fmt::format("<built-in:{}>", file_or_builtin), overrides);
  const bool looks_like_path = file_or_builtin.find('/') != std::string::npos || file_or_builtin.ends_with(".toml");
  if (looks_like_path) return read_case_file(file_or_builtin, overrides);
  fail({{file_or_builtin, 0, "",
         fmt::format("no such case file, and no built-in case of that name (built-in cases: {})",
                     names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", ")))}});
}

}  // namespace dp
