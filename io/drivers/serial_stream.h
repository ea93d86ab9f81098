// The serial byte stream of the serial-port drivers (drivers.nmea_gnss, drivers.imu_heading): opened in
// initialize() (or inherited as "fd:N", which is never reopened), read without blocking at every hit, closed on
// a read error or end of file and reopened from the tick every `reopen_interval`. Header only, like
// driver_support.h, so that the pure driver library stays free of the runtime.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "io/drivers/device.h"
#include "io/drivers/driver_support.h"

namespace trellis::drivers {

class SerialStream {
 public:
  SerialStream(std::string path, long baud, double reopen_interval, double link_timeout)
      : path_(std::move(path)), baud_(baud) {
    link_.reopen_interval = reopen_interval;
    link_.timeout = link_timeout;
  }

  // For initialize(): a port that cannot be opened then is an error the user sees before tick 0,
  // "<driver>: open <path>: <why> (<hint>)".
  void open_or_throw(const char* driver, const char* hint) {
    if (const auto inherited = inherited_fd(path_)) {
      device_.adopt(*inherited, /*inherited=*/true);
      inherited_ = true;
    } else {
      OpenError e;
      bool tty = false;
      const int fd = open_serial(path_.c_str(), baud_, tty, e);
      if (fd < 0) throw std::runtime_error(std::string(driver) + ": " + e.message(path_) + " (" + hint + ")");
      device_.adopt(fd, false);
    }
    link_.opened(0.0);
  }

  // One hit at graph time t: reopens the port when it is due, then hands what is waiting to on_bytes(span).
  // on_restart() is called where the byte stream restarts (the port lost or reopened), so that the decoder drops
  // a message cut in half.
  template <class OnBytes, class OnRestart>
  void poll(double t, OnBytes&& on_bytes, OnRestart&& on_restart) {
    if (!device_.is_open() && !inherited_ && link_.should_retry(t)) reopen(t, on_restart);
    if (!device_.is_open()) return;
    int err = 0;
    bool got = false;
    const bool alive = drain(device_.fd(), buffer_, kMaxReads, err, [&](std::span<const std::uint8_t> b) {
      got = true;
      on_bytes(b);
    });
    if (got) link_.data(t);
    if (!alive) {
      if (err != 0) ++link_.read_errors;
      device_.close();
      on_restart();
      link_.lost(t, err);
    }
  }

  // Open, and (with a link timeout) bytes arrived within it.
  bool up(double t) const noexcept { return link_.up(t); }
  void close() noexcept { device_.close(); }
  void report(MetricsReport& m, const std::string& prefix) const { link_.report(m, prefix); }

 private:
  static constexpr int kMaxReads = 16;

  template <class OnRestart>
  void reopen(double t, OnRestart& on_restart) {
    OpenError e;
    bool tty = false;
    const int fd = open_serial(path_.c_str(), baud_, tty, e);
    if (fd < 0) {
      ++link_.reopen_failures;
      link_.lost(t, e.error);
      return;
    }
    device_.adopt(fd, false);
    on_restart();
    ++link_.reopens;
    link_.opened(t);
  }

  std::string path_;
  long baud_;
  bool inherited_ = false;
  Device device_;
  Link link_;
  std::array<std::uint8_t, 4096> buffer_{};
};

}  // namespace trellis::drivers
