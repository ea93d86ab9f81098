// Overrides of one element of a list parameter: block.param[i], block.param[i][j], block.param[i].field, from
// --set and -p files, on blocks, on subsystem parameters and through the include's params; their errors, the
// order in which they combine with whole-parameter overrides, and the resolved graph.yaml that holds the result.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/compiled_graph.h"
#include "runtime/graph_writer.h"

namespace trellis {
namespace {

// A vector (c.value), a matrix without field names (g.k, and d.k left at its default), rows with field names
// written as maps and as lists (obstacles.static), a subsystem parameter that two blocks share (offsets) and an
// include with one.
const char* kGraph = R"(
clock: {base_period: 0.1, duration: 1}
params:
  offsets: {default: [1, 2, 3], unit: "", doc: both constants' values, range: [-5, 10]}
  period: {default: 0.1, unit: s, kind: sample_time, doc: the rate of c}
blocks:
  c: {type: sources.constant, params: {value: [1, 2, 3]}, sample_time: $period}
  g: {type: math.gain, params: {k: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}
  d: {type: math.gain}
  left: {type: sources.constant, params: {value: $offsets}}
  right: {type: sources.constant, params: {value: $offsets}}
  by_name:
    type: world.obstacles
    params: {static: [{x: 10, y: 2.8, r_safe: 0.6}, {x: 20, y: 0, r_safe: 0.5}]}
  by_position:
    type: world.obstacles
    params: {static: [[10, 2.8, 0.6], [20, 0, 0.5]]}
  scaled:
    include: graphs/gain_with_param.yaml
wires:
  - c.y -> g.u
  - left.y -> d.u
  - right.y -> scaled.u
)";

GraphSpec load(const std::vector<std::string>& sets, const std::vector<std::string>& files = {}) {
  LoadOptions options;
  options.sets = sets;
  options.override_files = files;
  return load_graph_text(kGraph, "elements.yaml", "tests/runtime", options);
}

std::unique_ptr<CompiledGraph> compiled(const std::vector<std::string>& sets,
                                        const std::vector<std::string>& files = {}) {
  return compile_graph(load(sets, files));
}

const ParamValue& value_of(const CompiledGraph& g, const std::string& block, const std::string& param) {
  const CompiledBlock& b = g.blocks[g.find_block(block)];
  for (std::size_t i = 0; i < b.type->params.size(); ++i) {
    if (b.type->params[i].name == param) return b.params.values()[i];
  }
  throw std::runtime_error("no parameter " + param);
}

std::vector<double> vector_of(const CompiledGraph& g, const std::string& block, const std::string& param) {
  return std::get<std::vector<double>>(value_of(g, block, param));
}

Eigen::MatrixXd matrix_of(const CompiledGraph& g, const std::string& block, const std::string& param) {
  return std::get<Eigen::MatrixXd>(value_of(g, block, param));
}

// The first error that loading and compiling with these overrides gives (a block that fails leaves the inputs it
// feeds unconnected, which are reported after it).
Diagnostic first_error(const std::vector<std::string>& sets, const std::vector<std::string>& files = {}) {
  try {
    compiled(sets, files);
  } catch (const GraphError& e) {
    return e.diagnostics().front();
  }
  return {{}, "no error"};
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ElementOverrides, SetAnElementARowAndAnEntryByColumn) {
  const auto g = compiled({"c.value[1]=5", "g.k[0][2]=4", "g.k[2]=[7, 8, 9]"});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{1, 5, 3}));
  Eigen::MatrixXd k(3, 3);
  k << 1, 0, 4, 0, 1, 0, 7, 8, 9;
  EXPECT_EQ(matrix_of(*g, "g", "k"), k);
}

TEST(ElementOverrides, NameAFieldOfARowWrittenAsAMapOrAsAList) {
  const auto g = compiled({"by_name.static[1].y=3.5", "by_position.static[1].y=3.5", "by_position.static[0].r_safe=0.9",
                           "by_name.static[0]={x: 1, y: 2, r_safe: 0.4}"});
  Eigen::MatrixXd expected(2, 3);
  expected << 1, 2, 0.4, 20, 3.5, 0.5;
  EXPECT_EQ(matrix_of(*g, "by_name", "static"), expected);
  expected.row(0) << 10, 2.8, 0.9;
  EXPECT_EQ(matrix_of(*g, "by_position", "static"), expected);
}

TEST(ElementOverrides, ChangeAnElementOfTheDefault) {
  const auto g = compiled({"d.k[0][0]=3"});  // math.gain's default k is [[1]]
  EXPECT_EQ(matrix_of(*g, "d", "k"), Eigen::MatrixXd::Constant(1, 1, 3.0));
}

TEST(ElementOverrides, CombineInOrderWithWholeValues) {
  // Elements of one parameter combine; the same element twice: the later wins.
  auto g = compiled({"c.value[0]=10", "c.value[2]=30", "c.value[2]=31"});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{10, 2, 31}));
  // A whole value drops the element overrides before it, and those after it change it.
  g = compiled({"c.value[0]=10", "c.value=[4, 5, 6]", "c.value[1]=50"});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{4, 50, 6}));
  // -p files come before --set, in both directions.
  const std::string whole = temp_file("trellis_elements_whole.yaml", "c.value: [7, 8, 9]\n");
  const std::string element = temp_file("trellis_elements_element.yaml", "c:\n  value[0]: 70\n");
  g = compiled({"c.value[1]=80"}, {whole});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{7, 80, 9}));
  g = compiled({"c.value=[4, 5, 6]"}, {element});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{4, 5, 6}));
  g = compiled({}, {whole, element});
  EXPECT_EQ(vector_of(*g, "c", "value"), (std::vector<double>{70, 8, 9}));
}

TEST(ElementOverrides, ReachSubsystemParametersAndTheBlocksTheyFeed) {
  // The top-level graph's own parameter, by name: both blocks that take it change.
  auto g = compiled({"offsets[1]=9"});
  EXPECT_EQ(vector_of(*g, "left", "value"), (std::vector<double>{1, 9, 3}));
  EXPECT_EQ(vector_of(*g, "right", "value"), (std::vector<double>{1, 9, 3}));
  // An element of a block parameter the subsystem parameter feeds sets the parameter's element: they stay equal.
  g = compiled({"left.value[0]=7", "offsets[2]=8"});
  EXPECT_EQ(vector_of(*g, "left", "value"), (std::vector<double>{7, 2, 8}));
  EXPECT_EQ(vector_of(*g, "right", "value"), (std::vector<double>{7, 2, 8}));
  // A whole value of the parameter drops the earlier elements.
  g = compiled({"offsets[0]=7", "right.value=[4, 5, 6]"});
  EXPECT_EQ(vector_of(*g, "left", "value"), (std::vector<double>{4, 5, 6}));
  // The graph's own parameter in a -p file, by name alone.
  g = compiled({}, {temp_file("trellis_elements_own.yaml", "offsets[1]: 9\n")});
  EXPECT_EQ(vector_of(*g, "left", "value"), (std::vector<double>{1, 9, 3}));
  // A block inside an include ('/' in its name), and the include's parameter (k = 2 is a 1 x 1 gain matrix).
  g = compiled({"scaled/twice.k[0][0]=6"});
  EXPECT_EQ(matrix_of(*g, "scaled/twice", "k"), Eigen::MatrixXd::Constant(1, 1, 6.0));
  g = compiled({"scaled.k[0][0]=7"});
  EXPECT_EQ(matrix_of(*g, "scaled/twice", "k"), Eigen::MatrixXd::Constant(1, 1, 7.0));
  const GraphSpec spec = load({"offsets[1]=9"});
  for (const SubsystemParamSpec& p : spec.parameters) {
    if (p.path != "offsets") continue;
    ASSERT_EQ(p.element_overrides.size(), 1u);  // what `trellis params` shows beside the value
    EXPECT_EQ(p.element_overrides[0].path(), "offsets[1]");
  }
  // An include's params naming an element of a block inside it, and of its own parameter.
  const auto included = compile_graph(load_graph_text(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  c: {type: sources.constant, params: {value: [1]}}
  first:
    include: graphs/scaler.yaml
    params: {"twice.k[0][0]": 4}
  second:
    include: graphs/gain_with_param.yaml
    params: {"k[0][0]": 5}
wires:
  - c.y -> first.u, second.u
)", "include.yaml", "tests/runtime"));
  EXPECT_EQ(matrix_of(*included, "first/twice", "k"), Eigen::MatrixXd::Constant(1, 1, 4.0));
  EXPECT_EQ(matrix_of(*included, "second/twice", "k"), Eigen::MatrixXd::Constant(1, 1, 5.0));
}

TEST(ElementOverrides, AnIndexOutOfRangeSaysTheLength) {
  Diagnostic e = first_error({"c.value[3]=1"});
  EXPECT_EQ(e.where.file, "--set c.value[3]=1");
  EXPECT_NE(e.message.find("parameter 'value' has 3 elements; value[3] is out of range (valid: 0 .. 2)"),
            std::string::npos) << e.message;
  e = first_error({"by_name.static[2].x=1"});
  EXPECT_NE(e.message.find("parameter 'static' has 2 rows; static[2].x is out of range (valid: 0 .. 1)"),
            std::string::npos) << e.message;
  e = first_error({"g.k[0][3]=1"});
  EXPECT_NE(e.message.find("rows of parameter 'k' have 3 columns; k[0][3] is out of range (valid: 0 .. 2)"),
            std::string::npos) << e.message;
  e = first_error({"by_name.moving[0].x=1"});  // an element of an empty default
  EXPECT_NE(e.message.find("parameter 'moving' has 0 rows; moving[0].x is out of range (it is empty)"),
            std::string::npos) << e.message;
}

TEST(ElementOverrides, AnUnknownFieldListsTheFields) {
  Diagnostic e = first_error({"by_position.static[0].z=1"});
  EXPECT_EQ(e.where.file, "--set by_position.static[0].z=1");
  EXPECT_NE(e.message.find("rows of parameter 'static' have no field 'z' (fields: x, y, r_safe)"), std::string::npos)
      << e.message;
  e = first_error({"g.k[0].x=1"});
  EXPECT_NE(e.message.find("rows of parameter 'k' have no field names"), std::string::npos) << e.message;
  e = first_error({"by_name.static[0]={x: 1, y: 2, r_safe: 0.4, z: 3}"});
  EXPECT_NE(e.message.find("parameter 'static[0]' has no field 'z' (fields: x, y, r_safe)"), std::string::npos)
      << e.message;
  e = first_error({"by_name.static[0]={x: 1, y: 2}"});
  EXPECT_NE(e.message.find("parameter 'static[0]' needs a number for 'r_safe'"), std::string::npos) << e.message;
}

TEST(ElementOverrides, AnElementOfAScalarOrOfANumberIsAnError) {
  Diagnostic e = first_error({"by_name.capacity[0]=1"});
  EXPECT_NE(e.message.find("parameter 'capacity' is one value (an integer in [0, 1000]), not a list"),
            std::string::npos)
      << e.message;
  e = first_error({"c.value[0][1]=1"});
  EXPECT_NE(e.message.find("element value[0] is a number, so 'value[0][1]' selects nothing"), std::string::npos)
      << e.message;
  e = first_error({"g.sample_time[0]=1"});
  EXPECT_NE(e.message.find("a sample time has no elements"), std::string::npos) << e.message;
  e = first_error({"period[0]=1"});
  EXPECT_EQ(e.where.file, "--set period[0]=1");
  EXPECT_NE(e.message.find("override of 'period[0]': it feeds c.sample_time, which has no elements"), std::string::npos)
      << e.message;
  e = first_error({"clock.duration[0]=1"});
  EXPECT_NE(e.message.find("'clock.duration' is a graph setting, which has no elements"), std::string::npos)
      << e.message;
}

TEST(ElementOverrides, AMalformedSelectorIsAnErrorAtTheOverride) {
  for (const std::string selector : {"[x]", "[-1]", "[1", "[]", "[1000000001]", "[99999999999999999999]", "[0].",
                                     "[0][1][2]", "[0].x.y", "[0]x", "[+1]", "[ 1]"}) {
    const std::string set = "g.k" + selector + "=1";
    const Diagnostic e = first_error({set});
    EXPECT_EQ(e.where.file, "--set " + set);
    EXPECT_NE(e.message.find("'" + selector + "' is not an element: write [i]"), std::string::npos) << e.message;
  }
}

TEST(ElementOverrides, ValuesAreCheckedAsTheParametersElements) {
  Diagnostic e = first_error({"c.value[0]=fast"});
  EXPECT_NE(e.message.find("parameter 'value[0]' = 'fast' is not a finite real number"), std::string::npos)
      << e.message;
  e = first_error({"g.k[1]=[1, 2]"});
  EXPECT_NE(e.message.find("parameter 'k[1]' has 2 elements; expected a list of 3 real numbers"), std::string::npos)
      << e.message;
  e = first_error({"by_name.path_motion[0]=1"});
  EXPECT_NE(e.message.find("has 0 rows"), std::string::npos) << e.message;
  // A subsystem parameter's declared range holds for the elements set too.
  e = first_error({"offsets[2]=20"});
  EXPECT_EQ(e.where.file, "--set offsets[2]=20");
  EXPECT_NE(e.message.find("parameter 'offsets[2]' = 20 is out of its range [-5, 10]"), std::string::npos) << e.message;
  // What the block itself refuses is reported where the value was written, naming the elements changed.
  e = first_error({"by_name.static[1].r_safe=0"});
  EXPECT_EQ(e.where.file, "elements.yaml");
  EXPECT_NE(e.message.find("r_safe = 0"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("(its elements set by overrides: static[1].r_safe at --set by_name.static[1].r_safe=0)"),
            std::string::npos) << e.message;
}

TEST(ElementOverrides, OtherMistakesAreReportedAtTheOverride) {
  // A -p file's line and column.
  const std::string file = temp_file("trellis_elements_errors.yaml", "c:\n  value[7]: 1\n");
  Diagnostic e = first_error({}, {file});
  EXPECT_EQ(e.where.file, file);
  EXPECT_EQ(e.where.line, 2);
  EXPECT_EQ(e.where.column, 13);
  // A parameter the block does not have, with the nearest name.
  e = first_error({"c.valeu[0]=1"});
  EXPECT_NE(e.message.find("has no parameter 'valeu'"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("did you mean 'value'"), std::string::npos) << e.message;
  // An element takes a value, not a reference.
  e = first_error({"c.value[0]=$offsets"});
  EXPECT_NE(e.message.find("an element takes a value"), std::string::npos) << e.message;
  // A required parameter with no value has no elements to set.
  try {
    compile_graph(load_graph_text("clock: {base_period: 0.1, duration: 1}\nblocks:\n  n: {type: test.needs_gain}\n",
                                  "needs.yaml", ".", {{}, {"n.gain[0]=1"}}));
    FAIL();
  } catch (const GraphError& error) {
    ASSERT_EQ(error.diagnostics().size(), 1u) << error.what();
    EXPECT_EQ(error.diagnostics()[0].where.file, "--set n.gain[0]=1");
    EXPECT_NE(error.diagnostics()[0].message.find("needs parameter 'gain' as a whole"), std::string::npos)
        << error.what();
  }
}

TEST(ElementOverrides, TheResolvedGraphHoldsTheWholeValues) {
  const auto g = compiled({"c.value[1]=5", "by_position.static[1].y=3.5", "offsets[0]=-1"});
  const std::string resolved = resolved_graph_yaml(*g);
  const auto again = compile_graph(load_graph_text(resolved, "graph.yaml", "."));
  EXPECT_EQ(vector_of(*again, "c", "value"), (std::vector<double>{1, 5, 3}));
  EXPECT_EQ(matrix_of(*again, "by_position", "static")(1, 1), 3.5);
  EXPECT_EQ(vector_of(*again, "right", "value"), (std::vector<double>{-1, 2, 3}));
  EXPECT_EQ(resolved_graph_yaml(*again).substr(resolved_graph_yaml(*again).find("name:")),
            resolved.substr(resolved.find("name:")));
}

}  // namespace
}  // namespace trellis
