// Table parameters (ParamKind::Table): rows of named fields of their own kinds, checked field by field with the
// field's own range or choices, defaults filling what a row leaves out; element overrides of a row or a field;
// the YAML written back for graph.yaml reads back to the same value.

#include <gtest/gtest.h>

#include <string>

#include "runtime/param_convert.h"
#include "runtime/param_element.h"

namespace trellis {
namespace {

ParamSpec moves() {
  return param::table("moves",
                      {param::choice("do", "wait", {"wait", "go"}, "what").required(),
                       param::real("speed", 0.5, "m/s", "how fast").in(Interval::closed(0, 2)),
                       param::integer("laps", 1, "how often").in(Interval::at_least(1)),
                       param::text("towards", "", "whom")},
                      "a list of moves");
}

std::optional<ParamValue> convert(const ParamSpec& spec, const std::string& yaml, std::string& why) {
  return convert_param(spec, {YAML::Load(yaml), {"test.yaml", 1, 1}}, why);
}

TEST(TableParams, RowsAreMapsOfTheFieldsWithDefaultsFillingTheRest) {
  std::string why;
  const auto v = convert(moves(), "[{do: go, speed: 1.5, towards: Obs2}, {do: wait, laps: 3}]", why);
  ASSERT_TRUE(v) << why;
  const auto& t = std::get<TableRows>(*v);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.text(0, "do"), "go");
  EXPECT_EQ(t.number(0, "speed"), 1.5);
  EXPECT_EQ(t.number(0, "laps"), 1.0);  // default
  EXPECT_EQ(t.text(0, "towards"), "Obs2");
  EXPECT_EQ(t.number(1, "speed"), 0.5);  // default
  EXPECT_EQ(t.number(1, "laps"), 3.0);
  EXPECT_EQ(t.text(1, "towards"), "");
}

TEST(TableParams, EachFieldIsCheckedByItsOwnDeclarationAndNamedWithItsRow) {
  std::string why;
  EXPECT_FALSE(convert(moves(), "[{do: go}, {do: go, speed: 3}]", why));
  EXPECT_EQ(why, "parameter 'moves[1].speed' = 3 is out of range: expected a real number in [0, 2] [m/s]");
  EXPECT_FALSE(convert(moves(), "[{do: fly}]", why));
  EXPECT_EQ(why, "parameter 'moves[0].do' = 'fly' is not allowed; expected one of: wait, go");
  EXPECT_FALSE(convert(moves(), "[{do: go, laps: 1.5}]", why));
  EXPECT_NE(why.find("'moves[0].laps' = '1.5' is not an integer"), std::string::npos) << why;
  EXPECT_FALSE(convert(moves(), "[{speed: 1}]", why));
  EXPECT_EQ(why, "parameter 'moves[0].do' is required in every row; expected one of: wait, go");
  EXPECT_FALSE(convert(moves(), "[{do: go, colour: red}]", why));
  EXPECT_EQ(why, "parameter 'moves[0]' has no field 'colour' (fields: do, speed, laps, towards)");
  EXPECT_FALSE(convert(moves(), "[[go, 1]]", why));
  EXPECT_NE(why.find("expected a map of the fields do, speed, laps, towards"), std::string::npos) << why;
  EXPECT_FALSE(convert(moves(), "go", why));
  EXPECT_NE(why.find("is not a list of rows"), std::string::npos) << why;
}

TEST(TableParams, WrittenYamlReadsBackToTheSameValue) {
  std::string why;
  const auto v = convert(moves(), "[{do: go, speed: 0.1, towards: Moving2}, {do: wait}]", why);
  ASSERT_TRUE(v) << why;
  const auto again = convert_param(moves(), {param_to_yaml(*v), {}}, why);
  ASSERT_TRUE(again) << why;
  EXPECT_EQ(std::get<TableRows>(*again), std::get<TableRows>(*v));
  EXPECT_EQ(flow_text(*v), "[{do: go, speed: 0.1, laps: 1, towards: Moving2}, ...] (2 rows)");
}

TEST(TableParams, ElementOverridesSetAFieldOrAWholeRow) {
  std::string why;
  const ParamSpec spec = moves();
  auto v = convert(spec, "[{do: go}, {do: wait, speed: 1}]", why);
  ASSERT_TRUE(v) << why;
  auto element = [&](const std::string& selector, const std::string& yaml) {
    const auto sel = parse_element_selector(selector, why);
    EXPECT_TRUE(sel) << why;
    return ElementOverride{"moves", *sel, {YAML::Load(yaml), {}}};
  };
  ASSERT_TRUE(apply_element_override(spec, *v, element("[1].do", "go"), why)) << why;
  EXPECT_EQ(std::get<TableRows>(*v).text(1, "do"), "go");
  EXPECT_EQ(std::get<TableRows>(*v).number(1, "speed"), 1.0);  // the rest of the row stays
  ASSERT_TRUE(apply_element_override(spec, *v, element("[0]", "{do: wait, laps: 2}"), why)) << why;
  EXPECT_EQ(std::get<TableRows>(*v).number(0, "laps"), 2.0);
  EXPECT_EQ(std::get<TableRows>(*v).number(0, "speed"), 0.5);  // a whole row: defaults again
  EXPECT_FALSE(apply_element_override(spec, *v, element("[1].speed", "9"), why));
  EXPECT_EQ(why, "parameter 'moves[1].speed' = 9 is out of range: expected a real number in [0, 2] [m/s]");
  EXPECT_FALSE(apply_element_override(spec, *v, element("[2].do", "go"), why));
  EXPECT_NE(why.find("has 2 rows"), std::string::npos) << why;
  EXPECT_FALSE(apply_element_override(spec, *v, element("[0][1]", "1"), why));
  EXPECT_NE(why.find("selected by field name"), std::string::npos) << why;
  EXPECT_FALSE(apply_element_override(spec, *v, element("[0].pace", "1"), why));
  EXPECT_NE(why.find("no field 'pace' (fields: do, speed, laps, towards)"), std::string::npos) << why;
}

TEST(TableParams, FieldsAreRealsIntegersTextsOrChoicesWithDistinctNames) {
  EXPECT_THROW(param::table("t", {param::vector("v", {}, "", "")}, ""), std::invalid_argument);
  EXPECT_THROW(param::table("t", {param::real("a", 0, "", ""), param::text("a", "", "")}, ""), std::invalid_argument);
  EXPECT_NE(moves().describe_expected().find("rows, maps of the fields do (required), speed, laps, towards"),
            std::string::npos);
}

}  // namespace
}  // namespace trellis
