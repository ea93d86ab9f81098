#pragma once
// Every block type with its metadata: name, documentation, parameters and a factory. Block families register
// themselves from their own .cpp file with TRELLIS_REGISTER_BLOCK, so adding a block touches no central list.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/block.h"
#include "runtime/param.h"

namespace trellis {

using BlockFactory = std::function<std::unique_ptr<Block>(const Params&, Declarations&)>;

struct BlockType {
  std::string name;     // "family.kind", e.g. "plant.unicycle"
  std::string summary;  // one line
  std::string doc;      // what it computes, with equation numbers where it implements the paper
  std::vector<ParamSpec> params;
  BlockFactory make;
};

template <class T>
BlockFactory factory_of() {
  return [](const Params& p, Declarations& d) -> std::unique_ptr<Block> { return std::make_unique<T>(p, d); };
}

class Registry {
 public:
  static Registry& global();

  void add(BlockType type);  // a second type of the same name is a programming error: throws
  const BlockType* find(std::string_view name) const;
  std::vector<const BlockType*> all() const;  // sorted by name
  std::vector<std::string> closest_names(std::string_view name, std::size_t at_most = 3) const;

  // While a plugin is being loaded (runtime/plugin_loader.cpp), add() appends to `into` instead, so that the
  // registrations a plugin's static initialisers make are checked like the types it lists, and a duplicate is
  // reported rather than thrown out of dlopen. nullptr: add() registers again.
  void collect_registrations(std::vector<BlockType>* into) { collecting_ = into; }

 private:
  std::vector<std::unique_ptr<BlockType>> types_;
  std::vector<BlockType>* collecting_ = nullptr;
};

#define TRELLIS_CONCAT_INNER(a, b) a##b
#define TRELLIS_CONCAT(a, b) TRELLIS_CONCAT_INNER(a, b)
// Registers a block type at static-initialisation time: TRELLIS_REGISTER_BLOCK(unicycle_type());
#define TRELLIS_REGISTER_BLOCK(type_expression)                                      \
  [[maybe_unused]] static const bool TRELLIS_CONCAT(trellis_registered_, __LINE__) = \
      (::trellis::Registry::global().add(type_expression), true)

}  // namespace trellis
