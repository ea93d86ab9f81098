// Structured ports (runtime/signal_layout.h): slicing keeps whole records, selection by name, references by name,
// and the compiler's checks and resolution between producer and consumer.

#include <gtest/gtest.h>

#include "runtime/compiled_graph.h"
#include "runtime/signal_layout.h"

namespace trellis {
namespace {

SignalLayout obstacles() { return SignalLayout::records_of({"x", "y", "vx", "vy", "r_safe"}, {"Obs1", "Moving1", "Moving2"}); }

TEST(SignalLayout, WidthAndFit) {
  EXPECT_EQ(obstacles().width(), 15);
  const SignalLayout expected = SignalLayout::records_of({"x", "y", "vx", "vy", "r_safe"});
  EXPECT_TRUE(expected.fits(10));
  EXPECT_FALSE(expected.fits(7));
  const SignalLayout window = SignalLayout::records_of({"a", "b"}).with_header({"T_s"});
  EXPECT_TRUE(window.fits(5));
  EXPECT_FALSE(window.fits(4));
  EXPECT_TRUE(SignalLayout::named({"x", "y", "psi"}).fits(3));
}

TEST(SignalLayout, ASliceOfWholeRecordsKeepsThemAndTheirNames) {
  const SignalLayout s = slice_layout(obstacles(), 5, 15);
  EXPECT_EQ(s.records, (std::vector<std::string>{"Moving1", "Moving2"}));
  EXPECT_EQ(s.fields, obstacles().fields);
  EXPECT_FALSE(slice_layout(obstacles(), 5, 7).structured());  // cuts through a record
  const SignalLayout pose = SignalLayout::named({"x", "y", "psi"});
  EXPECT_EQ(slice_layout(pose, 0, 2).header, (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(slice_layout(SignalLayout{}, 0, 2).structured());
}

TEST(SignalLayout, SelectsRecordsAndFieldsByName) {
  std::string why;
  auto s = select_in(obstacles(), 15, 0, -1, "Moving2", "y", why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->begin, 11);
  EXPECT_EQ(s->end, 12);
  s = select_in(obstacles(), 15, 0, -1, "Moving1", "", why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->begin, 5);
  EXPECT_EQ(s->end, 10);
  EXPECT_EQ(s->layout.records, (std::vector<std::string>{"Moving1"}));
  s = select_in(SignalLayout::named({"x", "y", "psi"}), 3, 0, -1, "", "psi", why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->begin, 2);
  // Names resolve within a slice of whole records.
  s = select_in(obstacles(), 15, 5, 15, "Moving2", "x", why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->begin, 10);
}

TEST(SignalLayout, AnUnknownNameListsTheNamesThereAre) {
  std::string why;
  EXPECT_FALSE(select_in(obstacles(), 15, 0, -1, "Moving3", "", why));
  EXPECT_NE(why.find("its records: Obs1, Moving1, Moving2"), std::string::npos) << why;
  EXPECT_FALSE(select_in(obstacles(), 15, 0, -1, "Obs1", "z", why));
  EXPECT_NE(why.find("its fields: x, y, vx, vy, r_safe"), std::string::npos) << why;
  EXPECT_FALSE(select_in(SignalLayout{}, 4, 0, -1, "", "x", why));
  EXPECT_NE(why.find("unstructured"), std::string::npos) << why;
}

TEST(PortRefByName, ParsesRecordsAndFields) {
  std::string why;
  auto r = parse_port_ref("obstacles.obstacles[Moving2].x", {}, why);
  ASSERT_TRUE(r) << why;
  EXPECT_EQ(r->block, "obstacles");
  EXPECT_EQ(r->port, "obstacles");
  EXPECT_EQ(r->record, "Moving2");
  EXPECT_EQ(r->field, "x");
  EXPECT_FALSE(r->sliced);
  EXPECT_EQ(r->str(), "obstacles.obstacles[Moving2].x");
  r = parse_port_ref("controller/robot.pose.psi", {}, why);
  ASSERT_TRUE(r) << why;
  EXPECT_EQ(r->block, "controller/robot");
  EXPECT_EQ(r->field, "psi");
  r = parse_port_ref("robot.pose[0:2]", {}, why);
  ASSERT_TRUE(r) << why;
  EXPECT_TRUE(r->sliced);
  EXPECT_FALSE(r->named());
  EXPECT_FALSE(parse_port_ref("robot.pose[1].x", {}, why));
  EXPECT_NE(why.find("name the record"), std::string::npos) << why;
  EXPECT_FALSE(parse_port_ref("robot.pose[Moving 2]", {}, why));
}

const char* kGraph =
    "clock: {base_period: 0.01, duration: 0.1}\n"
    "blocks:\n"
    "  robot: {type: plant.unicycle}\n"
    "  u: {type: sources.constant, params: {value: [0.5, 0.1]}}\n"
    "  obstacles:\n"
    "    type: world.obstacles\n"
    "    params: {static: [[4, 0, 0.6], [8, 1, 0.6]], paths: [{path: 0, x: 0, y: 3}, {path: 0, x: 9, y: 3}],\n"
    "             path_motion: [{speed: 1, r_safe: 0.5, t_start: 0}], path_names: Walker, capacity: 4}\n"
    "  hold: {type: math.zero_order_hold, sample_time: 0.05}\n"
    "  near: {type: math.gain}\n"
    "wires:\n"
    "  - u.y -> robot.u\n"
    "  - obstacles.obstacles -> hold.u\n"
    "  - obstacles.obstacles[Walker] -> near.u\n";

TEST(StructuredGraph, NamesResolveThroughWiresAndBlocksThatPassTheirInputOn) {
  auto g = compile_graph(load_graph_text(kGraph, "inline.yaml", "."));
  std::string why;
  auto at = [&](const std::string& text) { return g->resolve_signal(*parse_port_ref(text, {}, why)); };
  EXPECT_EQ(at("obstacles.obstacles[static1].y").begin, 6);
  EXPECT_EQ(at("obstacles.obstacles[slot3]").begin, 15);
  // A hold's output has its input's width, and so its layout and names.
  EXPECT_EQ(at("hold.y[Walker].r_safe").begin, 14);
  EXPECT_EQ(at("hold.y[Walker].r_safe").column(0), "hold.y[14]");
  // A wire that selects one record carries a list of one record.
  EXPECT_EQ(at("near.y").layout.records, (std::vector<std::string>{"Walker"}));
  EXPECT_EQ(at("robot.pose.psi").begin, 2);
  EXPECT_EQ(at("robot.pose.psi").column(0), "robot.pose[2]");
}

TEST(StructuredGraph, LogColumnsByNameAreTheIndexedColumns) {
  const std::string text = std::string(kGraph) + "log: ['obstacles.obstacles[Walker].x', robot.pose.psi]\n"
                           "metrics:\n  closest_y: {signal: 'obstacles.obstacles[static0].y', reduce: min}\n";
  auto g = compile_graph(load_graph_text(text, "inline.yaml", "."));
  ASSERT_EQ(g->log_columns.size(), 2u);
  EXPECT_EQ(g->log_columns[0].name, "obstacles.obstacles[10]");
  EXPECT_EQ(g->log_columns[1].name, "robot.pose[2]");
  ASSERT_EQ(g->metrics.size(), 1u);
  std::string why;
  EXPECT_EQ(g->metrics[0].offset, g->resolve_output(*parse_port_ref("obstacles.obstacles[1]", {}, why)).first);
}

}  // namespace
}  // namespace trellis
