#include "io/plot/decimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace trellis::plot {
namespace {

PanelGeometry geometry(int width, Limits xlim, Limits ylim = {0, 1}) {
  PanelGeometry g;
  g.x = 50;
  g.y = 20;
  g.width = width;
  g.height = 100;
  g.xlim = xlim;
  g.ylim = ylim;
  return g;
}

TEST(PlotDecimate, NonFinitePointsSplitRuns) {
  const std::vector<double> x{0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> y{0, 1, NAN, 3, INFINITY, -INFINITY, 6};
  const auto runs = finite_runs(x, y);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0], (std::vector<Point>{{0, 0}, {1, 1}}));
  EXPECT_EQ(runs[1], (std::vector<Point>{{3, 3}}));
  EXPECT_EQ(runs[2], (std::vector<Point>{{6, 6}}));
  EXPECT_TRUE(finite_runs({NAN}, {1}).empty());
  EXPECT_TRUE(finite_runs({}, {}).empty());
}

TEST(PlotDecimate, ColumnsKeepFirstLowestHighestAndLastInOrder) {
  // 100 points in 10 columns (x from 0 to 9.9 over 0..10): column 3 holds a spike up and one down.
  std::vector<Point> run;
  for (int i = 0; i < 100; ++i) run.push_back({i * 0.1, 0.5});
  run[34].y = 0.9;
  run[37].y = 0.1;
  const auto kept = decimate_columns(run, geometry(10, {0, 10}));
  EXPECT_LE(kept.size(), 40u);
  EXPECT_EQ(kept.front(), run.front());
  EXPECT_EQ(kept.back(), run.back());
  EXPECT_NE(std::find(kept.begin(), kept.end(), run[34]), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), run[37]), kept.end());
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end(), [](Point a, Point b) { return a.x < b.x; }));
}

TEST(PlotDecimate, PointsOutsideTheAreaKeepTheirEntryAndExit) {
  // Zoomed in on 4..6: points left and right collapse into two extra columns that still keep their last and
  // first points, so the line crosses the plot edges at the right height.
  std::vector<Point> run;
  for (int i = 0; i <= 1000; ++i) run.push_back({i * 0.01, std::sin(i * 0.01)});
  const auto kept = decimate_columns(run, geometry(20, {4, 6}));
  EXPECT_LT(kept.size(), 100u);
  EXPECT_NE(std::find(kept.begin(), kept.end(), run[399]), kept.end());  // last point left of 4
  EXPECT_NE(std::find(kept.begin(), kept.end(), run[600]), kept.end());  // first point at or right of 6
}

TEST(PlotDecimate, ShortRunsAreUntouched) {
  const std::vector<Point> run{{0, 0}, {1, 5}, {2, -5}};
  EXPECT_EQ(decimate_for_display(run, geometry(100, {0, 2})), run);
}

TEST(PlotDecimate, TimeSeriesUseColumnsAndPathsUseDistance) {
  std::vector<Point> series;
  for (int i = 0; i < 30000; ++i) series.push_back({i * 1e-3, std::sin(i * 1e-3)});
  EXPECT_LE(decimate_for_display(series, geometry(300, {0, 30})).size(), 4u * 300u + 8u);

  std::vector<Point> circle;  // 30000 points on a circle of radius 50 pixels: ~314 px of path
  for (int i = 0; i < 30000; ++i) {
    const double angle = i * 2 * M_PI / 29999;
    circle.push_back({0.5 + 0.25 * std::cos(angle), 0.5 + 0.5 * std::sin(angle)});
  }
  const auto thinned = decimate_for_display(circle, geometry(200, {0, 1}));
  EXPECT_LT(thinned.size(), 2000u);
  EXPECT_GT(thinned.size(), 300u);
  EXPECT_EQ(thinned.back(), circle.back());
}

TEST(PlotDecimate, ThinningKeepsFarAwayPoints) {
  const std::vector<Point> run{{0.5, 0.5}, {0.5000001, 0.5}, {1e300, 1e300}, {0.5, 0.5}};
  const auto kept = thin_by_distance(run, geometry(100, {0, 1}), 0.25);
  EXPECT_EQ(kept, (std::vector<Point>{{0.5, 0.5}, {1e300, 1e300}, {0.5, 0.5}}));
}

}  // namespace
}  // namespace trellis::plot
