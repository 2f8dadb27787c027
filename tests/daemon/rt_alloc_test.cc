// The rt cycle allocates nothing and takes no lock once active, over thousands of cycles.
//
// This test binary counts, on threads that have switched counting on:
// - allocations: a replaced global operator new, and (outside sanitizer builds, whose runtime
//   owns malloc) malloc, calloc and realloc interposed in front of glibc's;
// - locks: pthread mutex, rwlock, condition-variable, spinlock and semaphore waits, interposed
//   in front of glibc's by symbol (the executable's definitions win over libc's, also for calls
//   from libstdc++), forwarding to the real ones found with dlsym(RTLD_NEXT).
// The rt thread switches counting on from inside hal Read once the loop is active, so every
// instruction of the rt loop after that (cycle, hand-offs, segment, timer) is counted.

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <new>
#include <thread>
#include <vector>

#include "daemon/rt_cycle.h"
#include "daemon/rt_scheduler.h"
#include "daemon/shm_state.h"
#include "tests/daemon/fake_hardware.h"
#ifdef SUREFOOT_WALK_ALLOC_TEST
#include "config/config_loader.h"
#include "daemon/lockstep_scheduler.h"
#include "daemon/locomotion.h"
#include "daemon/sequencer.h"
#include "sim/daemon_controller.h"
#include "sim/simulation.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"
#endif

namespace {

std::atomic<long> g_allocations{0};
std::atomic<long> g_locks{0};
thread_local bool t_counting = false;

void CountAllocation() {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void CountLock() {
  if (t_counting) g_locks.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

// ---- allocation counting ----
// GCC 12 flags free() on memory from operator new once it inlines these replacements (as it may
// in this larger binary); here that pairing is the point (both sides are ours).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  CountAllocation();
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  CountAllocation();
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  CountAllocation();
  const auto alignment = static_cast<std::size_t>(align);
  if (void* memory = std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)) {
    return memory;
  }
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
// The nothrow forms (std::stable_sort's temporary buffer uses them): counted too, and paired
// with the free() above (otherwise the runtime's nothrow new met our delete; ASan:
// alloc-dealloc-mismatch).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  CountAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  CountAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete[](void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
#pragma GCC diagnostic pop

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* memory, std::size_t size);

void* malloc(std::size_t size) {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  CountAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* memory, std::size_t size) {
  CountAllocation();
  return __libc_realloc(memory, size);
}
}
#endif

// ---- lock counting ----
namespace {

// The real functions, resolved at start-up (and lazily, for calls before that): no guarded
// local statics here, since a static's guard may itself take a lock.
enum RealFunction {
  kMutexLock, kMutexTrylock, kMutexTimedlock, kRwlockRdlock, kRwlockWrlock, kSpinLock,
  kCondWait, kCondTimedwait, kSemWait, kNumRealFunctions
};
constexpr const char* kRealNames[kNumRealFunctions] = {
    "pthread_mutex_lock", "pthread_mutex_trylock", "pthread_mutex_timedlock",
    "pthread_rwlock_rdlock", "pthread_rwlock_wrlock", "pthread_spin_lock",
    "pthread_cond_wait", "pthread_cond_timedwait", "sem_wait"};
std::atomic<void*> g_real[kNumRealFunctions] = {};

template <typename Function>
Function Real(RealFunction which) {
  void* function = g_real[which].load(std::memory_order_relaxed);
  if (function == nullptr) {
    function = dlsym(RTLD_NEXT, kRealNames[which]);
    g_real[which].store(function, std::memory_order_relaxed);
  }
  return reinterpret_cast<Function>(function);
}

[[gnu::constructor]] void ResolveRealFunctions() {
  for (int i = 0; i < kNumRealFunctions; ++i) Real<void*>(static_cast<RealFunction>(i));
}

}  // namespace

extern "C" {
int pthread_mutex_lock(pthread_mutex_t* mutex) noexcept {
  CountLock();
  return Real<int (*)(pthread_mutex_t*)>(kMutexLock)(mutex);
}
int pthread_mutex_trylock(pthread_mutex_t* mutex) noexcept {
  CountLock();
  return Real<int (*)(pthread_mutex_t*)>(kMutexTrylock)(mutex);
}
int pthread_mutex_timedlock(pthread_mutex_t* mutex, const timespec* until) noexcept {
  CountLock();
  return Real<int (*)(pthread_mutex_t*, const timespec*)>(kMutexTimedlock)(mutex, until);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* lock) noexcept {
  CountLock();
  return Real<int (*)(pthread_rwlock_t*)>(kRwlockRdlock)(lock);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* lock) noexcept {
  CountLock();
  return Real<int (*)(pthread_rwlock_t*)>(kRwlockWrlock)(lock);
}
int pthread_spin_lock(pthread_spinlock_t* lock) noexcept {
  CountLock();
  return Real<int (*)(pthread_spinlock_t*)>(kSpinLock)(lock);
}
int pthread_cond_wait(pthread_cond_t* cond, pthread_mutex_t* mutex) {
  CountLock();
  return Real<int (*)(pthread_cond_t*, pthread_mutex_t*)>(kCondWait)(cond, mutex);
}
int pthread_cond_timedwait(pthread_cond_t* cond, pthread_mutex_t* mutex, const timespec* until) {
  CountLock();
  return Real<int (*)(pthread_cond_t*, pthread_mutex_t*, const timespec*)>(kCondTimedwait)(
      cond, mutex, until);
}
int sem_wait(sem_t* semaphore) {
  CountLock();
  return Real<int (*)(sem_t*)>(kSemWait)(semaphore);
}
}

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;

struct Counts {
  long allocations;
  long locks;
};

Counts CountsNow() { return {g_allocations.load(), g_locks.load()}; }

// The counters can fail: an allocation and a lock inside a counting scope are seen.
TEST(RtAllocationTest, CountersSeeAnAllocationAndALock) {
  std::mutex mutex;
  const Counts before = CountsNow();
  t_counting = true;
  {
    std::vector<int> values(16, 1);
    std::lock_guard<std::mutex> lock(mutex);
    values.push_back(2);
  }
  t_counting = false;
  const Counts after = CountsNow();
  EXPECT_GE(after.allocations - before.allocations, 2);
  EXPECT_EQ(after.locks - before.locks, 1);
}

// A script of operator requests over the cycles, so that the counted cycles go through every
// branch: stand-up, hold, e-stop, requests dropped while latched, reset, a silent joint, a
// sit-down and damping.
struct Script {
  OperatorIntent intent;
  std::uint64_t estops = 0;
  void At(std::uint64_t cycle, testing::FakeHardware& hardware) {
    auto ask = [&](Request request) {
      ++intent.sequence;
      intent.request = request;
    };
    switch (cycle % 2000) {
      case 1: ask(Request::kStand); break;
      case 500: ++estops; break;
      case 600: ask(Request::kStand); break;  // dropped: latched
      case 700: ++intent.resets; ask(Request::kStand); break;
      case 1200: hardware.SetSilentJoints(1u << 3); break;
      case 1250: hardware.SetSilentJoints(0); ++intent.resets; ask(Request::kStand); break;
      case 1700: ask(Request::kSitDown); break;
      case 1900: ask(Request::kDamp); break;
      default: break;
    }
  }
};

TEST(RtAllocationTest, RtCycleAllocatesNothingAndLocksNothingOverTenThousandCycles) {
  testing::FakeHardware hardware(testing::LyingPose(), milliseconds(1));
  hardware.Init();
  hardware.Configure();
  hardware.Activate();
  RtCycle cycle(testing::TestRobotConfig(), testing::TestControllerConfig(),
                testing::TestDaemonConfig());
  ShmStateWriter segment("/surefoot-test-alloc-" + std::to_string(getpid()));
  hal::RobotState measured;
  SeqLock<DaemonState> published;
  LoopStats stats;
  stats.period = milliseconds(1);
  Script script;
  std::vector<ControlMode> modes_seen;
  modes_seen.reserve(16);
  bool faulted = false;

  const Counts before = CountsNow();
  for (std::uint64_t c = 1; c <= 10000; ++c) {
    t_counting = true;
    script.At(c, hardware);
    stats.cycle_time.Record(std::chrono::microseconds(c % 97));
    const DaemonState& state = RunHalCycle(hardware, &measured, cycle, milliseconds(c),
                                           script.intent, script.estops, stats.Summarize());
    published.Write(state);
    segment.Write(state);
    t_counting = false;
    if (modes_seen.empty() || modes_seen.back() != state.mode) modes_seen.push_back(state.mode);
    faulted = faulted || state.safety.damping;
  }
  const Counts after = CountsNow();
  EXPECT_EQ(after.allocations - before.allocations, 0);
  EXPECT_EQ(after.locks - before.locks, 0);
  EXPECT_TRUE(faulted);
  EXPECT_GE(modes_seen.size(), 12u) << "the script should have moved through the modes";
}

// hal decorator that switches counting on for the rt thread once `armed`, and counts the
// cycles it saw armed.
class CountingHardware final : public hal::Hardware {
 public:
  explicit CountingHardware(hal::Hardware& inner) : inner_(inner) {}
  hal::TransitionStatus Init() override { return inner_.Init(); }
  hal::TransitionStatus Configure() override { return inner_.Configure(); }
  hal::TransitionStatus Activate() override { return inner_.Activate(); }
  hal::TransitionStatus Deactivate() override { return inner_.Deactivate(); }
  hal::CycleStatus Read(hal::RobotState* state) override {
    t_counting = armed.load(std::memory_order_acquire);
    if (t_counting) armed_reads.fetch_add(1, std::memory_order_relaxed);
    return inner_.Read(state);
  }
  hal::CycleStatus Write(const hal::RobotCommand& command) override {
    return inner_.Write(command);
  }
  hal::Lifecycle lifecycle() const override { return inner_.lifecycle(); }
  std::string last_error() const override { return inner_.last_error(); }

  std::atomic<bool> armed{false};
  std::atomic<long> armed_reads{0};

 private:
  hal::Hardware& inner_;
};

// Drives the script from the supervisor thread (its own allocations are not counted).
class ScriptedSupervisor final : public SupervisorComponent {
 public:
  ScriptedSupervisor(RtScheduler** scheduler, testing::FakeHardware& hardware)
      : scheduler_(scheduler), hardware_(hardware) {}
  void Step(const DaemonState& state, OperatorIntent* intent) override {
    const std::uint64_t phase = state.cycle / 250;  // the supervisor runs every 20 ms
    if (phase == last_phase_) return;
    last_phase_ = phase;
    auto ask = [&](Request request) {
      ++intent->sequence;
      intent->request = request;
    };
    switch (phase % 8) {
      case 0: ask(Request::kStand); break;
      case 2: (*scheduler_)->RequestEStop(); break;
      case 3: ++intent->resets; ask(Request::kStand); break;
      case 5: hardware_.SetSilentJoints(1u << 8); break;
      case 6: hardware_.SetSilentJoints(0); ++intent->resets; ask(Request::kSitDown); break;
      default: break;
    }
  }

 private:
  RtScheduler** scheduler_;
  testing::FakeHardware& hardware_;
  std::uint64_t last_phase_ = ~std::uint64_t{0};
};

TEST(RtAllocationTest, RtThreadAllocatesNothingAndLocksNothingOverThousandsOfCycles) {
  testing::FakeHardware fake(testing::LyingPose(), milliseconds(1));
  CountingHardware hardware(fake);
  hardware.Init();
  hardware.Configure();
  hardware.Activate();
  config::ControllerConfig controller = testing::TestControllerConfig();
  controller.loops.wbc_rate_hz = 1000.0;
  const DaemonConfig config = testing::TestDaemonConfig();
  RtCycle cycle(testing::TestRobotConfig(), controller, config);
  ShmStateWriter segment("/surefoot-test-alloc-rt-" + std::to_string(getpid()));
  RtScheduler* scheduler_pointer = nullptr;
  ScriptedSupervisor supervisor(&scheduler_pointer, fake);
  RtScheduler scheduler(hardware, cycle, config, PeriodsOf(controller.loops, config), nullptr,
                        &supervisor, &segment);
  scheduler_pointer = &scheduler;

  scheduler.Start();
  while (scheduler.cycles() < 20) std::this_thread::sleep_for(milliseconds(1));
  const Counts before = CountsNow();
  hardware.armed.store(true, std::memory_order_release);
  while (hardware.armed_reads.load() < 3000) std::this_thread::sleep_for(milliseconds(10));
  const Counts after = CountsNow();
  hardware.armed.store(false, std::memory_order_release);
  scheduler.Stop();

  EXPECT_EQ(after.allocations - before.allocations, 0);
  EXPECT_EQ(after.locks - before.locks, 0);
  DaemonState state;
  scheduler.ReadState(&state);
  EXPECT_GE(state.cycle, 3000u);
}

#ifdef SUREFOOT_WALK_ALLOC_TEST
// Walking: the lock-step tick (Sequencer, the rt cycle with the WBC tracking the MPC, Locomotion's
// SQP step and its hand-off) on the ODE robot, counted from the walk command over two strides.
TEST(RtAllocationTest, WalkingCycleAndMpcStepAllocateNothingAndLockNothing) {
  const model::RobotModel& model = surefoot::testing::Aliengo();
  const config::RobotConfig& robot = surefoot::testing::ShippedRobotConfig();
  const config::ControllerConfig& controller = surefoot::testing::ShippedControllerConfig();
  sim::Simulation simulation(model, sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                             sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 3);
  sim::DaemonController daemon(model, robot, controller, 9.81);
  hal::Hardware& hardware = simulation.hardware();
  hardware.Init();
  hardware.Configure();
  hardware.Activate();
  hal::RobotState measured;
  hal::RobotCommand command;
  hardware.Read(&measured);
  daemon.Reset(measured);
  auto cycle = [&](bool counted) {
    hardware.Read(&measured);
    t_counting = counted;
    daemon.Step(measured.stamp, measured, &command);
    t_counting = false;
    hardware.Write(command);
    for (int i = 0; i < 4; ++i) simulation.Step();
  };
  for (int i = 0; i < 750 && daemon.state().mode != ControlMode::kStanding; ++i) cycle(false);
  ASSERT_EQ(daemon.state().mode, ControlMode::kStanding);
  ValidatedCommand walk;
  walk.kind = CommandKind::kWalk;
  walk.walk.probe = false;

  const Counts before = CountsNow();
  t_counting = true;
  daemon.Command(walk);
  t_counting = false;
  std::uint64_t tracked = 0;
  for (int i = 0; i < 2000; ++i) {  // two strides of 4 s at 250 Hz
    cycle(true);
    tracked = std::max(tracked, daemon.state().walk.tracked_solution);
  }
  const Counts after = CountsNow();
  EXPECT_EQ(after.allocations - before.allocations, 0);
  EXPECT_EQ(after.locks - before.locks, 0);
  EXPECT_EQ(daemon.state().mode, ControlMode::kWalking) << "the counted cycles should walk";
  EXPECT_GT(tracked, 500u) << "the counted cycles should have tracked MPC solutions";
}

// The stride TO's job of the planner thread (Ipopt: it allocates, by design), uncounted: the
// real-time scheduler runs it on a thread of its own, lock-step on the ticking thread.
class UncountedPlanner final : public BackgroundComponent {
 public:
  explicit UncountedPlanner(BackgroundComponent& inner) : inner_(inner) {}
  bool RunPending() override {
    const bool counting = t_counting;
    t_counting = false;
    const bool ran = inner_.RunPending();
    t_counting = counting;
    return ran;
  }
  void Publish() override { inner_.Publish(); }
  double last_job_s() const override { return inner_.last_job_s(); }

 private:
  BackgroundComponent& inner_;
};

// Probing: the same with the probing walk (the state machine, its plan and the SQP on the mpc
// path; the WBC tracking the probing foot's force, the estimator without that foot on the rt
// path; the records ring), counted from the walk command through the first leg's probes.
TEST(RtAllocationTest, ProbingWalkCycleAndMpcStepAllocateNothingAndLockNothing) {
  const model::RobotModel model =
      model::RobotModel::LoadFromFile(SUREFOOT_SOURCE_DIR "/config/aliengo.urdf");
  const config::RobotConfig robot = config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  const config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  sim::Simulation simulation(model, sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                             sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 4);
  const DaemonConfig daemon_config;
  const StandTorques feed_forward{
      CalcStandingGravityTorques(model, robot.nominal_stance, 9.81),
      CalcStandingGravityTorques(model, daemon_config.sit_pose, 9.81)};
  RtCycle cycle(robot, controller, daemon_config, feed_forward);
  Locomotion locomotion(cycle.model(), robot, controller);
  cycle.AttachLocomotion(&locomotion);
  StridePlannerComponent planner(locomotion.stride_planning(), locomotion.centroidal_model(),
                                 controller);
  UncountedPlanner uncounted(planner);
  CommandQueue commands;
  Sequencer sequencer(true, &commands);
  const SchedulerPeriods periods = PeriodsOf(controller.loops, daemon_config);
  LockStepScheduler scheduler(cycle, periods, &locomotion, &sequencer, periods.mpc, &uncounted,
                              std::chrono::milliseconds(200));
  hal::Hardware& hardware = simulation.hardware();
  hardware.Init();
  hardware.Configure();
  hardware.Activate();
  hal::RobotState measured;
  auto tick = [&](bool counted) {
    hardware.Read(&measured);
    t_counting = counted;
    const DaemonState& state = scheduler.Tick(measured.stamp, measured);
    ProbingRecord record;
    while (locomotion.records().Pop(&record)) {
    }
    t_counting = false;
    hardware.Write(state.command);
    for (int i = 0; i < 4; ++i) simulation.Step();
  };
  auto up = [&] {
    return scheduler.state().mode == ControlMode::kStanding ||
           scheduler.state().mode == ControlMode::kBalancing;
  };
  for (int i = 0; i < 1000 && !up(); ++i) tick(false);
  ASSERT_TRUE(up()) << ToString(scheduler.state().mode);
  ValidatedCommand walk;
  walk.id = 1;
  walk.kind = CommandKind::kWalk;
  walk.walk.probe = true;

  const Counts before = CountsNow();
  t_counting = true;
  commands.Push(walk);
  t_counting = false;
  std::array<bool, probing::kNumLegPhases> seen{};
  for (int i = 0; i < 3500; ++i) {  // 14 s: the first leg's turn and into the second
    tick(true);
    for (std::uint8_t p : scheduler.state().walk.probing.phase) seen[p] = true;
  }
  const Counts after = CountsNow();
  EXPECT_EQ(after.allocations - before.allocations, 0);
  EXPECT_EQ(after.locks - before.locks, 0);
  EXPECT_EQ(scheduler.state().mode, ControlMode::kWalking) << "the counted cycles should walk";
  EXPECT_TRUE(scheduler.state().walk.probe);
  EXPECT_GT(planner.jobs(), 0u);
  for (auto phase : {probing::LegPhase::kOpt, probing::LegPhase::kMove,
                     probing::LegPhase::kDetectContact, probing::LegPhase::kProbe,
                     probing::LegPhase::kProbeAround}) {
    EXPECT_TRUE(seen[static_cast<std::size_t>(phase)]) << "no cycle in " << probing::ToString(phase);
  }
}
#endif

}  // namespace
}  // namespace surefoot::daemon
