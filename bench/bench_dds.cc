// DDS bridge figures over loopback UDP (two Cyclone domains of this process on one external
// domain, so that samples take the network path, as between surefootctl and surefootd):
//   BM_CommandToHandoff  operator's dds_write -> the validated command in the supervisor's
//                        CommandQueue (what the rt side can see next);
//   BM_CommandRoundTrip  operator's dds_write -> the reply taken by the operator;
//   BM_TelemetryRate     telemetry at a configured rate for 2 s: published and received per
//                        second, and the fraction lost (best effort);
//   BM_CommandToRtThread operator's stand -> the rt loop took it (DaemonState::applied_intent),
//                        through the supervisor thread at 50 Hz (and 250 Hz), on the daemon's
//                        real RtScheduler over FakeHardware (tests/dds/rt_wiring.h);
//   BM_CommandToRtThreadDaemon  the same through surefootd's own wiring: the Daemon (its
//                        Sequencer on the supervisor thread at the default 50 Hz) and
//                        DaemonBridgeHooks, over FakeHardware;
//   BM_EStopToRtThread/N operator's e-stop -> latched by the rt loop (the intake's RequestEStop,
//                        on Cyclone's receive thread), with a flood of N commands/s from another
//                        participant (0: none); arrival_* from the intake's call.
//   ...Secure            BM_CommandToHandoff, BM_CommandRoundTrip and BM_TelemetryRate/1000
//                        with DDS Security on both sides (config/dds/cyclonedds-security.xml,
//                        the build's test PKI: daemon and operator identities; encrypted data,
//                        signed messages), where the build made the PKI (tests/dds).
// Latencies: p50/p99/max counters in microseconds over all iterations.
//   build/release/bench/bench_dds --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "daemon/dds_bridge.h"
#include "idl/dds_topics.h"
#if SUREFOOT_BENCH_RT_WIRING
#include "daemon/bridge_wiring.h"
#include "daemon/daemon.h"
#include "tests/dds/rt_wiring.h"
#endif

namespace {

using namespace surefoot;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kLoopbackConfigUri =
    "file://" SUREFOOT_SOURCE_DIR "/config/dds/cyclonedds-loopback.xml";

std::string ExternalDomain(const std::string& base) {
  return base + ",<Domain Id=\"any\"><Discovery><ExternalDomainId>0</ExternalDomainId></Discovery></Domain>";
}

enum class Security { kOff, kOn };

// A domain's configuration: CYCLONEDDS_URI on the external domain, with kOn the shipped security
// configuration and `identity` of the test PKI (Cyclone expands the two variables when the
// domain is created, right after this returns).
std::string DomainConfig(Security security, [[maybe_unused]] const char* identity) {
  const std::string base = ExternalDomain(std::getenv("CYCLONEDDS_URI"));
  if (security == Security::kOff) return base;
#ifdef SUREFOOT_BENCH_PKI
  setenv("SUREFOOT_DDS_PKI", SUREFOOT_BENCH_PKI, 1);
  setenv("SUREFOOT_DDS_IDENTITY", identity, 1);
  return base + ",file://" SUREFOOT_SOURCE_DIR "/config/dds/cyclonedds-security.xml";
#else
  std::abort();  // the secure benchmarks are only registered with a PKI
#endif
}

// A bridge in its own domain with a standing robot (or the given hooks), and an operator in
// another.
struct Setup {
  Setup(double telemetry_rate_hz, const std::string& robot_name,
        std::optional<daemon::BridgeHooks> hooks = std::nullopt, Security security = Security::kOff)
      : config(MakeConfig(telemetry_rate_hz, robot_name)),
        daemon_domain(11, DomainConfig(security, "daemon")),
        operator_domain(12, DomainConfig(security, "operator")),
        bridge(Config(), hooks ? *hooks : Hooks()),
        participant(operator_domain.id()),
        command_topic(participant),
        reply_topic(participant),
        telemetry_topic(participant),
        commands(participant, command_topic, dds::CommandWriterQos(config.robot, milliseconds(500))),
        replies(participant, reply_topic, dds::ReplyQos(config.robot)),
        telemetry(participant, telemetry_topic, dds::TelemetryQos(config.robot)) {
    bridge.Start();
  }

  static daemon::BridgeConfig MakeConfig(double rate, const std::string& robot) {
    setenv("CYCLONEDDS_URI", kLoopbackConfigUri.c_str(), 0);
    daemon::BridgeConfig c;
    c.robot = robot + "-" + std::to_string(getpid());
    c.domain = 11;
    c.telemetry_rate_hz = rate;
    c.log = false;
    // The benchmarks' operator sends hundreds of commands a second, far above an operator's 20.
    c.intake.writer_rate_hz = 1000.0;
    c.intake.writer_burst = 1000;
    c.intake.global_rate_hz = 5000.0;
    c.intake.global_burst = 5000;
    return c;
  }
  const daemon::BridgeConfig& Config() const { return config; }
  daemon::BridgeHooks Hooks() {
    daemon::BridgeHooks hooks;
    // A supervisor that takes every command at once (the bridge replies once it is taken).
    hooks.read_snapshot = [this](daemon::RobotSnapshot* s) {
      s->mode = daemon::OperatorMode::kStanding;
      daemon::ValidatedCommand taken;
      while (handoff.Pop(&taken)) applied = taken.id;
      s->applied_command_id = applied;
    };
    hooks.request_estop = [] { return std::uint64_t{0}; };
    hooks.request_stop = [] { return std::uint64_t{0}; };
    hooks.commands = &handoff;
    return hooks;
  }

  surefoot_Command Make(surefoot_CommandKind kind) {
    surefoot_Command command{};
    command.session = 42;
    command.sequence_number = ++sequence;
    command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
    command.kind = kind;
    return command;
  }
  surefoot_Command Stand() { return Make(surefoot_CMD_STAND); }

  daemon::BridgeConfig config;
  dds::Domain daemon_domain;
  dds::Domain operator_domain;
  daemon::CommandQueue handoff;
  std::uint64_t applied = 0;  // the bridge's thread only
  daemon::DdsBridge bridge;
  dds::Participant participant;
  dds::Topic<surefoot_Command> command_topic;
  dds::Topic<surefoot_Reply> reply_topic;
  dds::Topic<surefoot_Telemetry> telemetry_topic;
  dds::Writer<surefoot_Command> commands;
  dds::Reader<surefoot_Reply> replies;
  dds::Reader<surefoot_Telemetry> telemetry;
  std::uint64_t sequence = 0;
};

void ReportLatencies(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = us.back();
}

void CommandToHandoff(benchmark::State& state, Security security) {
  Setup setup(10.0, "bench-handoff", std::nullopt, security);
  if (!setup.commands.WaitForReaders(1, seconds(10))) {
    state.SkipWithError("the bridge's command reader did not match");
    return;
  }
  std::vector<double> us;
  for (auto _ : state) {
    const surefoot_Command command = setup.Stand();
    const std::uint64_t handed = setup.handoff.pushed();
    const auto start = Clock::now();
    setup.commands.Write(command);
    while (setup.handoff.pushed() <= handed) {
      std::this_thread::yield();  // two cores: leave one to the bridge and Cyclone
    }
    const auto end = Clock::now();
    const double elapsed = std::chrono::duration<double>(end - start).count();
    state.SetIterationTime(elapsed);
    us.push_back(elapsed * 1e6);
    std::this_thread::sleep_for(milliseconds(1));  // the bridge answers before the next one
  }
  ReportLatencies(state, us);
}
void BM_CommandToHandoff(benchmark::State& state) { CommandToHandoff(state, Security::kOff); }
BENCHMARK(BM_CommandToHandoff)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

void CommandRoundTrip(benchmark::State& state, Security security) {
  Setup setup(10.0, "bench-roundtrip", std::nullopt, security);
  if (!setup.commands.WaitForReaders(1, seconds(10)) || !setup.replies.WaitForWriters(1, seconds(10))) {
    state.SkipWithError("the bridge did not match");
    return;
  }
  std::vector<double> us;
  for (auto _ : state) {
    const surefoot_Command command = setup.Stand();
    const auto start = Clock::now();
    setup.commands.Write(command);
    bool answered = false;
    while (!answered) {
      setup.replies.TakeEach([&](const surefoot_Reply& reply, const dds_sample_info_t&) {
        answered = answered || reply.sequence_number == command.sequence_number;
      });
      if (!answered) std::this_thread::yield();
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(elapsed);
    us.push_back(elapsed * 1e6);
    std::this_thread::sleep_for(milliseconds(1));  // as in BM_CommandToHandoff
  }
  ReportLatencies(state, us);
}
void BM_CommandRoundTrip(benchmark::State& state) { CommandRoundTrip(state, Security::kOff); }
BENCHMARK(BM_CommandRoundTrip)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

void TelemetryRate(benchmark::State& state, Security security) {
  const double rate = static_cast<double>(state.range(0));
  Setup setup(rate, "bench-telemetry-" + std::to_string(state.range(0)), std::nullopt, security);
  if (!setup.telemetry.WaitForWriters(1, seconds(10))) {
    state.SkipWithError("the bridge's telemetry writer did not match");
    return;
  }
  std::this_thread::sleep_for(milliseconds(200));  // the writer has matched the reader too
  for (auto _ : state) {
    setup.telemetry.TakeEach([](const surefoot_Telemetry&, const dds_sample_info_t&) {});
    const auto published_before = setup.bridge.stats().telemetry_published;
    std::uint64_t received = 0;
    const auto start = Clock::now();
    while (Clock::now() - start < seconds(2)) {
      received += static_cast<std::uint64_t>(
          setup.telemetry.TakeEach([](const surefoot_Telemetry&, const dds_sample_info_t&) {}));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const auto published = setup.bridge.stats().telemetry_published - published_before;
    state.counters["published_per_s"] = static_cast<double>(published) / elapsed;
    state.counters["received_per_s"] = static_cast<double>(received) / elapsed;
    state.counters["lost_fraction"] =
        published > 0 ? 1.0 - static_cast<double>(received) / static_cast<double>(published) : 0.0;
    state.counters["late_ticks"] = static_cast<double>(setup.bridge.stats().telemetry_late);
  }
}
void BM_TelemetryRate(benchmark::State& state) { TelemetryRate(state, Security::kOff); }
BENCHMARK(BM_TelemetryRate)->Arg(50)->Arg(250)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);

#ifdef SUREFOOT_BENCH_PKI
void BM_CommandToHandoffSecure(benchmark::State& state) { CommandToHandoff(state, Security::kOn); }
BENCHMARK(BM_CommandToHandoffSecure)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);
void BM_CommandRoundTripSecure(benchmark::State& state) { CommandRoundTrip(state, Security::kOn); }
BENCHMARK(BM_CommandRoundTripSecure)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);
void BM_TelemetryRateSecure(benchmark::State& state) { TelemetryRate(state, Security::kOn); }
BENCHMARK(BM_TelemetryRateSecure)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);
#endif

#if SUREFOOT_BENCH_RT_WIRING
// Sleeps a random part of `period` (seeded): a command then meets the loops at every phase, not
// at the one the previous iteration's end locked it to.
void SleepRandomPhase(std::mt19937& random, std::chrono::nanoseconds period) {
  std::uniform_int_distribution<std::int64_t> phase(0, period.count());
  std::this_thread::sleep_for(std::chrono::nanoseconds(phase(random)));
}

template <typename Predicate>
bool SpinUntil(Predicate done, std::chrono::nanoseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

void BM_CommandToRtThread(benchmark::State& state) {
  daemon::testing::RtRig rig(std::chrono::microseconds(1'000'000 / state.range(0)));  // supervisor period
  Setup setup(10.0, "bench-rt-" + std::to_string(state.range(0)), rig.Hooks());
  if (!setup.commands.WaitForReaders(1, seconds(10))) {
    state.SkipWithError("the bridge's command reader did not match");
    return;
  }
  std::vector<double> us;
  std::mt19937 random(1);
  const auto supervisor_period = std::chrono::microseconds(1'000'000 / state.range(0));
  for (auto _ : state) {
    SleepRandomPhase(random, supervisor_period);
    const std::uint64_t before = rig.State().applied_intent;
    const auto start = Clock::now();
    setup.commands.Write(setup.Stand());
    if (!SpinUntil([&] { return rig.State().applied_intent > before; }, seconds(2))) {
      state.SkipWithError("the rt loop did not take the command");
      return;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(elapsed);
    us.push_back(elapsed * 1e6);
  }
  ReportLatencies(state, us);
}
BENCHMARK(BM_CommandToRtThread)->Arg(50)->Arg(250)->UseManualTime()->Iterations(300)->Unit(benchmark::kMicrosecond);

void BM_CommandToRtThreadDaemon(benchmark::State& state) {
  daemon::testing::FakeHardware hardware(daemon::testing::LyingPose());
  daemon::CommandQueue commands;
  const daemon::DaemonConfig config = daemon::testing::TestDaemonConfig();
  daemon::Daemon rt(hardware, daemon::testing::TestRobotConfig(),
                    daemon::testing::TestControllerConfig(), config, {}, &commands);
  rt.Start();
  auto applied_intent = [&rt] {
    daemon::DaemonState s;
    rt.scheduler().ReadState(&s);
    return s.applied_intent;
  };
  // Destroyed before `rt`: the bridge's hooks point into it.
  Setup setup(10.0, "bench-daemon", daemon::DaemonBridgeHooks(rt, &commands));
  if (!setup.commands.WaitForReaders(1, seconds(10))) {
    state.SkipWithError("the bridge's command reader did not match");
    return;
  }
  std::vector<double> us;
  std::mt19937 random(3);
  const auto supervisor_period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / config.supervisor_rate_hz));
  for (auto _ : state) {
    SleepRandomPhase(random, supervisor_period);
    const std::uint64_t before = applied_intent();
    const auto start = Clock::now();
    setup.commands.Write(setup.Stand());
    if (!SpinUntil([&] { return applied_intent() > before; }, seconds(2))) {
      state.SkipWithError("the rt loop did not take the command");
      return;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(elapsed);
    us.push_back(elapsed * 1e6);
  }
  ReportLatencies(state, us);
}
BENCHMARK(BM_CommandToRtThreadDaemon)->UseManualTime()->Iterations(300)->Unit(benchmark::kMicrosecond);

// A flood of commands from another participant: `rate_hz` per second (in bursts every
// millisecond) from one writer, over 64 sessions, until destroyed.
class Flood {
 public:
  Flood(dds_domainid_t domain, const std::string& robot, int rate_hz)
      : participant_(domain),
        topic_(participant_),
        writer_(participant_, topic_, dds::CommandWriterQos(robot, milliseconds(500))),
        thread_([this, rate_hz] { Run(rate_hz); }) {}
  Flood(const Flood&) = delete;
  Flood& operator=(const Flood&) = delete;
  ~Flood() {
    running_ = false;
    thread_.join();
  }
  std::uint64_t sent() const { return sent_.load(); }

 private:
  void Run(int rate_hz) {
    const int per_ms = std::max(1, rate_hz / 1000);
    std::array<std::uint64_t, 64> sequence{};
    auto next = Clock::now();
    std::uint64_t n = 0;
    while (running_) {
      for (int i = 0; i < per_ms; ++i, ++n) {
        surefoot_Command command{};
        const std::size_t session = n % sequence.size();
        command.session = 0x1000 + session;
        command.sequence_number = ++sequence[session];
        command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
        command.kind = surefoot_CMD_WALK;  // refused (and rate-limited): the robot is damped
        command.walk.speed = 0.025;
        command.walk.direction_B[0] = 1.0;
        if (writer_.Write(command) == DDS_RETCODE_OK) sent_.fetch_add(1);
      }
      next += milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  }

  dds::Participant participant_;
  dds::Topic<surefoot_Command> topic_;
  dds::Writer<surefoot_Command> writer_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> sent_{0};
  std::thread thread_;
};

// arg 0: commands per second of a flood from another participant (0: none). Counters:
// arrival_* from the intake's e-stop (the listener's call of RtScheduler::RequestEStop) to the rt
// loop's damping state visible; the timed latency is from the operator's write.
void BM_EStopToRtThread(benchmark::State& state) {
  daemon::testing::RtRig rig;
  std::atomic<std::int64_t> arrival_ns{0};
  daemon::BridgeHooks hooks = rig.Hooks();
  hooks.request_estop = [&, estop = hooks.request_estop] {
    arrival_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                         Clock::now().time_since_epoch()).count());
    return estop();
  };
  Setup setup(100.0, "bench-estop-" + std::to_string(state.range(0)), hooks);
  if (!setup.commands.WaitForReaders(1, seconds(10))) {
    state.SkipWithError("the bridge's command reader did not match");
    return;
  }
  std::optional<Flood> flood;
  if (state.range(0) > 0) {
    flood.emplace(setup.operator_domain.id(), setup.config.robot, static_cast<int>(state.range(0)));
    std::this_thread::sleep_for(milliseconds(500));  // matched and flooding
  }
  const std::uint64_t flood_start = flood ? flood->sent() : 0;
  const auto flood_clock = Clock::now();
  std::vector<double> us;
  std::vector<double> arrival_us;
  std::mt19937 random(2);
  for (auto _ : state) {
    SleepRandomPhase(random, milliseconds(4));  // the rt period
    const auto start = Clock::now();
    setup.commands.Write(setup.Make(surefoot_CMD_ESTOP));
    if (!SpinUntil([&] { return rig.State().safety.damping; }, seconds(2))) {
      state.SkipWithError("the rt loop did not latch the e-stop");
      return;
    }
    const auto end = Clock::now();
    const double elapsed = std::chrono::duration<double>(end - start).count();
    state.SetIterationTime(elapsed);
    us.push_back(elapsed * 1e6);
    arrival_us.push_back(static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                 end.time_since_epoch()).count() -
                                             arrival_ns.load()) * 1e-3);
    // Untimed: reset once the bridge has answered the e-stop.
    std::this_thread::sleep_for(milliseconds(30));
    setup.commands.Write(setup.Make(surefoot_CMD_RESET));
    if (!SpinUntil([&] { return !rig.State().safety.damping; }, seconds(2))) {
      state.SkipWithError("the reset did not clear the e-stop");
      return;
    }
  }
  ReportLatencies(state, us);
  std::sort(arrival_us.begin(), arrival_us.end());
  auto at = [&](double q) {
    return arrival_us[static_cast<std::size_t>(q * static_cast<double>(arrival_us.size() - 1))];
  };
  state.counters["arrival_p50_us"] = at(0.50);
  state.counters["arrival_p99_us"] = at(0.99);
  state.counters["arrival_max_us"] = arrival_us.back();
  if (flood) {
    state.counters["flood_per_s"] =
        static_cast<double>(flood->sent() - flood_start) /
        std::chrono::duration<double>(Clock::now() - flood_clock).count();
  }
}
BENCHMARK(BM_EStopToRtThread)->Arg(0)->Arg(10000)->UseManualTime()->Iterations(200)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
