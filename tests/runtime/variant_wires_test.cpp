// Variants that change a base graph's wires: `splice:` inserts a block of the variant into a wire of the base,
// `remove: [{wire: ...}]` takes one wire out. Errors point at the variant's line and column.

#include <gtest/gtest.h>

#include <string>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

// with_subsystem.yaml: c = [1, 2] -> first (y = 2 u) -> second (y = 3 u).
std::unique_ptr<CompiledGraph> variant(const std::string& text) {
  return compile_graph(load_graph_text("base: with_subsystem.yaml\n" + text, "variant.yaml", "tests/runtime/graphs"));
}

std::vector<double> after_one_step(CompiledGraph& g, const std::string& signal) {
  Simulator sim(g);
  sim.initialize();
  sim.step();
  std::string why;
  const auto [offset, width] = g.resolve_output(*parse_port_ref(signal, {}, why));
  return {g.signals.begin() + offset, g.signals.begin() + offset + width};
}

std::string errors_of(const std::string& text) {
  try {
    variant(text);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(VariantWires, ASplicedBlockSitsInTheWire) {
  auto g = variant("blocks:\n  boost: {type: math.gain, params: {k: 10}}\n"
                   "splice:\n  - {wire: c.y -> first.u, block: boost}\n");
  EXPECT_EQ(after_one_step(*g, "first.y"), (std::vector<double>{20, 40}));  // 2 * 10 * [1, 2]
  EXPECT_EQ(after_one_step(*g, "second.y"), (std::vector<double>{60, 120}));
}

TEST(VariantWires, ASpliceNamesItsPorts) {
  auto g = variant("blocks:\n  sum: {type: math.sum, params: {signs: '++'}}\n  one: {type: sources.constant, params: {value: [1, 1]}}\n"
                   "wires: [one.y -> sum.u2]\n"
                   "splice:\n  - {wire: first.y -> second.u, block: sum, in: u1, out: y}\n");
  EXPECT_EQ(after_one_step(*g, "second.y"), (std::vector<double>{9, 15}));  // 3 * (2 * [1, 2] + 1)
}

TEST(VariantWires, RemovingAWireFreesItsInputForAnother) {
  auto g = variant("remove: [{wire: first.y -> second.u}]\nwires: [c.y -> second.u]\n");
  EXPECT_EQ(after_one_step(*g, "second.y"), (std::vector<double>{3, 6}));  // 3 * [1, 2]
}

TEST(VariantWires, AWireTheBaseDoesNotHaveIsAnErrorAtItsPlace) {
  const std::string splice = errors_of("blocks:\n  boost: {type: math.gain, params: {k: 10}}\n"
                                       "splice:\n  - {wire: c.y -> second.u, block: boost}\n");
  EXPECT_NE(splice.find("variant.yaml:5:12: error: the base graph has no wire 'c.y -> second.u' (wired into it: "
                        "'first.y -> second.u')"),
            std::string::npos)
      << splice;
  const std::string remove = errors_of("remove: [{wire: c.y -> nowhere.u}]\n");
  EXPECT_NE(remove.find("variant.yaml:2:17: error: the base graph has no wire 'c.y -> nowhere.u' (nothing is wired "
                        "into nowhere.u)"),
            std::string::npos)
      << remove;
  const std::string two = errors_of("remove: [{wire: 'c.y -> first.u, second.u'}]\n");
  EXPECT_NE(two.find("variant.yaml:2:17: error: a wire of the base graph is named 'source.port -> destination.port' "
                     "(one destination)"),
            std::string::npos)
      << two;
}

TEST(VariantWires, ASplicedBlockMustExist) {
  const std::string e = errors_of("splice:\n  - {wire: c.y -> first.u, block: boost}\n");
  EXPECT_NE(e.find("variant.yaml:3:35: error: the graph has no block 'boost'"), std::string::npos) << e;
}

TEST(VariantWires, ASpliceNeedsABase) {
  try {
    load_graph_text("clock: {duration: 1}\nblocks: {c: {type: sources.constant}}\nsplice: []\n", "plain.yaml", ".");
    FAIL() << "accepted";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.yaml:3:9: error: 'splice' changes a base graph; this file names none"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis
