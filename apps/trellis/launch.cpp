// trellis launch FILE: starts the processes of a deployment (each a `trellis deploy GRAPH`) with one DDS domain
// and one discovery configuration, forwards SIGINT/SIGTERM, stops them in reverse start order (SIGTERM, then
// SIGKILL after a timeout), and reports how each one ended. docs/deploy.md, "The launcher".
//
//   name: field_on_loopback
//   domain_id: 42                 # exported as TRELLIS_DDS_DOMAIN and ROS_DOMAIN_ID
//   network: loopback             # loopback: CYCLONEDDS_URI = loopback-only configuration (127.0.0.1, lo) with
//                                 # the tag; environment: the caller's CYCLONEDDS_URI is passed on unchanged
//   discovery_tag: auto           # auto: $TRELLIS_DDS_TAG, else a new unique tag; "": none; or a fixed tag
//   output: out/field             # each process writes to <output>/<name>/ (relative to the current directory)
//   stop_timeout: 5               # s from SIGTERM to SIGKILL, per process
//   duration: 0                   # s before everything is stopped; 0: until SIGINT/SIGTERM
//   processes:
//     - {name: sim_robot, graph: ../graphs/deploy/sim_robot.yaml}          # graphs relative to this file
//     - {name: robot, graph: ../graphs/deploy/robot.yaml, args: [--rt-priority, 80], on_exit: stop_all}
//     - {name: operator, graph: ../graphs/deploy/operator.yaml, delay: 0.5}
//
// The launcher itself never opens DDS (a process that uses Cyclone must not fork); children are spawned fresh
// with posix_spawn, in a process group of their own so that a terminal's Ctrl-C reaches only the launcher, which
// then stops them in order (the robot's zero command still reaches the simulated robot).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "apps/trellis/commands.h"

#ifdef TRELLIS_HAVE_DDS_BLOCKS
#include "io/dds/config.h"
#endif

extern char** environ;

namespace trellis::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<int> launch_signal{0};
extern "C" void on_launch_signal(int sig) { launch_signal.store(sig); }

struct ProcessSpec {
  std::string name;
  std::string graph;  // resolved path
  std::vector<std::string> args;
  bool stop_all_on_exit = false;
  double delay_s = 0.0;
};

struct LaunchSpec {
  std::string name;
  int domain_id = 0;
  bool loopback = true;
  std::string tag;
  std::string output;
  double stop_timeout_s = 5.0;
  double duration_s = 0.0;
  std::vector<ProcessSpec> processes;
};

struct Running {
  const ProcessSpec* spec = nullptr;
  pid_t pid = -1;
  bool exited = false;
  int status = 0;
  bool stopped_by_us = false;   // we sent SIGTERM
  bool killed_by_us = false;    // we had to send SIGKILL
};

std::string generated_tag() {
  std::random_device rd;
  char buf[64];
  std::snprintf(buf, sizeof buf, "trellis-launch-%ld-%08x", static_cast<long>(::getpid()), rd());
  return buf;
}

// Throws std::runtime_error with file:line: what.
LaunchSpec read_launch_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  auto where = [&](const YAML::Node& n) { return path + ":" + std::to_string(n.Mark().line + 1) + ": "; };
  if (!root.IsMap()) throw std::runtime_error(path + ": a launch file is a map with 'processes'");
  static const char* keys[] = {"name", "domain_id", "network", "discovery_tag", "output", "stop_timeout", "duration",
                               "processes"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find_if(std::begin(keys), std::end(keys), [&](const char* a) { return k == a; }) == std::end(keys))
      throw std::runtime_error(where(it->first) + "unknown key '" + k +
                               "' (expected name, domain_id, network, discovery_tag, output, stop_timeout, duration, "
                               "processes)");
  }
  LaunchSpec s;
  const fs::path dir = fs::path(path).parent_path();
  s.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  try {
    if (root["domain_id"]) s.domain_id = root["domain_id"].as<int>();
    if (root["stop_timeout"]) s.stop_timeout_s = root["stop_timeout"].as<double>();
    if (root["duration"]) s.duration_s = root["duration"].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": expected a number");
  }
  if (s.domain_id < 0 || s.domain_id > 232) throw std::runtime_error(where(root["domain_id"]) + "domain_id must be in [0, 232]");
  if (s.stop_timeout_s <= 0) throw std::runtime_error(where(root["stop_timeout"]) + "stop_timeout must be > 0");
  const std::string network = root["network"] ? root["network"].as<std::string>() : "loopback";
  if (network != "loopback" && network != "environment")
    throw std::runtime_error(where(root["network"]) + "network is 'loopback' or 'environment', found '" + network + "'");
  s.loopback = network == "loopback";
  const std::string tag = root["discovery_tag"] ? root["discovery_tag"].as<std::string>() : "auto";
  if (tag == "auto") {
    const char* env = std::getenv("TRELLIS_DDS_TAG");
    s.tag = env != nullptr && *env != '\0' ? env : generated_tag();
  } else {
    s.tag = tag;
  }
  s.output = root["output"] ? root["output"].as<std::string>() : "out/" + s.name;
  const YAML::Node procs = root["processes"];
  if (!procs || !procs.IsSequence() || procs.size() == 0)
    throw std::runtime_error(path + ": 'processes' must list at least one process");
  for (const YAML::Node& p : procs) {
    if (!p.IsMap() || !p["name"] || !p["graph"])
      throw std::runtime_error(where(p) + "a process needs 'name' and 'graph'");
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (k != "name" && k != "graph" && k != "args" && k != "on_exit" && k != "delay")
        throw std::runtime_error(where(it->first) + "unknown key '" + k +
                                 "' in a process (expected name, graph, args, on_exit, delay)");
    }
    ProcessSpec ps;
    ps.name = p["name"].as<std::string>();
    for (char c : ps.name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
        throw std::runtime_error(where(p["name"]) + "a process name uses letters, digits, '_' and '-'");
    for (const auto& other : s.processes)
      if (other.name == ps.name) throw std::runtime_error(where(p["name"]) + "two processes named '" + ps.name + "'");
    const fs::path g = p["graph"].as<std::string>();
    ps.graph = (g.is_absolute() ? g : dir / g).lexically_normal().string();
    if (p["args"]) {
      if (!p["args"].IsSequence()) throw std::runtime_error(where(p["args"]) + "args is a list of strings");
      for (const YAML::Node& a : p["args"]) ps.args.push_back(a.as<std::string>());
    }
    if (p["on_exit"]) {
      const std::string e = p["on_exit"].as<std::string>();
      if (e != "continue" && e != "stop_all")
        throw std::runtime_error(where(p["on_exit"]) + "on_exit is 'continue' or 'stop_all'");
      ps.stop_all_on_exit = e == "stop_all";
    }
    if (p["delay"]) ps.delay_s = p["delay"].as<double>();
    s.processes.push_back(std::move(ps));
  }
  return s;
}

std::string describe_status(const Running& r) {
  if (!r.exited) return "still running";
  std::string s;
  if (WIFEXITED(r.status)) {
    s = "exited with status " + std::to_string(WEXITSTATUS(r.status));
  } else if (WIFSIGNALED(r.status)) {
    const int sig = WTERMSIG(r.status);
    s = "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  } else {
    s = "ended (wait status " + std::to_string(r.status) + ")";
  }
  if (r.killed_by_us) s += ", after the stop timeout";
  else if (r.stopped_by_us) s += ", stopped by the launcher";
  return s;
}

bool reap(Running& r) {
  if (r.exited || r.pid <= 0) return r.exited;
  int status = 0;
  if (::waitpid(r.pid, &status, WNOHANG) == r.pid) {
    r.exited = true;
    r.status = status;
  }
  return r.exited;
}

void stop_process(Running& r, double timeout_s) {
  if (reap(r) || r.pid <= 0) return;
  r.stopped_by_us = true;
  ::kill(r.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    if (reap(r)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.killed_by_us = true;
  ::kill(r.pid, SIGKILL);
  int status = 0;
  ::waitpid(r.pid, &status, 0);
  r.exited = true;
  r.status = status;
}

std::string self_exe(const char* fallback) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(fallback) : p.string();
}

}  // namespace

int launch_command(const Options& o) {
  if (o.positional.size() != 1) {
    std::fprintf(stderr, "trellis: launch expects one launch file\n");
    return kUsage;
  }
  LaunchSpec spec;
  try {
    spec = read_launch_file(o.positional[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kInvalidGraph;
  }
  if (!o.output.empty()) spec.output = o.output;
  if (o.duration_s >= 0) spec.duration_s = o.duration_s;

  // The children's environment: the caller's, with the domain and the DDS configuration.
  std::vector<std::string> env;
  auto drop = [](const std::string& kv, const char* key) {
    return kv.rfind(std::string(key) + "=", 0) == 0;
  };
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv = *e;
    if (drop(kv, "TRELLIS_DDS_DOMAIN") || drop(kv, "ROS_DOMAIN_ID") || drop(kv, "TRELLIS_DDS_TAG")) continue;
    if (spec.loopback && drop(kv, "CYCLONEDDS_URI")) continue;
    env.push_back(kv);
  }
  env.push_back("TRELLIS_DDS_DOMAIN=" + std::to_string(spec.domain_id));
  env.push_back("ROS_DOMAIN_ID=" + std::to_string(spec.domain_id));
  if (spec.loopback) {
#ifdef TRELLIS_HAVE_DDS_BLOCKS
    env.push_back("TRELLIS_DDS_TAG=" + spec.tag);
    env.push_back("CYCLONEDDS_URI=" + dds::loopback_config({.discovery_tag = spec.tag}));
#else
    std::fprintf(stderr, "trellis: this build has no DDS (TRELLIS_WITH_DDS=OFF): 'network: loopback' is unavailable\n");
    return kRunFailed;
#endif
  }
  std::vector<char*> envp;
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);

  struct sigaction action {};
  action.sa_handler = on_launch_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const std::string exe = self_exe("trellis");
  std::printf("trellis launch: %s on DDS domain %d, %s%s, output %s/\n", spec.name.c_str(), spec.domain_id,
              spec.loopback ? "loopback only" : "CYCLONEDDS_URI from the environment",
              spec.loopback ? (", discovery tag " + spec.tag).c_str() : "", spec.output.c_str());
  std::fflush(stdout);

  std::vector<Running> running(spec.processes.size());
  pid_t group = 0;
  bool stop_all = false;
  std::string why = "";
  const auto start = Clock::now();
  for (std::size_t i = 0; i < spec.processes.size() && !stop_all; ++i) {
    const ProcessSpec& p = spec.processes[i];
    running[i].spec = &p;
    if (p.delay_s > 0) {
      const auto until = Clock::now() + std::chrono::duration<double>(p.delay_s);
      while (Clock::now() < until && launch_signal.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (launch_signal.load() != 0) break;
    const fs::path dir = fs::path(spec.output) / p.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string log = (dir / "console.log").string();
    std::vector<std::string> args = {exe, "deploy", p.graph, "-o", dir.string()};
    args.insert(args.end(), p.args.begin(), p.args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setpgroup(&attr, group);  // 0 for the first: a new group; the others join it
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
      std::fprintf(stderr, "trellis launch: cannot start %s: %s\n", p.name.c_str(), std::strerror(rc));
      stop_all = true;
      why = "a process could not be started";
      break;
    }
    if (group == 0) group = pid;
    running[i].pid = pid;
    std::printf("trellis launch: %s pid %ld group %ld: %s -> %s/ (console.log)\n", p.name.c_str(),
                static_cast<long>(pid), static_cast<long>(group), p.graph.c_str(), dir.string().c_str());
    std::fflush(stdout);
  }

  // Supervise: until a signal, the duration, or a stop_all process exits.
  while (!stop_all) {
    if (const int sig = launch_signal.load(); sig != 0) {
      why = std::string("received ") + strsignal(sig);
      break;
    }
    if (spec.duration_s > 0 && Clock::now() - start >= std::chrono::duration<double>(spec.duration_s)) {
      why = "duration reached";
      break;
    }
    bool all_done = true;
    for (Running& r : running) {
      if (r.pid <= 0 || r.exited) continue;
      if (reap(r)) {
        std::printf("trellis launch: %s %s\n", r.spec->name.c_str(), describe_status(r).c_str());
        std::fflush(stdout);
        if (r.spec->stop_all_on_exit) {
          stop_all = true;
          why = r.spec->name + " exited";
        }
      } else {
        all_done = false;
      }
    }
    if (all_done) {
      why = "every process exited";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  std::printf("trellis launch: stopping (%s)\n", why.c_str());
  std::fflush(stdout);
  for (auto it = running.rbegin(); it != running.rend(); ++it) stop_process(*it, spec.stop_timeout_s);

  bool ok = true;
  for (const Running& r : running) {
    if (r.spec == nullptr) continue;
    if (r.pid <= 0) {
      std::printf("trellis launch: %s not started\n", r.spec->name.c_str());
      ok = false;
      continue;
    }
    std::printf("trellis launch: %s %s\n", r.spec->name.c_str(), describe_status(r).c_str());
    ok = ok && WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0;
  }
  std::fflush(stdout);
  return ok ? kOk : kRunFailed;
}

}  // namespace trellis::cli
