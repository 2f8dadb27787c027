#pragma once
/// @file
/// The shared-memory state segment: the rt loop's full DaemonState, every cycle, readable by any
/// local process without middleware (library surefoot::daemon_shm).
///
/// Layout of the POSIX shared-memory object (e.g. /dev/shm/surefoot-state), native byte order:
///   ShmHeader (magic, version, sizes, a hash of the state's layout, writer pid), then a
///   SeqLock<DaemonState> (daemon/wait_free.h): an even sequence number around the state's words.
/// The writer sets `magic` last, so a segment that is still being set up is refused as such.
/// A reader refuses a segment whose version, sizes or layout hash differ from its own build.

#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "daemon/daemon_state.h"
#include "daemon/wait_free.h"

namespace surefoot::daemon {

inline constexpr std::uint64_t kShmMagic = 0x544f4f4645525553;  // "SUREFOOT" read little-endian
/// Bump when the meaning of a field changes without its layout changing.
inline constexpr std::uint32_t kShmVersion = 3;  // 2: estimate and walk state; 3: direct requests

/// A hash of the offsets and sizes of DaemonState's fields (and of theirs): two builds whose
/// layouts differ have different hashes.
std::uint64_t StateLayoutHash();

struct ShmHeader {
  std::atomic<std::uint64_t> magic{0};  ///< kShmMagic once the segment is ready
  std::uint32_t version = 0;            ///< kShmVersion of the writer
  std::uint32_t header_size = 0;        ///< sizeof(ShmHeader)
  std::uint64_t segment_size = 0;       ///< sizeof(ShmSegment)
  std::uint64_t state_size = 0;         ///< sizeof(DaemonState)
  std::uint64_t layout_hash = 0;        ///< StateLayoutHash() of the writer
  std::int64_t writer_pid = 0;
};

struct ShmSegment {
  ShmHeader header;
  SeqLock<DaemonState> state;
};

/// Throws std::invalid_argument unless `name` is a valid POSIX shm name: "/" then 1..254
/// characters without "/".
void ValidateShmName(const std::string& name);

/// Whether `pid` names a running process (kill(pid, 0) does not say ESRCH).
bool ProcessAlive(std::int64_t pid);

/// Creates and fills the segment: an identity (non-copyable). Owned by the daemon.
///
/// The segment is created exclusively (O_EXCL) with mode 0640: the daemon's user writes, its
/// group (local tools such as `surefootctl top`) reads, nobody else. A segment that is already
/// there is taken over only if it is the daemon user's own and its writer is no longer running
/// (a stale segment of a killed daemon); one whose writer runs, or that belongs to another user,
/// is refused with a message that says so. If another process truncates the segment while the
/// daemon runs, the daemon does not die of SIGBUS: its mapping is replaced by private memory
/// (the state is no longer published; `truncated()` says so).
class ShmStateWriter {
 public:
  /// Creates the segment `name` (see the class comment). Throws std::invalid_argument for a bad
  /// name, std::runtime_error for a segment in use or another user's, std::system_error naming
  /// the segment and the failed call otherwise.
  explicit ShmStateWriter(std::string name);
  ShmStateWriter(const ShmStateWriter&) = delete;
  ShmStateWriter& operator=(const ShmStateWriter&) = delete;
  /// Unmaps and removes the segment.
  ~ShmStateWriter();

  /// Real-time (wait-free, no syscall): publishes `state`.
  void Write(const DaemonState& state) noexcept { segment_->state.Write(state); }
  const std::string& name() const { return name_; }
  /// Any thread: whether another process truncated the segment (its mapping was replaced).
  bool truncated() const noexcept;

 private:
  std::string name_;
  ShmSegment* segment_ = nullptr;
  int guard_ = -1;  // slot in the SIGBUS guard's table
};

/// Maps a segment read-only and copies consistent states out of it: an identity (non-copyable).
class ShmStateReader {
 public:
  /// Throws std::runtime_error with the segment's name and the reason if it does not exist, is
  /// too small, is not a Surefoot state segment, or was written by a build with another
  /// version or layout (the message gives both).
  explicit ShmStateReader(const std::string& name);
  ShmStateReader(const ShmStateReader&) = delete;
  ShmStateReader& operator=(const ShmStateReader&) = delete;
  ~ShmStateReader();

  /// The latest complete state (retries while the writer overlaps; lock-free).
  void Read(DaemonState* out) const noexcept { segment_->state.Read(out); }
  /// One attempt: false (and `*out` unspecified) if a write overlapped the copy.
  bool TryRead(DaemonState* out) const noexcept { return segment_->state.TryRead(out); }
  /// States written so far.
  std::uint64_t writes() const noexcept { return segment_->state.writes(); }
  pid_t writer_pid() const noexcept { return static_cast<pid_t>(segment_->header.writer_pid); }
  /// Whether the segment was truncated under this reader (its mapping was replaced by zeros
  /// instead of a SIGBUS): what it reads then is not the daemon's state.
  bool truncated() const noexcept;

 private:
  const ShmSegment* segment_ = nullptr;
  std::size_t mapped_size_ = 0;
  int guard_ = -1;
};

}  // namespace surefoot::daemon
