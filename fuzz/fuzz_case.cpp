// libFuzzer target: the case-file parser and its validation. Any input must end in a parsed case
// or a UserError, never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/case_loader.hpp"
#include "common/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    mpsfem::parse_case(std::string(reinterpret_cast<const char*>(data), size), "fuzz.case");
  } catch (const mpsfem::UserError&) {
  }
  return 0;
}
