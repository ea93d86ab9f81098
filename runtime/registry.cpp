#include "runtime/registry.h"

#include <algorithm>
#include <stdexcept>

namespace trellis {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

Registry& Registry::global() {
  static Registry registry;
  return registry;
}

void Registry::add(BlockType type) {
  if (find(type.name) != nullptr) throw std::logic_error("block type registered twice: " + type.name);
  types_.push_back(std::make_unique<BlockType>(std::move(type)));
}

const BlockType* Registry::find(std::string_view name) const {
  for (const auto& t : types_) {
    if (t->name == name) return t.get();
  }
  return nullptr;
}

std::vector<const BlockType*> Registry::all() const {
  std::vector<const BlockType*> list;
  for (const auto& t : types_) list.push_back(t.get());
  std::sort(list.begin(), list.end(), [](const BlockType* a, const BlockType* b) { return a->name < b->name; });
  return list;
}

std::vector<std::string> Registry::closest_names(std::string_view name, std::size_t at_most) const {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& t : types_) scored.emplace_back(edit_distance(name, t->name), t->name);
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> names;
  for (const auto& [distance, n] : scored) {
    if (names.size() == at_most || distance > std::max<std::size_t>(3, name.size() / 3)) break;
    names.push_back(n);
  }
  return names;
}

}  // namespace trellis
