#include "sim/vfa_command.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "config/config_loader.h"
#include "daemon/foothold_adapter.h"
#include "daemon/map_source.h"
#include "model/robot_model.h"
#include "sim/cli_args.h"
#include "sim/elevation_map.h"
#include "sim/sim_map_feed.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"

namespace surefoot::sim {
namespace {

constexpr const char* kLegNames[4] = {"FR", "FL", "RR", "RL"};

constexpr const char* kVfaUsage =
    "usage: surefoot-sim vfa SCENARIO --at X,Y [--seed N] [--out FILE] [--config DIR]\n"
    "The Visual Foothold Adaptation of the four next footholds with the robot standing at\n"
    "(X, Y) m on the scenario's terrain, each one gait.target_distance_m ahead of its foot,\n"
    "on the simulated elevation map ray cast there; written as JSON (default out/vfa.json).\n"
    "Plot: /usr/bin/python3 sim/plots/vfa_plot.py FILE [--leg FR|FL|RR|RL] [--out FILE.png]\n";

std::array<double, 2> ParsePair(const std::string& flag, const std::string& text) {
  const std::size_t comma = text.find(',');
  std::array<double, 2> out{};
  const auto parse = [&](std::string_view part, double* value) {
    const auto result = std::from_chars(part.data(), part.data() + part.size(), *value);
    return result.ec == std::errc() && result.ptr == part.data() + part.size() && !part.empty() &&
           std::isfinite(*value);
  };
  if (comma == std::string::npos || !parse(std::string_view(text).substr(0, comma), &out[0]) ||
      !parse(std::string_view(text).substr(comma + 1), &out[1])) {
    throw UsageError(flag + " " + text + ": expected X,Y (two finite numbers, m)");
  }
  return out;
}

void Vector(std::ostream& out, const Eigen::Vector3d& v) {
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
}

void Number(std::ostream& out, double x) {
  if (std::isfinite(x)) {
    out << x;
  } else {
    out << "null";
  }
}

}  // namespace

VfaOptions ParseVfaArguments(const std::vector<std::string>& args) {
  VfaOptions options;
  bool have_scenario = false, have_at = false;
  ArgReader reader(args);
  while (reader.Next()) {
    const std::string& flag = reader.flag();
    const auto value = [&reader] { return reader.Value(); };
    if (flag == "--at") {
      options.at = ParsePair(flag, value());
      have_at = true;
    } else if (flag == "--seed") {
      options.seed = ParseSeed(flag, value());
    } else if (flag == "--out") {
      options.out = value();
      if (options.out.empty()) throw UsageError("--out needs a file");
    } else if (flag == "--config") {
      options.config_dir = value();
    } else if (flag.rfind("-", 0) == 0 && flag.size() > 1) {
      throw UsageError("unknown option " + flag);
    } else if (have_scenario) {
      throw UsageError("one scenario only, got a second: " + flag);
    } else {
      options.scenario = flag;
      have_scenario = true;
    }
  }
  if (!have_scenario) throw UsageError("vfa needs a SCENARIO file");
  if (!have_at) throw UsageError("vfa needs --at X,Y (the base position, m)");
  return options;
}

void WriteVfaJson(const std::string& scenario, std::uint64_t seed, const terrain::ElevationMap& map,
                  const std::vector<VfaLook>& looks, std::ostream& out) {
  out << std::setprecision(6);
  out << "{\n  \"scenario\": \"" << scenario << "\",\n  \"seed\": " << seed << ",\n";
  out << "  \"map\": {\"frame\": \"" << map.frame_name() << "\", \"resolution\": " << map.resolution
      << ", \"x0\": " << map.origin_x << ", \"y0\": " << map.origin_y << ", \"rows\": " << map.rows
      << ", \"cols\": " << map.cols << ",\n    \"heights\": [";
  for (int i = 0; i < map.rows; ++i) {
    out << (i == 0 ? "[" : ",\n      [");
    for (int j = 0; j < map.cols; ++j) {
      if (j > 0) out << ", ";
      Number(out, map.height(i, j));
    }
    out << "]";
  }
  out << "]},\n  \"footholds\": [";
  for (std::size_t k = 0; k < looks.size(); ++k) {
    const terrain::FootholdQuery& q = looks[k].query;
    const terrain::FootholdAdaptation& a = looks[k].adaptation;
    out << (k == 0 ? "\n" : ",\n") << "    {\"leg\": \"" << kLegNames[q.leg] << "\", \"status\": \""
        << terrain::ToString(a.status) << "\", \"map_age_s\": " << a.map_age_s
        << ",\n     \"p_ref_W\": ";
    Vector(out, q.p_ref_W);
    out << ", \"p_liftoff_W\": ";
    Vector(out, q.p_liftoff_W);
    out << ", \"p_W\": ";
    Vector(out, a.p_W);
    out << ",\n     \"has_region\": " << (a.has_region ? "true" : "false");
    if (a.has_region) {
      out << ", \"region\": {\"A\": [";
      for (int r = 0; r < 4; ++r) {
        out << (r == 0 ? "" : ", ");
        Vector(out, a.region.A.row(r).transpose());
      }
      out << "], \"b\": [" << a.region.b(0) << ", " << a.region.b(1) << ", " << a.region.b(2)
          << ", " << a.region.b(3) << "], \"normal_W\": ";
      Vector(out, a.region.normal_W);
      out << ", \"vertices_W\": [";
      for (int r = 0; r < 4; ++r) {
        out << (r == 0 ? "" : ", ");
        Vector(out, a.region.vertices_W[static_cast<std::size_t>(r)]);
      }
      out << "]}";
    }
    out << ",\n     \"window\": " << a.window << ", \"resolution\": " << a.resolution
        << ", \"x0\": " << a.x0 << ", \"y0\": " << a.y0 << ", \"chosen\": ";
    if (a.chosen_u >= 0) {
      out << "[" << a.chosen_u << ", " << a.chosen_v << "]";
    } else {
      out << "null";
    }
    out << ", \"safe_cells\": " << a.safe_cells << ",\n     \"heights\": [";
    for (int u = 0; u < a.window; ++u) {
      out << (u == 0 ? "[" : ", [");
      for (int v = 0; v < a.window; ++v) {
        if (v > 0) out << ", ";
        Number(out, a.height(u, v));
      }
      out << "]";
    }
    out << "],\n     \"verdicts\": [";
    for (int u = 0; u < a.window; ++u) {
      out << (u == 0 ? "[" : ", [");
      for (int v = 0; v < a.window; ++v) {
        out << (v > 0 ? ", \"" : "\"") << terrain::ToString(a.verdict(u, v)) << "\"";
      }
      out << "]";
    }
    out << "]}";
  }
  out << "\n  ]\n}\n";
}

int RunVfaCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  VfaOptions options;
  try {
    options = ParseVfaArguments(args);
  } catch (const UsageError& error) {
    err << "surefoot-sim vfa: " << error.what() << "\n" << kVfaUsage;
    return 2;
  }
  try {
    const Scenario scenario = LoadScenario(options.scenario);
    const config::RobotConfig robot = config::LoadRobotConfig(options.config_dir / "robot.yaml");
    const config::ControllerConfig controller =
        config::LoadControllerConfig(options.config_dir / "controller.yaml");
    const SimConfig sim_config = LoadSimConfig(options.config_dir / "sim.yaml");
    const model::RobotModel model = model::RobotModel::LoadFromFile(robot.urdf);
    const std::uint64_t seed = options.seed.value_or(scenario.default_seed);

    StartPose start = scenario.start;
    start.x = options.at[0];
    start.y = options.at[1];
    Simulation sim(model, sim_config, scenario.terrain, start,
                   model::Vector12(robot.nominal_stance.data()), seed);
    const RobotTruth& truth = sim.robot().truth();
    ElevationMapper mapper(sim.terrain(), scenario.elevation_map, ElevationMapSeed(seed));
    mapper.Update(std::chrono::nanoseconds(0), truth.X_WB);
    // The controller's frame is the simulator's world here: the odometry is the ground truth.
    auto maps = std::make_unique<daemon::MapSource>();
    ToControllerMap(mapper.map(), truth.X_WB, truth.X_WB, scenario.elevation_map.noise_stddev,
                    controller.terrain.map.frame, 1, &maps->BeginWrite());
    maps->Publish();

    // Each foot one stride's target distance ahead along the heading, the base moved as much.
    const double step = controller.gait.target_distance_m;
    const Eigen::Vector3d ahead(step * std::cos(start.yaw), step * std::sin(start.yaw), 0.0);
    Eigen::Isometry3d X_WB_touchdown = truth.X_WB;
    X_WB_touchdown.translation() += ahead;
    std::vector<VfaLook> looks(4);
    std::array<terrain::FootholdQuery, 4> queries;
    for (int leg = 0; leg < 4; ++leg) {
      terrain::FootholdQuery& q = queries[static_cast<std::size_t>(leg)];
      q.leg = leg;
      q.p_liftoff_W = truth.p_WF[static_cast<std::size_t>(leg)];
      q.p_ref_W = q.p_liftoff_W + ahead;  // the nominal reference: level with the foot
      q.X_WB_touchdown = X_WB_touchdown;
    }
    std::array<terrain::FootholdAdaptation, 4> adaptations;
    std::ostringstream log;
    daemon::FootholdAdapter adapter(daemon::MakeVfaSettings(controller, model), maps.get(),
                                    [&](std::string_view line) { log << line; });
    adapter.Adapt(queries, /*use_map=*/true, std::chrono::nanoseconds(0), adaptations);
    for (int leg = 0; leg < 4; ++leg) {
      const auto k = static_cast<std::size_t>(leg);
      looks[k] = VfaLook{queries[k], adaptations[k]};
      const terrain::FootholdAdaptation& a = adaptations[k];
      out << kLegNames[leg] << ": " << terrain::ToString(a.status) << ", reference ("
          << queries[k].p_ref_W.x() << ", " << queries[k].p_ref_W.y() << ") -> foothold ("
          << a.p_W.x() << ", " << a.p_W.y() << ", " << a.p_W.z() << ") m, " << a.safe_cells
          << " of " << a.window * a.window << " cells safe\n";
    }
    if (!options.out.parent_path().empty())
      std::filesystem::create_directories(options.out.parent_path());
    std::ofstream file(options.out);
    // The map the VFA used (maps->Latest() is the adapter's to read; this copy is the same map).
    auto map = std::make_unique<terrain::ElevationMap>();
    ToControllerMap(mapper.map(), truth.X_WB, truth.X_WB, scenario.elevation_map.noise_stddev,
                    controller.terrain.map.frame, 1, map.get());
    WriteVfaJson(scenario.name, seed, *map, looks, file);
    file.close();
    if (!file) throw std::runtime_error("cannot write " + options.out.string());
    out << "wrote " << options.out.string() << "\n";
  } catch (const std::exception& error) {
    err << "surefoot-sim vfa: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace surefoot::sim
