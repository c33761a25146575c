#pragma once
// The case-file schema, written once: every key of every table with its type, default, allowed
// range or words, when it applies and a one-line doc, bound to its member of the Case. The
// reader (type and range checks, defaults, unknown-key suggestions), the writer
// (case_to_toml, the case.toml of a run), the round-trip test and the reference tables of
// docs/cases.md (`deltaplus schema`) all come from these lists. Checks that join several keys
// (a box's min < max, a polygon's area, …) follow the per-key pass in case_reader.cpp.
//
// A key's default is the initialiser of its Case member (case.hpp); physics defaults there are
// the constants of model/defaults.hpp.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "deltaplus/case/case.hpp"

namespace dp {

/// The allowed interval of a number.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  [[nodiscard]] bool contains(double v) const;
  [[nodiscard]] bool bounded() const;
  [[nodiscard]] std::string describe() const;  ///< "> 0", ">= 0", "in (0, 3]" …
};

namespace schema {

using Names = std::span<const std::string_view>;

inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr Range positive{0.0, inf, true, false};
inline constexpr Range non_negative{0.0, inf, false, false};
inline constexpr Range unit_interval{0.0, 1.0, false, false};

/// How many elements an array key holds.
enum class Count {
  axes,        ///< one per axis (`dimension`)
  horizontal,  ///< `dimension` − 1: the horizontal coordinates
  dofs,        ///< one per degree of freedom of a body: 3 in 2D, 6 in 3D
  points,      ///< at least three 2D points (polygon vertices)
  matrix,      ///< `dimension` rows of `dimension` numbers
};

/// The number of elements of `count` (0: not checked, when the dimension is invalid).
int elements(Count count, int dim);

/// An enum member of a Spec, read and written through the words of its enum (case.hpp).
template <class Spec>
struct WordRef {
  std::size_t (*get)(const Spec&);
  void (*set)(Spec&, std::size_t);
  Names words;
};

/// A list of enum values, one word each.
template <class Spec>
struct WordListRef {
  std::vector<std::size_t> (*get)(const Spec&);
  void (*set)(Spec&, const std::vector<std::size_t>&);
  Names words;
};

template <class>
struct member_of;
template <class S, class T>
struct member_of<T S::*> {
  using spec = S;
  using type = T;
};

/// The WordRef of the enum member M (`word_ref<&ShiftingSpec::mode>()`).
template <auto M>
WordRef<typename member_of<decltype(M)>::spec> word_ref() {
  using S = typename member_of<decltype(M)>::spec;
  using E = typename member_of<decltype(M)>::type;
  return {[](const S& s) { return static_cast<std::size_t>(s.*M); },
          [](S& s, std::size_t i) { s.*M = static_cast<E>(i); }, Words<E>::all};
}

/// The WordListRef of the std::vector<enum> member M.
template <auto M>
WordListRef<typename member_of<decltype(M)>::spec> word_list_ref() {
  using S = typename member_of<decltype(M)>::spec;
  using E = typename member_of<decltype(M)>::type::value_type;
  return {[](const S& s) {
            std::vector<std::size_t> out;
            for (E e : s.*M) out.push_back(static_cast<std::size_t>(e));
            return out;
          },
          [](S& s, const std::vector<std::size_t>& in) {
            (s.*M).clear();
            for (std::size_t i : in) (s.*M).push_back(static_cast<E>(i));
          },
          Words<E>::all};
}

/// std::visit with one lambda per alternative of a Field.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

/// The member a key is bound to; the alternative is the key's TOML type.
template <class Spec>
using Field = std::variant<double Spec::*, int Spec::*, bool Spec::*, std::string Spec::*, Vector Spec::*,
                           std::vector<bool> Spec::*, std::vector<Vector> Spec::*, WordRef<Spec>, WordListRef<Spec>>;

/// What the keys read before it say about a key.
struct Use {
  enum Kind {
    optional,  ///< read if present
    required,  ///< must be present; `why` is appended to the message (" (a box needs min and max)")
    skip,      ///< ignored (neither read nor written)
    reject,    ///< present is an error: "'<key>' <why>"
  } kind = optional;
  std::string why;
};

/// What a rule may look at besides the spec: the dimension and the keys found wrong so far.
struct Context {
  int dim = 2;  ///< 0 when [case] dimension is invalid
  std::vector<std::string_view> failed;
  [[nodiscard]] bool ok(std::string_view key) const;
};

template <class Spec>
using Rule = Use (*)(const Spec&, const Context&);

/// One key of a table.
template <class Spec>
struct Key {
  std::string_view name;
  Field<Spec> field;
  std::string_view doc;             ///< its meaning, one line (docs/cases.md)
  Range range{};                    ///< numbers and integers
  Rule<Spec> rule = nullptr;        ///< null: always optional
  Count count = Count::axes;        ///< arrays
  bool zeros = false;               ///< arrays: the default is `count` zeros (false, the first word)
  bool omit_default = false;        ///< written only when it differs from the default (an "off" value)
  std::string_view default_note{};  ///< docs: the default where it is not the member's initialiser
  std::string_view allowed_note{};  ///< docs: what else is allowed, where it applies
};

template <class Spec>
const std::vector<Key<Spec>>& keys();

/// A table of the case: one Spec, or (an array of tables) one per item.
template <class Spec>
struct TableOf {
  std::string_view name;
  Spec Case::*one = nullptr;
  std::vector<Spec> Case::*list = nullptr;
  bool (*present)(const Case&) = nullptr;  ///< one table only written when this says so
};

/// Call `f(table, keys)` for every table, in the order of the case file.
template <class F>
void for_each_table(F&& f) {
  f(TableOf<CaseInfo>{"case", &Case::info}, keys<CaseInfo>());
  f(TableOf<DomainSpec>{"domain", &Case::domain}, keys<DomainSpec>());
  f(TableOf<ResolutionSpec>{"resolution", &Case::resolution}, keys<ResolutionSpec>());
  f(TableOf<PhysicsSpec>{"physics", &Case::physics}, keys<PhysicsSpec>());
  f(TableOf<TimeSpec>{"time", &Case::time}, keys<TimeSpec>());
  f(TableOf<ShiftingSpec>{"shifting", &Case::shifting}, keys<ShiftingSpec>());
  f(TableOf<FluidSpec>{"fluid", nullptr, &Case::fluids}, keys<FluidSpec>());
  f(TableOf<WallSpec>{"walls", nullptr, &Case::walls}, keys<WallSpec>());
  f(TableOf<BodySpec>{"bodies", nullptr, &Case::bodies}, keys<BodySpec>());
  f(TableOf<OpenBoundarySpec>{"open_boundary", &Case::open_boundary, nullptr,
                              [](const Case& c) { return c.open_boundary.enabled; }},
    keys<OpenBoundarySpec>());
  f(TableOf<RefinementSpec>{"refinement", nullptr, &Case::refinement}, keys<RefinementSpec>());
  f(TableOf<ProbeSpec>{"probes", nullptr, &Case::probes}, keys<ProbeSpec>());
  f(TableOf<GaugeSpec>{"gauges", nullptr, &Case::gauges}, keys<GaugeSpec>());
  f(TableOf<OutputSpec>{"output", &Case::output}, keys<OutputSpec>());
  f(TableOf<GuardSpec>{"guard", &Case::guard}, keys<GuardSpec>());
  f(TableOf<CheckpointSpec>{"checkpoint", &Case::checkpoint}, keys<CheckpointSpec>());
}

/// A table as the unknown-key checks and the docs see it.
struct KeyDoc {
  std::string_view name;
  std::string type, default_value, allowed;
  std::string_view doc;
};
struct Table {
  std::string_view name;
  bool is_list;  ///< an array of tables ([[fluid]]) rather than one table
  std::vector<std::string_view> keys;
  std::vector<KeyDoc> docs;
};

const std::vector<Table>& tables();
/// The table of that name; throws std::out_of_range for an unknown one.
const Table& table(std::string_view name);

/// The TOML text of a key's value in `spec` (numbers in the shortest form that reads back to
/// the same double, floats always with a '.', 'e' or "nan").
template <class Spec>
std::string toml_value(const Key<Spec>& key, const Spec& spec);

/// Whether the key holds the same value in both (NaN equals NaN).
template <class Spec>
bool same(const Key<Spec>& key, const Spec& a, const Spec& b);

/// The dotted keys ("fluid[1].radius", "bodies" for a different count) whose values differ.
std::vector<std::string> differences(const Case& a, const Case& b);

/// The keys of each table that hold their default in every item of every case in `cases`
/// ("walls.top"): what a round-trip test has not exercised.
std::vector<std::string> keys_left_at_default(std::span<const Case> cases);

/// The reference table of one case table, as docs/cases.md shows it (Markdown).
std::string markdown_table(std::string_view table);

/// `text` (docs/cases.md) with every block between `<!-- BEGIN generated: [table] -->` and
/// `<!-- END generated -->` replaced by markdown_table(table). Throws std::runtime_error for a
/// marker without its end or naming an unknown table.
std::string regenerate_docs(const std::string& text);

}  // namespace schema
}  // namespace dp
