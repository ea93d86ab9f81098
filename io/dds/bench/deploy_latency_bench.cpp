// trellis_deploy_latency_bench: joystick-to-velocity-command latency through DDS and the trellis runtime, on
// loopback, between two processes.
//
// The robot process (this one) loads a graph (default graphs/deploy/bench_latency.yaml: dds.remote_stick -> the
// shared controller's tick -> dds.cmd_vel_writer, which sends the stick position on) and steps it with the
// runtime's Simulator. The operator process (this executable again, --role operator) publishes sensor_msgs/Joy
// on rt/trellis_bench/joy, each carrying a sequence code in axes[0], and takes the geometry_msgs/Twist that
// answers it on rt/trellis_bench/cmd_vel. Both sides use CLOCK_MONOTONIC, which all processes of a machine share.
//
//   --tick event (default): the robot sleeps on its stick reader (a DDS waitset on the block's own reader) and
//     steps the graph when a Joy arrives. latency = cmd_vel taken by the operator - Joy written: transport both
//     ways, the wake-up, the take, the graph tick with the controller, the write. This is the number the 0.2 ms
//     median / 1 ms p99 targets are about.
//   --tick periodic [--period-us 10000]: the robot ticks at absolute deadlines as `trellis deploy` does; the
//     operator writes each Joy at a random phase. Reports the end-to-end time (which includes the wait for the
//     next tick, uniform over a period) and the time from the tick's start to the command's arrival.
//
//   trellis_deploy_latency_bench [--samples 20000] [--warmup 500] [--tick event|periodic] [--period-us 10000]
//                                [--graph graphs/deploy/bench_latency.yaml] [--domain 60] [--pace-us 1000]
//                                [--rt-priority N] [--security ENCLAVE]
// --security ENCLAVE: both processes secured with the enclave folder ENCLAVE (the `bench` identity of
// scripts/make-security.sh --bench; the robot side's blocks get it as $TRELLIS_DDS_SECURITY_*, as under
// `trellis launch`).
// --rt-priority N: both processes ask for SCHED_FIFO priority N before they open DDS (so Cyclone's threads
// inherit it), as `trellis deploy --rt-priority N` does; refused: a warning, and the default scheduler.
// Run from the repository root. Loopback only, a discovery tag unique to the run.
#include <dds/version.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "io/dds/blocks/support.h"
#include "io/dds/dds.h"
#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"
#include "runtime/simulator.h"

extern char** environ;

namespace {

using namespace trellis::dds;

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
void sleep_until(int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

struct Options {
  std::string role = "robot";
  std::string tag;
  std::string tick = "event";
  std::string graph = "graphs/deploy/bench_latency.yaml";
  std::string results;
  uint32_t domain = 60;
  int samples = 20000;
  int warmup = 500;
  int period_us = 10000;
  int pace_us = 1000;
  int rt_priority = 0;
  std::string security;  // enclave folder; empty: no DDS Security
};

std::optional<trellis::dds::SecurityFiles> security_of(const Options& o) {
  if (o.security.empty()) return std::nullopt;
  return trellis::dds::enclave_files(o.security);
}

// SCHED_FIFO for this thread and the threads it creates afterwards (Cyclone's included). Returns what happened.
std::string ask_for_fifo(int priority) {
  if (priority <= 0) return "default scheduler";
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) return "SCHED_FIFO " + std::to_string(priority);
  return std::string("default scheduler (SCHED_FIFO refused: ") + std::strerror(errno) + ")";
}

// Sequence codes 1..500 in axes[0] as k / 1000 (exact enough in float32 to round back).
constexpr int kCodes = 500;
int code_of(int64_t i) { return static_cast<int>(i % kCodes) + 1; }
int decode(double u) { return static_cast<int>(std::lround(u * 1000.0)); }

struct Summary {
  double min = 0, median = 0, mean = 0, p90 = 0, p99 = 0, p999 = 0, max = 0;
  size_t n = 0;
};
Summary summarise(std::vector<int64_t> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) { return static_cast<double>(v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))]); };
  double sum = 0;
  for (auto x : v) sum += static_cast<double>(x);
  s.min = static_cast<double>(v.front());
  s.median = at(0.5);
  s.mean = sum / static_cast<double>(v.size());
  s.p90 = at(0.9);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = static_cast<double>(v.back());
  return s;
}
void print_row(const char* name, const Summary& s) {
  std::printf("| %-44s | %6zu | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f |\n", name, s.n, s.min / 1e3,
              s.median / 1e3, s.mean / 1e3, s.p90 / 1e3, s.p99 / 1e3, s.p999 / 1e3, s.max / 1e3);
}

double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = 0;
  f >> l;
  return l;
}
std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

// ---- the operator side ----------------------------------------------------------------------------------------

int run_operator(const Options& o) {
  (void)ask_for_fifo(o.rt_priority);
  const Domain domain(o.domain, loopback_config({.discovery_tag = o.tag, .security = security_of(o)}));
  const Participant p(domain);
  Writer<msg::Joy> joy(p, "trellis_bench/joy", QosProfile::ros_default());
  Reader<msg::Twist> cmd(p, "trellis_bench/cmd_vel", QosProfile::ros_default());
  const dds_entity_t ws = check(dds_create_waitset(p.handle()), "waitset");
  const dds_entity_t rc = check(dds_create_readcondition(cmd.handle(), DDS_ANY_STATE), "read condition");
  check(dds_waitset_attach(ws, rc, 0), "attach");
  if (!joy.wait_for_readers(1, std::chrono::seconds(20)) || !cmd.wait_for_writers(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "operator: no robot matched within 20 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Sample<msg::Joy> j;
  seq_resize(j->axes, 4);
  seq_resize(j->buttons, 12);
  msg::Twist t{};
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> phase(0, o.period_us);
  std::vector<int64_t> J, C;
  std::vector<int> seqs;
  const int total = o.warmup + o.samples;
  J.reserve(static_cast<size_t>(total));
  C.reserve(static_cast<size_t>(total));
  int lost = 0;
  for (int64_t i = 0; i < total; ++i) {
    const int code = code_of(i);
    j->axes._buffer[0] = static_cast<float>(code / 1000.0);
    const int64_t t0 = now_ns();
    joy.write(j);
    bool ok = false;
    int64_t t1 = 0;
    const int64_t deadline = t0 + 500000000;
    while (now_ns() < deadline) {
      dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(50));
      if (cmd.take_latest(t) && decode(t.linear.x) == code) {
        t1 = now_ns();
        ok = true;
        break;
      }
    }
    if (!ok) {
      ++lost;
    } else if (i >= o.warmup) {
      J.push_back(t0);
      C.push_back(t1);
      seqs.push_back(static_cast<int>(i));
    }
    // Pace: event mode a fixed gap; periodic mode a random phase within the next period.
    const int gap_us = o.tick == "periodic" ? o.period_us / 2 + phase(rng) : o.pace_us;
    sleep_until(now_ns() + static_cast<int64_t>(gap_us) * 1000);
  }
  std::ofstream out(o.results);
  out << "lost " << lost << "\n";
  for (size_t k = 0; k < J.size(); ++k) out << seqs[k] << " " << J[k] << " " << C[k] << "\n";
  dds_delete(rc);
  dds_delete(ws);
  return 0;
}

// ---- the robot side -------------------------------------------------------------------------------------------

int run_robot(const Options& o, int argc, char** argv) {
  (void)argc;
  // The operator side: this executable again, started before this process opens DDS.
  const std::string results = "/tmp/trellis_deploy_latency_" + std::to_string(::getpid()) + ".txt";
  std::vector<std::string> args = {argv[0], "--role", "operator", "--tag", o.tag, "--tick", o.tick,
                                   "--domain", std::to_string(o.domain), "--samples", std::to_string(o.samples),
                                   "--warmup", std::to_string(o.warmup), "--period-us", std::to_string(o.period_us),
                                   "--pace-us", std::to_string(o.pace_us), "--results", results,
                                   "--rt-priority", std::to_string(o.rt_priority)};
  if (!o.security.empty()) {
    args.push_back("--security");
    args.push_back(o.security);
  }
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, cargv.data(), environ) != 0) {
    std::perror("posix_spawn");
    return 1;
  }

  const std::string scheduling = ask_for_fifo(o.rt_priority);
  // The graph's DDS blocks find their domain through the environment.
  ::setenv("TRELLIS_DDS_DOMAIN", std::to_string(o.domain).c_str(), 1);
  ::setenv("TRELLIS_DDS_TAG", o.tag.c_str(), 1);
  ::unsetenv("CYCLONEDDS_URI");
  if (const auto files = security_of(o)) {
    trellis::dds::SecurityFiles named = *files;
    for (const char* field : trellis::dds::kSecurityFields)
      ::setenv(trellis::dds::blocks::security_env_name(field).c_str(),
               trellis::dds::security_field(named, field).c_str(), 1);
  }
  std::unique_ptr<trellis::CompiledGraph> graph;
  try {
    graph = trellis::compile_graph(trellis::load_graph(o.graph));
  } catch (const trellis::GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    return 1;
  }
  // Where the stick's output lives, to see which Joy a tick took (periodic mode).
  int stick_offset = -1;
  for (const auto& b : graph->blocks) {
    if (b.name != "stick") continue;
    for (size_t i = 0; i < b.decl.outputs().size(); ++i)
      if (b.decl.outputs()[i].name == "stick") stick_offset = b.out_offset[i];
  }
  trellis::Simulator sim(*graph);
  sim.initialize();
  const dds_entity_t joy_reader = trellis::dds::blocks::find_block_reader("rt/trellis_bench/joy");
  if (joy_reader <= 0 || stick_offset < 0) {
    std::fprintf(stderr, "the graph needs a dds.remote_stick named 'stick' on trellis_bench/joy\n");
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    return 1;
  }
  const auto participant =
      trellis::dds::blocks::shared_participant({o.domain, trellis::dds::blocks::Transport::loopback, o.tag,
                                                security_of(o)});
  const dds_entity_t ws = check(dds_create_waitset(participant->handle()), "waitset");
  const dds_entity_t rc = check(dds_create_readcondition(joy_reader, DDS_ANY_STATE), "read condition");
  check(dds_waitset_attach(ws, rc, 0), "attach");

  std::vector<int64_t> compute;
  compute.reserve(static_cast<size_t>(o.samples + o.warmup) * 2);
  std::map<int, int64_t> tick_of_code;  // periodic: code -> start of the tick that first output it
  std::vector<std::pair<int64_t, int>> ticks;  // (start, code) per tick
  ticks.reserve(2000000);
  int status = 0;
  bool child_done = false;
  const int64_t give_up = now_ns() + 900LL * 1000000000;
  int64_t next = now_ns() + o.period_us * 1000LL;
  while (!child_done && now_ns() < give_up) {
    int64_t start;
    if (o.tick == "event") {
      const dds_return_t n = dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(50));
      start = now_ns();
      if (n <= 0) {
        child_done = waitpid(child, &status, WNOHANG) == child;
        continue;
      }
    } else {
      sleep_until(next);
      start = now_ns();
      next += o.period_us * 1000LL;
      if (start > next) next = start + o.period_us * 1000LL;  // fell behind: skip, as the executor does
    }
    sim.step();
    const int64_t done = now_ns();
    compute.push_back(done - start);
    if (o.tick == "periodic") ticks.emplace_back(start, decode(graph->signals[static_cast<size_t>(stick_offset)]));
    if ((compute.size() & 63) == 0 || o.tick == "periodic") child_done = waitpid(child, &status, WNOHANG) == child;
  }
  if (!child_done) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  sim.terminate();
  dds_delete(rc);
  dds_delete(ws);

  // The operator's samples.
  std::ifstream in(results);
  std::string word;
  int lost = 0;
  in >> word >> lost;
  std::vector<int64_t> e2e, from_tick, wait_for_tick;
  int seq;
  int64_t J, C;
  size_t tick_index = 0;
  while (in >> seq >> J >> C) {
    e2e.push_back(C - J);
    if (o.tick == "periodic") {
      // The first tick that started after the Joy was written and output its code.
      while (tick_index < ticks.size() && ticks[tick_index].first < J) ++tick_index;
      for (size_t k = tick_index; k < ticks.size() && ticks[k].first < C; ++k) {
        if (ticks[k].second == code_of(seq)) {
          from_tick.push_back(C - ticks[k].first);
          wait_for_tick.push_back(ticks[k].first - J);
          break;
        }
      }
    }
  }
  std::remove(results.c_str());

  utsname u{};
  uname(&u);
  std::printf("trellis_deploy_latency_bench: Joy -> %s -> cmd_vel, loopback, ROS 2 default QoS, tick %s%s\n",
              o.graph.c_str(), o.tick.c_str(),
              o.tick == "periodic" ? (" every " + std::to_string(o.period_us) + " us").c_str() : " (on Joy arrival)");
  std::printf("DDS Security: %s\n", o.security.empty() ? "off" : ("on, enclave " + o.security).c_str());
  std::printf("machine: %s, %s %s, Cyclone DDS %s, %s, load average %.2f at the end; %d lost\n\n",
              cpu_model().c_str(), u.sysname, u.release, DDS_VERSION, scheduling.c_str(), load_average(), lost);
  std::printf("| microseconds                                 |      n |      min |   median |     mean |      p90 |      p99 |    p99.9 |      max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  if (o.tick == "event") {
    print_row("Joy written -> cmd_vel taken (through the tick)", summarise(e2e));
  } else {
    print_row("Joy written -> cmd_vel taken (end to end)", summarise(e2e));
    print_row("tick start -> cmd_vel taken", summarise(from_tick));
    print_row("Joy written -> tick start (sampling wait)", summarise(wait_for_tick));
  }
  print_row("graph tick (step) on the robot side", summarise(compute));
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--role") o.role = next();
    else if (a == "--tag") o.tag = next();
    else if (a == "--tick") o.tick = next();
    else if (a == "--graph") o.graph = next();
    else if (a == "--results") o.results = next();
    else if (a == "--domain") o.domain = static_cast<uint32_t>(std::stoul(next()));
    else if (a == "--samples") o.samples = std::stoi(next());
    else if (a == "--warmup") o.warmup = std::stoi(next());
    else if (a == "--period-us") o.period_us = std::stoi(next());
    else if (a == "--pace-us") o.pace_us = std::stoi(next());
    else if (a == "--rt-priority") o.rt_priority = std::stoi(next());
    else if (a == "--security") o.security = next();
    else {
      std::fprintf(stderr, "unknown option %s (see the comment at the top of deploy_latency_bench.cpp)\n", a.c_str());
      return 2;
    }
  }
  if (o.tick != "event" && o.tick != "periodic") {
    std::fprintf(stderr, "--tick is event or periodic\n");
    return 2;
  }
  if (o.tag.empty()) o.tag = unique_discovery_tag("trellis-deploy-bench");
  return o.role == "operator" ? run_operator(o) : run_robot(o, argc, argv);
}
