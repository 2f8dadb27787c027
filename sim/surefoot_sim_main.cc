// surefoot-sim: headless scenario runs with the daemon's controller or the WBC in lock-step
// (sim/scenario_runner.h), suites of them and their plots (sim/eval/eval_command.h,
// sim/eval/plots.h), and the motor-bus emulator (sim/can_emulator.h) for surefootd --hal can.
// SIGINT (Ctrl-C) and SIGTERM end either cleanly: a run stops at the next control cycle and writes
// what was recorded; the emulator prints its counters and exits 0. SIGUSR1 toggles the emulator's
// --silent-bus.

#include <atomic>
#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/daemon_controller.h"
#include "sim/eval/eval_command.h"
#include "sim/eval/plots.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "sim/wbc_controller.h"
#if SUREFOOT_HAVE_SIM_CAN
#include "sim/can_emulator.h"
#endif

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_toggles{0};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free count");

extern "C" void OnStop(int /*signal*/) { g_stop.store(true, std::memory_order_relaxed); }
extern "C" void OnToggle(int /*signal*/) { g_toggles.fetch_add(1, std::memory_order_relaxed); }

void Handle(int signal, void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  sigaction(signal, &action, nullptr);
}

constexpr const char* kEmulateUsage =
    "usage: surefoot-sim emulate --can IFACE[,IFACE...] [--scenario FILE] [--config DIR]\n"
    "                            [--silent-bus N [--silent-on-signal]] [--drop-share P] [--seed N]\n"
    "Answers surefootd --hal can on the buses of DIR/robot.yaml (one IFACE per bus, in order) as\n"
    "the Aliengo's motors and IMU would, with the ODE world of FILE paced by the wall clock\n"
    "(slower where this machine cannot keep up; a status line each second gives the real-time\n"
    "factor and the trunk's ground truth).\n"
    "  --silent-bus N        bus N sends nothing (from the start, or with --silent-on-signal\n"
    "                        from the first SIGUSR1; each SIGUSR1 toggles it)\n"
    "  --drop-share P        drop this share of replies and IMU frames, [0, 1)\n"
    "  --seed N              drops, sensor noise and terrain (default 1)\n";

#if SUREFOOT_HAVE_SIM_CAN
int Emulate(const std::vector<std::string>& args) {
  surefoot::sim::EmulateOptions options;
  try {
    options = surefoot::sim::ParseEmulateArguments(args);
  } catch (const surefoot::sim::UsageError& error) {
    std::cerr << "surefoot-sim emulate: " << error.what() << "\n" << kEmulateUsage;
    return 2;
  }
  try {
    const surefoot::sim::EmulatorCounters c =
        surefoot::sim::RunEmulator(options, g_stop, g_toggles, std::cerr);
    std::cerr << "surefoot-sim emulate: stopped after " << c.sim_time_s << " s simulated: frames "
              << c.frames_received << " received (" << c.commands << " commands, " << c.specials
              << " mode frames, " << c.ignored << " ignored), " << c.replies_sent << " replies, "
              << c.imu_samples << " IMU samples, " << c.frames_dropped << " dropped, "
              << c.frames_silenced << " silenced; real-time factor " << c.real_time_factor
              << " over " << c.wall_time_s << " s (" << c.behind_s
              << " s behind the wall clock); trunk at " << c.trunk_height_m << " m, tilt "
              << c.trunk_tilt_deg << " deg\n";
  } catch (const std::exception& error) {
    std::cerr << "surefoot-sim emulate: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
#endif

// --controller daemon|wbc (ParseRunArguments has refused any other name).
std::unique_ptr<surefoot::sim::Controller> MakeController(
    const surefoot::sim::ControllerContext& context) {
  if (context.name == "wbc") return surefoot::sim::MakeWbcController(context);
  if (!context.scenario.foot_lifts.empty()) {
    throw std::invalid_argument("scenario " + context.scenario.name +
                                " has foot_lifts, which only --controller wbc performs");
  }
  return surefoot::sim::MakeDaemonController(context);
}

}  // namespace

int main(int argc, char** argv) {
  Handle(SIGINT, OnStop);
  Handle(SIGTERM, OnStop);
  Handle(SIGUSR1, OnToggle);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "eval" || args[0] == "plot")) {
    // Each run of a suite is a child process of this very program.
    std::error_code error;
    std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) program = std::filesystem::absolute(argv[0]);
    const surefoot::sim::PlotEnvironment plots = surefoot::sim::FindPlotEnvironment(program);
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "plot") return surefoot::sim::RunPlotCommandLine(rest, plots, std::cout, std::cerr);
    return surefoot::sim::RunEvalCommandLine(rest, program, plots, std::cout, std::cerr, &g_stop);
  }
  if (!args.empty() && args[0] == "emulate") {
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--help" || args[i] == "-h") {
        std::cout << kEmulateUsage;
        return 0;
      }
    }
#if SUREFOOT_HAVE_SIM_CAN
    return Emulate(std::vector<std::string>(args.begin() + 1, args.end()));
#else
    std::cerr << "surefoot-sim: emulate is not part of this build (no hal/can)\n";
    return 2;
#endif
  }
  return surefoot::sim::RunCommandLine(args, MakeController, std::cout, std::cerr, &g_stop);
}
