#pragma once
// The formats a run writes: figures as PNG, SVG or PDF, logs as CSV (always) and MCAP. Shared by the graph
// loader (log: formats, plots: formats), the command line (--plot-format, --log-format) and the run.

#include <optional>
#include <string>
#include <vector>

#include "runtime/graph_spec.h"

namespace trellis {

inline const std::vector<std::string> kPlotFormats = {"png", "svg", "pdf"};
inline const std::vector<std::string> kLogFormats = {"csv", "mcap"};

// "png,svg" -> {"png", "svg"}: each one of `allowed`, none twice, at least one. On a bad list, nothing and
// `why` says what is wrong ("'gif' is not one of png, svg, pdf").
std::optional<std::vector<std::string>> parse_format_list(const std::string& text, const std::vector<std::string>& allowed,
                                                          std::string& why);

// The files a plot writes inside the run folder: its file name with each of its formats' extensions
// (file: lambda.png, formats: [png, pdf] -> lambda.png, lambda.pdf).
std::vector<std::string> figure_files(const PlotSpec& plot);

bool logs_mcap(const GraphSpec& spec);

}  // namespace trellis
