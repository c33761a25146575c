// libFuzzer target: any bytes given to the case reader either read to a Case or throw
// CaseErrors — never crash, hang, leak or throw anything else — and a Case that reads writes
// back (case_to_toml) to TOML that reads back to the same text.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "deltaplus/case/case_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dp::Case c;
  try {
    c = dp::read_case_text(text, "fuzz.toml");
  } catch (const dp::CaseErrors&) {
    return 0;  // rejected with messages: the expected outcome for most inputs
  }
  const std::string resolved = dp::case_to_toml(c);
  try {
    const std::string again = dp::case_to_toml(dp::read_case_text(resolved, "resolved.toml"));
    if (again != resolved) {
      std::fprintf(stderr, "case_to_toml is not a fixed point:\n%s\n---\n%s\n", resolved.c_str(), again.c_str());
      std::abort();
    }
  } catch (const dp::CaseErrors& e) {
    std::fprintf(stderr, "the resolved case does not read back:\n%s\n---\n%s\n", e.what(), resolved.c_str());
    std::abort();
  }
  return 0;
}
