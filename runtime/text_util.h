#pragma once
// Text helpers for messages: "did you mean" suggestions.

#include <string>
#include <string_view>
#include <vector>

namespace trellis {

// Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidates closest to `name` (at most `at_most`, and only reasonably close ones), best first.
std::vector<std::string> closest_matches(std::string_view name, const std::vector<std::string>& candidates,
                                         std::size_t at_most = 3);

}  // namespace trellis
