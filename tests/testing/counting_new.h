#pragma once
// The no-allocation harness of the real-time tests: a replacement global operator new that counts
// every call (g_news), for binaries built with EIGEN_RUNTIME_NO_MALLOC and assertions on, so that
// an Eigen heap allocation aborts and every other one is counted. Include it in exactly one
// translation unit of a test binary (it defines the replaceable allocation functions).

#include <atomic>
#include <cstdlib>
#include <new>

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test needs EIGEN_RUNTIME_NO_MALLOC"
#endif
#ifdef NDEBUG
#error "this test needs assertions (Eigen's malloc check is an assertion)"
#endif

inline std::atomic<long> g_news{0};

// GCC 12 flags free() on memory from operator new once it inlines these replacements; here that
// pairing is the point (both sides are ours), so the warning does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
