#include "runtime/registry.h"

#include "runtime/text_util.h"

#include <algorithm>
#include <stdexcept>

namespace trellis {

Registry& Registry::global() {
  static Registry registry;
  return registry;
}

void Registry::add(BlockType type) {
  if (collecting_ != nullptr) {
    collecting_->push_back(std::move(type));
    return;
  }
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
  std::vector<std::string> names;
  for (const auto& t : types_) names.push_back(t->name);
  return closest_matches(name, names, at_most);
}

}  // namespace trellis
