#pragma once
// A counting global operator new for the no-allocation tests: include it in exactly one source
// file of a test binary. AllocationCount() is the number of allocations so far.

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace surefoot::testing {
inline std::atomic<long> g_allocations{0};
inline long AllocationCount() { return g_allocations.load(); }
}  // namespace surefoot::testing

void* operator new(std::size_t size) {
  surefoot::testing::g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
