#include "deltaplus/io/checkpoint.hpp"

#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "deltaplus/io/atomic_file.hpp"
#include "deltaplus/io/byte_sink.hpp"

namespace dp {

static_assert(std::endian::native == std::endian::little, "the checkpoint format is little-endian");

namespace {

constexpr char magic[8] = {'D', 'P', 'C', 'H', 'K', 'P', 'T', '\0'};
constexpr std::size_t header_size = 32;

/// Raw little-endian values and arrays into a sink.
template <class Sink>
class Encoder {
 public:
  explicit Encoder(Sink& sink) : sink_(sink) {}

  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    sink_.raw(&v, sizeof(T));
  }
  void raw(const void* p, std::size_t n) { sink_.raw(p, n); }

  /// One array: element size, count, elements (Eigen fixed-size vectors are plain doubles).
  template <class Vec>
  void array(const Vec& a) {
    using T = typename Vec::value_type;
    put(static_cast<std::uint32_t>(sizeof(T)));
    put(static_cast<std::uint64_t>(a.size()));
    if (!a.empty()) raw(a.data(), a.size() * sizeof(T));
  }

 private:
  Sink& sink_;
};

/// A section: tag (4 bytes), u64 length, the bytes `body` encodes (counted first).
template <class Sink, class Body>
void section(Sink& sink, std::string_view tag, Body&& body) {
  CountSink counter;
  Encoder<CountSink> count(counter);
  body(count);
  Encoder<Sink> out(sink);
  out.raw(tag.data(), 4);
  out.put(counter.size);
  body(out);
}

/// Reads what an Encoder wrote, every read bounds-checked.
class Reader {
 public:
  Reader(std::string_view data, std::string what) : data_(data), what_(std::move(what)) {}

  void raw(void* p, std::size_t n) {
    if (n > data_.size() - pos_) throw CheckpointError(fmt::format("{}: section ends early (truncated)", what_));
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get() {
    T v;
    raw(&v, sizeof(T));
    return v;
  }

  template <class Vec>
  void array(Vec& a, std::string_view name) {
    using T = typename Vec::value_type;
    const auto elem = get<std::uint32_t>();
    const auto count = get<std::uint64_t>();
    if (elem != sizeof(T))
      throw CheckpointError(
          fmt::format("{}: {} has {}-byte elements, this build expects {}", what_, name, elem, sizeof(T)));
    if (count > (data_.size() - pos_) / sizeof(T))
      throw CheckpointError(fmt::format("{}: {} ends early (truncated)", what_, name));
    a.resize(count);
    if (count) raw(a.data(), count * sizeof(T));
  }

  void done() const {
    if (pos_ != data_.size())
      throw CheckpointError(fmt::format("{}: {} unexpected bytes at the end", what_, data_.size() - pos_));
  }

 private:
  std::string_view data_;
  std::string what_;
  std::size_t pos_ = 0;
};

template <class Set>
std::size_t array_count(const Set& set) {
  std::size_t n = 0;
  set.for_each_array([&](auto&) { ++n; });
  return n;
}

template <class Enc, class Set>
void put_arrays(Enc& b, const Set& set) {
  b.put(static_cast<std::uint32_t>(array_count(set)));
  set.for_each_array([&](const auto& a) { b.array(a); });
}

template <class Set>
void get_arrays(Reader& r, Set& set, std::string_view what) {
  const auto n = r.get<std::uint32_t>();
  if (n != array_count(set))
    throw CheckpointError(
        fmt::format("{} holds {} arrays, this build {} (written by another format)", what, n, array_count(set)));
  int k = 0;
  set.for_each_array([&](auto& a) { r.array(a, fmt::format("{} array {}", what, k++)); });
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  Fnv1a f;
  f.update(bytes.data(), bytes.size());
  return f.h;
}

CheckpointFile CheckpointFile::parse(std::string bytes, const std::string& source) {
  CheckpointFile f;
  f.source_ = source;
  if (bytes.size() < header_size || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw CheckpointError(bytes.size() < sizeof magic || std::memcmp(bytes.data(), magic, sizeof magic) != 0
                              ? fmt::format("{}: not a deltaplus checkpoint", source)
                              : fmt::format("{}: truncated header", source));
  std::uint32_t version = 0, dim = 0;
  std::uint64_t size = 0, sum = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&dim, bytes.data() + 12, 4);
  std::memcpy(&size, bytes.data() + 16, 8);
  std::memcpy(&sum, bytes.data() + 24, 8);
  if (version != checkpoint_format_version)
    throw CheckpointError(fmt::format("{}: checkpoint format version {}, this deltaplus reads version {}", source,
                                      version, checkpoint_format_version));
  if (dim != 2 && dim != 3) throw CheckpointError(fmt::format("{}: dimension {} (corrupt header)", source, dim));
  if (size != bytes.size() - header_size)
    throw CheckpointError(fmt::format("{}: {} payload bytes, the header says {} ({})", source,
                                      bytes.size() - header_size, size,
                                      size > bytes.size() - header_size ? "truncated" : "trailing bytes"));
  const std::string_view payload(bytes.data() + header_size, size);
  if (fnv1a64(payload) != sum)
    throw CheckpointError(fmt::format("{}: checksum mismatch (the file is corrupt)", source));
  for (std::size_t at = 0; at < payload.size();) {
    if (payload.size() - at < 12) throw CheckpointError(fmt::format("{}: torn section header", source));
    const std::string tag(payload.substr(at, 4));
    std::uint64_t len = 0;
    std::memcpy(&len, payload.data() + at + 4, 8);
    at += 12;
    if (len > payload.size() - at) throw CheckpointError(fmt::format("{}: section {} ends early", source, tag));
    f.sections_[tag] = {header_size + at, static_cast<std::size_t>(len)};
    at += len;
  }
  f.version_ = version;
  f.dimension_ = static_cast<int>(dim);
  f.bytes_ = std::move(bytes);
  return f;
}

CheckpointFile CheckpointFile::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("cannot read {}: {}", path.string(), std::strerror(errno)));
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw CheckpointError(fmt::format("cannot read {}", path.string()));
  return parse(std::move(bytes), path.string());
}

bool CheckpointFile::has(std::string_view tag) const { return sections_.find(tag) != sections_.end(); }

std::string_view CheckpointFile::section(std::string_view tag) const {
  const auto it = sections_.find(tag);
  if (it == sections_.end()) throw CheckpointError(fmt::format("{}: no {} section", source_, tag));
  return std::string_view(bytes_).substr(it->second.first, it->second.second);
}

std::string CheckpointFile::meta(const std::string& key) const {
  if (!has("META")) return {};
  std::istringstream in{std::string(section("META"))};
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + "=", 0) == 0) return line.substr(key.size() + 1);
  return {};
}

namespace {

/// The tag of a level's section: the level-0 tags as they always were ("FLUI"), level k ≥ 1's
/// as its first two letters and k ("FL01").
std::string level_tag(std::string_view tag, int level) {
  return level == 0 ? std::string(tag) : fmt::format("{}{:02d}", tag.substr(0, 2), level);
}

template <int D, class Sink>
void encode_level(Sink& sink, const State<D>& s, const StepStats& stats, int level) {
  section(sink, level_tag("STAT", level), [&](auto& b) {
    b.put(static_cast<std::uint64_t>(stats.singular_L));
    b.put(static_cast<std::uint64_t>(stats.surface.surface));
    b.put(static_cast<std::uint64_t>(stats.surface.region));
    b.put(stats.shift.max_shift);
    b.put(stats.shift.mean_shift);
    b.put(static_cast<std::uint64_t>(stats.shift.capped));
  });
  section(sink, level_tag("FLUI", level), [&](auto& b) {
    b.put(s.fluid.spacing);
    put_arrays(b, s.fluid);
  });
  section(sink, level_tag("GHOS", level), [&](auto& b) {
    b.put(s.ghosts.volume);
    put_arrays(b, s.ghosts);
  });
  section(sink, level_tag("GRID", level), [&](auto& b) { b.array(s.fluid_grid.built_pos); });
  // The ghosts' positions at their grid's last sort: moving bodies carry their ghosts across
  // cells between sorts, and the resumed run must keep the cells that sort gave them.
  section(sink, level_tag("GGRD", level), [&](auto& b) { b.array(s.ghost_grid.built_pos); });
  section(sink, level_tag("BODY", level), [&](auto& b) {
    b.put(static_cast<std::uint64_t>(s.bodies.size()));
    for (const auto& body : s.bodies) body.for_each_state([&](double v) { b.put(v); });
  });
}

template <int D, class Sink>
void encode_payload(Sink& sink, const State<D>& s, const StepStats& stats, const RunCursor& cursor,
                    const std::string& case_toml) {
  section(sink, "META", [&](auto& b) {
    const std::string meta = fmt::format("program_version={}\n", DELTAPLUS_VERSION);
    b.raw(meta.data(), meta.size());
  });
  section(sink, "CASE", [&](auto& b) { b.raw(case_toml.data(), case_toml.size()); });
  section(sink, "TIME", [&](auto& b) {
    b.put(s.time);
    b.put(s.dt);
    b.put(static_cast<std::int64_t>(s.step));
    b.put(s.dt_initial);
  });
  section(sink, "RUNC", [&](auto& b) {
    b.put(cursor.next_output);
    b.put(cursor.next_probe);
    b.put(cursor.frame);
  });
  encode_level<D>(sink, s, stats, 0);
  section(sink, "OPEN", [&](auto& b) { s.open.for_each_state([&](auto v) { b.put(v); }); });
}

/// A refined run's levels 1…: each level's sections, and the ids their next daughters take.
template <int D, class Sink>
void encode_finer(Sink& sink, const CheckpointLevels<D>& finer) {
  if (finer.states.empty()) return;
  section(sink, "APRI", [&](auto& b) {
    b.put(static_cast<std::uint64_t>(finer.states.size()));
    for (const auto id : finer.next_id) b.put(id);
  });
  for (std::size_t k = 0; k < finer.states.size(); ++k)
    encode_level<D>(sink, *finer.states[k], finer.stats[k], static_cast<int>(k) + 1);
}

/// The header: magic, format version, dimension, payload size and checksum.
template <int D, class Sink>
void encode_header(Sink& sink, const HashSink& payload) {
  Encoder<Sink> e(sink);
  e.raw(magic, sizeof magic);
  e.put(checkpoint_format_version);
  e.put(static_cast<std::uint32_t>(D));
  e.put(payload.size);
  e.put(payload.hash.h);
}

/// DIR/checkpoint.bin written by `writer` through write_file_atomic, the one it replaces kept
/// as DIR/checkpoint.prev.bin (a hard link made before the new file is complete, so at every
/// instant both names hold a complete checkpoint once two were written).
void rotate_and_write(const std::filesystem::path& dir, const std::function<void(std::ostream&)>& writer) {
  namespace fs = std::filesystem;
  const fs::path current = dir / checkpoint_file_name, prev = dir / checkpoint_prev_name;
  std::error_code ec;
  if (fs::exists(current, ec)) {
    // prev ← current before current is replaced: a link, renamed over the old prev (atomic).
    const fs::path link = dir / (std::string(checkpoint_prev_name) + ".link");
    fs::remove(link, ec);
    fs::create_hard_link(current, link, ec);
    if (!ec) fs::rename(link, prev, ec);
    if (ec) {  // a file system without hard links: copy instead
      std::ifstream in(current, std::ios::binary);
      write_file_atomic(prev, std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
    }
  }
  write_file_atomic(current, writer);
}

}  // namespace

template <int D>
std::string encode_checkpoint(const State<D>& s, const StepStats& stats, const RunCursor& cursor,
                              const std::string& case_toml, const CheckpointLevels<D>* finer) {
  const CheckpointLevels<D> none;
  const auto& more = finer ? *finer : none;
  HashSink payload;
  encode_payload<D>(payload, s, stats, cursor, case_toml);
  encode_finer<D>(payload, more);
  std::string out;
  out.reserve(header_size + payload.size);
  StringSink sink{out};
  encode_header<D>(sink, payload);
  encode_payload<D>(sink, s, stats, cursor, case_toml);
  encode_finer<D>(sink, more);
  return out;
}

template <int D>
void write_checkpoint(const std::filesystem::path& dir, const State<D>& s, const StepStats& stats,
                      const RunCursor& cursor, const std::string& case_toml, const CheckpointLevels<D>* finer) {
  const CheckpointLevels<D> none;
  const auto& more = finer ? *finer : none;
  HashSink payload;
  encode_payload<D>(payload, s, stats, cursor, case_toml);
  encode_finer<D>(payload, more);
  rotate_and_write(dir, [&](std::ostream& os) {
    StreamSink sink{os};
    encode_header<D>(sink, payload);
    encode_payload<D>(sink, s, stats, cursor, case_toml);
    encode_finer<D>(sink, more);
  });
}

namespace {
/// A level's sections into s (level 0: the tags of an unrefined run).
template <int D>
void decode_level(const CheckpointFile& f, State<D>& s, StepStats& stats, int level, bool fluid_only = false,
                  std::vector<RigidBody<D>>* bodies_to = nullptr) {
  auto tag = [level](std::string_view t) { return level_tag(t, level); };
  {
    Reader r(f.section(tag("STAT")), f.source() + " " + tag("STAT"));
    stats.singular_L = r.get<std::uint64_t>();
    stats.surface.surface = r.get<std::uint64_t>();
    stats.surface.region = r.get<std::uint64_t>();
    stats.shift.max_shift = r.get<double>();
    stats.shift.mean_shift = r.get<double>();
    stats.shift.capped = r.get<std::uint64_t>();
    r.done();
  }
  const std::size_t n_ghosts = s.ghosts.size();
  {
    Reader r(f.section(tag("FLUI")), f.source() + " " + tag("FLUI"));
    s.fluid.spacing = r.get<double>();
    get_arrays(r, s.fluid, "the fluid");
    r.done();
  }
  // Zones changed on resume (Levels::regrid_resumed): the fluid, and the bodies of the
  // checkpoint's body level for the case's; the ghosts are those the case built, re-sorted.
  if (fluid_only) {
    bool consistent = true;
    s.fluid.for_each_array([&](auto& a) { consistent = consistent && (a.empty() || a.size() == s.fluid.size()); });
    if (!consistent) throw CheckpointError(fmt::format("{}: arrays of different lengths", f.source()));
    if (bodies_to == nullptr || !f.has(tag("BODY"))) return;
    Reader r(f.section(tag("BODY")), f.source() + " " + tag("BODY"));
    const auto n = r.get<std::uint64_t>();
    if (n != bodies_to->size())
      throw CheckpointError(fmt::format("{}: {} bodies, the case has {}", f.source(), n, bodies_to->size()));
    for (auto& body : *bodies_to) body.for_each_state([&](double& v) { v = r.get<double>(); });
    r.done();
    return;
  }
  {
    Reader r(f.section(tag("GHOS")), f.source() + " " + tag("GHOS"));
    s.ghosts.volume = r.get<double>();
    get_arrays(r, s.ghosts, "the ghosts");
    r.done();
  }
  if (s.ghosts.size() != n_ghosts)
    throw CheckpointError(fmt::format("{}: {} ghosts, the case builds {}", f.source(), s.ghosts.size(), n_ghosts));
  bool consistent = true;
  s.fluid.for_each_array([&](auto& a) { consistent = consistent && (a.empty() || a.size() == s.fluid.size()); });
  s.ghosts.for_each_array([&](auto& a) { consistent = consistent && (a.empty() || a.size() == n_ghosts); });
  {
    Reader r(f.section(tag("GRID")), f.source() + " " + tag("GRID"));
    r.array(s.fluid_grid.built_pos, "the grid positions");
    r.done();
  }
  if (f.has(tag("GGRD"))) {
    Reader r(f.section(tag("GGRD")), f.source() + " " + tag("GGRD"));
    r.array(s.ghost_grid.built_pos, "the ghost grid positions");
    r.done();
  } else {  // older checkpoints: the ghosts' present positions
    s.ghost_grid.built_pos = s.ghosts.pos;
  }
  if (!consistent || s.fluid_grid.built_pos.size() != s.fluid.size() || s.ghost_grid.built_pos.size() != n_ghosts)
    throw CheckpointError(fmt::format("{}: arrays of different lengths", f.source()));
  if (f.has(tag("BODY"))) {
    Reader r(f.section(tag("BODY")), f.source() + " " + tag("BODY"));
    const auto n = r.get<std::uint64_t>();
    if (n != s.bodies.size())
      throw CheckpointError(fmt::format("{}: {} bodies, the case has {}", f.source(), n, s.bodies.size()));
    for (auto& body : s.bodies) body.for_each_state([&](double& v) { v = r.get<double>(); });
    r.done();
  } else if (!s.bodies.empty()) {
    throw CheckpointError(fmt::format("{}: no BODY section, the case has {} bodies", f.source(), s.bodies.size()));
  }
}

}  // namespace

int checkpoint_levels(const CheckpointFile& f) {
  if (!f.has("APRI")) return 1;
  Reader r(f.section("APRI"), f.source() + " APRI");
  return static_cast<int>(r.get<std::uint64_t>()) + 1;
}

template <int D>
void decode_checkpoint(const CheckpointFile& f, State<D>& s, StepStats& stats, RunCursor& cursor, bool fluid_only,
                       std::vector<RigidBody<D>>* bodies_to) {
  if (f.dimension() != D)
    throw CheckpointError(fmt::format("{}: a {}D checkpoint, the case is {}D", f.source(), f.dimension(), D));
  {
    Reader r(f.section("TIME"), f.source() + " TIME");
    s.time = r.get<double>();
    s.dt = r.get<double>();
    s.step = r.get<std::int64_t>();
    s.dt_initial = r.get<double>();
    r.done();
  }
  {
    Reader r(f.section("RUNC"), f.source() + " RUNC");
    cursor.next_output = r.get<double>();
    cursor.next_probe = r.get<double>();
    cursor.frame = r.get<std::int64_t>();
    r.done();
  }
  decode_level<D>(f, s, stats, 0, fluid_only, bodies_to);
  if (f.has("OPEN")) {
    Reader r(f.section("OPEN"), f.source() + " OPEN");
    s.open.for_each_state([&](auto& v) { v = r.get<std::remove_reference_t<decltype(v)>>(); });
    r.done();
  }
}

template <int D>
void decode_finer_levels(const CheckpointFile& f, RestoredLevels<D>& finer) {
  const std::size_t n = finer.states.size();
  if (!f.has("APRI")) {
    if (n > 0)
      throw CheckpointError(fmt::format("{}: an unrefined run's checkpoint, the case has {} refinement levels",
                                        f.source(), n + 1));
    return;
  }
  {
    Reader r(f.section("APRI"), f.source() + " APRI");
    const auto levels = r.get<std::uint64_t>();
    if (levels != n)
      throw CheckpointError(fmt::format("{}: {} refinement levels, the case has {}", f.source(), levels + 1, n + 1));
    finer.next_id.resize(n);
    for (auto& id : finer.next_id) id = r.get<std::int64_t>();
    r.done();
  }
  finer.stats.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& s = *finer.states[k];
    decode_level<D>(f, s, finer.stats[k], static_cast<int>(k) + 1, finer.fluid_only, k + 1 == n ? finer.bodies_to : nullptr);
  }
}

void write_checkpoint_file(const std::filesystem::path& dir, const std::string& bytes) {
  rotate_and_write(dir, [&](std::ostream& os) { os.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

namespace {

/// "table.key" → value for every key line of a case_to_toml text; items of arrays of tables
/// are numbered from 0 ("walls[1].slip").
std::vector<std::pair<std::string, std::string>> flatten(const std::string& toml) {
  std::vector<std::pair<std::string, std::string>> out;
  std::map<std::string, int> items;
  std::string prefix;
  std::istringstream in(toml);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("[[", 0) == 0) {
      const std::string name = line.substr(2, line.find("]]") - 2);
      prefix = fmt::format("{}[{}].", name, items[name]++);
    } else if (line[0] == '[') {
      prefix = line.substr(1, line.find(']') - 1) + ".";
    } else if (const auto eq = line.find(" = "); eq != std::string::npos) {
      out.emplace_back(prefix + line.substr(0, eq), line.substr(eq + 3));
    } else {
      out.emplace_back(prefix + line, "");
    }
  }
  return out;
}

}  // namespace

std::vector<CaseChange> case_changes(const std::string& old_toml, const std::string& new_toml) {
  const auto a = flatten(old_toml), b = flatten(new_toml);
  std::map<std::string, std::string> old_map(a.begin(), a.end()), new_map(b.begin(), b.end());
  std::vector<CaseChange> changes;
  for (const auto& [k, v] : b) {
    const auto it = old_map.find(k);
    if (it == old_map.end())
      changes.push_back({k, "", v});
    else if (it->second != v)
      changes.push_back({k, it->second, v});
  }
  for (const auto& [k, v] : a)
    if (!new_map.count(k)) changes.push_back({k, v, ""});
  return changes;
}

bool change_is_safe(const std::string& key) {
  // physics.nu: the state stays a valid one; the run goes on at another Reynolds number.
  static const char* const safe[] = {"case.description", "time.end",    "time.output_interval", "time.probe_interval",
                                     "output.",          "guard.",      "checkpoint.",          "physics.nu"};
  for (const char* s : safe) {
    const std::string_view p(s);
    if (p.back() == '.' ? key.rfind(p, 0) == 0 : key == p) return true;
  }
  return false;
}

template std::string encode_checkpoint<2>(const State<2>&, const StepStats&, const RunCursor&, const std::string&,
                                          const CheckpointLevels<2>*);
template void write_checkpoint<2>(const std::filesystem::path&, const State<2>&, const StepStats&, const RunCursor&,
                                  const std::string&, const CheckpointLevels<2>*);
template void write_checkpoint<3>(const std::filesystem::path&, const State<3>&, const StepStats&, const RunCursor&,
                                  const std::string&, const CheckpointLevels<3>*);
template std::string encode_checkpoint<3>(const State<3>&, const StepStats&, const RunCursor&, const std::string&,
                                          const CheckpointLevels<3>*);
template void decode_finer_levels<2>(const CheckpointFile&, RestoredLevels<2>&);
template void decode_finer_levels<3>(const CheckpointFile&, RestoredLevels<3>&);
template void decode_checkpoint<2>(const CheckpointFile&, State<2>&, StepStats&, RunCursor&, bool,
                                   std::vector<RigidBody<2>>*);
template void decode_checkpoint<3>(const CheckpointFile&, State<3>&, StepStats&, RunCursor&, bool,
                                   std::vector<RigidBody<3>>*);

}  // namespace dp
