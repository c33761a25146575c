#pragma once
// ParaView collection file (.pvd) listing the .vtp files of a run with their times.
#include <filesystem>
#include <string>
#include <vector>

namespace dp {

class PvdSeries {
 public:
  struct Entry {
    double time;
    std::string file;  ///< relative to the .pvd's folder
  };

  explicit PvdSeries(std::filesystem::path pvd_file);

  /// Append a data set (or replace the entry of the same file) and rewrite the .pvd
  /// atomically, so a crash never leaves a collection that lists a half-written state.
  void add(double time, const std::string& relative_vtp_name);
  /// Drop entries later than `time` and rewrite (resume from a checkpoint at `time`).
  void truncate_after(double time);
  /// Replace the entries by those of the existing file (none if it does not exist). Throws
  /// std::runtime_error, naming file:line, for a DataSet line it cannot read.
  void load_existing();

  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void write() const;

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace dp
