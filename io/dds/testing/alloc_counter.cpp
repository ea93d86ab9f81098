#include "io/dds/testing/alloc_counter.h"

#include <cerrno>
#include <cstddef>
#include <cstdlib>

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);
void* __libc_memalign(size_t alignment, size_t size);
}

namespace {
// Initial-exec TLS of the executable: reading it never allocates (safe inside malloc).
thread_local bool t_counting = false;
thread_local uint64_t t_allocations = 0;
thread_local uint64_t t_frees = 0;
thread_local bool t_probe = false;

inline void count_alloc() noexcept {
  if (t_counting) ++t_allocations;
}
}  // namespace

extern "C" {
void* malloc(size_t size) noexcept {
  count_alloc();
  t_probe = true;
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) noexcept {
  count_alloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) noexcept {
  count_alloc();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  if (p && t_counting) ++t_frees;
  __libc_free(p);
}
void* memalign(size_t alignment, size_t size) noexcept {
  count_alloc();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  count_alloc();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  count_alloc();
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace trellis::dds::testing {

void set_alloc_counting(bool on) noexcept { t_counting = on; }

AllocCount alloc_count() noexcept { return {t_allocations, t_frees}; }

bool alloc_counter_active() noexcept {
  t_probe = false;
  void* volatile p = std::malloc(16);
  std::free(p);
  return t_probe;
}

}  // namespace trellis::dds::testing
