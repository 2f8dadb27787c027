#pragma once
/// @file
/// The results of a suite (sim/eval/suite.h): one record per run, read from the run's folder
/// (metrics.json, terrain.json, its exit status), and per scenario and variant the figures the
/// paper's comparison rests on; written as DIR/summary.json (everything, including each run's
/// record, so that `surefoot-sim eval --merge` can join shards without their run folders) and
/// DIR/summary.md (the table).
///
/// Definitions (the same in both files and in the README):
/// - success: the run reached the goal (outcome goal_reached, which a fall ends before);
///   success rate = successes / runs that ran (unavailable runs excluded; runs that crashed or
///   were interrupted count as failures);
/// - crossing time: simulated time at the goal less the scenario's walk start, successes only;
/// - trapped legs: times a leg got trapped under a plank (ground truth), and runs with any;
/// - trapped feet: times a foot centre went under a plank (the older, foot-only record);
/// - probes, collapses detected, alternatives used, probe-around failures, return-safe, strides,
///   the walk's stop reason, the time probing (a foot in PROBE or PROBE_AROUND) and its share of
///   the probing walk's time: from metrics.json's "probing" record, for runs whose walk probed
///   (its "walk" is "probing"; the baseline's record says "baseline" and is not counted);
///   false collapses: probes judged "collapsed" whose foothold lies on rigid ground (the
///   highest surface there, in terrain.json, is ground-fixed: ground, beam, deck, step or solid
///   block);
/// - real-time factor: simulated time / wall-clock time of the run.
/// Fields that a run's metrics.json does not have are read as absent (null), not as zero.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/eval/suite.h"

namespace surefoot::sim {

/// How a run's process ended, as the suite runner saw it.
struct RunExit {
  int exit_code = -1;  ///< the exit status, or -1 when a signal ended it
  int signal = 0;      ///< the signal that ended it, 0 if none
  double wall_time_s = 0.0;
  bool interrupted = false;  ///< the suite was stopped (SIGINT/SIGTERM) while it ran
};

/// One run's results: a value. NaN (null in JSON) where a figure does not apply or is absent.
struct RunRecord {
  std::string scenario;
  std::string variant;
  std::uint64_t seed = 0;
  std::string dir;  ///< the run's folder, relative to the summary's folder (or absolute)
  /// "ok" (ran to an outcome), "unavailable" (the variant does not exist in this build),
  /// "error" (exit code or signal without metrics), "interrupted".
  std::string status;
  int exit_code = -1;
  int signal = 0;
  std::string message;  ///< why it is not "ok": the run's last line on stderr
  std::string outcome;  ///< metrics.json's (goal_reached, fell, time_out, interrupted)
  bool success = false;
  double time_s = std::numeric_limits<double>::quiet_NaN();
  double crossing_time_s = std::numeric_limits<double>::quiet_NaN();
  double distance_m = std::numeric_limits<double>::quiet_NaN();
  int falls = 0;
  std::string fall_cause;
  double fall_time_s = std::numeric_limits<double>::quiet_NaN();
  int trapped_legs = 0;  ///< trapping episodes of a leg under a plank
  int trapped_feet = 0;  ///< times a foot centre went under a plank
  /// metrics.json had a "probing" record of a walk that probed ("walk" absent or "probing").
  bool has_probing = false;
  std::string probe_walk;  ///< the record's "walk" ("probing", "baseline", "none"); empty: none
  int probes = 0;
  int collapses_detected = 0;
  int false_collapses = 0;
  int alternatives_used = 0;
  int probe_around_failures = 0;
  int return_safe = 0;
  int strides = 0;
  int records_dropped = 0;
  std::string stop_reason;  ///< why the probing walk ended ("none" while it ran)
  double probing_time_s = std::numeric_limits<double>::quiet_NaN();
  double walking_time_s = std::numeric_limits<double>::quiet_NaN();
  double probing_time_share = std::numeric_limits<double>::quiet_NaN();  ///< in [0, 1]
  double real_time_factor = std::numeric_limits<double>::quiet_NaN();
  double wall_time_s = std::numeric_limits<double>::quiet_NaN();
};

/// Reads the results of `run` of `suite` from `out_dir / run.dir` and how its process ended.
/// Never throws for a run's own files: a missing or unreadable metrics.json makes the record an
/// "error" with the reason in `message`.
RunRecord ReadRunRecord(const Suite& suite, const SuiteRun& run, const std::filesystem::path& out_dir,
                        const RunExit& exit);

/// The figures of one scenario and variant: a value. Medians and worsts are NaN when no run
/// gives one.
struct GroupSummary {
  std::string scenario;
  std::string variant;
  int runs = 0;         ///< records of this group
  int ran = 0;          ///< runs - unavailable
  int unavailable = 0;
  int errors = 0;       ///< crashed or failed without metrics
  int interrupted = 0;
  int successes = 0;
  double success_rate = std::numeric_limits<double>::quiet_NaN();  ///< successes / ran
  int falls = 0;                          ///< runs that fell
  std::map<std::string, int> fall_causes; ///< cause -> runs
  int trapped_legs = 0;
  int runs_with_trapped_legs = 0;
  int trapped_feet = 0;
  double crossing_time_median_s = std::numeric_limits<double>::quiet_NaN();
  double crossing_time_worst_s = std::numeric_limits<double>::quiet_NaN();
  double distance_median_m = std::numeric_limits<double>::quiet_NaN();
  double distance_min_m = std::numeric_limits<double>::quiet_NaN();
  int runs_with_probing = 0;  ///< runs whose metrics had a probing record
  int probes = 0;
  double probes_per_run_median = std::numeric_limits<double>::quiet_NaN();
  int collapses_detected = 0;
  int false_collapses = 0;
  int alternatives_used = 0;
  int probe_around_failures = 0;
  int return_safe = 0;
  double probing_time_share_median = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, int> stop_reasons;  ///< the probing walks' stop reasons -> runs
  int records_dropped = 0;                   ///< probing records the runs could not keep
  double real_time_factor_median = std::numeric_limits<double>::quiet_NaN();
  double real_time_factor_min = std::numeric_limits<double>::quiet_NaN();
  std::string unavailable_message;  ///< the first unavailable run's message
};

/// A suite's summary: a value.
struct SuiteSummary {
  std::string suite;                   ///< Suite::name
  std::string suite_file;
  std::vector<std::string> scenarios;  ///< names, in the suite's order
  std::vector<std::string> scenario_files;
  std::vector<std::string> variants;   ///< in the suite's order
  std::uint64_t first_seed = 1;
  int seeds = 0;
  int matrix_runs = 0;                 ///< scenarios x variants x seeds
  /// "K/N" of the shard, "1/1" for a whole suite, "merged" for a merge.
  std::string shard = "1/1";
  std::vector<std::string> merged_from;  ///< the folders a merge joined
  std::vector<RunRecord> runs;          ///< in matrix order
  std::vector<GroupSummary> groups;     ///< scenarios x variants, in the suite's order
  int missing_runs = 0;                 ///< runs of the matrix (or shard) without a record
  double wall_time_s = 0.0;             ///< of the eval (sum over merged shards)
};

/// The suite-level fields of a summary for `suite` (shard "K/N"), without runs.
SuiteSummary SummaryOf(const Suite& suite, Shard shard);
/// Fills `summary->groups` from `summary->runs`.
void Summarize(SuiteSummary* summary);

/// summary.json's text: the suite fields, the groups and every run's record.
std::string SummaryJson(const SuiteSummary& summary);
/// summary.md's text: a heading with the matrix, one table row per scenario and variant, and one
/// row per run.
std::string SummaryMarkdown(const SuiteSummary& summary);
/// Reads a summary.json (as SummaryJson writes it). Throws std::runtime_error naming the file
/// and field when it is not one.
SuiteSummary ReadSummaryJson(const std::filesystem::path& path);

/// Joins the summaries of shards of one suite (read from DIR/summary.json of each of `dirs`) into
/// one, with run folders relative to `out_dir`. Throws std::runtime_error naming the folder when
/// a summary is missing, belongs to another suite (name, scenarios, variants or seeds differ), or
/// repeats a run another one has.
SuiteSummary MergeSummaries(const std::vector<std::filesystem::path>& dirs,
                            const std::filesystem::path& out_dir);

}  // namespace surefoot::sim
