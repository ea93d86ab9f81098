#include "io/drivers/device.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/input.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace trellis::drivers {

std::optional<int> inherited_fd(const std::string& spec) noexcept {
  if (spec.size() < 4 || spec.compare(0, 3, "fd:") != 0) return std::nullopt;
  int fd = -1;
  const auto [end, ec] = std::from_chars(spec.data() + 3, spec.data() + spec.size(), fd);
  if (ec != std::errc() || end != spec.data() + spec.size() || fd < 0) return std::nullopt;
  return fd;
}

std::optional<unsigned> baud_constant(long baud) noexcept {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return std::nullopt;
  }
}

std::string OpenError::message(const std::string& device) const {
  return std::string(step) + " " + device + ": " + std::strerror(error);
}

ReadResult read_some(int fd, std::span<std::uint8_t> buf) noexcept {
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n > 0) return {ReadStatus::data, static_cast<std::size_t>(n), 0};
    if (n == 0) return {ReadStatus::closed, 0, 0};
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {ReadStatus::would_block, 0, 0};
    return {ReadStatus::error, 0, errno};
  }
}

Device::~Device() { close(); }

void Device::adopt(int fd, bool inherited) noexcept {
  close();
  fd_ = fd;
  inherited_ = inherited;
  if (fd_ >= 0) {
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  }
}

void Device::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int open_serial(const char* path, long baud, bool& is_tty, OpenError& error) noexcept {
  is_tty = false;
  const auto speed = baud_constant(baud);
  if (!speed) {
    error = {"baud rate for", EINVAL};
    return -1;
  }
  const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = {"open", errno};
    return -1;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    if (errno == ENOTTY || errno == EINVAL) return fd;  // a FIFO or a file: read as it is
    error = {"tcgetattr", errno};
    ::close(fd);
    return -1;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tio.c_cflag = (tio.c_cflag & ~CSIZE) | CS8;
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  // VMIN 1: with O_NONBLOCK an empty read is EAGAIN, so that 0 bytes means end of file (hang-up). VMIN 0 would
  // make an empty read return 0 as well.
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, *speed);
  ::cfsetospeed(&tio, *speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    error = {"tcsetattr", errno};
    ::close(fd);
    return -1;
  }
  ::tcflush(fd, TCIFLUSH);
  is_tty = true;
  return fd;
}

int open_input(const char* path, bool grab, OpenError& error) noexcept {
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = {"open", errno};
    return -1;
  }
  if (grab && ::ioctl(fd, EVIOCGRAB, 1) != 0 && errno != ENOTTY && errno != EINVAL) {
    error = {"EVIOCGRAB (another program holds the device)", errno};
    ::close(fd);
    return -1;
  }
  return fd;
}

int open_can(const char* interface, std::span<const std::uint32_t> socket_ids, OpenError& error) noexcept {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    error = {"socket(PF_CAN) for", errno};
    return -1;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    error = {"SIOCGIFINDEX (no such CAN interface)", errno};
    ::close(fd);
    return -1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    error = {"bind", errno};
    ::close(fd);
    return -1;
  }
  const can_err_mask_t errors = CAN_ERR_MASK;  // every error class: bus-off, controller, ack, timeouts, ...
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  if (!socket_ids.empty()) {
    can_filter filters[16];
    const std::size_t n = socket_ids.size() < 16 ? socket_ids.size() : 16;
    for (std::size_t i = 0; i < n; ++i) {
      filters[i].can_id = socket_ids[i];
      filters[i].can_mask = (socket_ids[i] & CAN_EFF_FLAG) ? (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_EFF_MASK)
                                                           : (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK);
    }
    if (socket_ids.size() <= 16)
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(n * sizeof(can_filter)));
  }
  return fd;
}

}  // namespace trellis::drivers
