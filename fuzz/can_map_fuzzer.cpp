// libFuzzer main of the can_map target; the work is in entry_can_map.cpp (shared with tests/fuzz_regressions).
#include "fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trellis::fuzz::fuzz_can_map(data, size);
}
