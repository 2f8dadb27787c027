#include "sim/scenario_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "config/config_loader.h"
#include "config/yaml_reader.h"
#include "model/algorithms.h"
#include "model/support_polygon.h"
#include "sim/cli_args.h"
#include "sim/elevation_map.h"
#include "sim/eval/json.h"
#include "sim/eval/terrain_json.h"
#include "sim/scenario.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"
#include "sim/telemetry.h"
#include "sim/terrain.h"

namespace surefoot::sim {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kRockMovedThreshold = 0.02;  // m: a rock displaced more than this has moved

// metrics.json's numbers: 9 significant digits, null where not finite.
std::string MetricNumber(double value) { return JsonNumber(value, 9); }

double TiltOf(const model::Matrix3& R_WB) { return std::acos(std::clamp(R_WB(2, 2), -1.0, 1.0)); }

// Records what a balance controller does, judged with the ground truth.
class BalanceRecorder {
 public:
  BalanceRecorder(const model::RobotModel& model, const Terrain& terrain, double cycle_s)
      : model_(model), terrain_(terrain), data_(model), cycle_s_(cycle_s) {}

  void Record(const ControllerActivity& a, const RobotTruth& truth, double time_s,
              BalanceMetrics* m) {
    if (a.balancing) {
      if (m->start_s < 0.0) m->start_s = time_s;
      m->balancing_s += cycle_s_;
    }
    const model::Vector3& p_WB = truth.X_WB.translation();
    if (a.standing) {
      const double error = p_WB.z() - terrain_.NominalHeightAt(p_WB.x(), p_WB.y()) -
                           a.stand_height_m;
      m->stand_height_m = a.stand_height_m;
      m->standing_s += cycle_s_;
      squared_error_sum_ += error * error;
      ++standing_cycles_;
      m->stand_height_rms_error_m = std::sqrt(squared_error_sum_ / static_cast<double>(standing_cycles_));
      m->stand_height_max_error_m = std::max(m->stand_height_max_error_m, std::abs(error));
    }
    if (a.lifted_leg < 0 || a.lifted_leg >= model::kNumLegs) {
      if (in_lift_) m->foot_lifts.back().completed = a.balancing;
      in_lift_ = false;
      return;
    }
    if (!in_lift_ || m->foot_lifts.back().leg != a.lifted_leg) {
      FootLiftRecord record;
      record.leg = a.lifted_leg;
      record.start_s = time_s;
      m->foot_lifts.push_back(record);
      in_lift_ = true;
    }
    FootLiftRecord& record = m->foot_lifts.back();
    if (!a.foot_up) return;
    record.up_s += cycle_s_;
    if (a.foot_held) record.held_s += cycle_s_;
    const auto k = static_cast<std::size_t>(a.lifted_leg);
    const model::Vector3& p_foot = truth.p_WF[k];
    record.max_clearance_m =
        std::max(record.max_clearance_m, p_foot.z() - terrain_.NominalHeightAt(p_foot.x(), p_foot.y()) -
                                             model_.foot_radius());
    model::Triangle2 others;
    std::size_t corner = 0;
    for (std::size_t leg = 0; leg < model::kNumLegs; ++leg) {
      if (leg != k) others[corner++] = truth.p_WF[leg].head<2>();
    }
    model::Configuration config{truth.X_WB, truth.q};
    model::CalcForwardKinematics(model_, config, &data_);
    const Eigen::Vector2d com = model::CalcCenterOfMass(model_, &data_).head<2>();
    record.min_com_margin_m =
        std::min(record.min_com_margin_m, model::CalcSupportMargin(others, com));
  }

 private:
  const model::RobotModel& model_;
  const Terrain& terrain_;
  model::RobotData data_;
  double cycle_s_;
  double squared_error_sum_ = 0.0;
  long standing_cycles_ = 0;
  bool in_lift_ = false;
};

}  // namespace

std::string UsageText() {
  return "usage: surefoot-sim run SCENARIO [--seed N] [--out DIR] [--duration S]\n"
         "                        [--controller daemon|wbc] [--variant NAME] [--no-probe]\n"
         "                        [--map | --blind] [--config DIR] [--telemetry-hz F]\n"
         "                        [--truth-to-controller] [--quiet]\n"
         "       surefoot-sim vfa SCENARIO --at X,Y [--seed N] [--out FILE.json]\n"
         "       surefoot-sim run --help\n"
         "       surefoot-sim emulate --help\n"
         "       surefoot-sim eval --help\n"
         "       surefoot-sim plot --help\n"
         "\n"
         "Runs a scenario (config/scenarios/*.yaml) headless with a controller in lock-step\n"
         "(controller 250 Hz, physics 1 kHz), faster than real time, and writes DIR/metrics.json\n"
         "and DIR/telemetry.csv (PlotJuggler-readable, time in the first column), and\n"
         "DIR/terrain.json (the terrain as built with the seed, for plots).\n"
         "\n"
         "  --seed N              terrain, sensor and solver seed (default: the scenario's)\n"
         "  --out DIR             output folder, created if missing (default out/run)\n"
         "  --duration S          simulated seconds at most (default: the scenario's)\n"
         "  --controller NAME     daemon (default): surefootd's controller assembly in lock-step:\n"
         "                        the staged stand-up with gravity feed-forward, the whole-body\n"
         "                        controller's stand once it ends, and the scenario's walk from\n"
         "                        its start: the probing walk (the stride TO's envelope pressed\n"
         "                        on each foothold before it is trusted) unless the scenario's\n"
         "                        walk.probe or --no-probe asks for the MPC-only baseline; the\n"
         "                        MPC at 100 Hz tracked by the WBC at 250 Hz;\n"
         "                        wbc: stand-up, then the whole-body controller's stand and the\n"
         "                        scenario's foot_lifts (three-leg stance); metrics.json then has\n"
         "                        a \"balance\" record\n"
         "  --variant NAME        the daemon controller's walk, whatever the scenario's walk.probe\n"
         "                        says: baseline (the MPC-only crawl, as --no-probe), probe-blind\n"
         "                        (the probing walk without the elevation map), probe-map (with\n"
         "                        it; exit 3 where this build cannot run it); default: the\n"
         "                        scenario's own choice\n"
         "  --config DIR          folder with robot.yaml, controller.yaml, sim.yaml (default "
         "config)\n"
         "  --telemetry-hz F      telemetry rows per simulated second, at most one per control\n"
         "                        cycle (default 50)\n"
         "  --truth-to-controller hand the controller the ground truth (debugging only)\n"
         "  --no-probe            the scenario's walk as the MPC-only baseline (walk --no-probe),\n"
         "                        whatever its `probe` key says (with --variant: only baseline)\n"
         "  --map, --blind        the scenario's probing walk on the elevation map (the simulated\n"
         "                        map fed to the controller: probe-map) or blind (probe-blind),\n"
         "                        whatever its use_map says (with --variant: where it agrees)\n"
         "  --quiet               no progress lines on stderr\n"
         "\n"
         "Exit: 0 run ended (see metrics.json for the outcome), 1 bad scenario or config file,\n"
         "2 bad arguments, 3 the --variant is unavailable in this build, 130 interrupted (Ctrl-C;\n"
         "what was recorded is written).\n"
         "\n"
         "vfa: the foothold adaptation of the four next footholds with the base standing at\n"
         "(X, Y) on the scenario's terrain (its elevation map, ray cast there), written as JSON\n"
         "(default out/vfa.json) for sim/plots/vfa_plot.py.\n";
}

const char* ToString(WalkVariant variant) {
  switch (variant) {
    case WalkVariant::kBaseline:
      return "baseline";
    case WalkVariant::kProbeBlind:
      return "probe-blind";
    case WalkVariant::kProbeMap:
      return "probe-map";
  }
  return "unknown";
}

std::optional<WalkVariant> ParseWalkVariant(std::string_view name) {
  for (WalkVariant v : {WalkVariant::kBaseline, WalkVariant::kProbeBlind, WalkVariant::kProbeMap}) {
    if (name == ToString(v)) return v;
  }
  return std::nullopt;
}

WalkVariant ResolveWalkVariant(const RunOptions& options, const Scenario& scenario) {
  if (options.variant) return *options.variant;
  const bool probe = scenario.walk && scenario.walk->probe && !options.no_probe;
  if (!probe) return WalkVariant::kBaseline;
  const bool use_map = options.use_map.value_or(scenario.walk->use_map);
  return use_map ? WalkVariant::kProbeMap : WalkVariant::kProbeBlind;
}

RunOptions ParseRunArguments(const std::vector<std::string>& args) {
  RunOptions options;
  bool have_scenario = false;
  bool have_variant = false;
  ArgReader reader(args);
  while (reader.Next()) {
    const std::string& flag = reader.flag();
    const bool inline_value = reader.has_inline_value();
    if (flag == "--seed") {
      options.seed = ParseSeed(flag, reader.Value());
    } else if (flag == "--out") {
      options.out_dir = reader.Value();
      if (options.out_dir.empty()) throw UsageError("--out needs a folder");
    } else if (flag == "--duration") {
      options.duration_s = ParsePositive(flag, reader.Value());
    } else if (flag == "--controller") {
      options.controller = reader.Value();
      if (options.controller != "daemon" && options.controller != "wbc") {
        throw UsageError("--controller " + options.controller + ": unknown (allowed: daemon, wbc)");
      }
    } else if (flag == "--variant") {
      const std::string name = reader.Value();
      const std::optional<WalkVariant> variant = ParseWalkVariant(name);
      if (!variant) {
        throw UsageError("--variant " + name +
                         ": unknown (allowed: baseline, probe-blind, probe-map)");
      }
      options.variant = *variant;
      have_variant = true;
    } else if (flag == "--config") {
      options.config_dir = reader.Value();
    } else if (flag == "--telemetry-hz") {
      options.telemetry_rate_hz = ParsePositive(flag, reader.Value());
    } else if (flag == "--truth-to-controller" && !inline_value) {
      options.truth_to_controller = true;
    } else if ((flag == "--map" || flag == "--blind") && !inline_value) {
      const bool use_map = flag == "--map";
      if (options.use_map && *options.use_map != use_map) {
        throw UsageError("--map and --blind exclude each other");
      }
      options.use_map = use_map;
    } else if (flag == "--quiet" && !inline_value) {
      options.quiet = true;
    } else if (flag == "--no-probe" && !inline_value) {
      options.no_probe = true;
    } else if (flag.rfind("-", 0) == 0 && flag.size() > 1) {
      throw UsageError("unknown option " + reader.arg());
    } else if (have_scenario) {
      throw UsageError("one scenario only, got a second: " + flag);
    } else {
      options.scenario = flag;
      have_scenario = true;
    }
  }
  if (!have_scenario) throw UsageError("run needs a SCENARIO file");
  if (options.variant && options.no_probe && *options.variant != WalkVariant::kBaseline) {
    throw UsageError(std::string("--no-probe and --variant ") + ToString(*options.variant) +
                     " contradict each other: --no-probe is the baseline (--variant baseline)");
  }
  if (options.use_map) {
    const char* flag = *options.use_map ? "--map" : "--blind";
    // --map is probe-map; --blind agrees with the two walks without the map.
    const bool map_variant = options.variant && *options.variant == WalkVariant::kProbeMap;
    if (options.variant && *options.use_map != map_variant) {
      throw UsageError(std::string(flag) + " and --variant " + ToString(*options.variant) +
                       " contradict each other: --map is the probing walk on the elevation map "
                       "(--variant probe-map), --blind any other");
    }
    if (*options.use_map && options.no_probe) {
      throw UsageError("--map and --no-probe contradict each other: the MPC-only baseline reads no "
                       "elevation map (--map is the probing walk on it, probe-map)");
    }
    if (options.controller != "daemon") {
      throw UsageError(std::string(flag) + " selects the daemon controller's walk; --controller " +
                       options.controller + " has none");
    }
  }
  if (have_variant && options.controller != "daemon") {
    throw UsageError("--variant selects the daemon controller's walk; --controller " +
                     options.controller + " has none");
  }
  return options;
}

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kGoalReached:
      return "goal_reached";
    case Outcome::kFell:
      return "fell";
    case Outcome::kTimeOut:
      return "time_out";
    case Outcome::kWalkStopped:
      return "walk_stopped";
    case Outcome::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

void WriteMetricsJson(const RunMetrics& m, const std::filesystem::path& path) {
  std::ostringstream json;
  json << "{\n";
  json << "  \"scenario\": " << JsonString(m.scenario) << ",\n";
  json << "  \"seed\": " << m.seed << ",\n";
  json << "  \"controller\": " << JsonString(m.controller) << ",\n";
  json << "  \"variant\": " << (m.variant.empty() ? "null" : JsonString(m.variant)) << ",\n";
  json << "  \"outcome\": " << JsonString(ToString(m.outcome)) << ",\n";
  json << "  \"time_s\": " << MetricNumber(m.time_s) << ",\n";
  json << "  \"duration_s\": " << MetricNumber(m.duration_s) << ",\n";
  json << "  \"wall_time_s\": " << MetricNumber(m.wall_time_s) << ",\n";
  json << "  \"real_time_factor\": "
       << MetricNumber(m.wall_time_s > 0.0 ? m.time_s / m.wall_time_s : 0.0) << ",\n";
  json << "  \"start_x_m\": " << MetricNumber(m.start_x_m) << ",\n";
  json << "  \"start_y_m\": " << MetricNumber(m.start_y_m) << ",\n";
  json << "  \"final_x_m\": " << MetricNumber(m.final_x_m) << ",\n";
  json << "  \"distance_m\": " << MetricNumber(m.distance_m) << ",\n";
  json << "  \"course_length_m\": " << MetricNumber(m.course_length_m) << ",\n";
  json << "  \"falls\": " << m.falls << ",\n";
  json << "  \"fall_time_s\": " << (m.falls > 0 ? MetricNumber(m.fall_time_s) : "null") << ",\n";
  json << "  \"walk_ended_s\": " << (m.walk_ended_s >= 0.0 ? MetricNumber(m.walk_ended_s) : "null")
       << ",\n";
  json << "  \"fall_reason\": " << (m.falls > 0 ? JsonString(m.fall_reason) : "null") << ",\n";
  json << "  \"fall_events\": [";
  for (std::size_t i = 0; i < m.fall_events.size(); ++i) {
    const FallEvent& e = m.fall_events[i];
    json << (i ? ", " : "") << "{\"time_s\": " << MetricNumber(e.time_s)
         << ", \"cause\": " << JsonString(e.cause) << ", \"detail\": " << JsonString(e.detail)
         << "}";
  }
  json << "],\n";
  json << "  \"legs_trapped\": " << m.legs_trapped << ",\n";
  json << "  \"trapped_legs\": [";
  for (std::size_t i = 0; i < m.trapped_legs.size(); ++i) {
    const TrapEpisode& t = m.trapped_legs[i];
    json << (i ? ",\n    " : "\n    ") << "{\"leg\": " << JsonString(std::string(model::LegName(t.leg)))
         << ", \"plank\": " << t.plank << ", \"part\": " << JsonString(std::string(ToString(t.part)))
         << ", \"start_s\": " << MetricNumber(t.start_s) << ", \"end_s\": " << MetricNumber(t.end_s)
         << ", \"max_force_n\": " << MetricNumber(t.max_force_n) << "}";
  }
  json << (m.trapped_legs.empty() ? "],\n" : "\n  ],\n");
  json << "  \"leg_part_contacts\": [";
  bool first_part = true;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    for (const LegPart part : {LegPart::kHip, LegPart::kThigh, LegPart::kCalf}) {
      const PartContactRecord& r =
          m.leg_part_contacts[static_cast<std::size_t>(leg)][static_cast<std::size_t>(part)];
      json << (first_part ? "\n    " : ",\n    ") << "{\"leg\": "
           << JsonString(std::string(model::LegName(leg)))
           << ", \"part\": " << JsonString(std::string(ToString(part)))
           << ", \"first_s\": " << (r.first_s >= 0.0 ? MetricNumber(r.first_s) : "null")
           << ", \"contact_s\": " << MetricNumber(r.contact_s) << ", \"episodes\": " << r.episodes
           << ", \"max_force_n\": " << MetricNumber(r.max_force_n) << "}";
      first_part = false;
    }
  }
  json << "\n  ],\n";
  json << "  \"min_base_height_m\": " << MetricNumber(m.min_base_height_m) << ",\n";
  json << "  \"max_tilt_deg\": " << MetricNumber(m.max_tilt_deg) << ",\n";
  json << "  \"feet_trapped\": " << m.trapped_feet.size() << ",\n";
  json << "  \"trapped_feet\": [";
  for (std::size_t i = 0; i < m.trapped_feet.size(); ++i) {
    json << (i ? ", " : "")
         << "{\"leg\": " << JsonString(std::string(model::LegName(m.trapped_feet[i].leg)))
         << ", \"time_s\": " << MetricNumber(m.trapped_feet[i].time_s) << "}";
  }
  json << "],\n";
  json << "  \"tilted_planks\": " << m.tilted_planks.size() << ",\n";
  json << "  \"tilted_plank_list\": [";
  for (std::size_t i = 0; i < m.tilted_planks.size(); ++i) {
    json << (i ? ", " : "") << "{\"index\": " << m.tilted_planks[i].first
         << ", \"max_tilt_deg\": " << MetricNumber(m.tilted_planks[i].second) << "}";
  }
  json << "],\n";
  json << "  \"missing_planks\": [";
  for (std::size_t i = 0; i < m.missing_planks.size(); ++i)
    json << (i ? ", " : "") << m.missing_planks[i];
  json << "],\n";
  json << "  \"broken_blocks\": " << m.broken_blocks.size() << ",\n";
  json << "  \"broken_block_list\": [";
  for (std::size_t i = 0; i < m.broken_blocks.size(); ++i)
    json << (i ? ", " : "") << m.broken_blocks[i];
  json << "],\n";
  json << "  \"moved_rocks\": " << m.moved_rocks << ",\n";
  json << "  \"max_rock_displacement_m\": " << MetricNumber(m.max_rock_displacement_m) << ",\n";
  json << "  \"telemetry_rows\": " << m.telemetry_rows << ",\n";
  json << "  \"max_contacts\": " << m.max_contacts << ",\n";
  json << "  \"max_self_contacts\": " << m.max_self_contacts << ",\n";
  json << "  \"dropped_contacts\": " << m.dropped_contacts << ",\n";
  if (!m.controller_json.empty()) json << "  " << m.controller_json << ",\n";
  const BalanceMetrics& b = m.balance;
  json << "  \"balance\": {\n";
  json << "    \"start_s\": " << (b.start_s >= 0.0 ? MetricNumber(b.start_s) : "null") << ",\n";
  json << "    \"balancing_s\": " << MetricNumber(b.balancing_s) << ",\n";
  json << "    \"standing_s\": " << MetricNumber(b.standing_s) << ",\n";
  json << "    \"stand_height_m\": " << MetricNumber(b.stand_height_m) << ",\n";
  json << "    \"stand_height_rms_error_m\": " << MetricNumber(b.stand_height_rms_error_m) << ",\n";
  json << "    \"stand_height_max_error_m\": " << MetricNumber(b.stand_height_max_error_m) << ",\n";
  json << "    \"foot_lifts_requested\": " << b.foot_lifts_requested << ",\n";
  json << "    \"foot_lifts\": [";
  for (std::size_t i = 0; i < b.foot_lifts.size(); ++i) {
    const FootLiftRecord& r = b.foot_lifts[i];
    json << (i ? ",\n      " : "\n      ") << "{\"leg\": "
         << JsonString(std::string(model::LegName(r.leg))) << ", \"start_s\": "
         << MetricNumber(r.start_s) << ", \"up_s\": " << MetricNumber(r.up_s)
         << ", \"held_s\": " << MetricNumber(r.held_s)
         << ", \"min_com_margin_m\": " << MetricNumber(r.min_com_margin_m)
         << ", \"max_clearance_m\": " << MetricNumber(r.max_clearance_m)
         << ", \"completed\": " << (r.completed ? "true" : "false") << "}";
  }
  json << (b.foot_lifts.empty() ? "]\n" : "\n    ]\n");
  json << "  }\n";
  json << "}\n";
  std::ofstream out(path, std::ios::out | std::ios::trunc | std::ios::binary);
  out << json.str();
  out.flush();
  if (!out) throw std::runtime_error("metrics: cannot write " + path.string());
}

RunMetrics RunScenario(const RunOptions& options, const ControllerFactory& make_controller,
                       const std::atomic<bool>* stop, const ProgressFunction& progress) {
  const Scenario scenario = LoadScenario(options.scenario);
  const config::RobotConfig robot_config =
      config::LoadRobotConfig(options.config_dir / "robot.yaml");
  const config::ControllerConfig controller_config =
      config::LoadControllerConfig(options.config_dir / "controller.yaml");
  const SimConfig config = LoadSimConfig(options.config_dir / "sim.yaml");
  const model::RobotModel model = model::RobotModel::LoadFromFile(robot_config.urdf);

  RunMetrics metrics;
  metrics.scenario = scenario.name;
  metrics.seed = options.seed.value_or(scenario.default_seed);
  metrics.controller = options.controller;
  const WalkVariant variant = ResolveWalkVariant(options, scenario);
  if (options.controller == "daemon") metrics.variant = ToString(variant);
  metrics.duration_s =
      options.duration_s.value_or(std::chrono::duration<double>(scenario.duration).count());
  metrics.course_length_m = scenario.course_length;

  const model::Vector12 q_stance(robot_config.nominal_stance.data());
  Simulation sim(model, config, scenario.terrain, scenario.start, q_stance, metrics.seed);
  // The probing walk on the map (probe-map: --variant, --map or the scenario's walk.use_map) is
  // fed the ray caster's map; the others are fed none.
  std::optional<ElevationMapper> mapper;
  if (options.controller == "daemon" && variant == WalkVariant::kProbeMap) {
    mapper.emplace(sim.terrain(), scenario.elevation_map, ElevationMapSeed(metrics.seed));
  }
  const std::unique_ptr<Controller> made =
      make_controller(ControllerContext{model, robot_config, controller_config,
                                        config.world.gravity_mps2, options.controller, scenario,
                                        variant});
  Controller& controller = *made;

  // Lock-step: a whole number of physics steps per control cycle.
  const double dt = sim.world().dt();
  const double control_rate_hz = controller_config.loops.wbc_rate_hz;
  const auto steps_per_cycle = static_cast<int>(std::lround(1.0 / (control_rate_hz * dt)));
  if (steps_per_cycle < 1 || std::abs(steps_per_cycle * dt * control_rate_hz - 1.0) > 1e-9) {
    throw std::runtime_error("sim.yaml: world.time_step_s = " + std::to_string(dt) +
                             " does not divide the controller period 1 / loops.wbc_rate_hz = " +
                             std::to_string(1.0 / control_rate_hz) + " s");
  }
  const long cycles_per_second = std::lround(control_rate_hz);
  const int telemetry_every =
      std::max(1, static_cast<int>(std::lround(control_rate_hz / options.telemetry_rate_hz)));
  const auto cycles = static_cast<long>(std::llround(metrics.duration_s * control_rate_hz));

  SimHardware& hardware = sim.hardware();
  if (hardware.Init() != hal::TransitionStatus::kOk ||
      hardware.Configure() != hal::TransitionStatus::kOk) {
    throw std::runtime_error("sim hardware: " + hardware.last_error());
  }
  hal::RobotState state;
  hal::RobotCommand command;
  hardware.Read(&state);
  controller.Reset(state);
  if (hardware.Activate() != hal::TransitionStatus::kOk) {
    throw std::runtime_error("sim hardware: " + hardware.last_error());
  }

  std::filesystem::create_directories(options.out_dir);
  const std::vector<std::string> controller_columns = controller.TelemetryColumnNames();
  std::vector<double> controller_values(controller_columns.size(), 0.0);
  TelemetryWriter telemetry(options.out_dir / "telemetry.csv", controller_columns);
  const RobotSim& robot = sim.robot();
  const Terrain& terrain = sim.terrain();
  WriteTerrainJson(terrain, metrics.scenario, metrics.seed, options.out_dir / "terrain.json");
  TerrainTruth terrain_truth;
  metrics.start_x_m = robot.truth().X_WB.translation().x();
  metrics.start_y_m = robot.truth().X_WB.translation().y();
  metrics.min_base_height_m = std::numeric_limits<double>::infinity();
  std::array<bool, model::kNumLegs> trapped{};
  RunJudge judge(config.evaluation, robot.total_mass() * config.world.gravity_mps2);
  const double cycle_s = 1.0 / control_rate_hz;
  // Contact counts of every physics step, not only the cycle's last.
  const int contact_hook = sim.world().AddPostStepHook([&metrics, &sim](double) {
    metrics.max_contacts = std::max(metrics.max_contacts, sim.world().num_contacts());
    metrics.max_self_contacts =
        std::max(metrics.max_self_contacts, sim.world().num_self_contacts());
    metrics.dropped_contacts += sim.world().dropped_contacts();
  });
  const Clock::time_point wall_start = Clock::now();
  BalanceRecorder balance(model, terrain, 1.0 / control_rate_hz);
  metrics.balance.foot_lifts_requested = static_cast<int>(scenario.foot_lifts.size());

  Outcome outcome = Outcome::kTimeOut;
  double walk_ended_s = -1.0;  // when the controller's walk ended on its own
  for (long cycle = 0; cycle < cycles; ++cycle) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      outcome = Outcome::kInterrupted;
      break;
    }
    hardware.Read(&state);
    if (options.truth_to_controller) controller.ObserveGroundTruth(robot.truth());
    if (mapper && mapper->Update(state.stamp, robot.truth().X_WB)) {
      controller.ObserveElevationMap(mapper->map(), robot.truth().X_WB,
                                     scenario.elevation_map.noise_stddev);
    }
    controller.Step(state.stamp, state, &command);
    hardware.Write(command);
    for (int k = 0; k < steps_per_cycle; ++k) sim.Step();

    const RobotTruth& truth = robot.truth();
    const double time_s = std::chrono::duration<double>(sim.world().time()).count();
    const model::Vector3& p_WB = truth.X_WB.translation();
    const double height = p_WB.z() - terrain.NominalHeightAt(p_WB.x(), p_WB.y());
    const double tilt = TiltOf(truth.X_WB.linear());
    metrics.time_s = time_s;
    metrics.final_x_m = p_WB.x();
    metrics.distance_m = p_WB.x() - metrics.start_x_m;
    metrics.min_base_height_m = std::min(metrics.min_base_height_m, height);
    metrics.max_tilt_deg = std::max(metrics.max_tilt_deg, tilt * 180.0 / std::numbers::pi);
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      const auto k = static_cast<std::size_t>(leg);
      const bool under = terrain.IsUnderPlank(truth.p_WF[k]);
      if (under && !trapped[k]) metrics.trapped_feet.push_back(TrappedFoot{leg, time_s});
      trapped[k] = under;
    }
    terrain.CalcTruth(&terrain_truth);
    const ControllerActivity activity = controller.activity();
    balance.Record(activity, truth, time_s, &metrics.balance);
    if (activity.walk_ended && walk_ended_s < 0.0) walk_ended_s = metrics.walk_ended_s = time_s;

    judge.Observe(time_s, cycle_s, truth, height);
    const bool fallen = judge.fallen();
    metrics.falls = judge.falls();
    metrics.legs_trapped = judge.legs_trapped();
    if ((cycle + 1) % telemetry_every == 0) {
      double max_tilt = 0.0;
      for (const PlankTruth& plank : terrain_truth.planks)
        max_tilt = std::max(max_tilt, plank.max_tilt);
      TelemetryFrame frame{time_s,
                           &truth,
                           &state,
                           &command,
                           &hardware.motor_torques(),
                           terrain_truth.tilted_planks,
                           terrain_truth.broken_blocks,
                           max_tilt,
                           nullptr};
      if (!controller_values.empty()) {
        controller.CalcTelemetry(controller_values.data());
        frame.controller_values = controller_values.data();
      }
      telemetry.Write(frame);
    }
    if (progress && (cycle + 1) % cycles_per_second == 0) {
      metrics.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
      metrics.telemetry_rows = telemetry.rows();
      progress(metrics);
    }
    if (fallen && config.evaluation.stop_on_fall) {
      outcome = Outcome::kFell;
      break;
    }
    if (p_WB.x() >= scenario.course_length) {
      outcome = Outcome::kGoalReached;
      break;
    }
    if (walk_ended_s >= 0.0 && time_s >= walk_ended_s + kStandAfterWalkStop_s && !fallen) {
      outcome = Outcome::kWalkStopped;
      break;
    }
  }
  sim.world().RemoveHook(contact_hook);
  hardware.Deactivate();
  telemetry.Flush();
  metrics.outcome = outcome;
  metrics.falls = judge.falls();
  metrics.fall_events = judge.fall_events();
  if (!metrics.fall_events.empty()) {
    metrics.fall_time_s = metrics.fall_events.front().time_s;
    metrics.fall_reason = metrics.fall_events.front().cause;
  }
  metrics.trapped_legs = judge.trap_episodes();
  metrics.legs_trapped = judge.legs_trapped();
  metrics.leg_part_contacts = judge.part_contacts();
  metrics.controller_json = controller.MetricsJson();
  metrics.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  metrics.telemetry_rows = telemetry.rows();
  terrain.CalcTruth(&terrain_truth);
  for (const PlankTruth& plank : terrain_truth.planks) {
    if (plank.tilted)
      metrics.tilted_planks.emplace_back(plank.index, plank.max_tilt * 180.0 / std::numbers::pi);
  }
  metrics.missing_planks = terrain_truth.missing_planks;
  for (const BlockTruth& block : terrain_truth.blocks) {
    if (block.broken) metrics.broken_blocks.push_back(block.index);
  }
  for (const RockTruth& rock : terrain_truth.rocks) {
    if (rock.displacement > kRockMovedThreshold) ++metrics.moved_rocks;
    metrics.max_rock_displacement_m = std::max(metrics.max_rock_displacement_m, rock.displacement);
  }
  if (!std::isfinite(metrics.min_base_height_m)) metrics.min_base_height_m = 0.0;
  WriteMetricsJson(metrics, options.out_dir / "metrics.json");
  return metrics;
}

int RunCommandLine(const std::vector<std::string>& args, const ControllerFactory& make_controller,
                   std::ostream& out, std::ostream& err, const std::atomic<bool>* stop) {
  if (args.empty()) {
    err << "surefoot-sim: a command is needed\n" << UsageText();
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    out << UsageText();
    return 0;
  }
  if (args[0] != "run") {
    err << "surefoot-sim: unknown command " << args[0] << "\n" << UsageText();
    return 2;
  }
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      out << UsageText();
      return 0;
    }
  }
  RunOptions options;
  try {
    options = ParseRunArguments(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const UsageError& error) {
    err << "surefoot-sim run: " << error.what() << "\n" << UsageText();
    return 2;
  }
  const ProgressFunction progress = [&err, &options](const RunMetrics& m) {
    if (options.quiet) return;
    char line[256];
    std::snprintf(line, sizeof(line),
                  "[%s seed %llu] t %.0f/%.0f s  x %.3f m (goal %.2f)  falls %d  tilted %zu  "
                  "legs trapped %d  RTF %.1fx\n",
                  m.scenario.c_str(), static_cast<unsigned long long>(m.seed), m.time_s,
                  m.duration_s, m.final_x_m, m.course_length_m, m.falls, m.tilted_planks.size(),
                  m.legs_trapped, m.wall_time_s > 0.0 ? m.time_s / m.wall_time_s : 0.0);
    err << line << std::flush;
  };
  RunMetrics metrics;
  try {
    metrics = RunScenario(options, make_controller, stop, progress);
  } catch (const VariantUnavailable& error) {
    err << "surefoot-sim run: " << error.what() << "\n";
    return 3;
  } catch (const std::exception& error) {
    err << "surefoot-sim: " << error.what() << "\n";
    return 1;
  }
  char summary[512];
  std::snprintf(summary, sizeof(summary),
                "%s: %s after %.3f s (RTF %.1fx): distance %.3f m, falls %d%s%s, legs trapped "
                "%d, tilted planks %zu, broken blocks %zu; wrote %s\n",
                metrics.scenario.c_str(), ToString(metrics.outcome), metrics.time_s,
                metrics.wall_time_s > 0.0 ? metrics.time_s / metrics.wall_time_s : 0.0,
                metrics.distance_m, metrics.falls, metrics.falls > 0 ? " (" : "",
                metrics.falls > 0 ? (metrics.fall_reason + ")").c_str() : "", metrics.legs_trapped,
                metrics.tilted_planks.size(), metrics.broken_blocks.size(),
                (options.out_dir / "metrics.json").string().c_str());
  out << summary;
  const BalanceMetrics& b = metrics.balance;
  if (b.start_s >= 0.0) {
    int completed = 0;
    double min_margin = std::numeric_limits<double>::infinity();
    for (const FootLiftRecord& r : b.foot_lifts) {
      completed += r.completed ? 1 : 0;
      min_margin = std::min(min_margin, r.min_com_margin_m);
    }
    std::snprintf(summary, sizeof(summary),
                  "balance: from %.3f s, stand height error rms %.2f mm max %.2f mm over %.1f s; "
                  "foot lifts %d of %d completed, smallest CoM margin %.1f mm\n",
                  b.start_s, 1e3 * b.stand_height_rms_error_m, 1e3 * b.stand_height_max_error_m,
                  b.standing_s, completed, b.foot_lifts_requested,
                  std::isfinite(min_margin) ? 1e3 * min_margin : 0.0);
    out << summary;
  }
  return metrics.outcome == Outcome::kInterrupted ? 130 : 0;
}

}  // namespace surefoot::sim
