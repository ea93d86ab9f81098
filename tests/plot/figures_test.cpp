// The figure model the CLI draws from a run (apps/trellis/plots.cpp): a panel's obstacle signal is drawn record by
// record under the records' names, so that adding an obstacle neither mislabels nor drops one.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "apps/trellis/plots.h"
#include "runtime/run.h"

namespace trellis {
namespace {

struct Drawn {
  std::vector<std::string> series, circles;
};

Drawn trajectory_panel_of(const std::vector<std::string>& sets, const std::string& dir) {
  LoadOptions options;
  options.sets = sets;
  options.sets.push_back("clock.duration=60");
  auto graph = compile_graph(load_graph("graphs/exp2a.yaml", options));
  std::filesystem::remove_all(dir);
  run_simulation(*graph, dir);
  const auto figures = cli::figures_of(*graph, read_signal_csv(dir + "/signals.csv"));
  EXPECT_EQ(figures.front().first, "exp2a.png");
  Drawn drawn;
  for (const auto& s : figures.front().second.panels.front().series) drawn.series.push_back(s.label);
  for (const auto& c : figures.front().second.panels.front().circles)
    if (!c.label.empty()) drawn.circles.push_back(c.label);
  return drawn;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(PlotFigures, DrawsEveryObstacleOfTheRunUnderItsName) {
  const Drawn drawn = trajectory_panel_of({}, ::testing::TempDir() + "figures_exp2a");
  EXPECT_EQ(drawn.series, (std::vector<std::string>{"reference", "robot", "Moving1", "Moving2"}));
  EXPECT_EQ(drawn.circles, (std::vector<std::string>{"Obs1", "Obs2", "Obs3"}));
}

TEST(PlotFigures, AnAddedConeIsDrawnAndTheMovingObstaclesKeepTheirLabels) {
  const Drawn drawn =
      trajectory_panel_of({"obstacles.static=[[15,5.4,0.6]]"}, ::testing::TempDir() + "figures_exp2a_cone");
  EXPECT_EQ(drawn.series, (std::vector<std::string>{"reference", "robot", "Moving1", "Moving2"}));
  EXPECT_EQ(drawn.circles, (std::vector<std::string>{"Obs1", "Obs2", "Obs3", "static3"}));
  EXPECT_FALSE(has(drawn.series, "static3"));
}

}  // namespace
}  // namespace trellis
