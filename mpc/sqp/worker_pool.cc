#include "mpc/sqp/worker_pool.h"

#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace surefoot::mpc {
namespace {

// Pauses (each some tens of cycles) spun before sleeping, about 10 us: the workers' share of a
// stage loop usually ends within that, and a futex sleep and wake costs more.
constexpr int kSpins = 500;

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw std::invalid_argument("WorkerPool: threads = " + std::to_string(threads) +
                                " is out of range (allowed: 1.." + std::to_string(kMaxThreads) + ")");
  }
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { WorkerLoop(t); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void WorkerPool::Work(int thread) {
  for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < n_;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    call_(fn_, i, thread);
  }
}

void WorkerPool::RunErased(int n, Erased call, void* fn) {
  call_ = call;
  fn_ = fn;
  n_ = n;
  next_.store(0, std::memory_order_relaxed);
  running_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  // Release: the job above happens before a worker that sees the new generation reads it.
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  Work(0);
  for (int spin = 0; spin < kSpins; ++spin) {
    if (running_.load(std::memory_order_acquire) == 0) return;
    CpuRelax();
  }
  for (int r = running_.load(std::memory_order_acquire); r != 0;
       r = running_.load(std::memory_order_acquire)) {
    running_.wait(r, std::memory_order_acquire);
  }
}

void WorkerPool::WorkerLoop(int thread) {
  std::uint32_t seen = 0;
  for (;;) {
    generation_.wait(seen, std::memory_order_acquire);
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    Work(thread);
    // Release: this worker's results happen before the caller's return from Run.
    if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) running_.notify_one();
  }
}

}  // namespace surefoot::mpc
