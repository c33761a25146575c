#pragma once
// The case-file reader: TOML text → a validated Case with every default filled in.
// Every problem found (syntax, unknown keys, wrong types, out-of-range values, missing keys)
// is collected and thrown together as CaseErrors, each naming file, line and dotted key.
// The keys, their defaults and ranges are documented in docs/cases.md.
#include <string>
#include <vector>

#include "deltaplus/case/case.hpp"
#include "deltaplus/case/case_error.hpp"

namespace dp {

/// Read and validate a case file. `overrides` are `--set` strings, `dotted.path=value` with
/// a TOML value (`physics.c0=20`, `walls.0.slip="no-slip"`, `fluid.1.velocity=[1, 0]`),
/// applied to the parsed file before validation. Throws CaseErrors.
Case read_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// As read_case_file, for text already in memory; `source_name` is used in messages.
Case read_case_text(const std::string& text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

/// What the command line accepts as CASE: an existing file, else a built-in case name.
/// Throws CaseErrors naming the built-in cases when it is neither.
Case read_case(const std::string& file_or_builtin, const std::vector<std::string>& overrides = {});

/// The TOML text of a built-in case (cases/<name>.toml, embedded in the binary).
/// Throws CaseErrors listing the known names if there is none of that name.
std::string builtin_case_text(const std::string& name);

/// The names of the built-in cases, sorted.
std::vector<std::string> builtin_case_names();

/// The fully resolved case (every default written out) as TOML that read_case_text reads
/// back to an equal Case.
std::string case_to_toml(const Case& c);

}  // namespace dp
