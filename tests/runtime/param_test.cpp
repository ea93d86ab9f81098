// Parameter declarations (runtime/param.h): the one range check of a number and the flow text of a default.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "runtime/param.h"

namespace trellis {
namespace {

TEST(ParamSpec, AdmitsFiniteValuesInRangeOnly) {
  const ParamSpec gain = param::real("k_x", 0.6, "1/s", "surge gain").in(Interval::above(0));
  EXPECT_TRUE(gain.admits(0.6));
  EXPECT_FALSE(gain.admits(0.0));
  EXPECT_FALSE(gain.admits(std::nan("")));
  EXPECT_FALSE(gain.admits(std::numeric_limits<double>::infinity()));  // unbounded above is not "inf is fine"
  EXPECT_EQ(gain.out_of_range(-1.0), "parameter 'k_x' = -1 is out of range: expected a real number in (0, inf) [1/s]");
  const ParamSpec count = param::integer("components", 4, "sines").in(Interval::closed(1, 10));
  EXPECT_TRUE(count.admits(3.0));
  EXPECT_FALSE(count.admits(3.5));
  EXPECT_FALSE(count.admits(11.0));
}

TEST(ParamSpec, FlowTextOfScalars) {
  EXPECT_EQ(flow_text(ParamValue(0.08)), "0.08");
  EXPECT_EQ(flow_text(ParamValue(std::int64_t{4})), "4");
  EXPECT_EQ(flow_text(ParamValue(true)), "true");
  EXPECT_EQ(flow_text(ParamValue(std::string("left"))), "left");
  EXPECT_EQ(flow_text(ParamValue(std::string())), "\"\"");
}

TEST(ParamSpec, FlowTextOfListsShortensLongOnesWithTheirSize) {
  EXPECT_EQ(flow_text(ParamValue(std::vector<double>{10, 0, 0})), "[10, 0, 0]");
  EXPECT_EQ(flow_text(ParamValue(std::vector<double>{})), "[]");
  EXPECT_EQ(flow_text(ParamValue(std::vector<double>(12, 1.5))), "[1.5, 1.5, 1.5, ...] (12 values)");
  Eigen::MatrixXd small(2, 2);
  small << 0, 1, 2, 3;
  EXPECT_EQ(flow_text(ParamValue(small)), "[[0, 1], [2, 3]]");
  EXPECT_EQ(flow_text(ParamValue(Eigen::MatrixXd(0, 2))), "[]");
  EXPECT_EQ(flow_text(ParamValue(Eigen::MatrixXd::Zero(40, 5))), "[[0, 0, 0, ...], ...] (40 x 5)");
}

}  // namespace
}  // namespace trellis
