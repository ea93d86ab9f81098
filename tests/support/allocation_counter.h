#pragma once
// Counts heap allocations in a test binary. Linking the `trellis_allocation_counter` object library interposes the
// C allocator (malloc, calloc, realloc: operator new, Eigen, yaml-cpp and SUNDIALS all end there), so a test can
// assert that a stretch of code allocates nothing. A binary that links it has no other allocator interposed.

namespace trellis::testing {

// Counts the allocations made by `work()`.
template <class Work>
long count_allocations(Work&& work);

void start_counting_allocations();
long stop_counting_allocations();  // the number counted since start

template <class Work>
long count_allocations(Work&& work) {
  start_counting_allocations();
  work();
  return stop_counting_allocations();
}

}  // namespace trellis::testing
