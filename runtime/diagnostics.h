#pragma once
// Where something was written (file:line:column) and the errors that point there. Every check of a graph reports
// through these, so that a user always learns which line to fix and what was expected.

#include <stdexcept>
#include <string>
#include <vector>

namespace trellis {

struct SourceLoc {
  std::string file;  // a path, or a pseudo-source such as "command line"
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown

  std::string str() const;  // "file:line:column", "file" when line is unknown
};

struct Diagnostic {
  SourceLoc where;
  std::string message;

  std::string str() const { return where.str() + ": error: " + message; }
};

// Thrown when a graph cannot be loaded or checked; carries every problem found, not just the first.
class GraphError : public std::runtime_error {
 public:
  explicit GraphError(std::vector<Diagnostic> diagnostics);
  GraphError(SourceLoc where, std::string message) : GraphError(std::vector<Diagnostic>{{std::move(where), std::move(message)}}) {}
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// Collects diagnostics during one stage of checking; throws them together at the end of the stage.
class DiagnosticSink {
 public:
  // The same error at the same place is kept once (two wires into a missing block, say, are one fault).
  void error(SourceLoc where, std::string message);
  bool empty() const { return diagnostics_.empty(); }
  std::size_t size() const { return diagnostics_.size(); }
  void throw_if_any() const {
    if (!diagnostics_.empty()) throw GraphError(diagnostics_);
  }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace trellis
