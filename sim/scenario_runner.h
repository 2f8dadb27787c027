#pragma once
/// @file
/// Headless scenario runs: `surefoot-sim run SCENARIO [options]` steps a Simulation with a
/// Controller in lock-step (controller at the WBC rate, 250 Hz; physics at 1 kHz), as fast as the
/// machine allows, and writes DIR/metrics.json (the outcome and what happened to the terrain) and
/// DIR/telemetry.csv (sim/telemetry.h). Runs are deterministic: the same scenario, seed and
/// configuration give byte-identical telemetry.
///
/// Ground truth is used to judge the run (falls, trapped feet, distance; for a balance controller
/// such as `--controller wbc`, the stand height error and, while a foot is lifted, the true CoM's
/// margin inside the support triangle, from what Controller::activity says it is doing) and for
/// telemetry; the controller sees only hal::RobotState unless `--truth-to-controller` is given.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "model/robot_model.h"
#include "sim/controller.h"
#include "sim/run_judge.h"

namespace surefoot::sim {

/// The controller variant of a daemon-controller run's walk (`surefoot-sim run --variant`):
/// the MPC-only crawl (`surefootctl walk --no-probe`), or the probing walk blind or with the
/// elevation map. sim/daemon_controller.h maps each to the walk it commands (WalkRequestOf).
enum class WalkVariant { kBaseline, kProbeBlind, kProbeMap };
/// "baseline", "probe-blind", "probe-map".
const char* ToString(WalkVariant variant);
/// The variant named `name` (as ToString spells it); empty if there is none.
std::optional<WalkVariant> ParseWalkVariant(std::string_view name);

/// A variant that this build cannot run (`surefoot-sim run` exits 3): what() begins with
/// "unavailable: " and says what is missing.
class VariantUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What `surefoot-sim run` was asked to do: a value.
struct RunOptions {
  std::filesystem::path scenario;               ///< config/scenarios/*.yaml
  std::optional<std::uint64_t> seed;            ///< the scenario's default seed if empty
  std::filesystem::path out_dir = "out/run";    ///< created if missing
  std::optional<double> duration_s;             ///< the scenario's duration if empty; > 0
  std::string controller = "daemon";            ///< "daemon" (surefootd's assembly) or "wbc"
  /// The daemon controller's walk (--variant); empty: the scenario's walk.probe and --no-probe
  /// decide (ResolveWalkVariant).
  std::optional<WalkVariant> variant;
  std::filesystem::path config_dir = "config";  ///< robot.yaml, controller.yaml, sim.yaml
  double telemetry_rate_hz = 50.0;              ///< rows per simulated second, > 0; at most one
                                                ///< row per control cycle
  bool truth_to_controller = false;             ///< hand the controller the ground truth too
  bool quiet = false;                           ///< no progress lines
  bool no_probe = false;                        ///< the scenario's walk without probing; with
                                                ///< a variant, only kBaseline (else UsageError)
};

struct Scenario;

/// What a controller is built from: the run's model, configuration and scenario.
struct ControllerContext {
  const model::RobotModel& model;
  const config::RobotConfig& robot;
  const config::ControllerConfig& controller;
  double gravity_mps2;
  const std::string& name;    ///< RunOptions::controller ("daemon" or "wbc")
  const Scenario& scenario;   ///< e.g. its foot_lifts, for the WBC
  /// The walk the daemon controller commands: kBaseline (the MPC-only crawl) or kProbeBlind (the
  /// probing walk), as the runner resolved it from --variant, --no-probe and the scenario's
  /// walk.probe (ResolveWalkVariant); kProbeMap where asked for (the factory refuses what it
  /// cannot run with VariantUnavailable).
  WalkVariant variant = WalkVariant::kBaseline;
};
/// Builds the run's controller. The sim library has none of its own: surefoot-sim passes one
/// that builds the daemon's (sim/daemon_controller.h, library surefoot::sim_daemon) or the WBC
/// (sim/wbc_controller.h) by `name`.
using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;

/// Bad command-line arguments (exit code 2); what() says which and why.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The usage text of `surefoot-sim` (for --help and usage errors).
std::string UsageText();

/// The walk that a daemon-controller run of `scenario` commands: options.variant where given,
/// else kProbeBlind if the scenario's walk probes (walk.probe, default true) and --no-probe was
/// not given, else kBaseline (also for a scenario without a walk).
WalkVariant ResolveWalkVariant(const RunOptions& options, const Scenario& scenario);

/// Parses the arguments after `run` (e.g. {"config/scenarios/planks.yaml", "--seed", "2"}).
/// Throws UsageError naming the offending argument.
RunOptions ParseRunArguments(const std::vector<std::string>& args);

/// How a run ended. kWalkStopped: the controller ended its walk on its own (e.g. RETURN_SAFE)
/// and the robot then stood for kStandAfterWalkStop_s without falling.
enum class Outcome { kGoalReached, kFell, kTimeOut, kInterrupted, kWalkStopped };
inline constexpr double kStandAfterWalkStop_s = 10.0;
const char* ToString(Outcome outcome);

/// One time a foot centre went under a plank (rising edge of Terrain::IsUnderPlank; the older,
/// foot-only record, kept beside the trapped legs of RunJudge).
struct TrappedFoot {
  int leg = 0;
  double time_s = 0.0;
};

/// One three-leg stance as the runner saw it (Controller::activity, judged with the ground truth).
struct FootLiftRecord {
  int leg = 0;
  double start_s = -1.0;  ///< when the sequence began (CoM shift)
  double up_s = 0.0;      ///< time the foot was planned off the ground (lift, hold, lower)
  double held_s = 0.0;    ///< time it was held up
  /// Smallest margin of the true CoM inside the triangle of the other three true feet, while
  /// the foot was up (m; negative: outside).
  double min_com_margin_m = std::numeric_limits<double>::infinity();
  double max_clearance_m = 0.0;  ///< highest true foot centre above the terrain, less the radius
  bool completed = false;        ///< put down and back in the four-leg stand
};

/// What a balance controller did (from Controller::activity): a value.
struct BalanceMetrics {
  double start_s = -1.0;  ///< first cycle balancing, -1 if never
  double balancing_s = 0.0;
  /// True trunk height above the terrain against the stand height, over the cycles `standing`.
  double standing_s = 0.0;
  double stand_height_m = 0.0;
  double stand_height_rms_error_m = 0.0;
  double stand_height_max_error_m = 0.0;
  int foot_lifts_requested = 0;  ///< the scenario's foot_lifts
  std::vector<FootLiftRecord> foot_lifts;
};

/// The result of a run, as written to metrics.json: a value.
///
/// metrics.json holds one object with these fields (SI units; null where a value does not apply):
///  - scenario, seed, controller, outcome ("goal_reached", "fell", "time_out", "interrupted",
///    "walk_stopped": the controller ended its walk and the robot then stood kStandAfterWalkStop_s),
///    walk_ended_s (when it ended it, null if never),
///    time_s, duration_s, wall_time_s, real_time_factor (time_s / wall_time_s), start_x_m,
///    start_y_m, final_x_m, distance_m, course_length_m, min_base_height_m, max_tilt_deg, telemetry_rows;
///  - falls (number of falls), fall_time_s and fall_reason (the first fall event's time and cause,
///    null without one) and fall_events: [{time_s, cause, detail}], every start of a fall cause
///    (causes "height", "tilt", "trunk_on_terrain", "thigh_on_terrain"; sim/run_judge.h);
///  - legs_trapped (legs trapped beneath a plank at least once) and trapped_legs: [{leg ("FR"..),
///    plank, part ("hip", "thigh", "calf", "foot"), start_s, end_s, max_force_n}], every trapping
///    (the definition at PlankOnLeg, sim/ground_truth.h);
///  - leg_part_contacts: [{leg, part, first_s, contact_s, episodes, max_force_n}] for the hip,
///    thigh and calf of every leg (12 entries), their contacts with the terrain;
///  - feet_trapped and trapped_feet: [{leg, time_s}] (foot centres under a plank, the older
///    record);
///  - tilted_planks and tilted_plank_list: [{index, max_tilt_deg}], missing_planks: [index],
///    broken_blocks and broken_block_list: [index], moved_rocks, max_rock_displacement_m;
///  - max_contacts (most contact points in one physics step, sampled once per control cycle),
///    max_self_contacts (the robot against itself), dropped_contacts (robot contacts recorded
///    without force feedback, 0 unless World::kMaxFeedbackContacts was exceeded);
///  - balance: {start_s, balancing_s, standing_s, stand_height_m, stand_height_rms_error_m,
///    stand_height_max_error_m, foot_lifts_requested, foot_lifts: [{leg, start_s, up_s, held_s,
///    min_com_margin_m, max_clearance_m, completed}]}.
struct RunMetrics {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string controller;
  std::string variant;  ///< ToString(RunOptions::variant); empty for --controller wbc
  Outcome outcome = Outcome::kTimeOut;
  double time_s = 0.0;      ///< simulated time run
  double duration_s = 0.0;  ///< simulated time allowed
  double wall_time_s = 0.0;
  /// The controller's own members (Controller::MetricsJson), JSON text; empty: none.
  std::string controller_json;
  double start_x_m = 0.0;
  double start_y_m = 0.0;        ///< the base's start in W (the odometry frame's origin)
  double final_x_m = 0.0;
  double distance_m = 0.0;       ///< final_x - start_x, along the course (x of W)
  double course_length_m = 0.0;  ///< goal: base x >= this
  int falls = 0;
  double fall_time_s = -1.0;       ///< first fall, -1 if none
  double walk_ended_s = -1.0;      ///< when the controller ended its walk on its own, -1 if never
  std::string fall_reason;         ///< the first fall event's cause, empty if none
  std::vector<FallEvent> fall_events;
  double min_base_height_m = 0.0;  ///< over the terrain's nominal height
  double max_tilt_deg = 0.0;
  int legs_trapped = 0;
  std::vector<TrapEpisode> trapped_legs;
  /// [leg][LegPart]: hip, thigh, calf (the foot's entry unused)
  std::array<std::array<PartContactRecord, kNumLegParts>, model::kNumLegs> leg_part_contacts{};
  std::vector<TrappedFoot> trapped_feet;
  int max_contacts = 0;
  int max_self_contacts = 0;
  long dropped_contacts = 0;
  std::vector<std::pair<int, double>> tilted_planks;  ///< (plank index, max tilt deg)
  std::vector<int> missing_planks;
  std::vector<int> broken_blocks;
  int moved_rocks = 0;  ///< rocks displaced more than 2 cm
  double max_rock_displacement_m = 0.0;
  int telemetry_rows = 0;
  BalanceMetrics balance;
};

/// Writes `metrics` as JSON to `path`. Throws std::runtime_error naming the path on failure.
void WriteMetricsJson(const RunMetrics& metrics, const std::filesystem::path& path);

/// Called about once per simulated second with the metrics so far (progress lines, tests).
using ProgressFunction = std::function<void(const RunMetrics& so_far)>;

/// Runs `options`: loads the scenario, robot.yaml (its URDF and nominal stance), controller.yaml
/// (loops.wbc_rate_hz, stand_up) and sim.yaml (config::ConfigError on a bad file), runs until the
/// goal, a fall (if the config stops on falls), the duration, or `stop` becoming true (SIGINT), and
/// writes metrics.json and telemetry.csv into options.out_dir whatever ended the run. Throws
/// std::runtime_error (or config::ConfigError) when a file cannot be read or written.
RunMetrics RunScenario(const RunOptions& options, const ControllerFactory& make_controller,
                       const std::atomic<bool>* stop, const ProgressFunction& progress);

/// The whole command line of `surefoot-sim` (argv[0] excluded): returns the exit code. 0: the
/// run ended (whatever its outcome) or --help; 1: a bad scenario or config file, or an I/O error
/// (the message on `err`); 2: bad arguments (message and usage on `err`); 3: the --variant is
/// unavailable in this build (VariantUnavailable; nothing written); 130: interrupted by `stop`
/// (metrics and telemetry still written).
int RunCommandLine(const std::vector<std::string>& args, const ControllerFactory& make_controller,
                   std::ostream& out, std::ostream& err, const std::atomic<bool>* stop);

}  // namespace surefoot::sim
