#pragma once
// Counts heap allocations so that a test can prove a real-time call allocates nothing:
// alloc_counter.cc is the one translation unit of the binary with tests/testing/counting_new.h.

#include <cstddef>

namespace surefoot::testing {

/// Allocations made by the calling thread since it started.
std::size_t AllocationCount();

}  // namespace surefoot::testing
