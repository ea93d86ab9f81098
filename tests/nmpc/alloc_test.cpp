// The real-time contract: after construction, Solver::solve() performs no heap allocation, on every path (SQP with
// active obstacle constraints and line search, RTI, fallbacks on invalid input, iteration cap and timeout).
// This binary replaces the global operator new/delete and interposes malloc/calloc/realloc/free (glibc: forwarding
// to __libc_*), and counts calls inside a window around the solves. Eigen allocates through malloc, so both paths
// are watched.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <limits>
#include <new>

#include "blocks/controller/nmpc/solver.h"
#include "runtime/compiled_graph.h"
#include "runtime/metrics.h"
#include "runtime/simulator.h"
#include "tests/nmpc/sim.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
bool g_counting = false;
long g_mallocs = 0;  // malloc/calloc/realloc/memalign calls while counting
long g_news = 0;     // operator new calls while counting
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  if (g_counting) ++g_mallocs;
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  if (g_counting) ++g_mallocs;
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_mallocs;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  if (g_counting) ++g_mallocs;
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  if (g_counting) ++g_mallocs;
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  if (g_counting) ++g_mallocs;
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  if (g_counting) ++g_news;
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (g_counting) ++g_news;
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (g_counting) ++g_news;
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace trellis::nmpc {
namespace {

struct Window {
  Window() {
    g_mallocs = g_news = 0;
    g_counting = true;
  }
  ~Window() { g_counting = false; }
};

TEST(NmpcAllocations, CountingWorks) {
  long mallocs = 0, news = 0;
  {
    Window w;
    int* p = new int(3);
    delete p;
    void* q = std::malloc(16);
    std::free(q);
    Eigen::VectorXd v(100);
    v.setZero();
    mallocs = g_mallocs;
    news = g_news;
  }
  EXPECT_EQ(news, 1);
  EXPECT_GE(mallocs, 2);  // std::malloc and Eigen's vector
  // And allocations made inside the library (Eigen workspace of a constructor) are seen too.
  {
    Window w;
    const Params p;
    CondensedOcp ocp(p);
    mallocs = g_mallocs;
  }
  EXPECT_GT(mallocs, 10);
}

void closed_loop(Solver& solver, const Params& p, int ticks, long& mallocs, long& news) {
  const sim::Serpentine path(2, 12.0, 2.7, 0.7);
  const std::vector<sim::Obstacle> obstacles = {
      {{5.0, 0.35}, {0.0, 0.0}}, {{13.0, 1.0}, {0.0, 0.0}}, {{2.0, 2.4}, {0.3, 0.0}}, {{20.0, -0.3}, {-0.4, 0.0}}};
  Problem pb;  // constructed outside the window
  Eigen::Vector3d x(0.0, 0.2, 0.0);
  Eigen::Vector2d u(0.0, 0.0);
  int with_rows = 0, multi_iteration = 0;
  {
    Window w;
    for (int k = 0; k < ticks; ++k) {
      sim::fill_problem(p, path, k * p.sample_time, x, u, obstacles, pb);
      const Result r = solver.solve(pb);
      with_rows += r.num_constraints > 0;
      multi_iteration += r.sqp_iterations > 1;
      u = r.u0;
      x = sim::plant_step(x, u, p.sample_time);
    }
    mallocs = g_mallocs;
    news = g_news;
  }
  EXPECT_GT(with_rows, 20);
  if (p.mode == Mode::kSqp) {
    EXPECT_GT(multi_iteration, 20);
  }
}

TEST(NmpcAllocations, SqpWithObstaclesAllocatesNothingFromTheFirstSolveOn) {
  Params p;
  p.time_budget = std::numeric_limits<double>::infinity();
  p.max_obstacles = 4;
  Solver solver(p);
  long mallocs = -1, news = -1;
  closed_loop(solver, p, 400, mallocs, news);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(news, 0);
}

TEST(NmpcAllocations, RtiAllocatesNothing) {
  Params p;
  p.mode = Mode::kRti;
  p.time_budget = std::numeric_limits<double>::infinity();
  p.max_obstacles = 4;
  Solver solver(p);
  long mallocs = -1, news = -1;
  closed_loop(solver, p, 300, mallocs, news);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(news, 0);
}

TEST(NmpcAllocations, FallbackPathsAllocateNothing) {
  Params p;
  p.time_budget = std::numeric_limits<double>::infinity();
  p.max_obstacles = 2;
  Solver solver(p);
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 30.0);
  const std::vector<sim::Obstacle> obstacles = {{{4.0, 0.3}, {0.0, 0.0}}};
  Problem pb;
  Eigen::Vector3d x(0.0, 0.0, 0.0);
  Eigen::Vector2d u(0.0, 0.0);
  long mallocs = 0, news = 0;
  int fallbacks = 0;
  auto run = [&](int ticks, int corrupt) {
    Window w;
    for (int k = 0; k < ticks; ++k) {
      sim::fill_problem(p, line, k * p.sample_time, x, u, obstacles, pb);
      if (corrupt == 1) pb.x_ref[5](0) = std::numeric_limits<double>::quiet_NaN();
      if (corrupt == 2) pb.x0(0) = std::numeric_limits<double>::infinity();
      if (corrupt == 3) pb.num_obstacles = 99;
      const Result r = solver.solve(pb);
      fallbacks += r.fallback != Fallback::kNone;
      u = r.u0;
      if (corrupt != 2) x = sim::plant_step(x, u, p.sample_time);
    }
    mallocs += g_mallocs;
    news += g_news;
  };
  run(10, 0);
  run(3, 1);  // shifted
  run(2, 2);  // stop
  run(5, 0);
  run(2, 3);
  ASSERT_TRUE(solver.set_max_sqp_iterations(0));  // outside any window: validate() builds strings
  run(3, 0);
  ASSERT_TRUE(solver.set_max_sqp_iterations(10));
  ASSERT_TRUE(solver.set_time_budget(0.0));
  run(3, 0);
  EXPECT_GE(fallbacks, 13);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(news, 0);
}

// The runtime block in a graph: the example shared controller with the NMPC shared controller swapped in (the
// operator's stop from 8 s to 16 s, then the cone dead ahead: obstacle rows in the QPs from about 32 s, where the
// robot stops at the safe circle), 5000 ticks of the simulator, the block's output() hook at every one of them.
// The compiler, initialize() and tick 0 are outside the window (they size the solver's workspace and the timing
// buffers).
TEST(NmpcAllocations, TheNmpcBlockInAGraphAllocatesNothingPerTick) {
  std::ifstream in("graphs/examples/shared_control_line.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "../subsystems/shared_controller.yaml";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "../subsystems/nmpc_shared_controller.yaml");
  for (const char* solver : {"solver.method=adams", "solver.type=rk4"}) {
    LoadOptions o;
    o.sets = {solver, "controller/tracker/nmpc.enforce_time_budget=false"};
    auto graph = compile_graph(load_graph_text(yaml, "swap.yaml", "graphs/examples", o));
    Simulator sim(*graph);
    sim.initialize();
    sim.step();
    int ticks = 0;
    long mallocs = -1, news = -1;
    {
      Window w;
      for (; ticks < 5000 && sim.step(); ++ticks) {
      }
      mallocs = g_mallocs;
      news = g_news;
    }
    EXPECT_EQ(ticks, 5000) << solver;
    EXPECT_EQ(mallocs, 0) << solver;
    EXPECT_EQ(news, 0) << solver;
    MetricsReport m;
    for (const CompiledBlock& b : graph->blocks) b.block->report(m);
    const auto* rows = m.find("nmpc_calls_with_obstacle_rows");
    ASSERT_NE(rows, nullptr);
    EXPECT_GT(std::get<std::int64_t>(*rows), 1000) << solver;  // the constrained QPs were in the window
  }
}

}  // namespace
}  // namespace trellis::nmpc
