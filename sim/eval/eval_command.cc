#include "sim/eval/eval_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <thread>

#include "config/config_loader.h"
#include "config/yaml_reader.h"
#include "sim/cli_args.h"
#include "sim/eval/json.h"
#include "sim/eval/summary.h"
#include "sim/sim_config.h"

extern char** environ;

namespace surefoot::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

int ParseCount(const std::string& flag, const std::string& text, int min, int max) {
  int value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size() ||
      value < min || value > max) {
    throw UsageError(flag + " " + text + ": not an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return value;
}

std::string Clock_(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  const long s = std::lround(seconds);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%ldm%02lds", s / 60, s % 60);
  }
  return buffer;
}

// One child `surefoot-sim run`, started with its stdout and stderr in its run folder.
struct Child {
  pid_t pid = 0;
  SuiteRun run;
  Clock::time_point start;
};

pid_t Spawn(const std::filesystem::path& program, const std::vector<std::string>& args,
            const std::filesystem::path& dir) {
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& text : argv_text) argv.push_back(text.data());
  argv.push_back(nullptr);
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    throw std::runtime_error("cannot start " + program.string() + ": " + std::strerror(error));
  }
  return pid;
}

// The progress display: a bar redrawn in place on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::ostream& err, bool terminal, int total, int jobs)
      : err_(err), terminal_(terminal), total_(total), jobs_(jobs), start_(Clock::now()) {}

  void Finished(const RunRecord& r, double wall_s) {
    ++done_;
    ++by_status_[r.status == "ok" ? (r.success ? "success" : r.outcome) : r.status];
    if (r.status != "unavailable") {
      ++timed_;
      wall_sum_ += wall_s;
    }
    char line[512];
    std::snprintf(line, sizeof(line), "[%d/%d] %s/%s/seed-%llu: ", done_, total_,
                  r.scenario.c_str(), r.variant.c_str(), static_cast<unsigned long long>(r.seed));
    std::string text = line;
    if (r.status == "ok" || (r.status == "interrupted" && !r.outcome.empty())) {
      std::snprintf(line, sizeof(line),
                    "%s at %.1f s (distance %.2f m, falls %d%s%s, trapped legs %d, RTF %.1fx, "
                    "wall %.1f s)",
                    r.outcome.c_str(), r.time_s, r.distance_m, r.falls,
                    r.fall_cause.empty() ? "" : " ", r.fall_cause.c_str(), r.trapped_legs,
                    r.real_time_factor, wall_s);
      text += line;
    } else {
      text += r.status + (r.message.empty() ? "" : ": " + r.message);
    }
    if (terminal_) err_ << "\r\033[K";
    err_ << text << "\n" << std::flush;
  }

  void Draw(int running) {
    if (!terminal_) return;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    const double elapsed = Seconds(Clock::now() - start_);
    const double mean = timed_ > 0 ? wall_sum_ / timed_ : NAN;
    const double eta = mean * (total_ - done_) / std::max(1, jobs_);
    std::string counts;
    for (const auto& [status, count] : by_status_) {
      counts += " " + status + " " + std::to_string(count);
    }
    char line[512];
    std::snprintf(line, sizeof(line), "\r\033[K[%s] %d/%d runs, %d running |%s | %s elapsed, ETA %s",
                  bar.c_str(), done_, total_, running, counts.c_str(), Clock_(elapsed).c_str(),
                  Clock_(eta).c_str());
    err_ << line << std::flush;
  }

  void End() {
    if (terminal_) err_ << "\r\033[K" << std::flush;
  }

 private:
  std::ostream& err_;
  bool terminal_;
  int total_;
  int jobs_;
  Clock::time_point start_;
  int done_ = 0;
  int timed_ = 0;
  double wall_sum_ = 0.0;
  std::map<std::string, int> by_status_;
};

int WriteOutputs(SuiteSummary* summary, const std::filesystem::path& out_dir, bool plots,
                 bool plot_runs, const PlotEnvironment& plot_env, std::ostream& out,
                 std::ostream& err) {
  Summarize(summary);
  std::filesystem::create_directories(out_dir);
  WriteTextFile(out_dir / "summary.json", SummaryJson(*summary));
  const std::string markdown = SummaryMarkdown(*summary);
  WriteTextFile(out_dir / "summary.md", markdown);
  out << markdown << "\nwrote " << (out_dir / "summary.json").string() << " and "
      << (out_dir / "summary.md").string() << "\n"
      << std::flush;
  if (!plots) return 0;
  const int code =
      RunPlotScript(plot_env, {"suite", out_dir.string(), "--out", (out_dir / "plots").string()}, err);
  if (code != 0) {
    err << "surefoot-sim eval: the summary is written, the plots are not (plotting exit code "
        << code << "; --no-plots skips them)\n";
    return 4;
  }
  if (!plot_runs) return 0;
  int failed = 0;
  for (const RunRecord& r : summary->runs) {
    if (r.outcome.empty()) continue;  // no telemetry to draw
    const std::filesystem::path dir = out_dir / r.dir;
    if (RunPlotScript(plot_env, {"run", dir.string(), "--out", (dir / "plots").string()}, err) != 0) {
      ++failed;
    }
  }
  if (failed > 0) {
    err << "surefoot-sim eval: the plots of " << failed << " runs could not be drawn\n";
    return 4;
  }
  return 0;
}

int Merge(const EvalOptions& options, const PlotEnvironment& plot_env, std::ostream& out,
          std::ostream& err) {
  std::filesystem::path out_dir = options.out_dir;
  SuiteSummary merged;
  try {
    const std::filesystem::path first = options.merge.front() / "summary.json";
    if (out_dir.empty() && std::filesystem::exists(first)) {
      out_dir = std::filesystem::path("out") / "eval" / ReadSummaryJson(first).suite;
    }
    merged = MergeSummaries(options.merge, out_dir);
  } catch (const std::exception& error) {
    err << "surefoot-sim eval --merge: " << error.what() << "\n";
    return 1;
  }
  if (merged.missing_runs > 0) {
    err << "surefoot-sim eval --merge: " << merged.missing_runs << " of the " << merged.matrix_runs
        << " runs of the matrix are in none of the folders\n";
  }
  try {
    return WriteOutputs(&merged, out_dir, options.plots, /*plot_runs=*/false, plot_env, out, err);
  } catch (const std::exception& error) {
    err << "surefoot-sim eval --merge: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace

std::string EvalUsageText() {
  return "usage: surefoot-sim eval SUITE [--jobs N] [--seeds N] [--shard K/N] [--out DIR]\n"
         "                         [--config DIR] [--list] [--no-plots] [--plot-runs]\n"
         "       surefoot-sim eval --merge DIR... [--out DIR] [--no-plots]\n"
         "\n"
         "Runs the matrix of a suite (config/suites/*.yaml): its scenarios x seeds x controller\n"
         "variants, each run a child `surefoot-sim run` of this program, and writes DIR/runs/\n"
         "<scenario>/<variant>/seed-<n>/ (each run's files and its stdout/stderr), DIR/summary.json\n"
         "and DIR/summary.md (per scenario and variant: success rate, falls and causes, trapped\n"
         "legs, crossing times, distance, probes, collapses, false collapses on rigid ground,\n"
         "return-safe, real-time factor) and DIR/plots/*.png. A run that crashes is recorded as\n"
         "that run's failure; a variant this build cannot run is recorded as unavailable.\n"
         "\n"
         "  --jobs N      runs at once (default: one per core)\n"
         "  --seeds N     seeds first_seed .. first_seed + N - 1 of every scenario (default: the\n"
         "                suite's seeds)\n"
         "  --shard K/N   run part K of N of the matrix only (run p, counted from 0 in the suite's\n"
         "                order, when p mod N = K - 1), e.g. one per host or Slurm array task\n"
         "  --out DIR     output folder (default out/eval/<suite name>, and\n"
         "                out/eval/<suite name>/shard-K-of-N for a shard)\n"
         "  --config DIR  robot.yaml, controller.yaml, sim.yaml for every run (default config)\n"
         "  --list        print the runs (of the shard) and run nothing\n"
         "  --no-plots    write no PNG files\n"
         "  --plot-runs   also each run's plots (surefoot-sim plot) into its folder's plots/\n"
         "  --merge DIR...  join the summaries of shards (each DIR an eval --shard output folder)\n"
         "                into one summary in --out (default out/eval/<suite name>)\n"
         "\n"
         "Exit: 0 the suite ran (whatever the runs' outcomes; see summary.md), 1 bad suite,\n"
         "scenario or config file, or I/O error, 2 bad arguments, 4 summary written but no plots\n"
         "(python3 or matplotlib missing), 130 interrupted (the finished runs are summarised).\n";
}

EvalOptions ParseEvalArguments(const std::vector<std::string>& args) {
  EvalOptions options;
  bool merging = false;
  ArgReader reader(args);
  while (reader.Next()) {
    const std::string& flag = reader.flag();
    const bool inline_value = reader.has_inline_value();
    const auto value = [&reader] { return reader.Value(); };
    if (flag == "--jobs") {
      options.jobs = ParseCount(flag, value(), 1, 1024);
    } else if (flag == "--seeds") {
      options.seeds = ParseCount(flag, value(), 1, 10000);
    } else if (flag == "--shard") {
      options.shard = ParseShard(value());
    } else if (flag == "--out") {
      options.out_dir = value();
      if (options.out_dir.empty()) throw UsageError("--out needs a folder");
    } else if (flag == "--config") {
      options.config_dir = value();
    } else if (flag == "--list" && !inline_value) {
      options.list = true;
    } else if (flag == "--no-plots" && !inline_value) {
      options.plots = false;
    } else if (flag == "--plot-runs" && !inline_value) {
      options.plot_runs = true;
    } else if (flag == "--merge" && !inline_value) {
      merging = true;
    } else if (flag.rfind("-", 0) == 0 && flag.size() > 1) {
      throw UsageError("unknown option " + reader.arg());
    } else if (merging) {
      options.merge.emplace_back(flag);
    } else if (!options.suite.empty()) {
      throw UsageError("one SUITE only, got a second: " + flag);
    } else {
      options.suite = flag;
    }
  }
  if (merging) {
    if (options.merge.empty()) throw UsageError("--merge needs the shards' output folders");
    if (!options.suite.empty()) {
      throw UsageError("--merge joins output folders and takes no SUITE (got " +
                       options.suite.string() + " before --merge)");
    }
    if (options.seeds || options.shard.count != 1 || options.jobs != 0 || options.list ||
        options.plot_runs) {
      throw UsageError("--merge takes only --out and --no-plots");
    }
    return options;
  }
  if (options.suite.empty()) throw UsageError("eval needs a SUITE file (or --merge DIR...)");
  return options;
}

int RunEvalCommandLine(const std::vector<std::string>& args, const std::filesystem::path& program,
                       const PlotEnvironment& plot_env, std::ostream& out, std::ostream& err,
                       const std::atomic<bool>* stop) {
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") {
      out << EvalUsageText();
      return 0;
    }
  }
  EvalOptions options;
  try {
    options = ParseEvalArguments(args);
  } catch (const UsageError& error) {
    err << "surefoot-sim eval: " << error.what() << "\n" << EvalUsageText();
    return 2;
  }
  if (!options.merge.empty()) return Merge(options, plot_env, out, err);

  Suite suite;
  std::filesystem::path config_dir;
  try {
    suite = LoadSuite(options.suite);
    if (options.seeds) suite.seeds = *options.seeds;
    // Refuse a bad configuration once, here, rather than in every run.
    config_dir = std::filesystem::absolute(options.config_dir).lexically_normal();
    (void)config::LoadRobotConfig(config_dir / "robot.yaml");
    (void)config::LoadControllerConfig(config_dir / "controller.yaml");
    (void)LoadSimConfig(config_dir / "sim.yaml");
  } catch (const std::exception& error) {
    err << "surefoot-sim eval: " << error.what() << "\n";
    return 1;
  }
  const std::vector<SuiteRun> runs = ShardOf(MatrixOf(suite), options.shard);
  std::filesystem::path out_dir = options.out_dir;
  if (out_dir.empty()) {
    out_dir = std::filesystem::path("out") / "eval" / suite.name;
    if (options.shard.count > 1) {
      out_dir /= "shard-" + std::to_string(options.shard.index) + "-of-" +
                 std::to_string(options.shard.count);
    }
  }
  if (options.list) {
    for (const SuiteRun& run : runs) {
      out << run.position << " " << suite.scenarios[static_cast<std::size_t>(run.scenario)].name
          << " " << ToString(run.variant) << " " << run.seed << " " << (out_dir / run.dir).string()
          << "\n";
    }
    return 0;
  }
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  SuiteSummary summary = SummaryOf(suite, options.shard);
  const bool terminal = &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
  err << "surefoot-sim eval: " << suite.name << ": " << runs.size() << " runs";
  if (options.shard.count > 1) {
    err << " (shard " << options.shard.index << "/" << options.shard.count << " of "
        << summary.matrix_runs << ")";
  }
  err << ", " << jobs << " at a time, into " << out_dir.string() << "\n";
  Progress progress(err, terminal, static_cast<int>(runs.size()), jobs);

  const Clock::time_point start = Clock::now();
  std::vector<Child> running;
  std::size_t next = 0;
  bool stopping = false;
  int code = 0;
  Clock::time_point last_draw = start;
  try {
    // Once stopping, runs not started stay unstarted: the loop ends when the running ones have.
    while ((!stopping && next < runs.size()) || !running.empty()) {
      if (!stopping && stop != nullptr && stop->load(std::memory_order_relaxed)) {
        stopping = true;
        for (const Child& child : running) ::kill(child.pid, SIGTERM);  // they write and end
      }
      while (!stopping && next < runs.size() && static_cast<int>(running.size()) < jobs) {
        const SuiteRun& run = runs[next++];
        const SuiteScenario& scenario = suite.scenarios[static_cast<std::size_t>(run.scenario)];
        const std::filesystem::path dir = out_dir / run.dir;
        std::filesystem::remove_all(dir);  // nothing stale read back as this run's
        std::filesystem::create_directories(dir);
        std::vector<std::string> child_args{"run",      scenario.file.string(),
                                            "--seed",   std::to_string(run.seed),
                                            "--variant", ToString(run.variant),
                                            "--out",    dir.string(),
                                            "--config", config_dir.string()};
        if (scenario.duration_s) {
          child_args.push_back("--duration");
          child_args.push_back(JsonNumber(*scenario.duration_s));
        }
        running.push_back(Child{Spawn(program, child_args, dir), run, Clock::now()});
        progress.Draw(static_cast<int>(running.size()));
      }
      bool reaped = false;
      for (std::size_t i = 0; i < running.size();) {
        int status = 0;
        const pid_t done = ::waitpid(running[i].pid, &status, WNOHANG);
        if (done == 0 || (done < 0 && errno == EINTR)) {
          ++i;
          continue;
        }
        RunExit exit;
        exit.wall_time_s = Seconds(Clock::now() - running[i].start);
        exit.interrupted = stopping;
        if (done < 0) {
          exit.exit_code = -1;  // cannot happen for our own child; recorded as an error
        } else if (WIFEXITED(status)) {
          exit.exit_code = WEXITSTATUS(status);
        } else if (WIFSIGNALED(status)) {
          exit.signal = WTERMSIG(status);
        }
        RunRecord record = ReadRunRecord(suite, running[i].run, out_dir, exit);
        progress.Finished(record, exit.wall_time_s);
        summary.runs.push_back(std::move(record));
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        progress.Draw(static_cast<int>(running.size()));
        reaped = true;
      }
      if (!reaped) {
        if (Clock::now() - last_draw > std::chrono::seconds(1)) {
          progress.Draw(static_cast<int>(running.size()));
          last_draw = Clock::now();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
  } catch (const std::exception& error) {
    for (const Child& child : running) {
      ::kill(child.pid, SIGTERM);
      int status = 0;
      ::waitpid(child.pid, &status, 0);
    }
    progress.End();
    err << "surefoot-sim eval: " << error.what() << "\n";
    return 1;
  }
  progress.End();
  summary.wall_time_s = Seconds(Clock::now() - start);
  // Matrix order, whatever order the runs finished in.
  std::map<std::tuple<std::string, std::string, std::uint64_t>, int> position;
  for (const SuiteRun& run : runs) {
    position[{suite.scenarios[static_cast<std::size_t>(run.scenario)].name, ToString(run.variant),
              run.seed}] = run.position;
  }
  std::sort(summary.runs.begin(), summary.runs.end(), [&](const RunRecord& a, const RunRecord& b) {
    return position[{a.scenario, a.variant, a.seed}] < position[{b.scenario, b.variant, b.seed}];
  });
  summary.missing_runs = static_cast<int>(runs.size() - summary.runs.size());
  try {
    code = WriteOutputs(&summary, out_dir, options.plots && !stopping,
                        options.plot_runs && !stopping, plot_env, out, err);
  } catch (const std::exception& error) {
    err << "surefoot-sim eval: " << error.what() << "\n";
    return 1;
  }
  if (stopping) {
    err << "surefoot-sim eval: interrupted; " << summary.missing_runs
        << " runs not started, the summary has the runs that finished\n";
    return 130;
  }
  return code;
}

}  // namespace surefoot::sim
