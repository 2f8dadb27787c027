#include "daemon/shm_state.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstring>
#include <initializer_list>
#include <new>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace surefoot::daemon {
namespace {

std::uint64_t Fnv1a(std::initializer_list<std::size_t> values) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::size_t value : values) {
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (static_cast<std::uint64_t>(value) >> (8 * byte)) & 0xff;
      hash *= 0x100000001b3ull;
    }
  }
  return hash;
}

[[noreturn]] void ThrowSystemError(const std::string& name, const char* call) {
  throw std::system_error(errno, std::generic_category(),
                          "state segment " + name + ": " + call + " failed");
}

[[noreturn]] void Refuse(const std::string& name, const std::string& why) {
  throw std::runtime_error("state segment " + name + ": " + why);
}

std::string Hex(std::uint64_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << value;
  return out.str();
}

// ---- the SIGBUS guard: a truncated segment must not kill the process ----
// A store to, or load from, a page of a MAP_SHARED mapping past the end of its (since truncated)
// object raises SIGBUS. The handler maps private zero pages over the guarded range instead
// (MAP_FIXED: the faulting access is retried on them) and records the truncation. mmap is a
// plain system call on Linux, safe to make from the handler.
constexpr int kGuardSlots = 8;
struct GuardSlot {
  std::atomic<std::uintptr_t> begin{0};
  std::atomic<std::uintptr_t> end{0};
  std::atomic<bool> truncated{false};
};
GuardSlot g_guards[kGuardSlots];
struct sigaction g_previous_sigbus {};
std::atomic<bool> g_guard_installed{false};

void OnSigbus(int signal, siginfo_t* info, void* context) {
  const auto address = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (GuardSlot& slot : g_guards) {
    const std::uintptr_t begin = slot.begin.load(std::memory_order_acquire);
    const std::uintptr_t end = slot.end.load(std::memory_order_acquire);
    if (begin == 0 || address < begin || address >= end) continue;
    void* replaced = mmap(reinterpret_cast<void*>(begin), end - begin, PROT_READ | PROT_WRITE,
                          MAP_FIXED | MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (replaced != MAP_FAILED) {
      slot.truncated.store(true, std::memory_order_release);
      return;
    }
  }
  // Not ours: what would have happened without the guard.
  if ((g_previous_sigbus.sa_flags & SA_SIGINFO) != 0 && g_previous_sigbus.sa_sigaction != nullptr) {
    g_previous_sigbus.sa_sigaction(signal, info, context);
    return;
  }
  if (g_previous_sigbus.sa_handler != SIG_IGN && g_previous_sigbus.sa_handler != SIG_DFL &&
      g_previous_sigbus.sa_handler != nullptr) {
    g_previous_sigbus.sa_handler(signal);
    return;
  }
  std::signal(SIGBUS, SIG_DFL);
  raise(SIGBUS);
}

int Guard(const void* begin, std::size_t size) {
  if (!g_guard_installed.exchange(true)) {
    struct sigaction action {};
    action.sa_sigaction = &OnSigbus;
    action.sa_flags = SA_SIGINFO | SA_NODEFER;
    sigemptyset(&action.sa_mask);
    sigaction(SIGBUS, &action, &g_previous_sigbus);
  }
  for (int i = 0; i < kGuardSlots; ++i) {
    GuardSlot& slot = g_guards[i];
    if (slot.begin.load(std::memory_order_acquire) != 0) continue;
    slot.truncated.store(false, std::memory_order_relaxed);
    slot.end.store(reinterpret_cast<std::uintptr_t>(begin) + size, std::memory_order_release);
    slot.begin.store(reinterpret_cast<std::uintptr_t>(begin), std::memory_order_release);
    return i;
  }
  return -1;  // more than kGuardSlots segments at once: unguarded
}

void Unguard(int slot) {
  if (slot < 0) return;
  g_guards[slot].begin.store(0, std::memory_order_release);
  g_guards[slot].end.store(0, std::memory_order_release);
}

bool Truncated(int slot) {
  return slot >= 0 && g_guards[slot].truncated.load(std::memory_order_acquire);
}

}  // namespace

bool ProcessAlive(std::int64_t pid) {
  if (pid <= 0) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::uint64_t StateLayoutHash() {
  using hal::ImuState;
  using hal::JointCommand;
  using hal::JointState;
  using hal::RobotCommand;
  using hal::RobotState;
  return Fnv1a({
      sizeof(DaemonState), offsetof(DaemonState, cycle), offsetof(DaemonState, time),
      offsetof(DaemonState, measured), offsetof(DaemonState, read_status),
      offsetof(DaemonState, write_status), offsetof(DaemonState, command),
      offsetof(DaemonState, mode), offsetof(DaemonState, applied_intent),
      offsetof(DaemonState, safety), offsetof(DaemonState, timing),
      offsetof(DaemonState, estimate), offsetof(DaemonState, walk),
      offsetof(DaemonState, superseded_intent), offsetof(DaemonState, estops_taken),
      offsetof(DaemonState, estop_cycle), offsetof(DaemonState, stops_taken),
      offsetof(DaemonState, stop_cycle),
      sizeof(EstimateSnapshot), offsetof(EstimateSnapshot, valid), offsetof(EstimateSnapshot, p_WB),
      offsetof(EstimateSnapshot, quaternion_WB), offsetof(EstimateSnapshot, v_WB),
      offsetof(EstimateSnapshot, w_WB), offsetof(EstimateSnapshot, p_WCm),
      offsetof(EstimateSnapshot, p_WF), offsetof(EstimateSnapshot, f_WF),
      offsetof(EstimateSnapshot, in_contact), offsetof(EstimateSnapshot, external_force_W),
      offsetof(EstimateSnapshot, external_torque_W),
      sizeof(WalkState), offsetof(WalkState, request), offsetof(WalkState, walk),
      offsetof(WalkState, direction_B), offsetof(WalkState, probe), offsetof(WalkState, use_map),
      offsetof(WalkState, speed),
      offsetof(WalkState, stopping), offsetof(WalkState, tracked_solution),
      offsetof(WalkState, fallbacks),
      sizeof(RobotState), offsetof(RobotState, stamp), offsetof(RobotState, joints),
      offsetof(RobotState, imu), static_cast<std::size_t>(hal::kNumJoints),
      sizeof(JointState), offsetof(JointState, position), offsetof(JointState, velocity),
      offsetof(JointState, torque), offsetof(JointState, temperature),
      offsetof(JointState, faults),
      sizeof(ImuState), offsetof(ImuState, quaternion_WB), offsetof(ImuState, gyro_B),
      offsetof(ImuState, accel_B), offsetof(ImuState, valid),
      sizeof(RobotCommand), offsetof(RobotCommand, stamp), offsetof(RobotCommand, joints),
      sizeof(JointCommand), offsetof(JointCommand, mode), offsetof(JointCommand, position),
      offsetof(JointCommand, velocity), offsetof(JointCommand, kp), offsetof(JointCommand, kd),
      offsetof(JointCommand, torque),
      sizeof(SafetyStatus), offsetof(SafetyStatus, damping), offsetof(SafetyStatus, reason),
      offsetof(SafetyStatus, reason_joint), offsetof(SafetyStatus, faults),
      offsetof(SafetyStatus, clamped_joints),
      sizeof(LoopTiming), offsetof(LoopTiming, period), offsetof(LoopTiming, cycles),
      offsetof(LoopTiming, deadline_misses), offsetof(LoopTiming, cycle_time),
      offsetof(LoopTiming, period_error),
      sizeof(DurationSummary), offsetof(DurationSummary, p50), offsetof(DurationSummary, p99),
      offsetof(DurationSummary, max),
  });
}

void ValidateShmName(const std::string& name) {
  const bool valid = name.size() >= 2 && name.size() <= 255 && name[0] == '/' &&
                     name.find('/', 1) == std::string::npos;
  if (!valid) {
    throw std::invalid_argument("state segment name \"" + name +
                                "\" is invalid: \"/\" then 1..254 characters without \"/\"");
  }
}

ShmStateWriter::ShmStateWriter(std::string name) : name_(std::move(name)) {
  ValidateShmName(name_);
  const std::string path = "/dev/shm" + name_;
  int fd = -1;
  for (int attempt = 0; attempt < 2 && fd < 0; ++attempt) {
    fd = shm_open(name_.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0640);
    if (fd >= 0 || errno != EEXIST) break;
    // There already: whose, and is its writer still running?
    const int old = shm_open(name_.c_str(), O_RDONLY | O_CLOEXEC, 0);
    struct stat info {};
    if (old < 0 || fstat(old, &info) != 0) {
      const int error = errno;
      if (old >= 0) close(old);
      Refuse(name_, "it exists (" + path + ") and cannot be opened (" + std::strerror(error) +
                        "): another user's? Remove it, or choose another --state-segment");
    }
    if (info.st_uid != geteuid()) {
      close(old);
      Refuse(name_, "it exists (" + path + ") and belongs to uid " + std::to_string(info.st_uid) +
                        ", not to this daemon's uid " + std::to_string(geteuid()) +
                        ": remove it (as its owner or root), or choose another --state-segment");
    }
    std::int64_t pid = 0;
    if (static_cast<std::size_t>(info.st_size) >= sizeof(ShmHeader)) {
      ShmHeader header_copy;
      if (pread(old, &header_copy.writer_pid, sizeof(header_copy.writer_pid),
                offsetof(ShmHeader, writer_pid)) ==
          static_cast<ssize_t>(sizeof(header_copy.writer_pid))) {
        pid = header_copy.writer_pid;
      }
    }
    close(old);
    if (pid != getpid() && ProcessAlive(pid)) {
      Refuse(name_, "it is in use by the running process " + std::to_string(pid) +
                        " (another surefootd?): choose another --state-segment");
    }
    // Stale (its writer is gone): replace it. Readers of the old one keep their mapping.
    if (shm_unlink(name_.c_str()) != 0 && errno != ENOENT) ThrowSystemError(name_, "shm_unlink");
  }
  if (fd < 0) ThrowSystemError(name_, "shm_open");
  // fchmod: the group reads, whatever the daemon's umask; nobody else.
  if (fchmod(fd, 0640) != 0 || ftruncate(fd, sizeof(ShmSegment)) != 0) {
    const int error = errno;
    close(fd);
    shm_unlink(name_.c_str());
    errno = error;
    ThrowSystemError(name_, "fchmod/ftruncate");
  }
  void* memory = mmap(nullptr, sizeof(ShmSegment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int error = errno;
  close(fd);
  if (memory == MAP_FAILED) {
    shm_unlink(name_.c_str());
    errno = error;
    ThrowSystemError(name_, "mmap");
  }
  guard_ = Guard(memory, sizeof(ShmSegment));
  segment_ = new (memory) ShmSegment;  // touches every page: no page fault in the rt loop
  ShmHeader& header = segment_->header;
  header.version = kShmVersion;
  header.header_size = sizeof(ShmHeader);
  header.segment_size = sizeof(ShmSegment);
  header.state_size = sizeof(DaemonState);
  header.layout_hash = StateLayoutHash();
  header.writer_pid = getpid();
  header.magic.store(kShmMagic, std::memory_order_release);
}

ShmStateWriter::~ShmStateWriter() {
  segment_->~ShmSegment();
  Unguard(guard_);
  munmap(segment_, sizeof(ShmSegment));
  // Only our own segment: a truncated one may have been replaced by someone else's since.
  if (!Truncated(guard_)) shm_unlink(name_.c_str());
}

bool ShmStateWriter::truncated() const noexcept { return Truncated(guard_); }

ShmStateReader::ShmStateReader(const std::string& name) {
  ValidateShmName(name);
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) {
    const int error = errno;
    Refuse(name, std::string("cannot open it (") + std::strerror(error) +
                     "); is surefootd running?");
  }
  struct stat info {};
  if (fstat(fd, &info) != 0) {
    const int error = errno;
    close(fd);
    Refuse(name, std::string("fstat failed (") + std::strerror(error) + ")");
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  if (size < sizeof(ShmHeader)) {
    close(fd);
    Refuse(name, "it holds " + std::to_string(size) + " bytes, fewer than a header (" +
           std::to_string(sizeof(ShmHeader)) + "): not a Surefoot state segment");
  }
  void* memory = mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
  const int error = errno;
  close(fd);
  if (memory == MAP_FAILED) Refuse(name, std::string("mmap failed (") + std::strerror(error) + ")");
  segment_ = static_cast<const ShmSegment*>(memory);
  mapped_size_ = size;
  guard_ = Guard(memory, size);

  const ShmHeader& header = segment_->header;
  std::string why;
  if (const auto magic = header.magic.load(std::memory_order_acquire); magic != kShmMagic) {
    why = "magic " + Hex(magic) + " is not Surefoot's " + Hex(kShmMagic) +
          " (not a state segment, or its writer is still setting it up)";
  } else if (header.version != kShmVersion) {
    why = "written by state-segment version " + std::to_string(header.version) +
          ", this reader reads version " + std::to_string(kShmVersion) +
          ": use a reader built with the daemon's version";
  } else if (header.header_size != sizeof(ShmHeader) ||
             header.segment_size != sizeof(ShmSegment) ||
             header.state_size != sizeof(DaemonState) || header.layout_hash != StateLayoutHash() ||
             size < sizeof(ShmSegment)) {
    why = "its layout (state " + std::to_string(header.state_size) + " bytes, hash " +
          Hex(header.layout_hash) + ") differs from this reader's (state " +
          std::to_string(sizeof(DaemonState)) + " bytes, hash " + Hex(StateLayoutHash()) +
          "): use a reader built with the daemon's version";
  }
  if (!why.empty()) {
    Unguard(guard_);
    munmap(const_cast<ShmSegment*>(segment_), mapped_size_);
    Refuse(name, why);
  }
}

ShmStateReader::~ShmStateReader() {
  Unguard(guard_);
  munmap(const_cast<ShmSegment*>(segment_), mapped_size_);
}

bool ShmStateReader::truncated() const noexcept { return Truncated(guard_); }

}  // namespace surefoot::daemon
