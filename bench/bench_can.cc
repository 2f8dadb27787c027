// Cost of the MIT motor codec and the IMU frames (hal/can), per frame and per 12-motor cycle.
// Run: build/release/bench/bench_can --benchmark_repetitions=10 --benchmark_report_aggregates_only

#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"

namespace surefoot::hal::can {
namespace {

config::MotorModel Model() {
  config::MotorModel m;
  m.name = "bench";
  return m;
}

std::array<MotorCommand, 64> Commands() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<MotorCommand, 64> c{};
  for (auto& x : c) x = {10.0 * u(rng), 50.0 * u(rng), 250.0 + 200.0 * u(rng), 2.5 + 2.0 * u(rng), 15.0 * u(rng)};
  return c;
}

void BM_EncodeCommand(benchmark::State& state) {
  const config::MotorModel model = Model();
  const auto commands = Commands();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(EncodeCommand(1, commands[i++ & 63], model));
  }
}
BENCHMARK(BM_EncodeCommand);

void BM_DecodeReply(benchmark::State& state) {
  const config::MotorModel model = Model();
  const auto format = static_cast<ReplyFormat>(state.range(0));
  std::array<CanFrame, 64> frames{};
  const auto commands = Commands();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    MotorReply r;
    r.position = commands[k].position;
    r.velocity = commands[k].velocity;
    r.torque = commands[k].torque;
    r.voltage = 24.0;
    r.temperature = 40.0;
    frames[k] = EncodeReply(static_cast<std::uint8_t>(k % 12 + 1), 0, r, model, format);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(DecodeReply(frames[i++ & 63], 0, model));
  }
}
BENCHMARK(BM_DecodeReply)->Arg(6)->Arg(7)->Arg(8);

// One control cycle's codec work: 12 commands encoded, 12 replies decoded.
void BM_CodecCycle12Motors(benchmark::State& state) {
  const config::MotorModel model = Model();
  const auto commands = Commands();
  std::array<CanFrame, 12> tx{}, rx{};
  for (std::size_t k = 0; k < rx.size(); ++k) {
    rx[k] = EncodeReply(static_cast<std::uint8_t>(k + 1), 0, MotorReply{}, model, ReplyFormat::kTemperatureError);
  }
  for (auto _ : state) {
    for (std::size_t k = 0; k < tx.size(); ++k) tx[k] = EncodeCommand(static_cast<std::uint32_t>(k + 1), commands[k], model);
    double sum = 0.0;
    for (const CanFrame& f : rx) sum += DecodeReply(f, 0, model).position;
    benchmark::DoNotOptimize(tx);
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_CodecCycle12Motors);

void BM_ImuAssembleSample(benchmark::State& state) {
  ImuSample sample;
  sample.quaternion_WB = {0.9, 0.1, -0.3, 0.2};
  sample.gyro_B = {0.1, 0.2, 0.3};
  sample.accel_B = {0.0, 0.0, 9.81};
  std::array<std::array<CanFrame, kImuFrameCount>, 4> frames{};
  for (std::size_t k = 0; k < frames.size(); ++k) frames[k] = EncodeImuSample(sample, static_cast<std::uint8_t>(k), 0x100);
  ImuAssembler imu(0x100);
  ImuState out;
  std::size_t i = 0;
  for (auto _ : state) {
    for (const CanFrame& f : frames[i++ & 3]) imu.Feed(f);
    benchmark::DoNotOptimize(imu.TakeSample(&out));
  }
}
BENCHMARK(BM_ImuAssembleSample);

}  // namespace
}  // namespace surefoot::hal::can

BENCHMARK_MAIN();
