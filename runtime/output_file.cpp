#include "runtime/output_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace trellis {

OutputError::OutputError(const std::string& path, int error_number)
    : std::runtime_error("cannot write '" + path + "': " + std::strerror(error_number)) {}

std::string partial_path(const std::string& path) { return path + ".partial"; }

void commit_partial(const std::string& path) {
  const std::string partial = partial_path(path);
  if (std::rename(partial.c_str(), path.c_str()) != 0) throw OutputError(path, errno);
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string partial = partial_path(path);
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) throw OutputError(partial, errno);
  errno = 0;
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size() && std::fflush(file) == 0;
  const int write_error = errno;
  // fclose reports what the kernel refused only now (a delayed ENOSPC on some file systems).
  const bool closed = std::fclose(file) == 0;
  const int error = !written ? write_error : closed ? 0 : errno;
  if (!written || !closed) {
    std::remove(partial.c_str());
    throw OutputError(partial, error != 0 ? error : EIO);
  }
  commit_partial(path);
}

}  // namespace trellis
