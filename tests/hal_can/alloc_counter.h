#pragma once
// Counts heap allocations (global operator new is replaced in alloc_counter.cc) so that a test can
// prove a real-time call allocates nothing.

#include <cstddef>

namespace surefoot::testing {

/// Allocations made by the calling thread since it started.
std::size_t AllocationCount();

}  // namespace surefoot::testing
