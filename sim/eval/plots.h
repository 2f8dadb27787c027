#pragma once
/// @file
/// The plots of runs and suites (`surefoot-sim plot RUN_DIR`, and those `surefoot-sim eval`
/// writes): drawn by sim/plots/surefoot_plots.py with matplotlib under Debian's /usr/bin/python3
/// (python3-matplotlib), as PNG files with axes in SI units. This side finds the interpreter and
/// the script and runs it as a child process.
///
/// Exit codes of the script (and of `surefoot-sim plot`): 0 written, 1 a run or suite folder it
/// cannot read, 2 bad arguments, 4 python3 or matplotlib missing (the message says which and
/// how to install it).

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace surefoot::sim {

/// Where the plotting script and its interpreter are: a value.
struct PlotEnvironment {
  /// /usr/bin/python3, or the SUREFOOT_PYTHON environment variable where set (tests).
  std::filesystem::path python = "/usr/bin/python3";
  /// surefoot_plots.py: beside an installed surefoot-sim (../share/surefoot/plots/), else in the
  /// source tree the program was built from; empty if neither exists.
  std::filesystem::path script;
};

/// The plotting environment of the surefoot-sim at `program` (its own path, /proc/self/exe).
PlotEnvironment FindPlotEnvironment(const std::filesystem::path& program);

/// Runs the script with `args` (e.g. {"run", DIR, "--out", DIR/plots}), its output going to
/// this process's stdout and stderr; returns its exit code (4 with a message on `err` when the
/// interpreter or the script is missing; 1 when it was killed by a signal).
int RunPlotScript(const PlotEnvironment& env, const std::vector<std::string>& args,
                  std::ostream& err);

/// The usage text of `surefoot-sim plot`.
std::string PlotUsageText();

/// `surefoot-sim plot RUN_DIR [--out DIR]` (args after "plot"): returns the exit code.
int RunPlotCommandLine(const std::vector<std::string>& args, const PlotEnvironment& env,
                       std::ostream& out, std::ostream& err);

}  // namespace surefoot::sim
