// The motor-bus emulator's round trip (sim/can_emulator.h): from a command frame sent to the
// emulator to its reply received.
//  - BM_EmulatorFrameHandling: in process, the emulator's own path for one control cycle's frames
//    (12 commands: decode, latch as the joint's command, encode the reply); runs anywhere.
//  - BM_EmulatorSocketRoundTrip: over vcan0, `RunEmulator` (sockets, physics, IMU) in a thread of
//    this process answering one motor; skipped, with the reason, where vcan0..vcan3 are absent.
// Each reports the median and p99 of its per-iteration times (counters p50_us, p99_us).
// Run: build/release/bench/bench_emulator --benchmark_repetitions=5 --benchmark_report_aggregates_only
// (in the VM: scripts/vcan-vm.sh build/release build/release/bench/bench_emulator ...).

#include <benchmark/benchmark.h>
#include <poll.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config/config_loader.h"
#include "hal/can/mit_protocol.h"
#include "hal/can/socket_can.h"
#include "sim/can_emulator.h"

namespace surefoot::sim {
namespace {

namespace can = hal::can;
using Clock = std::chrono::steady_clock;

const config::RobotConfig& Robot() {
  static const config::RobotConfig robot =
      config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  return robot;
}

// Median and p99 of `samples` (ns) as counters, in microseconds.
void ReportPercentiles(benchmark::State& state, std::vector<double>& samples) {
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  const auto at = [&](double q) {
    return samples[std::min(samples.size() - 1, static_cast<std::size_t>(q * static_cast<double>(samples.size())))];
  };
  state.counters["p50_us"] = at(0.50) * 1e-3;
  state.counters["p99_us"] = at(0.99) * 1e-3;
}

void BM_EmulatorFrameHandling(benchmark::State& state) {
  const config::RobotConfig& robot = Robot();
  EmulatedMotors motors(robot);
  hal::RobotState measured;
  hal::RobotCommand command;
  std::array<can::CanFrame, hal::kNumJoints> frames{};
  std::array<std::size_t, hal::kNumJoints> bus{};
  can::CanFrame reply;
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const config::JointConfig& joint = robot.joints[static_cast<std::size_t>(j)];
    const auto id = static_cast<std::uint32_t>(joint.motor_id);
    bus[static_cast<std::size_t>(j)] = static_cast<std::size_t>(joint.bus);
    motors.Handle(bus[static_cast<std::size_t>(j)],
                  can::EncodeSpecial(id, can::SpecialCommand::kEnterMotorMode), measured, &command,
                  &reply);
    can::MotorCommand m{0.1 * j, 0.5, 20.0, 1.0, 0.3};
    frames[static_cast<std::size_t>(j)] =
        can::EncodeCommand(id, m, robot.motor_models[static_cast<std::size_t>(joint.motor_model)]);
    measured.joints[static_cast<std::size_t>(j)].position = 0.05 * j;
  }
  std::vector<double> samples;
  samples.reserve(1 << 20);
  for (auto _ : state) {
    const auto start = Clock::now();
    for (std::size_t j = 0; j < frames.size(); ++j) {
      motors.Handle(bus[j], frames[j], measured, &command, &reply);
      benchmark::DoNotOptimize(reply);
    }
    const auto elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(elapsed);
    if (samples.size() < samples.capacity()) samples.push_back(elapsed * 1e9);
  }
  ReportPercentiles(state, samples);
  state.SetItemsProcessed(state.iterations() * hal::kNumJoints);
}
BENCHMARK(BM_EmulatorFrameHandling)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_EmulatorSocketRoundTrip(benchmark::State& state) {
  const config::RobotConfig& robot = Robot();
  EmulateOptions options;
  options.config_dir = SUREFOOT_SOURCE_DIR "/config";
  options.scenario = SUREFOOT_SOURCE_DIR "/config/scenarios/flat.yaml";
  for (std::size_t b = 0; b < robot.buses.size(); ++b) options.interfaces.push_back("vcan" + std::to_string(b));
  const config::JointConfig& joint = robot.joints[0];
  const std::string interface = options.interfaces[static_cast<std::size_t>(joint.bus)];
  std::optional<can::CanSocket> socket;
  try {
    for (const std::string& name : options.interfaces) can::CanSocket probe(name);
    socket.emplace(interface);
  } catch (const std::exception& error) {
    state.SkipWithError((std::string("needs vcan0..vcan") + std::to_string(robot.buses.size() - 1) +
                         " (scripts/vcan-vm.sh runs it in a VM): " + error.what())
                            .c_str());
    for (auto _ : state) {}
    return;
  }
  std::atomic<bool> stop{false};
  std::atomic<int> toggles{0};
  std::ostringstream log;
  std::thread emulator([&] {
    try {
      RunEmulator(options, stop, toggles, log);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "bench_emulator: the emulator stopped: %s\n", error.what());
    }
  });
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the world is built

  const auto id = static_cast<std::uint32_t>(joint.motor_id);
  const config::MotorModel& model = robot.motor_models[static_cast<std::size_t>(joint.motor_model)];
  const auto host = static_cast<std::uint32_t>(robot.buses[static_cast<std::size_t>(joint.bus)].host_id);
  pollfd fd{socket->fd(), POLLIN, 0};
  std::array<can::CanFrame, 16> rx{};
  // Sends `frame` and waits (at most 1 s) for motor `id`'s reply; false if none came.
  const auto round_trip = [&](const can::CanFrame& frame) {
    socket->Send(std::span<const can::CanFrame>(&frame, 1));
    const auto deadline = Clock::now() + std::chrono::seconds(1);
    while (Clock::now() < deadline) {
      const timespec timeout{0, 10'000'000};
      ppoll(&fd, 1, &timeout, nullptr);
      can::BusEvents events;
      const can::CanSocket::Result got = socket->Receive(rx, &events);
      for (std::size_t i = 0; i < got.count; ++i) {
        const can::RawReply raw = can::DecodeReplyRaw(rx[i], host);
        if (raw.status == can::FrameStatus::kOk && raw.motor_id == id) return true;
      }
    }
    return false;
  };
  round_trip(can::EncodeSpecial(id, can::SpecialCommand::kEnterMotorMode));
  const can::CanFrame command = can::EncodeCommand(id, can::MotorCommand{}, model);  // limp
  std::vector<double> samples;
  samples.reserve(1 << 16);
  std::int64_t lost = 0;
  for (auto _ : state) {
    const auto start = Clock::now();
    const bool answered = round_trip(command);
    const auto elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(elapsed);
    if (!answered) ++lost;
    if (samples.size() < samples.capacity()) samples.push_back(elapsed * 1e9);
  }
  stop = true;
  emulator.join();
  ReportPercentiles(state, samples);
  state.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_EmulatorSocketRoundTrip)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace
}  // namespace surefoot::sim

BENCHMARK_MAIN();
