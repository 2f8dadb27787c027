#pragma once
/// @file
/// A bounded single-producer single-consumer FIFO of values whose copy assignment neither throws
/// nor allocates (trivially copyable ones, or fixed-size Eigen types): an identity
/// (non-copyable). Unlike TripleBuffer (latest wins) it keeps every value in order, so that a
/// hand-off of commands neither drops nor merges one (a full queue refuses the push, and the
/// producer says so). Wait-free on both sides: no lock, no allocation, no retry loop.
///
/// One producer and one consumer at a time; calls of one side may come from different threads
/// as long as they do not overlap (e.g. Cyclone's listener calls, which Cyclone serialises).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "daemon/wait_free.h"

namespace surefoot::daemon {

template <typename T, std::size_t kCapacity>
class SpscQueue {
  // Trivially destructible: the value owns no heap memory, so copying it neither allocates nor
  // throws (Eigen's fixed-size assignments cannot throw but are not declared noexcept).
  static_assert(std::is_copy_assignable_v<T> && std::is_trivially_destructible_v<T>,
                "SpscQueue copies values that own no memory");
  static_assert(kCapacity >= 1, "SpscQueue needs room for one value");

 public:
  SpscQueue() = default;
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  static constexpr std::size_t capacity() { return kCapacity; }

  /// Producer: appends a copy of `value`; false (nothing changes) when the queue is full.
  bool Push(const T& value) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= kCapacity) return false;
    slots_[tail % kCapacity] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: moves the oldest value into `*out`; false when the queue is empty.
  bool Pop(T* out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    *out = slots_[head % kCapacity];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: the oldest value without removing it (null when empty). Valid until Pop.
  const T* Front() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head % kCapacity];
  }

  /// Either side: values in the queue now (a snapshot).
  std::size_t size() const noexcept {
    return static_cast<std::size_t>(tail_.load(std::memory_order_acquire) -
                                    head_.load(std::memory_order_acquire));
  }
  /// Values pushed so far.
  std::uint64_t pushed() const noexcept { return tail_.load(std::memory_order_acquire); }

 private:
  std::array<T, kCapacity> slots_{};
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};  // written by the consumer
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};  // written by the producer
};

}  // namespace surefoot::daemon
