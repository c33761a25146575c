// The checkpoint format (io/checkpoint.hpp): a round trip restores every array bit for bit and
// the continued run equals the uninterrupted one; corruption, truncation and another format
// version are refused; unknown sections are skipped; the case comparison names keys.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "deltaplus/case/case_reader.hpp"
#include "deltaplus/core/parallel.hpp"
#include "deltaplus/io/checkpoint.hpp"
#include "deltaplus/sim/simulation.hpp"

using namespace dp;
namespace fs = std::filesystem;

namespace {

/// A coarse dam break (walls, δ+ shifting, free surface): 200 fluid particles.
Case small_case() { return read_case("dambreak_martin_moyce", {"resolution.dx=0.1", "output.vtk=false"}); }

template <class Set>
std::vector<std::string> array_bytes(Set& set) {
  std::vector<std::string> out;
  set.for_each_array(
      [&](const auto& a) { out.emplace_back(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(a[0])); });
  return out;
}

void advance(Simulation<2>& sim, int steps) {
  for (int k = 0; k < steps; ++k) ASSERT_EQ(sim.advance(1.0), "");
}

std::string encoded(Simulation<2>& sim, const RunCursor& cursor = {}) {
  return encode_checkpoint(sim.state(), sim.integrator().stats(), cursor, case_to_toml(sim.config()));
}

/// Rewrite the header's size and checksum after the payload was edited.
void reseal(std::string& bytes) {
  const std::uint64_t size = bytes.size() - 32;
  const std::uint64_t sum = fnv1a64(std::string_view(bytes).substr(32));
  std::memcpy(bytes.data() + 16, &size, 8);
  std::memcpy(bytes.data() + 24, &sum, 8);
}

void expect_refused(const std::string& bytes, const std::string& fragment) {
  try {
    CheckpointFile::parse(bytes, "ck.bin");
    ADD_FAILURE() << "accepted; expected an error with '" << fragment << "'";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

/// One thread: fast on a loaded machine and under the sanitizers (thread-count independence
/// is tests/physics/test_determinism.cpp's).
class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = max_threads();
    set_threads(1);
  }
  void TearDown() override { set_threads(threads_); }

 private:
  int threads_ = 0;
};

// tier: smoke
TEST_F(Checkpoint, RoundTripRestoresEveryArrayAndTheContinuedRun) {
  Simulation<2> a(small_case());
  advance(a, 13);  // between two sorts (every 20 steps): the neighbour lists are 13 steps old
  const RunCursor cursor{0.125, 0.0625, 7};
  const std::string bytes = encoded(a, cursor);

  Simulation<2> b(small_case());
  StepStats stats;
  RunCursor back;
  decode_checkpoint(CheckpointFile::parse(bytes, "ck.bin"), b.state(), stats, back);
  b.integrator().restore(b.state(), stats);
  EXPECT_EQ(back.next_output, cursor.next_output);
  EXPECT_EQ(back.next_probe, cursor.next_probe);
  EXPECT_EQ(back.frame, cursor.frame);
  EXPECT_EQ(b.state().time, a.state().time);
  EXPECT_EQ(b.state().step, a.state().step);
  EXPECT_EQ(b.state().dt_initial, a.state().dt_initial);
  EXPECT_EQ(array_bytes(b.state().fluid), array_bytes(a.state().fluid));
  EXPECT_EQ(array_bytes(b.state().ghosts), array_bytes(a.state().ghosts));
  EXPECT_EQ(b.state().fluid_grid.fluid_list.index, a.state().fluid_grid.fluid_list.index);
  EXPECT_EQ(b.state().ghost_grid.fluid_list.index, a.state().ghost_grid.fluid_list.index);
  EXPECT_EQ(encoded(b, cursor), bytes) << "a restored state encodes to the same bytes";

  advance(a, 12);  // across the next sort
  advance(b, 12);
  EXPECT_EQ(array_bytes(b.state().fluid), array_bytes(a.state().fluid)) << "the continued run differs";
  EXPECT_EQ(encoded(b), encoded(a));
}

// tier: smoke
TEST_F(Checkpoint, CorruptionTruncationAndVersionAreRefused) {
  Simulation<2> sim(small_case());
  const std::string good = encoded(sim);
  EXPECT_NO_THROW(CheckpointFile::parse(good, "ck.bin"));

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  expect_refused(flipped, "checksum mismatch");

  expect_refused(good.substr(0, good.size() - 100), "truncated");
  expect_refused(good.substr(0, 20), "truncated header");
  expect_refused("[case]\nname = \"x\"\n", "not a deltaplus checkpoint");

  std::string newer = good;
  newer[8] = static_cast<char>(checkpoint_format_version + 1);
  expect_refused(newer, fmt::format("format version {}", checkpoint_format_version + 1));

  // A section with a wrong length (resealed, so only the structure is wrong).
  std::string torn = good;
  torn.resize(torn.size() - 3);
  reseal(torn);
  expect_refused(torn, "ends early");
}

// tier: smoke
TEST_F(Checkpoint, UnknownSectionsAreSkipped) {
  Simulation<2> sim(small_case());
  std::string bytes = encoded(sim);
  const std::string extra = "a block of a future format";
  bytes += "XTRA";
  const std::uint64_t len = extra.size();
  bytes.append(reinterpret_cast<const char*>(&len), 8);
  bytes += extra;
  reseal(bytes);
  const CheckpointFile f = CheckpointFile::parse(bytes, "ck.bin");
  EXPECT_TRUE(f.has("XTRA"));
  EXPECT_EQ(f.section("XTRA"), extra);
  Simulation<2> b(small_case());
  StepStats stats;
  RunCursor cursor;
  EXPECT_NO_THROW(decode_checkpoint(f, b.state(), stats, cursor));
  EXPECT_EQ(f.meta("program_version"), DELTAPLUS_VERSION);
  EXPECT_EQ(f.case_toml(), case_to_toml(sim.config()));
}

// tier: smoke
TEST_F(Checkpoint, ADifferentCaseIsRefusedAtDecode) {
  Simulation<2> sim(small_case());
  const CheckpointFile f = CheckpointFile::parse(encoded(sim), "ck.bin");
  Simulation<2> other(read_case("dambreak_martin_moyce", {"resolution.dx=0.1", "walls.0.max=[4.0, 2.5]"}));
  StepStats stats;
  RunCursor cursor;
  EXPECT_THROW(decode_checkpoint(f, other.state(), stats, cursor), CheckpointError);
}

// tier: smoke
TEST_F(Checkpoint, WriteKeepsThePreviousOne) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("dp_checkpoint_test_{}", ::getpid());
  fs::create_directories(dir);
  write_checkpoint_file(dir, "first");
  EXPECT_FALSE(fs::exists(dir / checkpoint_prev_name));
  write_checkpoint_file(dir, "second");
  write_checkpoint_file(dir, "third");
  auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  };
  EXPECT_EQ(read(dir / checkpoint_file_name), "third");
  EXPECT_EQ(read(dir / checkpoint_prev_name), "second");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u) << "no temporary or link file is left";
  fs::remove_all(dir);
}

// tier: smoke
TEST_F(Checkpoint, CaseChangesNameTheKeys) {
  const std::string a = case_to_toml(small_case());
  const std::string b =
      case_to_toml(read_case("dambreak_martin_moyce", {"resolution.dx=0.1", "output.vtk=false", "time.end=2.0",
                                                       "walls.0.slip=\"no-slip\"", "physics.c0=50"}));
  const auto changes = case_changes(a, b);
  std::vector<std::string> keys;
  for (const auto& ch : changes) keys.push_back(ch.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"physics.c0", "time.end", "walls[0].slip"}));
  EXPECT_EQ(std::stod(changes[1].old_value), small_case().time.end);
  EXPECT_EQ(changes[1].new_value, "2.0");
  EXPECT_TRUE(case_changes(a, a).empty());
  EXPECT_TRUE(change_is_safe("time.end"));
  EXPECT_TRUE(change_is_safe("guard.max_density_error"));
  EXPECT_TRUE(change_is_safe("output.snapshots"));
  EXPECT_TRUE(change_is_safe("checkpoint.every_steps"));
  EXPECT_TRUE(change_is_safe("physics.nu"));  // another Reynolds number from a developed flow
  EXPECT_FALSE(change_is_safe("physics.c0"));
  EXPECT_FALSE(change_is_safe("time.cfl"));
  EXPECT_FALSE(change_is_safe("walls[0].slip"));
  EXPECT_FALSE(change_is_safe("probes[0].position"));
}
