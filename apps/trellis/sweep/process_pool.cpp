#include "apps/trellis/sweep/process_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace trellis::sweep {
namespace {

using Clock = std::chrono::steady_clock;

struct Worker {
  std::int64_t k = 0;
  pid_t pid = -1;
  int fd = -1;  // read end of the row pipe
  std::string row;
  Clock::time_point start;
  bool timed_out = false;
};

// Writes all of `bytes` to `fd` (in the child).
void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);
    done += static_cast<std::size_t>(n);
  }
}

Worker start(const PoolTasks& tasks, std::int64_t k) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: default signal handling (the parent decides when runs stop), the row down the pipe, and
    // _exit, so that nothing of the parent's (atexit handlers, stdio buffers, MPI) runs twice.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::close(fds[0]);
    write_all(fds[1], tasks.run(k));
    _exit(0);
  }
  ::close(fds[1]);
  return Worker{k, pid, fds[0], "", Clock::now(), false};
}

std::string describe_end(int status) {
  if (WIFSIGNALED(status)) {
    return "the run's process was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "the run's process exited with status " + std::to_string(WEXITSTATUS(status)) + " without a result";
}

// Reaps the worker and reports its row (or its failure).
void finish(const PoolTasks& tasks, Worker& w, double timeout_s) {
  ::close(w.fd);
  int status = 0;
  while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
  }
  const double wall = std::chrono::duration<double>(Clock::now() - w.start).count();
  const bool whole = WIFEXITED(status) && WEXITSTATUS(status) == 0 && !w.row.empty() && w.row.back() == '\n';
  if (whole) {
    tasks.finished(w.k, w.row);
  } else if (w.timed_out) {
    tasks.finished(w.k, tasks.failed(w.k, "timed out: still running after " + std::to_string(timeout_s) + " s of wall time (run_timeout)", wall));
  } else {
    tasks.finished(w.k, tasks.failed(w.k, describe_end(status), wall));
  }
}

void kill_all(std::vector<Worker>& workers) {
  for (Worker& w : workers) {
    ::kill(w.pid, SIGKILL);
    ::close(w.fd);
    while (::waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  workers.clear();
}

bool run_workers(const PoolTasks& tasks, const PoolOptions& options, std::vector<Worker>& workers) {
  bool handed_out = false;
  while (true) {
    if (options.interrupt != nullptr && options.interrupt->load() != 0) {
      kill_all(workers);
      return false;
    }
    while (!handed_out && static_cast<int>(workers.size()) < options.jobs) {
      const auto k = tasks.next();
      if (!k) handed_out = true;
      else workers.push_back(start(tasks, *k));
    }
    if (workers.empty()) return true;
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 50);
    if (ready < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    for (std::size_t i = workers.size(); i-- > 0;) {
      Worker& w = workers[i];
      bool ended = false;
      if (ready > 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buffer[65536];
        const ssize_t n = ::read(w.fd, buffer, sizeof buffer);
        if (n > 0) w.row.append(buffer, static_cast<std::size_t>(n));
        else if (n == 0 || errno != EINTR) ended = true;
      }
      if (!ended && std::chrono::duration<double>(Clock::now() - w.start).count() > options.run_timeout_s) {
        ::kill(w.pid, SIGKILL);
        w.timed_out = true;
        ended = true;
      }
      if (ended) {
        finish(tasks, w, options.run_timeout_s);
        workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
    if (tasks.idle) tasks.idle();
  }
}

}  // namespace

bool run_pool(const PoolTasks& tasks, const PoolOptions& options) {
  std::vector<Worker> workers;
  try {
    return run_workers(tasks, options, workers);
  } catch (...) {
    kill_all(workers);  // no orphaned runs when recording a row fails
    throw;
  }
}

}  // namespace trellis::sweep
