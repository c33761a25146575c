#pragma once
// Checkpoints: the complete state of a run in one versioned, checksummed binary file, from
// which `deltaplus run --resume DIR` continues bit for bit as if never stopped.
//
// File layout (all integers and doubles little-endian, as the host writes them):
//
//   offset  0  magic      8 bytes "DPCHKPT\0"
//           8  u32        format version (checkpoint_format_version)
//          12  u32        dimension (2 or 3)
//          16  u64        payload size in bytes
//          24  u64        FNV-1a 64 of the payload
//          32  payload    a sequence of sections: tag (4 ASCII bytes), u64 length, bytes
//
// Sections (a reader skips tags it does not know, so new ones — free bodies — can be added
// without breaking older files; a changed layout of an existing one bumps the version):
//   META  text "key=value" lines: program_version, case_name
//   CASE  the resolved case (case_to_toml), compared with the case a resumed run is given
//   TIME  f64 time, f64 dt, i64 step, f64 dt_initial
//   RUNC  f64 next_output, f64 next_probe, i64 frame (the run loop's cursor)
//   STAT  the integrator's last StepStats (u64 singular_L, u64 surface, u64 region,
//         f64 max_shift, f64 mean_shift, u64 capped): the diagnostics columns
//   FLUI  f64 spacing, u32 array count, then per array (FluidParticles::for_each_array
//         order): u32 element size, u64 element count, the raw elements
//   GHOS  f64 volume, then the ghost arrays as in FLUI
//   GRID  the fluid grid's positions at its last sort (one array as in FLUI): the
//         neighbour lists are rebuilt from them exactly as they were (Integrator::restore)
//   GGRD  the ghost grid's positions at its last sort (moving bodies' ghosts cross cells between
//         sorts); absent in older files: the ghosts' present positions are used
//   BODY  u64 count, then per body RigidBody::for_each_state's numbers (3D: x, v, a, forces,
//         then the orientation quaternion, ω, ω̇, torque; a 3D file from before 3D rotation
//         has the 2D-style tail and is refused as of the wrong length)
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "deltaplus/model/state.hpp"
#include "deltaplus/model/stats.hpp"

namespace dp {

inline constexpr std::uint32_t checkpoint_format_version =
    5;  // 2: particle kinds, open boundary; 3: no RK4 scratch, shift_normal; 4: ghost face normals;
        // 5: refinement (passive, split)
inline constexpr char checkpoint_file_name[] = "checkpoint.bin";
inline constexpr char checkpoint_prev_name[] = "checkpoint.prev.bin";

/// A checkpoint that cannot be used: unreadable, corrupt, truncated, wrong version or kind.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run loop's own state: when the next outputs are due and how many frames exist.
struct RunCursor {
  double next_output = 0.0;
  double next_probe = 0.0;
  std::int64_t frame = 0;
};

/// FNV-1a, 64 bits (Fowler–Noll–Vo): the payload checksum.
std::uint64_t fnv1a64(std::string_view bytes);

/// A verified checkpoint file: header checked (magic, version, size, checksum), sections
/// indexed by tag.
class CheckpointFile {
 public:
  /// Parse and verify `bytes`; `source` names the file in messages. Throws CheckpointError.
  static CheckpointFile parse(std::string bytes, const std::string& source);
  /// Read and verify a file. Throws CheckpointError.
  static CheckpointFile read(const std::filesystem::path& path);

  [[nodiscard]] int dimension() const { return dimension_; }
  [[nodiscard]] std::uint32_t version() const { return version_; }
  [[nodiscard]] const std::string& source() const { return source_; }
  /// The payload of section `tag`; throws CheckpointError if there is none.
  [[nodiscard]] std::string_view section(std::string_view tag) const;
  [[nodiscard]] bool has(std::string_view tag) const;
  /// A META value ("" if absent).
  [[nodiscard]] std::string meta(const std::string& key) const;
  [[nodiscard]] std::string case_toml() const { return std::string(section("CASE")); }

 private:
  std::string bytes_, source_;
  std::uint32_t version_ = 0;
  int dimension_ = 0;
  std::map<std::string, std::pair<std::size_t, std::size_t>, std::less<>> sections_;  ///< offset, size
};

/// The finer levels of a refined run (time/levels.hpp), level 1 first: their states, step
/// statistics and the ids their next daughters take (sections "FL01", …, and "APRI").
template <int D>
struct CheckpointLevels {
  std::vector<const State<D>*> states;
  std::vector<StepStats> stats;
  std::vector<std::int64_t> next_id;
};
/// The same to load into: states built from the same case. With other zones than the
/// checkpoint's (Levels::regrid_resumed), `states` holds the checkpoint's levels 1… (as many as
/// both have), `fluid_only` loads their fluid alone (their ghosts stay those the case built:
/// a level's wall ghosts follow its zones), and `bodies_to` takes the bodies of the
/// checkpoint's finest level (its body level), for the case's body level.
template <int D>
struct RestoredLevels {
  std::vector<State<D>*> states;
  std::vector<StepStats> stats;
  std::vector<std::int64_t> next_id;
  bool fluid_only = false;
  std::vector<RigidBody<D>>* bodies_to = nullptr;
};

/// How many levels the run of a checkpoint had (1: unrefined).
int checkpoint_levels(const CheckpointFile& f);

/// The bytes of a checkpoint of `s` (level 0) and the finer levels of a refined run.
template <int D>
std::string encode_checkpoint(const State<D>& s, const StepStats& stats, const RunCursor& cursor,
                              const std::string& case_toml, const CheckpointLevels<D>* finer = nullptr);

/// Load a checkpoint into `s`, a State built from the same case (its particle counts and
/// array layout must match; throws CheckpointError naming what differs). `fluid_only` and
/// `bodies_to`: as in RestoredLevels, for level 0 (bodies_to where level 0 is the
/// checkpoint's finest level).
template <int D>
void decode_checkpoint(const CheckpointFile& f, State<D>& s, StepStats& stats, RunCursor& cursor,
                       bool fluid_only = false, std::vector<RigidBody<D>>* bodies_to = nullptr);

/// Write the checkpoint of `s` as DIR/checkpoint.bin, streamed (no copy of the state is
/// built in memory), with the rotation of write_checkpoint_file.
template <int D>
void write_checkpoint(const std::filesystem::path& dir, const State<D>& s, const StepStats& stats,
                      const RunCursor& cursor, const std::string& case_toml,
                      const CheckpointLevels<D>* finer = nullptr);

/// The finer levels of a refined run from a checkpoint (after decode_checkpoint of level 0);
/// throws CheckpointError when the checkpoint has another number of levels than
/// finer.states + 1.
template <int D>
void decode_finer_levels(const CheckpointFile& f, RestoredLevels<D>& finer);

/// Write `bytes` as DIR/checkpoint.bin through write_file_atomic, keeping the one it
/// replaces as DIR/checkpoint.prev.bin (a hard link made before the new file is complete,
/// so at every instant both names hold a complete checkpoint once two were written).
void write_checkpoint_file(const std::filesystem::path& dir, const std::string& bytes);

/// One key of the resolved case whose value differs between two case texts.
struct CaseChange {
  std::string key;                   ///< dotted, as --set takes it: "time.end", "walls[0].slip"
  std::string old_value, new_value;  ///< "" where the key is absent on that side
};

/// The keys that differ between two case_to_toml texts, in the order of the new text.
std::vector<CaseChange> case_changes(const std::string& old_toml, const std::string& new_toml);

/// Whether a resumed run may take a new value of `key` (with --force) without its state
/// becoming inconsistent: the end time, output and probe intervals, output options, guard
/// values, checkpoint intervals and the description. Physics, geometry, resolution,
/// particles, probes (the probes.csv columns) and the integrator's settings are not.
bool change_is_safe(const std::string& key);

}  // namespace dp
