// A second process for the state-segment test: reads the segment named on the command line for
// the given seconds (and on, up to five times as long, until it has seen 20 new states: a
// loaded machine starves the readers of a fast writer) and checks that every state it copies
// is whole (tests/daemon/counter_state.h) and that states never go back. Prints its counts;
// exit status 0 only if all held, it saw 20 new states and some copies overlapped a write
// (were retried), so that the check was exercised.
//   shm_reader_probe NAME SECONDS

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "daemon/rt_thread.h"
#include "daemon/shm_state.h"
#include "tests/daemon/counter_state.h"

int main(int argc, char** argv) {
  using namespace surefoot::daemon;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s NAME SECONDS\n", argv[0]);
    return 2;
  }
  try {
    const ShmStateReader reader(argv[1]);
    const auto duration = std::chrono::duration<double>(std::atof(argv[2]));
    constexpr std::uint64_t kMinDistinct = 20;
    const auto start = MonotonicNow();
    const auto end = start + std::chrono::duration_cast<std::chrono::nanoseconds>(duration);
    const auto limit = start + 5 * (end - start);
    std::uint64_t reads = 0, retries = 0, torn = 0, backwards = 0, distinct = 0, last = 0;
    DaemonState state;
    for (auto now = start; now < end || (distinct < kMinDistinct && now < limit);
         now = MonotonicNow()) {
      while (!reader.TryRead(&state)) ++retries;
      ++reads;
      if (!testing::IsWhole(state)) {
        ++torn;
        continue;
      }
      if (state.cycle < last) ++backwards;
      if (state.cycle > last) ++distinct;
      last = state.cycle;
    }
    std::printf("reads %llu retries %llu torn %llu backwards %llu distinct %llu\n",
                static_cast<unsigned long long>(reads), static_cast<unsigned long long>(retries),
                static_cast<unsigned long long>(torn),
                static_cast<unsigned long long>(backwards),
                static_cast<unsigned long long>(distinct));
    return torn == 0 && backwards == 0 && distinct >= kMinDistinct && retries > 0 ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "shm_reader_probe: %s\n", error.what());
    return 3;
  }
}
