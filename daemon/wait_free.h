#pragma once
/// @file
/// Single-writer wait-free hand-offs between threads (and, for the seqlock, processes).
///
/// - `TripleBuffer<T>`: the latest value from one writer thread to one reader thread. Neither side
///   ever waits or retries: each side owns one slot and swaps it with the shared middle slot in one
///   atomic exchange.
/// - `SeqLock<T>`: the latest value from one writer to any number of readers, also across processes
///   (it is address-free, so it may live in shared memory). The writer never waits; a reader that
///   overlaps a write retries. The copy follows Boehm, "Can seqlocks get along with programming
///   language memory models?" (MSPC 2012): the payload is stored as relaxed atomic words, bracketed
///   by a release fence after the odd sequence number and an acquire fence before the re-check, so
///   the pattern is free of data races under the C++ memory model.
///
/// Both copy trivially copyable T, so that a hand-off never allocates, locks or throws. The triple
/// buffer also carries other T (the MPC's solution, with its trajectories in vectors) without
/// copying through it: the writer fills its own slot in place (`back()`, then `Publish()`), which
/// allocates nothing as long as the writer keeps the sizes it started with.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>

namespace surefoot::daemon {

/// Cache-line size used to keep the writer's and the reader's data apart (no false sharing).
inline constexpr std::size_t kCacheLine = 64;

/// The latest value of T from one writer thread to one reader thread: an identity
/// (non-copyable, non-movable). Before the first publication, the reader sees `initial` (the
/// three slots start as copies of it, which may allocate). Real-time on both sides: no lock, no
/// retry loop, and no allocation (for T that is not trivially copyable: as long as the writer's
/// in-place writes allocate nothing).
template <typename T>
class TripleBuffer {
 public:
  explicit TripleBuffer(const T& initial = T{}) {
    for (Slot& slot : slots_) slot.value = initial;
  }
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// Writer side: publishes a copy of `value` as the latest one (trivially copyable T only).
  void Write(const T& value) noexcept {
    static_assert(std::is_trivially_copyable_v<T>,
                  "TripleBuffer::Write copies: other types fill back() and Publish()");
    slots_[back_].value = value;
    Publish();
  }

  /// Writer side: the writer's own slot, to fill in place before Publish. It holds an older value
  /// (the one published two or more publications ago, or `initial`), not the latest one.
  T& back() noexcept { return slots_[back_].value; }

  /// Writer side: publishes back() as the latest value; back() becomes another slot.
  void Publish() noexcept {
    // acq_rel: release publishes the slot just written; acquire makes the reader's last reads of
    // the slot we get back happen before our next writes into it.
    back_ = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel) &
            kIndexMask;
  }

  /// Reader side: takes the newest published value if there is one. Returns true if `latest()`
  /// changed (a value was written since the last Fetch).
  bool Fetch() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
    return true;
  }

  /// Reader side: the value taken by the last successful Fetch (or `initial`).
  const T& latest() const noexcept { return slots_[front_].value; }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;  // set by the writer, cleared by the reader's swap

  struct alignas(kCacheLine) Slot {
    T value;
  };
  std::array<Slot, 3> slots_;
  alignas(kCacheLine) std::uint8_t back_ = 0;               // owned by the writer
  alignas(kCacheLine) std::atomic<std::uint8_t> middle_{1};  // shared, index | kFresh
  alignas(kCacheLine) std::uint8_t front_ = 2;              // owned by the reader
};

/// The latest value of T from one writer to many readers: an identity (non-copyable,
/// non-movable). Standard-layout and address-free, so that it can be placed in shared memory
/// (`shm_state.h`). Before the first `Write` a reader sees T's all-zero bytes, or `initial`.
/// Writer: real-time (wait-free, no allocation). Readers: lock-free, retrying while a write overlaps.
template <typename T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLock needs a trivially copyable T");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free,
                "SeqLock needs lock-free 64-bit atomics (address-free, usable across processes)");

 public:
  SeqLock() = default;
  explicit SeqLock(const T& initial) { Write(initial); }
  SeqLock(const SeqLock&) = delete;
  SeqLock& operator=(const SeqLock&) = delete;

  /// Writer side (one writer only): publishes `value`.
  void Write(const T& value) noexcept {
    const std::uint64_t seq = seq_.load(std::memory_order_relaxed);
    seq_.store(seq + 1, std::memory_order_relaxed);  // odd: a write is in progress
    std::atomic_thread_fence(std::memory_order_release);
    const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
    for (std::size_t i = 0; i < kWords; ++i) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes + i * 8, WordBytes(i));
      words_[i].store(word, std::memory_order_relaxed);
    }
    seq_.store(seq + 2, std::memory_order_release);
  }

  /// Reader side: one attempt. Returns false (and leaves `*out` unspecified) if a write overlapped.
  bool TryRead(T* out) const noexcept {
    const std::uint64_t seq_before = seq_.load(std::memory_order_acquire);
    if ((seq_before & 1) != 0) return false;
    auto* bytes = reinterpret_cast<unsigned char*>(out);
    for (std::size_t i = 0; i < kWords; ++i) {
      const std::uint64_t word = words_[i].load(std::memory_order_relaxed);
      std::memcpy(bytes + i * 8, &word, WordBytes(i));
    }
    std::atomic_thread_fence(std::memory_order_acquire);
    return seq_.load(std::memory_order_relaxed) == seq_before;
  }

  /// Reader side: retries until it has a consistent copy of the latest value.
  void Read(T* out) const noexcept {
    while (!TryRead(out)) {
    }
  }

  /// Number of completed writes (the sequence number halved).
  std::uint64_t writes() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  static constexpr std::size_t WordBytes(std::size_t i) {
    return i + 1 < kWords ? 8 : sizeof(T) - 8 * (kWords - 1);
  }

  alignas(kCacheLine) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace surefoot::daemon
