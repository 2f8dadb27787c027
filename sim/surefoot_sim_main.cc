// surefoot-sim: headless scenario runs (sim/scenario_runner.h). SIGINT (Ctrl-C) and SIGTERM end a
// run cleanly: the runner stops at the next control cycle and writes what was recorded.

#include <atomic>
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "sim/scenario_runner.h"

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnSignal(int /*signal*/) { g_stop.store(true, std::memory_order_relaxed); }

}  // namespace

int main(int argc, char** argv) {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return surefoot::sim::RunCommandLine(args, std::cout, std::cerr, &g_stop);
}
