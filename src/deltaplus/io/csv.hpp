#pragma once
// Append-only CSV time series (diagnostics, probes, bodies) that survive crashes and resumes.
#include <filesystem>
#include <string>
#include <vector>

namespace dp {

/// A CSV file with a header line and one row of doubles per call to row(). Each row is
/// formatted in memory and handed to the kernel in a single write(), so a crash leaves
/// complete lines only, except perhaps a torn last one, which resume drops. Values are
/// written with 17 significant digits so that they read back bit for bit.
class CsvSeries {
 public:
  /// Fresh mode: (re)create `file` with the header. Resume mode: keep the existing file,
  /// drop the rows whose first column (time) is > resume_time and a torn last line, rewrite
  /// it atomically and append from there (a missing file is created). Throws
  /// std::runtime_error if the existing header differs from `columns` or the file cannot be
  /// read or written, std::invalid_argument for a column name holding ',' or a newline.
  CsvSeries(std::filesystem::path file, std::vector<std::string> columns, bool resume = false,
            double resume_time = 0.0);
  ~CsvSeries();
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;
  CsvSeries(CsvSeries&& other) noexcept;
  CsvSeries& operator=(CsvSeries&& other) noexcept;

  /// Append one row; throws std::invalid_argument if values.size() != columns().size(),
  /// std::runtime_error if the write fails.
  void row(const std::vector<double>& values);
  /// Make the rows written so far durable (fsync).
  void flush();

  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  int fd_ = -1;
};

}  // namespace dp
