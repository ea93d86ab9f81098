// The format settings of a graph: log: formats and a plot's formats, each bad value reported at its
// line:column, and the files a plot writes.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/output_formats.h"

namespace trellis {
namespace {

const std::string kGraph = "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\n";

std::vector<std::string> errors_of(const std::string& text) {
  try {
    compile_graph(load_graph_text(text, "inline.yaml", "."));
  } catch (const GraphError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics())
      out.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.message);
    return out;
  }
  return {};
}

std::string plot(const std::string& file, const std::string& formats) {
  return kGraph + "plots:\n  - file: " + file + "\n    formats: " + formats + "\n    panels: [{series: [c.y]}]\n";
}

TEST(FormatKeys, LogFormatsAreCheckedWhereWritten) {
  EXPECT_EQ(load_graph_text(kGraph + "log: {signals: [c.y], formats: [csv, mcap]}\n", "g", ".").log_formats,
            (std::vector<std::string>{"csv", "mcap"}));
  EXPECT_EQ(load_graph_text(kGraph, "g", ".").log_formats, (std::vector<std::string>{"csv"}));
  const auto unknown = errors_of(kGraph + "log: {formats: [csv, bag]}\n");
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0], "4:22: 'log' formats: 'bag' is not one of csv, mcap");
  const auto no_csv = errors_of(kGraph + "log: {formats: [mcap]}\n");
  ASSERT_EQ(no_csv.size(), 1u);
  EXPECT_NE(no_csv[0].find("4:16: 'log' formats: signals.csv is always written"), std::string::npos) << no_csv[0];
  const auto twice = errors_of(kGraph + "log: {formats: [csv, csv]}\n");
  ASSERT_EQ(twice.size(), 1u);
  EXPECT_EQ(twice[0], "4:22: 'log' formats: 'csv' is listed twice");
  const auto scalar = errors_of(kGraph + "log: {formats: mcap}\n");
  ASSERT_EQ(scalar.size(), 1u);
  EXPECT_NE(scalar[0].find("4:16: 'log' formats is a list of one or more of: csv, mcap"), std::string::npos) << scalar[0];
}

TEST(FormatKeys, PlotFormatsNameTheFilesWritten) {
  const GraphSpec spec = load_graph_text(plot("lambda.png", "[png, svg, pdf]"), "g", ".");
  ASSERT_EQ(spec.plots.size(), 1u);
  EXPECT_EQ(figure_files(spec.plots[0]), (std::vector<std::string>{"lambda.png", "lambda.svg", "lambda.pdf"}));
  const GraphSpec by_extension = load_graph_text(kGraph + "plots:\n  - file: a.pdf\n    panels: [{series: [c.y]}]\n", "g", ".");
  EXPECT_EQ(figure_files(by_extension.plots[0]), (std::vector<std::string>{"a.pdf"}));
  const auto bad = errors_of(plot("lambda.png", "[png, gif]"));
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], "6:20: plot 'lambda.png': 'formats': 'gif' is not one of png, svg, pdf");
}

TEST(FormatKeys, CommandLineListsAreParsedStrictly) {
  std::string why;
  EXPECT_EQ(parse_format_list("png,pdf", kPlotFormats, why), (std::vector<std::string>{"png", "pdf"}));
  EXPECT_FALSE(parse_format_list("png,", kPlotFormats, why));
  EXPECT_FALSE(parse_format_list("", kPlotFormats, why));
  EXPECT_FALSE(parse_format_list("png,png", kPlotFormats, why));
  EXPECT_EQ(why, "'png' is listed twice");
  EXPECT_FALSE(parse_format_list("csv,MCAP", kLogFormats, why));
  EXPECT_EQ(why, "'MCAP' is not one of csv, mcap");
}

}  // namespace
}  // namespace trellis
