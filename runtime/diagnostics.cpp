#include "runtime/diagnostics.h"

namespace trellis {
namespace {

std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.str();
  }
  return text;
}

}  // namespace

std::string SourceLoc::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void DiagnosticSink::error(SourceLoc where, std::string message) {
  for (const Diagnostic& d : diagnostics_) {
    if (d.message == message && d.where.file == where.file && d.where.line == where.line && d.where.column == where.column)
      return;
  }
  diagnostics_.push_back({std::move(where), std::move(message)});
}

GraphError::GraphError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace trellis
