#include "tests/hal_can/alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
// Per thread, so that a helper thread of the test (a fake motor bus) does not count.
thread_local std::size_t t_allocations = 0;
}

namespace surefoot::testing {
std::size_t AllocationCount() { return t_allocations; }
}  // namespace surefoot::testing

void* operator new(std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
