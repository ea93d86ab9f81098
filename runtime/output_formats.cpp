#include "runtime/output_formats.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace trellis {

std::optional<std::vector<std::string>> parse_format_list(const std::string& text, const std::vector<std::string>& allowed,
                                                          std::string& why) {
  std::string all;
  for (const std::string& a : allowed) all += (all.empty() ? "" : ", ") + a;
  std::vector<std::string> formats;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      why = "'" + name + "' is not one of " + all;
      return std::nullopt;
    }
    if (std::find(formats.begin(), formats.end(), name) != formats.end()) {
      why = "'" + name + "' is listed twice";
      return std::nullopt;
    }
    formats.push_back(name);
  }
  if (formats.empty() || text.back() == ',') {
    why = "expected a comma-separated list of " + all;
    return std::nullopt;
  }
  return formats;
}

std::vector<std::string> figure_files(const PlotSpec& plot) {
  std::vector<std::string> files;
  for (const std::string& format : plot.formats)
    files.push_back(std::filesystem::path(plot.file).replace_extension(format).string());
  return files;
}

bool logs_mcap(const GraphSpec& spec) {
  return std::find(spec.log_formats.begin(), spec.log_formats.end(), "mcap") != spec.log_formats.end();
}

}  // namespace trellis
