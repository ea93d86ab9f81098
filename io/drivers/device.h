// Opening and reading the drivers' devices without blocking: serial ports (termios raw mode), Linux input
// devices, SocketCAN raw sockets, or a descriptor handed over by the parent process ("fd:N", for tests and for a
// privileged launcher). The blocks open in initialize() (a device that is missing then is an error the user
// sees before tick 0) and reopen lazily, from the tick, after a disconnection; every call here is non-blocking.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace trellis::drivers {

// "fd:N" names an already-open descriptor N; anything else is a path (or an interface name).
std::optional<int> inherited_fd(const std::string& spec) noexcept;

// The termios constant of a baud rate (B115200, ...); nullopt when it is not a standard rate.
std::optional<unsigned> baud_constant(long baud) noexcept;

// What a non-blocking read found.
enum class ReadStatus : std::uint8_t { data, would_block, closed, error };
struct ReadResult {
  ReadStatus status = ReadStatus::would_block;
  std::size_t bytes = 0;
  int error = 0;  // errno for `error` (ENODEV: an unplugged input device, EIO: a hung-up tty)
};
// One read(2) of at most buf.size() bytes; EINTR is retried, EAGAIN is would_block, 0 bytes is closed.
ReadResult read_some(int fd, std::span<std::uint8_t> buf) noexcept;

// A device the block owns: opened by path (reopened after a loss) or inherited ("fd:N", never reopened).
class Device {
 public:
  Device() = default;
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  int fd() const noexcept { return fd_; }
  bool is_open() const noexcept { return fd_ >= 0; }
  bool inherited() const noexcept { return inherited_; }
  // Adopts an open descriptor (made non-blocking).
  void adopt(int fd, bool inherited) noexcept;
  void close() noexcept;

 private:
  int fd_ = -1;
  bool inherited_ = false;
};

// Why an open failed, without allocating (the blocks reopen from the tick): the step and errno.
struct OpenError {
  const char* step = "";
  int error = 0;
  std::string message(const std::string& device) const;  // "open /dev/ttyACM0: No such file or directory"
};

// Serial port: O_RDWR | O_NOCTTY | O_NONBLOCK, raw 8N1, no flow control, VMIN 1 and VTIME 0 (an empty
// non-blocking read is EAGAIN, end of file is a hang-up), the input flushed.
// Something that is not a tty (a FIFO replaying a log) is accepted as it is (`is_tty` false). Returns the
// descriptor, or -1 with `error` set.
int open_serial(const char* path, long baud, bool& is_tty, OpenError& error) noexcept;

// Linux input device, O_RDONLY | O_NONBLOCK. Returns -1 with `error` set.
int open_input(const char* path, bool grab, OpenError& error) noexcept;

// SocketCAN raw socket bound to `interface`, non-blocking, receiving error frames (all classes) and, when ids is
// not empty, only those data frames. Returns -1 with `error` set.
int open_can(const char* interface, std::span<const std::uint32_t> socket_ids, OpenError& error) noexcept;

}  // namespace trellis::drivers
