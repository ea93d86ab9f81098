// "Did you mean" for names in a graph: blocks, subsystems, parameters and ports. A user who writes the name a
// block has inside its subsystem file ("lyap") meant the flattened one ("controller/tracker/lyap"), so a match
// of the last path components comes before edit distance.

#include <algorithm>

#include "runtime/graph_spec.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

std::string last_component(const std::string& name) {
  const auto slash = name.rfind('/');
  return slash == std::string::npos ? name : name.substr(slash + 1);
}

constexpr std::size_t kAtMost = 3;

}  // namespace

std::vector<std::string> nearest_names(const std::string& name, const std::vector<std::string>& candidates) {
  std::vector<std::string> found;
  for (const auto& c : candidates) {
    if (c != name && c.size() > name.size() && c.compare(c.size() - name.size(), name.size(), name) == 0 &&
        c[c.size() - name.size() - 1] == '/')
      found.push_back(c);
  }
  if (!found.empty()) {
    std::sort(found.begin(), found.end());
    if (found.size() > kAtMost) found.resize(kAtMost);
    return found;
  }
  found = closest_matches(name, candidates, kAtMost);
  if (!found.empty()) return found;
  // The last components alone: "controller/tracker/lyp" -> "controller/tracker/lyap".
  const std::string last = last_component(name);
  std::vector<std::string> lasts;
  for (const auto& c : candidates) lasts.push_back(last_component(c));
  for (const auto& near : closest_matches(last, lasts, kAtMost)) {
    for (const auto& c : candidates) {
      if (last_component(c) == near && std::find(found.begin(), found.end(), c) == found.end() && found.size() < kAtMost)
        found.push_back(c);
    }
  }
  return found;
}

std::string did_you_mean(const std::vector<std::string>& names) {
  if (names.empty()) return "";
  std::string s = " (did you mean ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += "'" + names[i] + "'";
  }
  return s + "?)";
}

}  // namespace trellis
