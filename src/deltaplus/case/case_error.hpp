#pragma once
// Errors in a case: each names the file, the line, the key and what was expected.
// The reader and the builder collect every problem they find and throw them together.
#include <stdexcept>
#include <string>
#include <vector>

namespace dp {

struct CaseProblem {
  std::string file;     ///< case file, or "--set" for a command-line override
  int line = 0;         ///< 1-based line in the file (0: unknown / whole file)
  std::string key;      ///< dotted key path, e.g. "walls[1].slip"
  std::string message;  ///< what is wrong and what was expected

  /// "file:line: key: message"
  [[nodiscard]] std::string format() const;
};

class CaseErrors : public std::runtime_error {
 public:
  explicit CaseErrors(std::vector<CaseProblem> problems);
  [[nodiscard]] const std::vector<CaseProblem>& problems() const { return problems_; }

 private:
  std::vector<CaseProblem> problems_;
};

}  // namespace dp
