// The controller blocks allocate nothing while ticks run: the example graph (unicycle, stick, scripted operator,
// obstacle and the whole shared controller) with a stop and a CBF avoidance, under CVODE. This binary interposes
// the C allocator, as tests/runtime/test_allocations.cpp does, and counts calls while ticks run.

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
bool counting = false;
long allocations = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  if (counting) ++allocations;
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  if (counting) ++allocations;
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

namespace trellis {
namespace {

long allocations_in(const std::string& solver) {
  LoadOptions o;
  o.sets = {solver};
  auto graph = compile_graph(load_graph("graphs/examples/shared_control_line.yaml", o));
  Simulator sim(*graph);
  sim.initialize();
  sim.step();
  allocations = 0;
  counting = true;
  int ticks = 0;
  for (; ticks < 7000 && sim.step(); ++ticks) {
  }
  counting = false;
  EXPECT_EQ(ticks, 7000);  // through the stop (8-16 s) and the avoidance (from about 27 s)
  return allocations;
}

// CVODE Adams (the example's solver) and RK4. (CVODE BDF allocates 3 times per solver reset inside the runtime's
// integrator, whatever the blocks: reported, not a block matter.)
TEST(ControllerAllocations, TheSharedControlExampleRunsWithoutAllocating) {
  EXPECT_EQ(allocations_in("solver.method=adams"), 0);
  EXPECT_EQ(allocations_in("solver.type=rk4"), 0);
}

}  // namespace
}  // namespace trellis
