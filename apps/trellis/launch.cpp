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
//   security:                     # optional: DDS Security for every process (docs/security.md), paths
//     identity_ca: keys/public/ca.cert.pem          # relative to this file; the fields every process shares
//     permissions_ca: keys/public/ca.cert.pem
//     governance: keys/enclaves/governance.p7s
//   processes:
//     - {name: sim_robot, graph: ../graphs/deploy/sim_robot.yaml}          # graphs relative to this file
//     - {name: robot, graph: ../graphs/deploy/robot.yaml, args: [--rt-priority, 80], on_exit: stop_all,
//        security: {enclave: keys/enclaves/robot}}  # an SROS2 enclave folder, or the six fields one by one
//     - {name: operator, graph: ../graphs/deploy/operator.yaml, delay: 0.5}
//
// With security, every process gets all six files (a process's own field, else the launch file's, else its
// enclave's), each is checked before any process starts, and they reach the process as $TRELLIS_DDS_SECURITY_*
// (io/dds/blocks/support.h), so that a bad file stops the deployment before anything runs.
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
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "apps/trellis/commands.h"
#include "runtime/diagnostics.h"
#include "runtime/settings_reader.h"
#include "runtime/yaml_util.h"

#ifdef TRELLIS_HAVE_DDS_BLOCKS
#include "io/dds/blocks/support.h"
#include "io/dds/config.h"
#include "io/dds/security.h"
#endif

extern char** environ;

namespace trellis::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<int> launch_signal{0};
extern "C" void on_launch_signal(int sig) { launch_signal.store(sig); }

// A process's DDS Security files by field name (kSecurityFields), resolved paths; empty when security is off.
using SecurityPaths = std::vector<std::pair<std::string, std::string>>;

struct ProcessSpec {
  std::string name;
  std::string graph;  // resolved path
  std::vector<std::string> args;
  bool stop_all_on_exit = false;
  double delay_s = 0.0;
  SecurityPaths security;
  SourceLoc loc;  // of the process's entry, for errors found after reading
};

struct LaunchSpec {
  std::string name;
  int domain_id = 0;
  bool loopback = true;
  std::string tag;
  std::string output;
  double stop_timeout_s = 5.0;
  double duration_s = 0.0;
  bool secured = false;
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

// The launch file's settings, declared like block parameters (runtime/settings_reader.h): kinds, defaults,
// ranges and docs in one place, every error at its file:line:column.
const std::vector<ParamSpec>& launch_settings() {
  static const std::vector<ParamSpec> specs = {
      param::text("name", "", "the deployment's name (default: the file's stem)"),
      param::integer("domain_id", 0, "DDS domain, exported as TRELLIS_DDS_DOMAIN and ROS_DOMAIN_ID")
          .in(Interval::closed(0, 232)),
      param::choice("network", "loopback", {"loopback", "environment"},
                    "loopback: a loopback-only Cyclone configuration; environment: the caller's CYCLONEDDS_URI"),
      param::text("discovery_tag", "auto", "auto: $TRELLIS_DDS_TAG, else a new unique tag; \"\": none; or a fixed tag"),
      param::text("output", "", "each process writes to <output>/<name>/ (default: out/<name>)"),
      param::real("stop_timeout", 5.0, "s", "from SIGTERM to SIGKILL, per process").in(Interval{0.0, 600.0, true, false}),
      param::real("duration", 0.0, "s", "before everything is stopped; 0: until SIGINT/SIGTERM")
          .in(Interval::closed(0.0, 1e7)),
  };
  return specs;
}

const std::vector<ParamSpec>& process_settings() {
  static const std::vector<ParamSpec> specs = {
      param::text("name", "", "the process's name: letters, digits, '_' and '-'").required(),
      param::path("graph", "", "the graph it deploys, relative to the launch file").required(),
      param::choice("on_exit", "continue", {"continue", "stop_all"}, "what its exit does to the others"),
      param::real("delay", 0.0, "s", "wait before it starts").in(Interval::closed(0.0, 3600.0)),
  };
  return specs;
}

// The six files of DDS Security (io/dds/security.h, kSecurityFields: the same names and order; repeated here so
// that a build without DDS still reads the file), as path settings; a process's section also takes `enclave`.
const char* const kSecurityFieldNames[] = {"identity_ca", "identity_certificate", "private_key",
                                           "permissions_ca", "governance", "permissions"};

std::vector<ParamSpec> security_specs(bool with_enclave) {
  std::vector<ParamSpec> specs;
  for (const char* f : kSecurityFieldNames) specs.push_back(param::path(f, "", "DDS Security file (docs/security.md)"));
  if (with_enclave)
    specs.push_back(param::path("enclave", "", "an SROS2 enclave folder: the fields not given, by SROS2's names"));
  return specs;
}
const std::vector<ParamSpec>& shared_security_settings() {
  static const std::vector<ParamSpec> specs = security_specs(false);
  return specs;
}
const std::vector<ParamSpec>& process_security_settings() {
  static const std::vector<ParamSpec> specs = security_specs(true);
  return specs;
}

// SROS2's file names in an enclave folder, by field (the order of kSecurityFieldNames).
const char* const kEnclaveFileNames[] = {"identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem",
                                         "governance.p7s", "permissions.p7s"};

// A process's files: its own field, else the launch file's, else its enclave's. Unset fields are reported.
SecurityPaths resolve_security(const Params* shared, const YAML::Node& own_node, const ProcessSpec& ps,
                               const std::string& path, DiagnosticSink& sink) {
  std::optional<Params> own;
  if (own_node) own = read_settings(own_node, path, process_security_settings(), {}, "a process's security", sink);
  const std::string enclave = own ? own->text("enclave") : std::string();
  const SourceLoc where = own_node ? loc_of(own_node, path) : ps.loc;
  SecurityPaths out;
  for (std::size_t i = 0; i < std::size(kSecurityFieldNames); ++i) {
    const char* f = kSecurityFieldNames[i];
    std::string v = own ? own->text(f) : std::string();
    if (v.empty() && shared != nullptr) v = shared->text(f);
    if (v.empty() && !enclave.empty()) v = (fs::path(enclave) / kEnclaveFileNames[i]).string();
    if (v.empty())
      sink.error(where, "process '" + ps.name + "': security." + f +
                     " is not set (give it in the process's security:, the launch file's security:, or an enclave:)");
    out.emplace_back(f, v);
  }
  return out;
}

bool valid_process_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

ProcessSpec read_process(const YAML::Node& p, const std::string& path, const std::vector<ProcessSpec>& earlier,
                         const Params* shared_security, bool secured, DiagnosticSink& sink) {
  const Params q = read_settings(p, path, process_settings(), {"args", "security"}, "a process", sink);
  ProcessSpec ps;
  ps.loc = loc_of(p, path);
  if (!p.IsMap()) return ps;
  ps.name = q.text("name");
  if (p["name"] && !valid_process_name(ps.name))
    sink.error(loc_of(p["name"], path), "a process name uses letters, digits, '_' and '-', found '" + ps.name + "'");
  for (const auto& other : earlier)
    if (other.name == ps.name) sink.error(loc_of(p["name"], path), "two processes named '" + ps.name + "'");
  ps.graph = q.text("graph");
  ps.stop_all_on_exit = q.text("on_exit") == "stop_all";
  ps.delay_s = q.real("delay");
  if (const YAML::Node args = p["args"]) {
    if (!args.IsSequence()) sink.error(loc_of(args, path), std::string("args is a list of strings, found ") + yaml_type_name(args));
    for (const YAML::Node& a : args) {
      if (a.IsScalar()) ps.args.push_back(a.Scalar());
      else sink.error(loc_of(a, path), "args is a list of strings, found " + std::string(yaml_type_name(a)));
    }
  }
  if (secured) ps.security = resolve_security(shared_security, p["security"], ps, path, sink);
  return ps;
}

// Throws GraphError with every problem of the file, each at its file:line:column.
LaunchSpec read_launch_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw GraphError({path, 0, 0}, "cannot read launch file '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw GraphError({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
  DiagnosticSink sink;
  const Params settings =
      read_settings(root, path, launch_settings(), {"processes", "security"}, "a launch file", sink);
  if (!root.IsMap()) sink.throw_if_any();
  LaunchSpec s;
  s.name = settings.text("name").empty() ? fs::path(path).stem().string() : settings.text("name");
  s.domain_id = static_cast<int>(settings.integer("domain_id"));
  s.loopback = settings.text("network") == "loopback";
  const std::string& tag = settings.text("discovery_tag");
  if (tag == "auto") {
    const char* env = std::getenv("TRELLIS_DDS_TAG");
    s.tag = env != nullptr && *env != '\0' ? env : generated_tag();
  } else {
    s.tag = tag;
  }
  s.output = settings.text("output").empty() ? "out/" + s.name : settings.text("output");
  s.stop_timeout_s = settings.real("stop_timeout");
  s.duration_s = settings.real("duration");
  const YAML::Node procs = root["processes"];
  std::optional<Params> shared_security;
  if (const YAML::Node sec = root["security"])
    shared_security = read_settings(sec, path, shared_security_settings(), {}, "the launch file's security", sink);
  // Security is on for all processes or none: a secured participant never talks to an unsecured one.
  s.secured = shared_security.has_value();
  if (procs && procs.IsSequence())
    for (const YAML::Node& p : procs) s.secured = s.secured || (p.IsMap() && p["security"]);
  if (!procs || !procs.IsSequence() || procs.size() == 0) {
    sink.error(loc_of(procs ? procs : root, path), "'processes' must list at least one process");
  } else {
    for (const YAML::Node& p : procs)
      s.processes.push_back(read_process(p, path, s.processes, shared_security ? &*shared_security : nullptr,
                                         s.secured, sink));
  }
  sink.throw_if_any();
  return s;
}

#ifdef TRELLIS_HAVE_DDS_BLOCKS
// Every process's files checked (io/dds/security.h) before any process starts; throws GraphError with each
// problem at its process.
void check_security(const LaunchSpec& spec) {
  DiagnosticSink sink;
  for (const ProcessSpec& p : spec.processes) {
    if (p.security.empty()) continue;
    dds::SecurityFiles files;
    for (const auto& [field, file] : p.security) dds::security_field(files, field) = file;
    try {
      dds::check_security_files(files);
    } catch (const dds::SecurityError& e) {
      sink.error(p.loc, "process '" + p.name + "': " + e.what());
    }
  }
  sink.throw_if_any();
}
#endif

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
  } catch (const GraphError& e) {
    for (const Diagnostic& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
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
    if (drop(kv, "TRELLIS_DDS_SECURITY_")) continue;  // the launch file decides security, like the domain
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
#ifdef TRELLIS_HAVE_DDS_BLOCKS
  try {
    check_security(spec);
  } catch (const GraphError& e) {
    for (const Diagnostic& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "trellis launch: no process started\n");
    return kInvalidGraph;
  }
#else
  if (spec.secured) {
    std::fprintf(stderr, "trellis: this build has no DDS (TRELLIS_WITH_DDS=OFF): 'security' is unavailable\n");
    return kRunFailed;
  }
#endif

  struct sigaction action {};
  action.sa_handler = on_launch_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const std::string exe = self_exe("trellis");
  std::printf("trellis launch: %s on DDS domain %d, %s%s, output %s/\n", spec.name.c_str(), spec.domain_id,
              spec.loopback ? "loopback only" : "CYCLONEDDS_URI from the environment",
              spec.loopback ? (", discovery tag " + spec.tag).c_str() : "", spec.output.c_str());
  if (spec.secured) std::printf("trellis launch: DDS Security on (every process has its own identity)\n");
  std::fflush(stdout);

  std::vector<Running> running(spec.processes.size());
  pid_t group = 0;
  bool stop_all = false;
  std::string why = "";
  const auto start = Clock::now();
  for (std::size_t i = 0; i < spec.processes.size() && !stop_all; ++i) {
    const ProcessSpec& p = spec.processes[i];
    running[i].spec = &p;
    // A start delay ends early at a signal or when the deployment's duration is reached (nothing more starts).
    const auto end_of_run = start + std::chrono::duration<double>(spec.duration_s > 0 ? spec.duration_s : 1e9);
    if (p.delay_s > 0) {
      const auto until = std::min(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(p.delay_s)),
                                  std::chrono::time_point_cast<Clock::duration>(end_of_run));
      while (Clock::now() < until && launch_signal.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (launch_signal.load() != 0 || Clock::now() >= end_of_run) break;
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
    // The process's environment: the deployment's, with its own security files.
    std::vector<std::string> process_env = env;
#ifdef TRELLIS_HAVE_DDS_BLOCKS
    for (const auto& [field, file] : p.security) process_env.push_back(dds::blocks::security_env_name(field) + "=" + file);
#endif
    std::vector<char*> envp;
    for (auto& kv : process_env) envp.push_back(kv.data());
    envp.push_back(nullptr);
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
