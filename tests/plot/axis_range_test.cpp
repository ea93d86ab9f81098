#include "io/plot/axis_range.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trellis::plot {
namespace {

Panel panel_with(std::vector<double> x, std::vector<double> y) {
  Panel panel;
  panel.series.push_back({std::move(x), std::move(y)});
  return panel;
}

TEST(PlotAxisRange, AutoLimitsAddTheMarginOnEachSide) {
  const Panel panel = panel_with({0, 10}, {-1, 3});
  const AxisLimits limits = panel_limits(panel, 400, 200, "test");
  EXPECT_DOUBLE_EQ(limits.x.first, -0.5);
  EXPECT_DOUBLE_EQ(limits.x.second, 10.5);
  EXPECT_DOUBLE_EQ(limits.y.first, -1.2);
  EXPECT_DOUBLE_EQ(limits.y.second, 3.2);
}

TEST(PlotAxisRange, NonFinitePointsDoNotCount) {
  const Panel panel = panel_with({0, NAN, 5, INFINITY, 10}, {0, 100, 1, 200, 2});
  Panel tight = panel;
  tight.xmargin = tight.ymargin = 0;
  const AxisLimits limits = panel_limits(tight, 400, 200, "test");
  EXPECT_EQ(limits.x, (Limits{0, 10}));
  EXPECT_EQ(limits.y, (Limits{0, 2}));
}

TEST(PlotAxisRange, ConstantAndEmptyDataGetAUsableRange) {
  EXPECT_EQ(auto_limits(Bounds{5, 5}, 0.05), (Limits{4.5, 5.5}));
  EXPECT_EQ(auto_limits(Bounds{0, 0}, 0.05), (Limits{-1, 1}));
  EXPECT_EQ(auto_limits(Bounds{}, 0.05), (Limits{0, 1}));
  const Limits nearly_constant = auto_limits(Bounds{1e6, 1e6 + 1e-7}, 0.05);
  EXPECT_LT(nearly_constant.first, 1e6 - 1);  // widened: 1e-7 on 1e6 is below what ticks can label
}

TEST(PlotAxisRange, HugeValuesStayFinite) {
  const Limits limits = auto_limits(Bounds{-1.7e308, 1.7e308}, 0.05);
  EXPECT_TRUE(std::isfinite(limits.first));
  EXPECT_TRUE(std::isfinite(limits.second));
  EXPECT_TRUE(std::isfinite(limits.second - limits.first));
}

TEST(PlotAxisRange, CirclesSegmentsAndBandsCount) {
  Panel panel;
  panel.circles.push_back({10, 20, 2, {}, true, ""});
  panel.segments.push_back({-5, 0, -4, 1});
  panel.bands.push_back({-INFINITY, 30});
  const PanelBounds bounds = data_bounds(panel);
  EXPECT_EQ(bounds.x.low, -5);
  EXPECT_EQ(bounds.x.high, 30);
  EXPECT_EQ(bounds.y.low, 0);
  EXPECT_EQ(bounds.y.high, 22);
}

TEST(PlotAxisRange, EqualAspectWidensTheZoomedInAxis) {
  Panel panel;
  panel.equal_aspect = true;
  panel.xlim = Limits{0, 10};
  panel.ylim = Limits{0, 10};
  const AxisLimits limits = panel_limits(panel, 600, 300, "test");
  EXPECT_EQ(limits.y, (Limits{0, 10}));
  EXPECT_DOUBLE_EQ(limits.x.first, -5);
  EXPECT_DOUBLE_EQ(limits.x.second, 15);
  EXPECT_DOUBLE_EQ((limits.x.second - limits.x.first) / 600, (limits.y.second - limits.y.first) / 300);
}

TEST(PlotAxisRange, BadExplicitLimitsNameThePanel) {
  Panel panel;
  for (const Limits& bad : {Limits{1, 1}, Limits{2, 1}, Limits{0, NAN}, Limits{-INFINITY, 0}, Limits{0, 1e301}}) {
    panel.ylim = bad;
    try {
      panel_limits(panel, 100, 100, "panel 3 ('speed')");
      FAIL() << "accepted ylim " << bad.first << ", " << bad.second;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("panel 3 ('speed')"), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("ylim"), std::string::npos) << error.what();
    }
  }
}

TEST(PlotAxisRange, BadMarginsAreRejected) {
  Panel panel;
  panel.xmargin = -0.1;
  EXPECT_THROW(panel_limits(panel, 100, 100, "p"), std::invalid_argument);
  panel.xmargin = NAN;
  EXPECT_THROW(panel_limits(panel, 100, 100, "p"), std::invalid_argument);
}

}  // namespace
}  // namespace trellis::plot
