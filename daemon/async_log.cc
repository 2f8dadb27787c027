#include "daemon/async_log.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

namespace surefoot::daemon {

struct AsyncLog::State {
  struct Line {
    std::size_t length = 0;
    std::array<char, kMaxLineLength + 1> text{};  // with the newline
  };
  std::mutex mutex;  // held only to copy a line in or out, never across write(2)
  std::condition_variable ready;
  std::array<Line, kMaxLines> lines;
  std::size_t head = 0;  // guarded by mutex
  std::size_t count = 0;
  std::size_t writing = 0;  // lines taken out and not yet written (guarded by mutex)
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> dropped{0};
  std::uint64_t dropped_reported = 0;  // log thread only
};

namespace {

void WriteAll(const char* text, std::size_t length) {
  while (length > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, length);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // stderr closed or broken: nothing better to do with the line
    }
    text += n;
    length -= static_cast<std::size_t>(n);
  }
}

}  // namespace

AsyncLog& AsyncLog::Instance() {
  static AsyncLog* log = new AsyncLog();  // never destroyed (see the class comment)
  return *log;
}

AsyncLog::AsyncLog() : state_(new State()) {
  std::thread([state = state_] {
    State::Line line;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(state->mutex);
        state->ready.wait(lock, [state] { return state->count > 0; });
        line = state->lines[state->head];
        state->head = (state->head + 1) % kMaxLines;
        --state->count;
        ++state->writing;
      }
      WriteAll(line.text.data(), line.length);
      state->written.fetch_add(1, std::memory_order_relaxed);
      {
        const std::lock_guard<std::mutex> lock(state->mutex);
        --state->writing;
      }
      state->ready.notify_all();  // Flush waits on the same condition
      const std::uint64_t dropped = state->dropped.load(std::memory_order_relaxed);
      if (dropped != state->dropped_reported) {
        char text[128];
        const int n = std::snprintf(text, sizeof(text),
                                    "surefootd: log: %llu line(s) dropped so far (stderr was too "
                                    "slow to take them)\n",
                                    static_cast<unsigned long long>(dropped));
        WriteAll(text, static_cast<std::size_t>(n));
        state->dropped_reported = dropped;
      }
    }
  }).detach();
}

bool AsyncLog::Write(std::string_view text) noexcept {
  State& state = *state_;
  {
    const std::lock_guard<std::mutex> lock(state.mutex);
    if (state.count == kMaxLines) {
      state.dropped.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    State::Line& line = state.lines[(state.head + state.count) % kMaxLines];
    std::size_t length = text.size();
    if (length > kMaxLineLength) {
      length = kMaxLineLength;
      std::memcpy(line.text.data(), text.data(), length - 3);
      std::memcpy(line.text.data() + length - 3, "...", 3);
    } else {
      std::memcpy(line.text.data(), text.data(), length);
    }
    line.text[length] = '\n';
    line.length = length + 1;
    ++state.count;
  }
  state.ready.notify_all();
  return true;
}

bool AsyncLog::Printf(const char* format, ...) noexcept {
  char text[kMaxLineLength + 1];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  if (n < 0) return false;
  const std::size_t length = static_cast<std::size_t>(n) < kMaxLineLength
                                 ? static_cast<std::size_t>(n)
                                 : kMaxLineLength;
  return Write(std::string_view(text, length));
}

bool AsyncLog::Flush(int timeout_ms) noexcept {
  State& state = *state_;
  std::unique_lock<std::mutex> lock(state.mutex);
  return state.ready.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                              [&state] { return state.count == 0 && state.writing == 0; });
}

std::uint64_t AsyncLog::written() const noexcept {
  return state_->written.load(std::memory_order_relaxed);
}
std::uint64_t AsyncLog::dropped() const noexcept {
  return state_->dropped.load(std::memory_order_relaxed);
}

}  // namespace surefoot::daemon
