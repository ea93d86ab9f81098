// Replays every file of fuzz/corpus/<target>/ (the seeds) and fuzz/regressions/<target>/ (inputs that once
// crashed a fuzzer, kept after the fix) through the fuzz target's entry function. A regression shows as a crash,
// an abort from a broken promise, or an exception escaping the entry function.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_entries.h"

namespace trellis::fuzz {
namespace {

namespace fsys = std::filesystem;
using Entry = int (*)(const std::uint8_t*, std::size_t);

std::vector<fsys::path> inputs_of(const std::string& target, const std::string& kind) {
  std::vector<fsys::path> files;
  const fsys::path dir = fsys::path("fuzz") / kind / target;
  if (!fsys::is_directory(dir)) return files;
  for (const auto& e : fsys::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> bytes_of(const fsys::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay(const std::string& target, Entry entry) {
  const auto seeds = inputs_of(target, "corpus");
  ASSERT_FALSE(seeds.empty()) << "no seed corpus in fuzz/corpus/" << target << " (run from the repository root)";
  auto files = seeds;
  const auto regressions = inputs_of(target, "regressions");
  files.insert(files.end(), regressions.begin(), regressions.end());
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const std::vector<std::uint8_t> bytes = bytes_of(file);
    EXPECT_NO_THROW(EXPECT_EQ(entry(bytes.data(), bytes.size()), 0));
  }
}

TEST(FuzzRegressions, Graph) { replay("graph", fuzz_graph); }
TEST(FuzzRegressions, Nmea) { replay("nmea", fuzz_nmea); }
TEST(FuzzRegressions, Xsens) { replay("xsens", fuzz_xsens); }
TEST(FuzzRegressions, CanMap) { replay("can_map", fuzz_can_map); }
TEST(FuzzRegressions, Failsafe) { replay("failsafe", fuzz_failsafe); }

}  // namespace
}  // namespace trellis::fuzz
