// `surefoot-sim plot RUN_DIR`: PNG files from a real short run (the MPC-only walk: the path over
// the terrain, no probe figures) and from a synthetic probing run that follows the probing walk's
// telemetry and metrics contract (all figures); the errors when python3 or matplotlib is
// missing and for a folder that is not a run's.

#include <gtest/gtest.h>

#include <cstdlib>
#include <unistd.h>

#include "tests/sim/eval_test_util.h"

namespace surefoot::sim {
namespace {

using testing::ChildResult;
using testing::EvalTempDir;
using testing::PngSize;
using testing::RunSim;
namespace fs = std::filesystem;

TEST(EvalPlotTest, DrawsTheTerrainPathOfARealRun) {
  SUREFOOT_NEED_MATPLOTLIB();
  const fs::path dir = EvalTempDir("real_run");
  const ChildResult run =
      RunSim({"run", "config/scenarios/planks.yaml", "--variant", "baseline", "--seed", "3",
              "--duration", "5", "--quiet", "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ChildResult plot = RunSim({"plot", (dir / "run").string()});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const auto [width, height] = PngSize(dir / "run" / "plots" / "path.png");
  EXPECT_GT(width, 600u);
  EXPECT_GT(height, 300u);
  // The MPC-only walk probes nothing: its phases are -1 and its probing log is empty.
  EXPECT_NE(plot.out.find("touch-downs, none probed"), std::string::npos) << plot.out;
  EXPECT_NE(plot.out.find("no probing walk: phases.png not drawn"), std::string::npos) << plot.out;
  EXPECT_NE(plot.out.find("no probing log: probes.png not drawn"), std::string::npos) << plot.out;
  EXPECT_NE(plot.out.find("no probes: fig7.png and fig8.png not drawn"), std::string::npos)
      << plot.out;
  EXPECT_FALSE(fs::exists(dir / "run" / "plots" / "fig7.png"));
}

TEST(EvalPlotTest, DrawsFigures7And8AndTheProbingRecordOfAProbingRun) {
  SUREFOOT_NEED_MATPLOTLIB();
  const fs::path dir = EvalTempDir("synthetic");
  const std::string make = "/usr/bin/python3 '" +
                           (testing::kSource / "tests" / "sim" / "eval_synthetic_run.py").string() +
                           "' '" + (dir / "run").string() + "'";
  ASSERT_EQ(std::system(make.c_str()), 0);
  const ChildResult plot =
      RunSim({"plot", (dir / "run").string(), "--out", (dir / "png").string()});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  for (const char* name :
       {"path.png", "fig7.png", "fig8.png", "phases.png", "probes.png", "stance_loads.png"}) {
    EXPECT_GT(PngSize(dir / "png" / name).first, 600u) << name;
  }
  // FL probes twice (diagonal RR, trusted 80 N, carries 100 N), FR once (diagonal RL: no limit).
  EXPECT_NE(plot.out.find("stance_loads.png: 2 probes with a trusted diagonal foot: above its "
                          "trusted load in 2 (peak / trusted: median 1.25, max 1.25)"),
            std::string::npos)
      << plot.out;
  EXPECT_NE(plot.out.find("3 footholds probed (1 collapsed, 2 safe)"), std::string::npos)
      << plot.out;
  EXPECT_NE(plot.out.find("fig7.png: 3 of 3 probes"), std::string::npos) << plot.out;
  EXPECT_NE(plot.out.find("phases.png: the phases of the four legs over 15.0 s"), std::string::npos)
      << plot.out;
  EXPECT_NE(plot.out.find("probes.png: 3 probes (1 collapsed, 2 safe)"), std::string::npos)
      << plot.out;
  EXPECT_NE(plot.out.find("fig8.png: probe 1 of 3, FR at 5.0 s, attempt 0, centre: safe"),
            std::string::npos)
      << plot.out;
  const ChildResult all = RunSim({"plot", (dir / "run").string(), "--all-probes", "--probe", "2"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.out.find("fig7.png: probes 1 to 3 of 3"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("fig8.png: probe 2 of 3, FL at 9.0 s, attempt 0, centre: collapsed"),
            std::string::npos)
      << all.out;
}

TEST(EvalPlotTest, SaysWhatIsMissingWithoutMatplotlibOrPython) {
  if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "/usr/bin/python3 is missing";
  const fs::path dir = EvalTempDir("missing");
  // python3 without its site packages: no matplotlib.
  const fs::path bare = dir / "python3-bare";
  testing::WriteExecutable(bare, "#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n");
  const ChildResult no_matplotlib =
      RunSim({"plot", dir.string()}, {{"SUREFOOT_PYTHON", bare.string()}});
  const ChildResult no_python =
      RunSim({"plot", dir.string()}, {{"SUREFOOT_PYTHON", (dir / "no" / "python3").string()}});
  EXPECT_EQ(no_matplotlib.exit_code, 4) << no_matplotlib.err;
  EXPECT_NE(no_matplotlib.err.find("matplotlib is missing"), std::string::npos) << no_matplotlib.err;
  EXPECT_NE(no_matplotlib.err.find("apt-get install python3-matplotlib"), std::string::npos);
  EXPECT_EQ(no_python.exit_code, 4) << no_python.err;
  EXPECT_NE(no_python.err.find("plots need " + (dir / "no" / "python3").string()),
            std::string::npos)
      << no_python.err;
}

TEST(EvalPlotTest, RefusesAFolderThatIsNotARunsAndBadArguments) {
  SUREFOOT_NEED_MATPLOTLIB();
  const fs::path dir = EvalTempDir("not_a_run");
  const ChildResult empty = RunSim({"plot", dir.string()});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.err.find("telemetry.csv: missing"), std::string::npos) << empty.err;
  const ChildResult none = RunSim({"plot"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("a RUN_DIR is needed"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace surefoot::sim
