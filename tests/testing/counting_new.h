#pragma once
// The no-allocation harness of the real-time tests: a replacement global operator new that counts
// every call, in all threads (g_news) and in the calling thread (t_news, for a test whose helper
// threads may allocate). Include it in exactly one translation unit of a test binary (it defines
// the replaceable allocation functions).
//
// A binary that tests Eigen code defines EIGEN_RUNTIME_NO_MALLOC and builds with assertions on
// (-UNDEBUG), so that an Eigen heap allocation inside Eigen::internal::set_is_malloc_allowed(false)
// aborts and every other allocation is counted (NoAllocationScope below); with NDEBUG that check
// would be silently off.

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(EIGEN_RUNTIME_NO_MALLOC) && defined(NDEBUG)
#error "Eigen's malloc check is an assertion: build this test without NDEBUG (-UNDEBUG)"
#endif

inline std::atomic<long> g_news{0};
inline thread_local long t_news = 0;

// GCC 12 flags free() on memory from operator new once it inlines these replacements; here that
// pairing is the point (both sides are ours), so the warning does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  ++t_news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): memory from the
// library's own nothrow new would otherwise reach the free() above (ASan: alloc-dealloc-mismatch),
// and those allocations would go uncounted.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return ::operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

#ifdef EIGEN_RUNTIME_NO_MALLOC
#include <Eigen/Core>

/// While alive: an Eigen heap allocation aborts, and news() counts every operator new since
/// construction (all threads).
class NoAllocationScope {
 public:
  NoAllocationScope() : start_(g_news.load()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoAllocationScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;
  long news() const { return g_news.load() - start_; }

 private:
  long start_;
};
#endif
