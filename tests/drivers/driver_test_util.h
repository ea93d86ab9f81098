// Helpers of the driver tests: NMEA sentences with their checksum, byte streams through a pseudo-terminal, a
// pipe, a FIFO or a socket pair (no hardware), and a scratch directory.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/block_harness.h"

namespace trellis::driver_test {

// Harness options: the sample period, and optional inputs left unwired.
inline HarnessOptions opts(double period, std::vector<std::string> unconnected = {}) {
  HarnessOptions o;
  o.period = period;
  o.unconnected = std::move(unconnected);
  return o;
}

inline std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// "$<body>*HH" (the checksum computed here, independently of the code under test).
inline std::string sentence(const std::string& body) {
  unsigned x = 0;
  for (const char c : body) x ^= static_cast<unsigned char>(c);
  char hh[8];
  std::snprintf(hh, sizeof hh, "*%02X", x & 0xFF);
  return "$" + body + hh;
}
inline std::string line(const std::string& body) { return sentence(body) + "\r\n"; }

// Degrees as NMEA "ddmm.mmmmmmm" / "dddmm.mmmmmmm" with the hemisphere letter (7 decimals of minutes: 0.2 mm).
inline std::string nmea_angle(double deg, bool latitude) {
  const char hemi = latitude ? (deg >= 0 ? 'N' : 'S') : (deg >= 0 ? 'E' : 'W');
  deg = std::abs(deg);
  int d = static_cast<int>(deg);
  double m = (deg - d) * 60.0;
  if (std::round(m * 1e7) >= 60.0 * 1e7) {
    ++d;
    m = 0.0;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, latitude ? "%02d%010.7f,%c" : "%03d%010.7f,%c", d, m, hemi);
  return buf;
}

// A GGA body at (lat, lon) with quality q; altitude and separation chosen so that h = alt + sep.
inline std::string gga_body(const char* time, double lat, double lon, int q, double h, double hdop = 0.6,
                            int sats = 24) {
  char tail[96];
  const double sep = 47.118;
  std::snprintf(tail, sizeof tail, ",%d,%02d,%.2f,%.4f,M,%.3f,M,%s,%s", q, sats, hdop, h - sep, sep,
                q >= 4 ? "1.0" : "", q >= 4 ? "0000" : "");
  return std::string("GNGGA,") + time + "," + nmea_angle(lat, true) + "," + nmea_angle(lon, false) + tail;
}

inline void write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    ASSERT_GT(w, 0) << "write failed";
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}
inline void write_all(int fd, const std::string& s) { write_all(fd, s.data(), s.size()); }
inline void write_all(int fd, const std::vector<std::uint8_t>& b) { write_all(fd, b.data(), b.size()); }

// A pseudo-terminal: the test writes to the master, the driver opens the slave by its path (termios and all).
// Bytes written to a pty master reach the slave through the kernel's flip buffer a moment later, so the test
// waits for them with FIONREAD on a second slave descriptor that it never reads.
struct Pty {
  int master = -1;
  int probe = -1;
  std::string slave;
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return;
    slave = ::ptsname(master);
  }
  ~Pty() {
    if (probe >= 0) ::close(probe);
    if (master >= 0) ::close(master);
  }
  bool ok() const { return master >= 0 && !slave.empty(); }
  // After the driver opened the slave (and set raw mode).
  void attach_probe() { probe = ::open(slave.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK); }
  // Writes and waits until the slave's input queue holds at least `pending` more bytes (1 s at most).
  void send(const std::string& s) { send(bytes_of(s)); }
  void send(const std::vector<std::uint8_t>& b) {
    int before = queued();
    write_all(master, b);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (queued() < before + static_cast<int>(b.size()) && std::chrono::steady_clock::now() < until) {
      timespec ts{0, 200000};
      ::nanosleep(&ts, nullptr);
    }
  }
  int queued() const {
    int n = 0;
    if (probe >= 0) ::ioctl(probe, FIONREAD, &n);
    return n;
  }
  void hang_up() {
    if (probe >= 0) ::close(probe);
    probe = -1;
    ::close(master);
    master = -1;
  }
};

// A pipe whose read end goes to the driver as "fd:N" (the driver owns it from then on).
struct Pipe {
  int read_end = -1, write_end = -1;
  Pipe() {
    int p[2];
    if (::pipe2(p, O_CLOEXEC) == 0) {
      read_end = p[0];
      write_end = p[1];
    }
  }
  ~Pipe() { close_writer(); }
  std::string spec() const { return "fd:" + std::to_string(read_end); }
  void close_writer() {
    if (write_end >= 0) ::close(write_end);
    write_end = -1;
  }
};

// A socket pair carrying struct can_frame records (SOCK_SEQPACKET keeps record boundaries, as a CAN_RAW socket
// does): end [0] goes to the driver as "fd:N", the test is the bus at end [1].
struct CanPair {
  int driver = -1, bus = -1;
  CanPair() {
    int s[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, s) == 0) {
      driver = s[0];
      bus = s[1];
    }
  }
  ~CanPair() { close_bus(); }
  std::string spec() const { return "fd:" + std::to_string(driver); }
  void close_bus() {
    if (bus >= 0) ::close(bus);
    bus = -1;
  }
};

// A scratch directory under the build's temp dir, removed at the end.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char tmpl[] = "/tmp/trellis_drivers_XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    if (p != nullptr) path = p;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name, const std::string& text) const {
    const auto f = path / name;
    FILE* out = std::fopen(f.c_str(), "w");
    if (out != nullptr) {
      std::fputs(text.c_str(), out);
      std::fclose(out);
    }
    return f.string();
  }
};

}  // namespace trellis::driver_test
