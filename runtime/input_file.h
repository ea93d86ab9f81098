#pragma once
// Reading the files a user names (graphs, includes, bases, -p files, scenes, waypoint tables, launch files, CAN
// maps): only regular files, and only up to a size limit, so that a path such as /dev/zero, /dev/stdin, a FIFO or
// a directory is refused at once with a clear reason instead of hanging, growing memory without bound or being
// read as empty.

#include <cstddef>
#include <optional>
#include <string>

namespace trellis {

// Larger than any graph, scene or waypoint table the project ships by three orders of magnitude.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;  // 16 MiB

// The whole file, or nothing with the reason in `why` ("'x' is a directory, not a regular file", "'x' is larger
// than 16 MiB", "cannot open 'x': No such file or directory"). Never blocks: the file is opened non-blocking and
// its type checked on the open descriptor.
std::optional<std::string> read_input_file(const std::string& path, std::string& why,
                                           std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace trellis
