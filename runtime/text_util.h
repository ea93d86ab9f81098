#pragma once
// Text helpers for messages: "did you mean" suggestions, and excerpts of what a user file holds.

#include <string>
#include <string_view>
#include <vector>

namespace trellis {

// Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidates closest to `name` (at most `at_most`, and only reasonably close ones), best first.
std::vector<std::string> closest_matches(std::string_view name, const std::vector<std::string>& candidates,
                                         std::size_t at_most = 3);

// `text` as a message may quote it: at most `at_most` characters (then "..."), control characters as '?', so that a
// message never echoes a long line of a file that was not meant as a graph.
std::string excerpt(std::string_view text, std::size_t at_most = 60);

// `s` as a JSON string: quoted, with quotes, backslashes and control characters escaped.
std::string json_quoted(const std::string& s);

}  // namespace trellis
