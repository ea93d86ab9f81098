// Every class of graph error, each from a bad graph file: the message says what is wrong, and it points at the
// line and column where the user must look.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "runtime/compiled_graph.h"
#include "runtime/input_file.h"

namespace trellis {
namespace {

struct BadGraph {
  const char* file;      // under tests/runtime/bad_graphs/
  const char* position;  // "line:column" of the diagnostic
  const char* message;   // a part of its text
};

std::ostream& operator<<(std::ostream& os, const BadGraph& b) { return os << b.file; }

class BadGraphTest : public ::testing::TestWithParam<BadGraph> {};

TEST_P(BadGraphTest, ReportsTheProblemWhereItWasWritten) {
  const BadGraph& bad = GetParam();
  const std::string path = std::string("tests/runtime/bad_graphs/") + bad.file;
  try {
    compile_graph(load_graph(path));
    FAIL() << path << " was accepted";
  } catch (const GraphError& e) {
    bool found = false;
    std::string all;
    for (const auto& d : e.diagnostics()) {
      all += d.str() + "\n";
      const std::string where = std::to_string(d.where.line) + ":" + std::to_string(d.where.column);
      if (where == bad.position && d.message.find(bad.message) != std::string::npos) found = true;
    }
    EXPECT_TRUE(found) << "expected '" << bad.message << "' at " << bad.position << ", got:\n" << all;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Validation, BadGraphTest,
    ::testing::Values(
        BadGraph{"unknown_block_type.yaml", "4:11", "unknown block type 'math.gian' (did you mean: math.gain"},
        BadGraph{"unknown_parameter.yaml", "5:32", "has no parameter 'gain' (its parameters: value)"},
        BadGraph{"missing_parameter.yaml", "3:3", "needs parameter 'gain': a real number"},
        BadGraph{"wrong_value_type.yaml", "6:14", "parameter 'value' = 'fast' is not a list"},
        BadGraph{"out_of_range.yaml", "8:22", "parameter 'widths' = 0 is out of range: expected a list of at least 1 real numbers in [1, 1000000]"},
        BadGraph{"unknown_port.yaml", "8:5", "block 'c' (sources.constant) has no output 'out'; its outputs: y"},
        BadGraph{"width_mismatch.yaml", "9:5", "width mismatch: 'command.y' carries 3 elements but input 'robot.u'"},
        BadGraph{"unconnected_input.yaml", "3:3", "input 'robot.u' (plant.unicycle, 2 wide"},
        BadGraph{"two_writers.yaml", "11:5", "input 'k.u' already has a writer ('a.y', wired at"},
        BadGraph{"algebraic_loop.yaml", "6:3", "algebraic loop: add -> half -> limit -> add"},
        BadGraph{"include_cycle.yaml", "3:14", "include cycle: "},
        BadGraph{"unreadable_include.yaml", "4:14", "cannot read included file"},
        BadGraph{"yaml_syntax.yaml", "5:26", "YAML syntax"},
        BadGraph{"unknown_top_key.yaml", "5:1", "unknown key 'wire' in a graph"},
        BadGraph{"bad_wire_syntax.yaml", "8:5", "a wire is written 'source.port -> destination.port"},
        BadGraph{"bad_sample_time.yaml", "5:18", "bad sample_time 'sometimes'"},
        BadGraph{"rate_not_multiple.yaml", "3:3", "is not a whole multiple of clock.base_period 1/100 s"},
        BadGraph{"missing_duration.yaml", "1:1", "no clock.duration"},
        BadGraph{"unknown_block_in_wire.yaml", "9:5", "the graph has no block 'robo' (did you mean 'robot'?)"},
        BadGraph{"slice_outside_port.yaml", "12:5", "'robot.pose[2:4]' is outside the port, which has 3 elements"},
        BadGraph{"fixed_sample_time.yaml", "8:18", "has a fixed sample time (continuous)"},
        BadGraph{"missing_export.yaml", "8:5", "subsystem 'scaled' exports no input 'input' (it exports: u)"},
        BadGraph{"second_document.yaml", "3:1", "a second YAML document ('---') begins here"},
        BadGraph{"duplicate_top_key.yaml", "5:1", "key 'blocks' appears twice in this map (first at line 2)"},
        BadGraph{"empty_include.yaml", "4:14", "'include' names no file (empty path)"},
        BadGraph{"empty_base.yaml", "1:7", "'base' names no file (empty path)"},
        BadGraph{"duplicate_block.yaml", "5:3", "key 'c' appears twice in this map (first at line 3)"},
        BadGraph{"wire_into_output.yaml", "8:5", "('y' is an output; a wire ends at an input)"},
        BadGraph{"wrong_sum_widths.yaml", "9:3", "inputs 'u1' (2 wide) and 'u2' (3 wide) of block 's'"},
        BadGraph{"width_checked_after_resolution.yaml", "7:3", "input 'obstacles' is 3 wide; expected 5 per obstacle"},
        BadGraph{"layout_mismatch.yaml", "9:5",
                 "layout mismatch: 'robot.pose' carries {x, y, psi} but input 'cbf.obstacles' of safety.cbf expects "
                 "records {x, y, vx, vy, r_safe}"},
        BadGraph{"metric_window_after_run.yaml", "6:50",
                 "metric 'settled': its window starts at from = 12 s, after the run ends (clock.duration = 10 s)"},
        BadGraph{"metric_window_before_run.yaml", "6:59",
                 "metric 'early': its window ends at until = -1 s, before the run starts at 0 s"},
        BadGraph{"unknown_record.yaml", "11:54",
                 "'obstacles.obstacles[moving1].y' has no record 'moving1'; its records: static0, moving0"},
        BadGraph{"unknown_field.yaml", "9:5", "'robot.pose.phi' has no field 'phi'; its fields: x, y, psi"},
        BadGraph{"name_on_unstructured.yaml", "6:19", "'c.y.x' names a part of an unstructured signal"},
        BadGraph{"panel_obstacles_not_records.yaml", "12:20",
                 "a panel's 'obstacles' are records with fields x, y and r_safe; 'robot.pose' is {x, y, psi}"},
        BadGraph{"optional_width_from_nothing.yaml", "4:3",
                 "output 'probe.echo' takes its width from the optional input 'probe.u', which is not connected"},
        // Subsystem parameters: errors where the value or the name was written, with what it fed.
        BadGraph{"unknown_subsystem_parameter.yaml", "7:14", "one of its parameters (k) (did you mean 'k'?)"},
        BadGraph{"bad_subsystem_parameter_value.yaml", "7:17", "block 'scaled/twice' (math.gain): parameter 'k' = 'fast'"},
        BadGraph{"undeclared_reference.yaml", "9:17", "'$gian' names no parameter of this file (declared in its 'params': gain) (did you mean 'gain'?)"},
        BadGraph{"unused_parameter.yaml", "3:3", "parameter 'unused' is declared but nothing in the file refers to it"},
        BadGraph{"parameter_out_of_range.yaml", "3:19", "parameter 'gain' = 5 is out of its range [0, 1] (it feeds k.k)"},
        BadGraph{"parameter_range_contradicts_block.yaml", "3:3", "the range [-1, 2] of parameter 'k_jx' is not inside that of map.k_jx, (0, inf)"},
        // Names that do not exist: the nearest one that does.
        BadGraph{"block_named_inside_subsystem.yaml", "8:5", "the graph has no block 'twice' (did you mean 'scaled/twice'?)"},
        BadGraph{"misspelt_port.yaml", "8:5", "has no output 'yy'; its outputs: y (did you mean 'y'?)"},
        BadGraph{"misspelt_parameter.yaml", "5:21", "has no parameter 'valeu' (its parameters: value) (did you mean 'value'?)"},
        // Hostile numbers: checked arithmetic for every index, slice and rational, never a wrap or an abort.
        BadGraph{"index_too_large.yaml", "6:5", "bad element selection in 'c.y[2147483647]': write [i] or [begin:end] with integers from 0 to 1000000000"},
        BadGraph{"export_slice_too_large.yaml", "6:5", "bad element selection in 's.y[2137483649:]'"},
        BadGraph{"export_slice_too_large.yaml", "5:6", "bad element selection in 'c.y[2147483647:]'"},
        BadGraph{"composed_slice_too_large.yaml", "6:5", "element selection 's.y[1000000000:]' is outside 's.y', which exports 's/c.y[1000000000:]'"},
        BadGraph{"slice_beyond_export.yaml", "6:5", "element selection 's.y[1:3]' is outside 's.y', which exports 's/c.y[0:2]'"},
        BadGraph{"mux_widths_overflow.yaml", "5:22", "parameter 'widths': sum to more elements than a port can hold"},
        BadGraph{"sample_time_too_large.yaml", "4:46", "sample time 0.01 s of block 'fast' has no common base period with the rates before it (9223372036854775807 s)"},
        BadGraph{"rates_without_common_base.yaml", "6:44", "of block 'c' has no common base period with the rates before it (1/100000980001501 s)"},
        BadGraph{"duration_too_long.yaml", "1:38", "clock.duration 1000000000000000000 s is more than 2^63 base periods of 1/100 s"},
        // Sections of the wrong shape, and files that are not regular files, are errors where they are written.
        BadGraph{"series_not_a_list.yaml", "8:17", "a panel's 'series' is a list, found a map"},
        BadGraph{"bands_not_a_list.yaml", "9:16", "a panel's 'bands' is a list, found a map"},
        BadGraph{"background_not_regular.yaml", "8:21", "cannot read the panel's background scene file: '/dev/zero' is a character device"}));

TEST(BadGraph, OutOfRangeNamesTheFieldAndItsRange) {
  try {
    compile_graph(load_graph_text("clock: {base_period: 0.01, duration: 1}\n"
                                  "solver: {rtol: -1}\n"
                                  "blocks:\n  c: {type: sources.clock}\n",
                                  "inline.yaml", "."));
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].where.str(), "inline.yaml:2:16");
    EXPECT_NE(e.diagnostics()[0].message.find("'solver.rtol' = -1 is out of range: expected a real number in (0, inf)"),
              std::string::npos)
        << e.diagnostics()[0].message;
  }
}

TEST(BadGraph, UnknownSolverChoicesListTheValidOnes) {
  try {
    compile_graph(load_graph_text("clock: {base_period: 0.01, duration: 1}\n"
                                  "solver: {type: ode45, table: verner}\n"
                                  "blocks:\n  c: {type: sources.clock}\n",
                                  "inline.yaml", "."));
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_EQ(e.diagnostics()[0].where.str(), "inline.yaml:2:16");
    EXPECT_EQ(e.diagnostics()[0].message, "solver.type is one of: cvode, erk, rk4; found 'ode45'");
    EXPECT_EQ(e.diagnostics()[1].where.str(), "inline.yaml:2:30");
    EXPECT_EQ(e.diagnostics()[1].message,
              "solver.table is one of: bogacki_shampine, zonneveld, cash_karp, dormand_prince; found 'verner'");
  }
}

TEST(BadGraph, UnreadableFileIsReportedWithItsPath) {
  try {
    load_graph("tests/runtime/bad_graphs/does_not_exist.yaml");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read graph file: cannot open "
                                         "'tests/runtime/bad_graphs/does_not_exist.yaml': No such file"),
              std::string::npos)
        << e.what();
  }
}

// Files are read only when they are regular files under the size limit: a device, a directory or a FIFO named as a
// graph, include, base or -p file is refused at once by its type (a FIFO is never waited on).
TEST(BadGraph, SpecialFilesAreRefusedByTheirType) {
  const std::string fifo = "/tmp/trellis_bad_graph_fifo_" + std::to_string(::getpid());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/zero", "'/dev/zero' is a character device, not a regular file"},
      {"/dev/stdin", "not a regular file"},
      {"tests/runtime", "'tests/runtime' is a directory, not a regular file"},
      {fifo, "is a FIFO (pipe), not a regular file"}};
  for (const auto& [path, expected] : cases) {
    try {
      load_graph(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const GraphError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    try {
      load_graph("tests/runtime/graphs/scaler.yaml", LoadOptions{.override_files = {path}});
      ADD_FAILURE() << path << " was accepted as a parameter file";
    } catch (const GraphError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot read parameter file: "), std::string::npos) << e.what();
    }
  }
  ::unlink(fifo.c_str());
}

TEST(BadGraph, AFileLargerThanTheLimitIsRefused) {
  std::string why;
  EXPECT_TRUE(read_input_file("tests/runtime/graphs/scaler.yaml", why, 100000).has_value()) << why;
  EXPECT_FALSE(read_input_file("tests/runtime/graphs/scaler.yaml", why, 10).has_value());
  EXPECT_NE(why.find("is larger than 10 bytes"), std::string::npos) << why;
}

TEST(BadGraph, ReportsEveryProblemAtOnce) {
  try {
    compile_graph(load_graph_text("clock: {base_period: 0.01, duration: 1}\n"
                                  "blocks:\n"
                                  "  a: {type: math.gian}\n"
                                  "  b: {type: sources.constant, params: {valu: 1}}\n",
                                  "inline.yaml", "."));
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u) << e.what();
  }
}

TEST(BadGraph, OverrideOfUnknownBlockIsAnError) {
  LoadOptions options;
  options.sets = {"robto.initial_pose=[0, 0, 0]"};
  try {
    load_graph("graphs/examples/unicycle_circle.yaml", options);
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("--set robto.initial_pose=[0, 0, 0]: error: override of 'robto.initial_pose': "
                                         "the graph has no block 'robto'"),
              std::string::npos)
        << e.what();
  }
}

TEST(BadGraph, OverrideWithBadValueNamesTheCommandLine) {
  LoadOptions options;
  options.sets = {"robot.initial_pose=[0, 0]"};
  try {
    compile_graph(load_graph("graphs/examples/unicycle_circle.yaml", options));
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("--set robot.initial_pose=[0, 0]: error: block 'robot' (plant.unicycle): "
                                         "parameter 'initial_pose' has 2 elements; expected a list of 3 real numbers"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis
