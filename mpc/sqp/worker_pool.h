#pragma once
/// @file
/// A fixed pool of worker threads that runs one function over the indices [0, n), the calling
/// thread taking part (OCS2's ThreadPool as its SQP uses it for the linearisation). Indices are
/// handed out one at a time from an atomic counter, so the split adapts to uneven work.
///
/// Real-time: after construction Run allocates nothing, throws nothing and takes no lock. Idle
/// workers sleep on an atomic generation counter (std::atomic::wait, a futex on Linux); Run wakes
/// them (one futex wake) and, once its own share is done, waits for theirs, spinning briefly and
/// then sleeping on the count of running workers. The workers are created by the constructor's
/// thread and inherit its scheduling (policy, priority and CPU affinity).

#include <atomic>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

namespace surefoot::mpc {

/// An identity (non-copyable, non-movable).
class WorkerPool {
 public:
  /// `threads` >= 1 in all, the caller of Run included: threads - 1 workers are started.
  /// Throws std::invalid_argument for threads < 1 or > kMaxThreads.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  static constexpr int kMaxThreads = 16;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls fn(i, thread) once for each i in [0, n), spread over the threads; `thread` in
  /// [0, threads()) names the thread making the call (0: the caller), for per-thread scratch.
  /// Returns when every call has returned. fn must not throw. One Run at a time.
  template <typename Fn>
  void Run(int n, Fn&& fn) {
    if (workers_.empty() || n <= 1) {
      for (int i = 0; i < n; ++i) fn(i, 0);
      return;
    }
    RunErased(n, &Call<std::remove_reference_t<Fn>>, &fn);
  }

 private:
  using Erased = void (*)(void* fn, int index, int thread);
  template <typename Fn>
  static void Call(void* fn, int index, int thread) {
    (*static_cast<Fn*>(fn))(index, thread);
  }
  void RunErased(int n, Erased call, void* fn);
  void WorkerLoop(int thread);
  void Work(int thread);

  // The job of the current Run (written before the generation is bumped).
  Erased call_ = nullptr;
  void* fn_ = nullptr;
  int n_ = 0;
  alignas(64) std::atomic<int> next_{0};         // next index to hand out
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // bumped per Run (and to stop)
  alignas(64) std::atomic<int> running_{0};      // workers still in the current Run
  std::atomic<bool> stop_{false};
  std::vector<std::thread> workers_;
};

}  // namespace surefoot::mpc
