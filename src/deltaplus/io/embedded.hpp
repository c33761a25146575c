#pragma once
// Files compiled into the binary: the built-in cases and the PNG snapshot script.
#include <string>
#include <vector>

namespace dp {

struct EmbeddedFile {
  std::string name;     ///< the case name (file name without .toml)
  std::string content;  ///< the TOML text
};

const std::vector<EmbeddedFile>& embedded_cases();
const char* embedded_snapshot_script();

}  // namespace dp
