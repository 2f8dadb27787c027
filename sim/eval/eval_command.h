#pragma once
/// @file
/// `surefoot-sim eval`: runs a suite's matrix (sim/eval/suite.h) of scenarios x seeds x
/// controller variants, each run a child process `surefoot-sim run ...` of the same program (so
/// that a run that crashes is that run's failure, recorded as such, and not the suite's), up to
/// --jobs at once (one per core by default), and writes into DIR:
///
///     DIR/runs/<scenario>/<variant>/seed-<n>/   metrics.json, telemetry.csv, terrain.json,
///                                               stdout.txt, stderr.txt (each run's folder kept)
///     DIR/summary.json, DIR/summary.md          per scenario and variant (sim/eval/summary.h)
///     DIR/plots/*.png                           success rate and crossing time (sim/eval/plots.h)
///     DIR/runs/.../plots/*.png                  each run's plots, with --plot-runs
///
/// `--shard K/N` runs part K of N of the matrix (the same part on any machine);
/// `surefoot-sim eval --merge DIR...` joins the shards' summaries into one. On a terminal a
/// progress bar shows the matrix; otherwise one plain line per finished run. SIGINT/SIGTERM stop
/// it: the runs in progress are asked to stop (they write what they recorded) and the summary of
/// what finished is written.

#include <atomic>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sim/eval/plots.h"
#include "sim/eval/suite.h"

namespace surefoot::sim {

/// What `surefoot-sim eval` was asked to do: a value.
struct EvalOptions {
  std::filesystem::path suite;            ///< empty for --merge
  std::vector<std::filesystem::path> merge;  ///< --merge DIRS
  int jobs = 0;                           ///< runs at once; 0: one per core
  std::optional<int> seeds;               ///< --seeds N: seeds first_seed .. first_seed + N - 1
  Shard shard;
  std::filesystem::path out_dir;          ///< empty: out/eval/<suite name> (see UsageText)
  std::filesystem::path config_dir = "config";
  bool list = false;                      ///< print the shard's runs, run nothing
  bool plots = true;
  bool plot_runs = false;                 ///< also each run's plots, into its folder's plots/
};

/// The usage text of `surefoot-sim eval`.
std::string EvalUsageText();

/// Parses the arguments after `eval`. Throws UsageError naming the offending argument.
EvalOptions ParseEvalArguments(const std::vector<std::string>& args);

/// `surefoot-sim eval ...` (args after "eval"); `program` is the surefoot-sim that runs each
/// run (this one: /proc/self/exe). Returns the exit code: 0 the suite ran (whatever its runs'
/// outcomes) and everything was written; 1 a bad suite, scenario or config file, or an I/O
/// error; 2 bad arguments; 4 the summary was written but the plots could not be (python3 or
/// matplotlib missing); 130 interrupted by `stop` (the summary of the finished runs written).
int RunEvalCommandLine(const std::vector<std::string>& args, const std::filesystem::path& program,
                       const PlotEnvironment& plots, std::ostream& out, std::ostream& err,
                       const std::atomic<bool>* stop);

}  // namespace surefoot::sim
