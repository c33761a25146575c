#include "deltaplus/case/case_error.hpp"

#include <fmt/format.h>

namespace dp {

std::string CaseProblem::format() const {
  std::string where = file;
  if (line > 0) where += fmt::format(":{}", line);
  if (key.empty()) return fmt::format("{}: {}", where, message);
  return fmt::format("{}: {}: {}", where, key, message);
}

namespace {
std::string join(const std::vector<CaseProblem>& ps) {
  std::string s;
  for (const auto& p : ps) {
    if (!s.empty()) s += '\n';
    s += p.format();
  }
  return s;
}
}  // namespace

CaseErrors::CaseErrors(std::vector<CaseProblem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

}  // namespace dp
