#pragma once
// The values of run k of a campaign, from the campaign seed and k alone, so that run k is the same run whatever
// the number of workers, shards, MPI ranks or resumptions. Run k is grid point k / samples (the last grid
// parameter varies fastest) and random draw k % samples; each random parameter draws from its own counter-based
// stream (splitmix64 of the run's seed and the parameter's index), never from a shared generator.
//
// Only the standard library's exactly specified parts are used (integer hashing, std::log, std::cos, std::sqrt,
// std::erfc of glibc), not std::*_distribution, whose algorithms differ between standard libraries.

#include <cstdint>
#include <string>
#include <vector>

#include "apps/trellis/sweep/campaign.h"

namespace trellis::sweep {

// Run k's seed, in [0, 2^53) so that it reads back exactly as a YAML integer and as a double in a CSV reader.
std::uint64_t run_seed(std::uint64_t campaign_seed, std::int64_t k);

// Each varied parameter's value for run k, as YAML flow text (numbers with 17 significant digits, so that
// `--set path=text` reproduces the value bit for bit). Throws std::runtime_error when a bounded normal cannot
// be drawn (load_campaign refuses bounds so narrow that this could happen).
std::vector<std::string> values_of_run(const Campaign& campaign, std::int64_t k);

// The --set assignments of run k: the campaign's fixed ones, then each varied value, then the derived seed.
std::vector<std::string> assignments_of_run(const Campaign& campaign, std::int64_t k);

// A number as values_of_run writes it: the shortest text that reads back to the same double.
std::string number_text(double value);

// The probability that a normal(mean, std) draw lies in [low, high]; bounded normals are drawn by rejection.
double normal_mass(double mean, double std_dev, double low, double high);

}  // namespace trellis::sweep
