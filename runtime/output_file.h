#pragma once
// Output files that never look complete when they are not: each is written under NAME.partial, every write
// checked, and renamed to NAME only once whole (docs/architecture.md, "Outputs of a run").

#include <stdexcept>
#include <string>
#include <string_view>

namespace trellis {

// A write that failed: "cannot write 'PATH': No space left on device".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, int error_number);
};

std::string partial_path(const std::string& path);  // PATH.partial

// Renames PATH.partial to PATH (replacing it); throws OutputError.
void commit_partial(const std::string& path);

// Writes `bytes` to PATH.partial, closes it, and renames it to PATH; throws OutputError (and removes the
// partial file) when any of that fails.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace trellis
