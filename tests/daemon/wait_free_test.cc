#include "daemon/wait_free.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

namespace surefoot::daemon {
namespace {

// A payload whose 64 fields all hold one counter: a torn read shows as fields that differ.
struct Payload {
  std::array<std::uint64_t, 64> fields{};
};

Payload Make(std::uint64_t counter) {
  Payload payload;
  payload.fields.fill(counter);
  return payload;
}

struct ReadCheck {
  std::uint64_t reads = 0;
  std::uint64_t torn = 0;       // fields of one read disagree
  std::uint64_t went_back = 0;  // a read older than the previous one
  std::atomic<std::uint64_t> distinct{0};  // reads that saw a newer value than the previous
  std::uint64_t last = 0;
  std::uint64_t retries = 0;  // seqlock copies refused because a write overlapped
};

void Check(const Payload& payload, ReadCheck* check) {
  ++check->reads;
  const std::uint64_t value = payload.fields[0];
  for (std::uint64_t field : payload.fields) {
    if (field != value) {
      ++check->torn;
      return;
    }
  }
  if (value < check->last) ++check->went_back;
  if (value > check->last) check->distinct.fetch_add(1, std::memory_order_relaxed);
  check->last = value;
}

// Runs `write(counter)` flat out on one thread while each reader thread runs `read(&check)`,
// for `duration` and then on until every reader has seen `min_distinct` new values (at most
// five times `duration`: a loaded machine starves a flat-out writer's readers, who retry while
// it is preempted mid-write). Returns one ReadCheck per reader and the last counter written.
template <typename WriteFn, typename ReadFn>
std::vector<ReadCheck> RunContended(int readers, std::chrono::milliseconds duration,
                                    std::uint64_t min_distinct, WriteFn write, ReadFn read,
                                    std::uint64_t* last_written) {
  std::atomic<bool> stop{false};
  std::vector<ReadCheck> checks(static_cast<std::size_t>(readers));
  std::thread writer([&] {
    std::uint64_t counter = 0;
    while (!stop.load(std::memory_order_relaxed)) write(++counter);
    *last_written = counter;
  });
  std::vector<std::thread> threads;
  for (auto& check : checks) {
    threads.emplace_back([&stop, &check, read] {
      while (!stop.load(std::memory_order_relaxed)) read(&check);
    });
  }
  auto enough = [&] {
    for (const auto& check : checks) {
      if (check.distinct.load(std::memory_order_relaxed) < min_distinct) return false;
    }
    return true;
  };
  std::this_thread::sleep_for(duration);
  for (int i = 0; i < 40 && !enough(); ++i) std::this_thread::sleep_for(duration / 10);
  stop.store(true);
  writer.join();
  for (auto& thread : threads) thread.join();
  return checks;
}

constexpr std::chrono::milliseconds kContention{1000};

// A pause of about a microsecond after each write: a writer that writes flat out starves
// seqlock readers (each overlapping copy retries), while a write still lands in the middle of
// many copies. The rt loop writes once per 4 ms.
void Pause() {
  const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(1);
  while (std::chrono::steady_clock::now() < end) {
  }
}

TEST(TripleBufferTest, ReaderNeverSeesATornOrOlderValueUnderContention) {
  TripleBuffer<Payload> buffer;
  std::uint64_t last_written = 0;
  const auto checks = RunContended(
      1, kContention, 20, [&](std::uint64_t counter) { buffer.Write(Make(counter)); },
      [&](ReadCheck* check) {
        buffer.Fetch();
        Check(buffer.latest(), check);
      },
      &last_written);
  EXPECT_EQ(checks[0].torn, 0u);
  EXPECT_EQ(checks[0].went_back, 0u);
  EXPECT_GE(checks[0].distinct.load(), 20u) << "the reader should have seen new values";
  buffer.Fetch();  // the reader thread may have taken the last value already
  EXPECT_EQ(buffer.latest().fields[0], last_written);
}

TEST(TripleBufferTest, FetchTakesTheNewestValueOnce) {
  TripleBuffer<Payload> buffer(Make(7));
  EXPECT_FALSE(buffer.Fetch());
  EXPECT_EQ(buffer.latest().fields[0], 7u);
  buffer.Write(Make(1));
  buffer.Write(Make(2));
  buffer.Write(Make(3));
  EXPECT_TRUE(buffer.Fetch());
  EXPECT_EQ(buffer.latest().fields[0], 3u);
  EXPECT_FALSE(buffer.Fetch());
  EXPECT_EQ(buffer.latest().fields[63], 3u);
}

// The in-place path, for a payload that is not trivially copyable (as the MPC's solution, whose
// trajectories live in vectors): the writer fills back() and publishes; the reader's latest() is
// never half written and never older than the one before.
TEST(TripleBufferTest, InPlaceWritesOfAVectorPayloadAreNeverTornUnderContention) {
  TripleBuffer<std::vector<std::uint64_t>> buffer(std::vector<std::uint64_t>(256, 0));
  std::uint64_t last_written = 0;
  const auto checks = RunContended(
      1, kContention, 20,
      [&](std::uint64_t counter) {
        std::vector<std::uint64_t>& slot = buffer.back();
        for (std::uint64_t& field : slot) field = counter;
        buffer.Publish();
      },
      [&](ReadCheck* check) {
        buffer.Fetch();
        Payload copy;
        for (std::size_t i = 0; i < copy.fields.size(); ++i) copy.fields[i] = buffer.latest()[i * 4];
        Check(copy, check);
      },
      &last_written);
  EXPECT_EQ(checks[0].torn, 0u);
  EXPECT_EQ(checks[0].went_back, 0u);
  EXPECT_GE(checks[0].distinct.load(), 20u) << "the reader should have seen new values";
  buffer.Fetch();
  EXPECT_EQ(buffer.latest().back(), last_written);
}

TEST(TripleBufferTest, BackIsNeverTheSlotTheReaderHolds) {
  TripleBuffer<std::vector<int>> buffer(std::vector<int>{0});
  for (int i = 1; i <= 10; ++i) {
    buffer.back() = std::vector<int>{i};
    buffer.Publish();
    ASSERT_TRUE(buffer.Fetch());
    EXPECT_EQ(buffer.latest().front(), i);
    EXPECT_NE(&buffer.back(), &buffer.latest());
  }
}

TEST(SeqLockTest, ReadersNeverSeeATornOrOlderValueUnderContention) {
  SeqLock<Payload> lock;
  std::uint64_t last_written = 0;
  const auto checks = RunContended(
      3, kContention, 20,
      [&](std::uint64_t counter) {
        lock.Write(Make(counter));
        Pause();
      },
      [&](ReadCheck* check) {
        Payload payload;
        while (!lock.TryRead(&payload)) ++check->retries;
        Check(payload, check);
      },
      &last_written);
  std::uint64_t retries = 0;
  for (const ReadCheck& check : checks) {
    EXPECT_EQ(check.torn, 0u);
    EXPECT_EQ(check.went_back, 0u);
    EXPECT_GE(check.distinct.load(), 20u) << "each reader should have seen new values";
    retries += check.retries;
  }
  EXPECT_GT(retries, 0u) << "no copy overlapped a write: the contention was not exercised";
  Payload payload;
  lock.Read(&payload);
  EXPECT_EQ(payload.fields[0], last_written);
  EXPECT_EQ(lock.writes(), last_written);
}

// The checker must be able to fail: the same payload copied as relaxed atomic words (race-free)
// but without the sequence check tears under the same contention.
class UncheckedBuffer {
 public:
  void Write(const Payload& payload) {
    for (std::size_t i = 0; i < words_.size(); ++i) {
      words_[i].store(payload.fields[i], std::memory_order_relaxed);
    }
  }
  void Read(Payload* payload) const {
    for (std::size_t i = 0; i < words_.size(); ++i) {
      payload->fields[i] = words_[i].load(std::memory_order_relaxed);
    }
  }

 private:
  std::array<std::atomic<std::uint64_t>, 64> words_{};
};

TEST(SeqLockTest, CheckerCatchesTheTornReadsOfAnUncheckedBuffer) {
  UncheckedBuffer buffer;
  std::uint64_t last_written = 0;
  const auto checks = RunContended(
      1, kContention, 0, [&](std::uint64_t counter) { buffer.Write(Make(counter)); },
      [&](ReadCheck* check) {
        Payload payload;
        buffer.Read(&payload);
        Check(payload, check);
      },
      &last_written);
  EXPECT_GT(checks[0].torn, 0u) << "of " << checks[0].reads << " reads";
}

TEST(SeqLockTest, CopiesAPayloadWhoseSizeIsNotAMultipleOfEightBytes) {
  struct Odd {
    std::array<unsigned char, 13> bytes;
  };
  Odd value{};
  for (std::size_t i = 0; i < value.bytes.size(); ++i) {
    value.bytes[i] = static_cast<unsigned char>(0xA0 + i);
  }
  SeqLock<Odd> lock(value);
  Odd copy{};
  ASSERT_TRUE(lock.TryRead(&copy));
  EXPECT_EQ(copy.bytes, value.bytes);
  EXPECT_EQ(lock.writes(), 1u);
}

}  // namespace
}  // namespace surefoot::daemon
