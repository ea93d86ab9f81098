// The entry functions of the fuzz targets (fuzz/*_fuzzer.cpp). The libFuzzer mains and the regression test
// (tests/fuzz_regressions) call the same functions, so that every input a fuzzer found is replayed by the normal
// test suite. Each returns 0 for any input; a bug shows as a crash, a sanitizer report, an uncaught exception, or
// an abort from require() (support.h) when a result breaks what the function it tests promises.
#pragma once

#include <cstddef>
#include <cstdint>

namespace trellis::fuzz {

// YAML graph text: load_graph_text, compile_graph, then a few ticks of the simulator.
int fuzz_graph(const std::uint8_t* data, std::size_t size);
// A byte stream into the NMEA GNSS receiver (and the NMEA field parsers on their own).
int fuzz_nmea(const std::uint8_t* data, std::size_t size);
// A byte stream into the Xsens message assembler and the MTData2 decoder.
int fuzz_xsens(const std::uint8_t* data, std::size_t size);
// A CAN message map (YAML), optionally followed by raw frames to decode with it.
int fuzz_can_map(const std::uint8_t* data, std::size_t size);
// Arbitrary field values through the fail-safe validation the DDS readers apply to received samples.
int fuzz_failsafe(const std::uint8_t* data, std::size_t size);

}  // namespace trellis::fuzz
