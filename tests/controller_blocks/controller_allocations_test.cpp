// The controller blocks allocate nothing while ticks run: the example graph (unicycle, stick, scripted operator,
// obstacle and the whole shared controller) with a stop and a CBF avoidance, under CVODE. This binary interposes
// the C allocator, as tests/runtime/allocations_test.cpp does, and counts calls while ticks run.

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "runtime/compiled_graph.h"
#include "tests/support/allocation_counter.h"
#include "runtime/simulator.h"


namespace trellis {
namespace {

long allocations_in(const std::string& solver) {
  LoadOptions o;
  o.sets = {solver};
  auto graph = compile_graph(load_graph("graphs/examples/shared_control_line.yaml", o));
  Simulator sim(*graph);
  sim.initialize();
  sim.step();
  int ticks = 0;
  const long allocations = testing::count_allocations([&] {
    for (; ticks < 7000 && sim.step(); ++ticks) {
    }
  });
  EXPECT_EQ(ticks, 7000);  // through the stop (8-16 s) and the avoidance (from about 27 s)
  return allocations;
}

// CVODE Adams (the example's solver), ERK and RK4. (CVODE BDF allocates 3 times per solver reset inside the
// runtime's integrator, whatever the blocks: reported, not a block matter.)
TEST(ControllerAllocations, TheSharedControlExampleRunsWithoutAllocating) {
  EXPECT_EQ(allocations_in("solver.method=adams"), 0);
  EXPECT_EQ(allocations_in("solver.type=erk"), 0);
  EXPECT_EQ(allocations_in("solver.type=rk4"), 0);
}

}  // namespace
}  // namespace trellis
