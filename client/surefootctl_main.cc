// surefootctl: see client/surefootctl.h and `surefootctl --help`.

#include <signal.h>

#include <atomic>
#include <iostream>

#include "client/surefootctl.h"

namespace {

std::atomic<bool> interrupted{false};

void OnSignal(int /*signal*/) { interrupted.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using surefoot::client::Options;
  Options options;
  try {
    options = surefoot::client::ParseArguments(argc, argv);
  } catch (const surefoot::client::UsageError& error) {
    std::cerr << "surefootctl: " << error.what() << "\n(surefootctl --help for usage)\n";
    return surefoot::client::kExitUsage;
  }
  if (options.help) {
    std::cout << surefoot::client::Usage();
    return surefoot::client::kExitOk;
  }
  // Ctrl-C and SIGTERM end walk and watch in order (a walk is stopped first).
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return surefoot::client::Run(options, std::cout, std::cerr, interrupted);
}
