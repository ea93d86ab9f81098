#include "io/plot/clip.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trellis::plot {
namespace {

const Window kUnit{0, 1, 0, 1};

TEST(PlotClip, InsideSegmentsAreReturnedBitForBit) {
  const Point a{0.1, 0.2}, b{0.7, 0.9};
  const auto clipped = clip_segment(a, b, kUnit);
  ASSERT_TRUE(clipped);
  EXPECT_EQ(clipped->first, a);
  EXPECT_EQ(clipped->second, b);
}

TEST(PlotClip, CrossingSegmentsAreCutAtTheEdges) {
  const auto clipped = clip_segment({-1, 0.5}, {2, 0.5}, kUnit);
  ASSERT_TRUE(clipped);
  EXPECT_DOUBLE_EQ(clipped->first.x, 0);
  EXPECT_DOUBLE_EQ(clipped->second.x, 1);
  EXPECT_DOUBLE_EQ(clipped->first.y, 0.5);
}

TEST(PlotClip, MissingSegmentsGiveNothing) {
  EXPECT_FALSE(clip_segment({-1, 2}, {2, 2}, kUnit));
  EXPECT_FALSE(clip_segment({-1, 0.5}, {-0.5, 3}, kUnit));
  EXPECT_FALSE(clip_segment({2, 0}, {0, -2}, kUnit));  // passes the corner outside
}

TEST(PlotClip, HugeCoordinatesClipToFinitePointsInTheWindow) {
  const auto clipped = clip_segment({-1.7e308, 0.5}, {1.7e308, 0.5}, kUnit);
  ASSERT_TRUE(clipped);
  for (Point p : {clipped->first, clipped->second}) {
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    EXPECT_GE(p.x, 0);
    EXPECT_LE(p.x, 1);
  }
  const auto steep = clip_segment({0.5, 0.5}, {0.5, 1e308}, kUnit);
  ASSERT_TRUE(steep);
  EXPECT_EQ(steep->second.x, 0.5);
  EXPECT_NEAR(steep->second.y, 1, 1e-12);
}

}  // namespace
}  // namespace trellis::plot
