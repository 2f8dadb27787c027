#include "tests/hal_can/alloc_counter.h"

#include "tests/testing/counting_new.h"

namespace surefoot::testing {
// Per thread, so that a helper thread of the test (a fake motor bus) does not count.
std::size_t AllocationCount() { return static_cast<std::size_t>(t_news); }
}  // namespace surefoot::testing
