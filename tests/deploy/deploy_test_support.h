// Shared by the deployment tests: loopback-only DDS settings with this folder's domain ids (100..149) and a
// discovery tag unique to the process, child processes with their own environment, a per-test alarm, and
// readers for signals.csv and metrics.json.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/dds/blocks/support.h"
#include "io/dds/dds.h"
#include "runtime/block.h"
#include "runtime/metrics.h"

extern char** environ;

namespace trellis::deploy_test {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Domain ids of tests/deploy: 100..149 (tests/dds owns 150..199). Each test binary takes its own range:
//   deploy_blocks_test 100..119, deploy_shutdown_test 120..129, deploy_launch_test 130..139, deploy_field_test 140..149.
inline dds::blocks::DomainSettings loopback_settings(std::uint32_t domain_id, const std::string& tag) {
  return {domain_id, dds::blocks::Transport::loopback, tag};
}

inline std::string block_dds_params(std::uint32_t domain_id, const std::string& tag) {
  return "domain_id: " + std::to_string(domain_id) + ", transport: loopback, discovery_tag: '" + tag + "'";
}

template <class F>
bool eventually(F pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(200us);
  }
}

inline double monotonic_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A child process (posix_spawn) with extra environment variables and stdout/stderr to a file; SIGTERM, then SIGKILL,
// when this object goes away.
class Child {
 public:
  Child(const std::string& exe, const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
        const std::string& log_file) {
    std::vector<std::string> envs;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      const std::string key = kv.substr(0, kv.find('='));
      if (!env.count(key)) envs.push_back(kv);
    }
    for (const auto& [k, v] : env) envs.push_back(k + "=" + v);
    std::vector<char*> envp;
    for (auto& s : envs) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (!log_file.empty()) {
      posix_spawn_file_actions_addopen(&fa, 1, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
    }
    if (posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() { stop(2000ms); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  // Waits for the exit up to the timeout; returns the wait status, or -1 if it is still running.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(5ms);
    }
    return status_;
  }
  int stop(std::chrono::milliseconds grace) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    if (wait(grace) != -1) return status_;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    pid_ = -1;
    return status_;
  }
  int status() const { return status_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A number a block reports (Block::report): NaN when absent or not a number.
inline double metric(const Block& b, const std::string& name) {
  MetricsReport r;
  b.report(r);
  const auto* v = r.find(name);
  if (v == nullptr) return std::nan("");
  if (const auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(v)) return *d;
  return std::nan("");
}

// A number from metrics.json (flat object of "name": value); NaN when absent or null.
inline double metric(const std::string& json, const std::string& name) {
  const std::string key = "\"" + name + "\":";
  auto at = json.find(key);
  if (at == std::string::npos) return std::nan("");
  at += key.size();
  while (at < json.size() && json[at] == ' ') ++at;
  if (json.compare(at, 4, "null") == 0) return std::nan("");
  return std::strtod(json.c_str() + at, nullptr);
}

// signals.csv as columns.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
  const std::vector<double>& operator[](const std::string& n) const {
    static const std::vector<double> none;
    const int i = col(n);
    return i < 0 ? none : cols[static_cast<std::size_t>(i)];
  }
  std::size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};
inline Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) c.names.push_back(f);
  c.cols.resize(c.names.size());
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t i = 0;
    for (std::string f; std::getline(r, f, ',') && i < c.cols.size(); ++i) c.cols[i].push_back(std::strtod(f.c_str(), nullptr));
    if (i != c.cols.size()) {  // a torn last row (killed process): drop it
      for (std::size_t k = 0; k < i; ++k) c.cols[k].pop_back();
      break;
    }
  }
  return c;
}

// SIGALRM after `seconds` for every test of the binary (nothing can hang CTest).
class AlarmPerTest : public ::testing::EmptyTestEventListener {
 public:
  explicit AlarmPerTest(unsigned seconds) : seconds_(seconds) {}
  void OnTestStart(const ::testing::TestInfo&) override { ::alarm(seconds_); }
  void OnTestEnd(const ::testing::TestInfo&) override { ::alarm(0); }

 private:
  unsigned seconds_;
};
inline bool install_alarm(unsigned seconds) {
  ::testing::UnitTest::GetInstance()->listeners().Append(new AlarmPerTest(seconds));
  return true;
}

}  // namespace trellis::deploy_test
