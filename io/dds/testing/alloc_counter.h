// Counts heap allocations made by the calling thread, to check that the hot paths allocate nothing.
//
// Link alloc_counter.cpp into an executable (not a library used by others): it replaces malloc, calloc, realloc,
// free, posix_memalign, aligned_alloc and memalign with counting wrappers around glibc's __libc_* functions, for
// the whole process (Cyclone's libddsc and libstdc++'s operator new included). Counting is per thread and off
// unless a thread turns it on, so the cost elsewhere is one thread-local test.
#pragma once

#include <cstdint>

namespace trellis::dds::testing {

struct AllocCount {
  uint64_t allocations = 0;  // malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign calls
  uint64_t frees = 0;        // free calls with a non-null pointer
};

// Turns counting on or off for the calling thread (counts are kept).
void set_alloc_counting(bool on) noexcept;
// The calling thread's counts so far.
AllocCount alloc_count() noexcept;
// True if this executable's malloc is the counting one (i.e. alloc_counter.cpp is linked in and interposes).
bool alloc_counter_active() noexcept;

// Counts the allocations of the calling thread between construction and count().
class AllocScope {
 public:
  AllocScope() noexcept : start_(alloc_count()) { set_alloc_counting(true); }
  ~AllocScope() { set_alloc_counting(false); }
  AllocScope(const AllocScope&) = delete;
  AllocScope& operator=(const AllocScope&) = delete;
  AllocCount count() const noexcept {
    const AllocCount now = alloc_count();
    return {now.allocations - start_.allocations, now.frees - start_.frees};
  }

 private:
  AllocCount start_;
};

}  // namespace trellis::dds::testing
