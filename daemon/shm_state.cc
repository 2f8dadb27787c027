#include "daemon/shm_state.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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

}  // namespace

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
      sizeof(EstimateSnapshot), offsetof(EstimateSnapshot, valid), offsetof(EstimateSnapshot, p_WB),
      offsetof(EstimateSnapshot, quaternion_WB), offsetof(EstimateSnapshot, v_WB),
      offsetof(EstimateSnapshot, w_WB), offsetof(EstimateSnapshot, p_WCm),
      offsetof(EstimateSnapshot, p_WF), offsetof(EstimateSnapshot, f_WF),
      offsetof(EstimateSnapshot, in_contact), offsetof(EstimateSnapshot, external_force_W),
      offsetof(EstimateSnapshot, external_torque_W),
      sizeof(WalkState), offsetof(WalkState, request), offsetof(WalkState, direction_B),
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
  // A segment left by a previous run is replaced: its readers keep their old mapping.
  if (shm_unlink(name_.c_str()) != 0 && errno != ENOENT) ThrowSystemError(name_, "shm_unlink");
  const int fd = shm_open(name_.c_str(), O_CREAT | O_EXCL | O_RDWR, 0644);
  if (fd < 0) ThrowSystemError(name_, "shm_open");
  // fchmod: any local process may read the state, whatever the daemon's umask.
  if (fchmod(fd, 0644) != 0 || ftruncate(fd, sizeof(ShmSegment)) != 0) {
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
  munmap(segment_, sizeof(ShmSegment));
  shm_unlink(name_.c_str());
}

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
    munmap(const_cast<ShmSegment*>(segment_), mapped_size_);
    Refuse(name, why);
  }
}

ShmStateReader::~ShmStateReader() { munmap(const_cast<ShmSegment*>(segment_), mapped_size_); }

}  // namespace surefoot::daemon
