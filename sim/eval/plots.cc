#include "sim/eval/plots.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace surefoot::sim {

PlotEnvironment FindPlotEnvironment(const std::filesystem::path& program) {
  PlotEnvironment env;
  if (const char* python = std::getenv("SUREFOOT_PYTHON"); python != nullptr && *python != '\0') {
    env.python = python;
  }
  std::error_code error;
  const std::filesystem::path installed =
      program.parent_path() / ".." / "share" / "surefoot" / "plots" / "surefoot_plots.py";
  const std::filesystem::path source = SUREFOOT_PLOTS_SOURCE_SCRIPT;
  if (std::filesystem::is_regular_file(installed, error)) {
    env.script = installed.lexically_normal();
  } else if (std::filesystem::is_regular_file(source, error)) {
    env.script = source;
  }
  return env;
}

int RunPlotScript(const PlotEnvironment& env, const std::vector<std::string>& args,
                  std::ostream& err) {
  if (::access(env.python.c_str(), X_OK) != 0) {
    err << "surefoot-sim: plots need " << env.python.string()
        << " (Debian: apt-get install python3 python3-matplotlib): " << std::strerror(errno)
        << "\n";
    return 4;
  }
  if (env.script.empty()) {
    err << "surefoot-sim: plots need surefoot_plots.py, found neither beside the program "
           "(../share/surefoot/plots/) nor at " SUREFOOT_PLOTS_SOURCE_SCRIPT "\n";
    return 4;
  }
  std::vector<std::string> argv_text{env.python.string(), env.script.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& text : argv_text) argv.push_back(text.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, env.python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    err << "surefoot-sim: cannot start " << env.python.string() << ": " << std::strerror(spawned)
        << "\n";
    return 4;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  err << "surefoot-sim: the plotting script was killed by signal " << WTERMSIG(status) << "\n";
  return 1;
}

std::string PlotUsageText() {
  return "usage: surefoot-sim plot RUN_DIR [--out DIR] [--all-probes] [--probe K]\n"
         "Draws one run's plots (PNG, matplotlib) from the files `surefoot-sim run` wrote in\n"
         "RUN_DIR (telemetry.csv, metrics.json, terrain.json): the base path over a top view of\n"
         "the terrain with every foothold marked by its probe verdict, and for a probing walk the\n"
         "paper's Fig. 7 (each probe's GRF envelope against the MPC's force; the CoM in the\n"
         "polygon of the other legs) and Fig. 8 (envelope, MPC force and the force estimated from\n"
         "joint torques on one time axis).\n"
         "  --out DIR       where the PNG files go (default RUN_DIR/plots)\n"
         "  --all-probes    Fig. 7 of every probe (fig7.png, fig7-2.png, ..., four each);\n"
         "                  default: up to four, the first of each verdict first\n"
         "  --probe K       the probe Fig. 8 shows, from 1 (default 1)\n"
         "Exit: 0 written, 1 RUN_DIR unreadable, 2 bad arguments, 4 python3 or matplotlib\n"
         "missing (apt-get install python3-matplotlib).\n";
}

int RunPlotCommandLine(const std::vector<std::string>& args, const PlotEnvironment& env,
                       std::ostream& out, std::ostream& err) {
  std::vector<std::string> script_args{"run"};
  bool have_dir = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      out << PlotUsageText();
      return 0;
    }
    if (args[i] == "--out" || args[i] == "--probe") {
      if (i + 1 >= args.size()) {
        err << "surefoot-sim plot: " << args[i] << " needs a value\n" << PlotUsageText();
        return 2;
      }
      script_args.push_back(args[i]);
      script_args.push_back(args[++i]);
    } else if (args[i] == "--all-probes") {
      script_args.push_back(args[i]);
    } else if (args[i].rfind("-", 0) == 0) {
      err << "surefoot-sim plot: unknown option " << args[i] << "\n" << PlotUsageText();
      return 2;
    } else if (have_dir) {
      err << "surefoot-sim plot: one RUN_DIR only, got a second: " << args[i] << "\n"
          << PlotUsageText();
      return 2;
    } else {
      script_args.insert(script_args.begin() + 1, args[i]);
      have_dir = true;
    }
  }
  if (!have_dir) {
    err << "surefoot-sim plot: a RUN_DIR is needed\n" << PlotUsageText();
    return 2;
  }
  out.flush();
  return RunPlotScript(env, script_args, err);
}

}  // namespace surefoot::sim
