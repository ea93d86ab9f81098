// trellis_dds_latency_bench: ping-pong latency of the DDS transport between two processes on loopback.
//
// The ping process (this one) writes a sensor_msgs/Joy (or a Twist) on rt/trellis_bench/ping; the pong process
// (this executable again, started here with --role pong) takes it and answers with a geometry_msgs/Twist on
// rt/trellis_bench/pong. Both stamp with CLOCK_MONOTONIC, which all processes of one machine share, so besides
// the round trip the one-way times are measured directly. Allocations of each side's write() and take_latest()
// are counted (io/dds/testing/alloc_counter.cpp).
//
//   trellis_dds_latency_bench [--samples 20000] [--warmup 1000] [--out joy|twist] [--wait waitset|spin]
//                             [--period-us 0] [--qos default|sensor_data] [--net loopback|multicast]
//                             [--domain 149] [--axes 4] [--buttons 12] [--security ENCLAVE]
//
// --wait waitset: each side sleeps in dds_waitset_wait until data arrives (wake-up latency included);
// --wait spin: each side polls take_latest() without sleeping (needs a free core per side).
// --period-us P: one ping every P microseconds (absolute schedule, like a control tick) instead of back to back.
// --security ENCLAVE: both sides secured with the enclave folder ENCLAVE (the `bench` identity of
// scripts/make-security.sh --bench: its governance encrypts rt/trellis_bench/* like the command topics).
// Loopback only; a discovery tag unique to the run isolates it from anything else on the domain id.
#include <dds/version.h>
#include <signal.h>
#include <spawn.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "io/dds/dds.h"
#include "io/dds/testing/alloc_counter.h"

extern char** environ;

namespace {

using namespace trellis::dds;
using trellis::dds::testing::AllocCount;
using trellis::dds::testing::AllocScope;

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Options {
  std::string role = "ping";
  std::string tag;
  std::string out = "joy";
  std::string wait = "waitset";
  std::string qos = "default";
  std::string net = "loopback";
  std::string security;  // enclave folder; empty: no DDS Security
  uint32_t domain = 149;
  int samples = 20000;
  int warmup = 1000;
  int period_us = 0;
  int axes = 4;
  int buttons = 12;
};

// Waits for data on a reader: in a waitset (sleeping) or by returning at once (spin: the caller polls).
class Waiter {
 public:
  Waiter(const Participant& p, dds_entity_t reader, bool spin) : spin_(spin) {
    if (spin_) return;
    ws_ = check(dds_create_waitset(p.handle()), "create waitset");
    rc_ = check(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition");
    check(dds_waitset_attach(ws_, rc_, 0), "attach read condition");
  }
  ~Waiter() {
    if (!spin_) {
      dds_waitset_detach(ws_, rc_);
      dds_delete(rc_);
      dds_delete(ws_);
    }
  }
  void wait(dds_duration_t timeout) {
    if (!spin_) dds_waitset_wait(ws_, nullptr, 0, timeout);
  }

 private:
  bool spin_;
  dds_entity_t ws_ = 0, rc_ = 0;
};

std::string config_for(const Options& o) {
  LoopbackConfig c{.discovery_tag = o.tag, .multicast = o.net == "multicast"};
  if (!o.security.empty()) {
    c.security = enclave_files(o.security);
    check_security_files(*c.security);
  }
  return loopback_config(c);
}

// ---- pong -----------------------------------------------------------------------------------------------------

template <class Out>
int64_t ping_seq(const Out& m);
template <>
int64_t ping_seq(const msg::Joy& m) {
  return m.buttons._length ? m.buttons._buffer[0] : -2;
}
template <>
int64_t ping_seq(const msg::Twist& m) {
  return static_cast<int64_t>(m.linear.y);
}

template <class Out>
int run_pong(const Options& o) {
  const Domain domain(o.domain, config_for(o));
  const Participant p(domain);
  const QosProfile qos = QosProfile::from_name(o.qos);
  Reader<Out> in(p, "trellis_bench/ping", qos);
  Writer<msg::Twist> back(p, "trellis_bench/pong", qos);
  Waiter waiter(p, in.handle(), o.wait == "spin");
  Sample<Out> ping;
  msg::Twist pong{};
  AllocCount take_allocs, write_allocs;
  int64_t answered = 0;
  const int64_t give_up = now_ns() + 600LL * 1000000000;  // never outlive a forgotten parent
  while (now_ns() < give_up) {
    waiter.wait(DDS_MSECS(200));
    bool got;
    {
      AllocScope s;
      got = in.take_latest(ping);
      if (answered >= o.warmup) {
        take_allocs.allocations += s.count().allocations;
        take_allocs.frees += s.count().frees;
      }
    }
    if (!got) continue;
    const int64_t t_rx = now_ns();
    const int64_t seq = ping_seq(*ping);
    if (seq == -1) break;  // stop
    pong.linear.x = static_cast<double>(seq);
    pong.angular.x = static_cast<double>(t_rx);
    pong.angular.y = static_cast<double>(now_ns());
    {
      AllocScope s;
      back.write(pong);
      if (answered >= o.warmup) {
        write_allocs.allocations += s.count().allocations;
        write_allocs.frees += s.count().frees;
      }
    }
    ++answered;
  }
  std::fprintf(stderr,
               "[pong] answered %lld; after warm-up: take_latest %llu allocs / %llu frees, write %llu allocs / "
               "%llu frees\n",
               (long long)answered, (unsigned long long)take_allocs.allocations,
               (unsigned long long)take_allocs.frees, (unsigned long long)write_allocs.allocations,
               (unsigned long long)write_allocs.frees);
  return 0;
}

// ---- ping -----------------------------------------------------------------------------------------------------

void make_ping(msg::Joy& j, int64_t seq, int64_t t0, const Options& o) {
  if (j.axes._length != static_cast<uint32_t>(o.axes)) seq_resize(j.axes, static_cast<uint32_t>(o.axes));
  if (j.buttons._length != static_cast<uint32_t>(o.buttons))
    seq_resize(j.buttons, static_cast<uint32_t>(o.buttons));
  j.header.stamp = to_ros_time(t0);
  set_frame_id(j.header, "operator_stick");
  j.axes._buffer[0] = 0.5f;   // pitch
  j.axes._buffer[1] = -0.1f;  // roll
  j.buttons._buffer[0] = static_cast<int32_t>(seq);
}
void make_ping(msg::Twist& t, int64_t seq, int64_t t0, const Options&) {
  t.linear.x = 0.7;
  t.linear.y = static_cast<double>(seq);
  t.angular.z = static_cast<double>(t0);
}

struct Stats {
  double median, p90, p99, p999, max, mean, min;
};
Stats stats_of(std::vector<int64_t> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const size_t i = static_cast<size_t>(
        std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())));
    return static_cast<double>(v[i]) / 1000.0;
  };
  double sum = 0;
  for (auto x : v) sum += static_cast<double>(x);
  return {at(0.5),
          at(0.9),
          at(0.99),
          at(0.999),
          static_cast<double>(v.back()) / 1000.0,
          sum / static_cast<double>(v.size()) / 1000.0,
          static_cast<double>(v.front()) / 1000.0};
}
void print_row(const char* name, const Stats& s) {
  std::printf("  %-26s %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f\n", name, s.min, s.median, s.mean, s.p90, s.p99,
              s.p999, s.max);
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

template <class Out>
int run_ping(const Options& o, const char* self) {
  // The pong side: this executable again.
  std::vector<std::string> args = {self,
                                   "--role",
                                   "pong",
                                   "--tag",
                                   o.tag,
                                   "--out",
                                   o.out,
                                   "--wait",
                                   o.wait,
                                   "--qos",
                                   o.qos,
                                   "--net",
                                   o.net,
                                   "--domain",
                                   std::to_string(o.domain),
                                   "--warmup",
                                   std::to_string(o.warmup)};
  if (!o.security.empty()) {
    args.push_back("--security");
    args.push_back(o.security);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) {
    std::perror("posix_spawn");
    return 1;
  }
  int rc = 0;
  {
    const Domain domain(o.domain, config_for(o));
    const Participant p(domain);
    const QosProfile qos = QosProfile::from_name(o.qos);
    Writer<Out> out(p, "trellis_bench/ping", qos);
    Reader<msg::Twist> in(p, "trellis_bench/pong", qos);
    Waiter waiter(p, in.handle(), o.wait == "spin");
    if (!out.wait_for_readers(1, std::chrono::seconds(20)) || !in.wait_for_writers(1, std::chrono::seconds(20))) {
      std::fprintf(stderr, "no pong process matched within 20 s\n");
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let discovery settle both ways

    Sample<Out> ping;
    msg::Twist pong{};
    std::vector<int64_t> rtt, one_way_out, one_way_back, write_call, take_call;
    const size_t n = static_cast<size_t>(o.samples);
    rtt.reserve(n);
    one_way_out.reserve(n);
    one_way_back.reserve(n);
    write_call.reserve(n);
    take_call.reserve(n);
    AllocCount write_allocs, take_allocs;
    int lost = 0;
    int64_t next = now_ns();
    for (int64_t i = 0; i < o.warmup + o.samples; ++i) {
      const bool measured = i >= o.warmup;
      if (o.period_us > 0) {
        next += static_cast<int64_t>(o.period_us) * 1000;
        timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      }
      const int64_t t0 = now_ns();
      make_ping(*ping, i, t0, o);
      {
        AllocScope s;
        out.write(ping);
        if (measured) {
          write_allocs.allocations += s.count().allocations;
          write_allocs.frees += s.count().frees;
        }
      }
      const int64_t t_written = now_ns();
      bool ok = false;
      int64_t t1 = 0, t_take = 0;
      const int64_t deadline = t0 + 1000000000;  // 1 s: counted as lost
      while (now_ns() < deadline) {
        waiter.wait(DDS_MSECS(100));
        const int64_t tt = now_ns();
        AllocScope s;
        const bool got = in.take_latest(pong);
        if (measured) {
          take_allocs.allocations += s.count().allocations;
          take_allocs.frees += s.count().frees;
        }
        if (got && static_cast<int64_t>(pong.linear.x) == i) {
          t1 = now_ns();
          t_take = t1 - tt;
          ok = true;
          break;
        }
      }
      if (!ok) {
        ++lost;
        continue;
      }
      if (measured) {
        rtt.push_back(t1 - t0);
        one_way_out.push_back(static_cast<int64_t>(pong.angular.x) - t0);
        one_way_back.push_back(t1 - static_cast<int64_t>(pong.angular.y));
        write_call.push_back(t_written - t0);
        take_call.push_back(t_take);
      }
    }
    // Stop the pong side.
    if constexpr (std::is_same_v<Out, msg::Joy>) {
      ping->buttons._buffer[0] = -1;
    } else {
      ping->linear.y = -1;
    }
    for (int k = 0; k < 5; ++k) {
      out.write(ping);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

    utsname u{};
    uname(&u);
    std::printf(
        "trellis_dds_latency_bench: %s -> pong process -> geometry_msgs/Twist, loopback %s, QoS %s, "
        "wait %s, %s\n",
        o.out == "joy"
            ? ("sensor_msgs/Joy (" + std::to_string(o.axes) + " axes, " + std::to_string(o.buttons) + " buttons)")
                  .c_str()
            : "geometry_msgs/Twist",
        o.net == "multicast" ? "(multicast discovery)" : "(unicast)", o.qos.c_str(), o.wait.c_str(),
        o.period_us > 0 ? ("one ping every " + std::to_string(o.period_us) + " us").c_str() : "back to back");
    std::printf("machine: %s, %u CPUs, Linux %s; Cyclone DDS %s\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), u.release, DDS_VERSION);
    std::printf("DDS Security: %s\n", o.security.empty() ? "off" : ("on, enclave " + o.security).c_str());
    std::printf("samples: %zu measured after %d warm-up, %d lost\n", rtt.size(), o.warmup, lost);
    if (rtt.empty()) {
      rc = 1;
    } else {
      std::printf("  %-26s %9s %9s %9s %9s %9s %9s %9s   (microseconds)\n", "", "min", "median", "mean", "p90",
                  "p99", "p99.9", "max");
      print_row("round trip", stats_of(rtt));
      print_row("one way, ping -> pong", stats_of(one_way_out));
      print_row("one way, pong -> ping", stats_of(one_way_back));
      print_row("write() call", stats_of(write_call));
      print_row("take_latest() call (hit)", stats_of(take_call));
      std::printf(
          "allocations after warm-up (ping thread): write %llu allocs / %llu frees, take_latest %llu allocs / "
          "%llu frees, over %zu round trips\n",
          (unsigned long long)write_allocs.allocations, (unsigned long long)write_allocs.frees,
          (unsigned long long)take_allocs.allocations, (unsigned long long)take_allocs.frees, rtt.size());
    }
    std::fflush(stdout);
  }
  // Wait for the pong side; kill it if it does not stop.
  for (int k = 0; k < 300; ++k) {
    int status;
    if (waitpid(child, &status, WNOHANG) == child) return rc;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--role")
      o.role = v;
    else if (k == "--tag")
      o.tag = v;
    else if (k == "--out")
      o.out = v;
    else if (k == "--wait")
      o.wait = v;
    else if (k == "--qos")
      o.qos = v;
    else if (k == "--net")
      o.net = v;
    else if (k == "--domain")
      o.domain = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--samples")
      o.samples = std::stoi(v);
    else if (k == "--warmup")
      o.warmup = std::stoi(v);
    else if (k == "--period-us")
      o.period_us = std::stoi(v);
    else if (k == "--axes")
      o.axes = std::stoi(v);
    else if (k == "--buttons")
      o.buttons = std::stoi(v);
    else if (k == "--security")
      o.security = v;
    else {
      std::fprintf(stderr, "unknown option %s (see the header of dds_latency_bench.cpp)\n", k.c_str());
      return 2;
    }
  }
  if ((o.out != "joy" && o.out != "twist") || (o.wait != "waitset" && o.wait != "spin") ||
      (o.net != "loopback" && o.net != "multicast") || o.samples < 1 || o.warmup < 0 || o.axes < 2 ||
      o.buttons < 1) {
    std::fprintf(stderr, "bad option value\n");
    return 2;
  }
  try {
    if (o.role == "pong") return o.out == "joy" ? run_pong<msg::Joy>(o) : run_pong<msg::Twist>(o);
    if (o.tag.empty()) o.tag = unique_discovery_tag("trellis-dds-bench");
    return o.out == "joy" ? run_ping<msg::Joy>(o, argv[0]) : run_ping<msg::Twist>(o, argv[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis_dds_latency_bench: %s\n", e.what());
    return 1;
  }
}
