#include "daemon/shm_state.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "tests/daemon/counter_state.h"

namespace surefoot::daemon {
namespace {

std::string UniqueName(const char* what) {
  return "/surefoot-test-" + std::string(what) + "-" + std::to_string(getpid());
}

std::string ReaderError(const std::string& name) {
  try {
    ShmStateReader reader(name);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

// Maps the segment read-write, as a foreign or older writer would have left it.
ShmHeader* MapHeader(const std::string& name) {
  const int fd = shm_open(name.c_str(), O_RDWR, 0);
  if (fd < 0) return nullptr;
  void* memory = mmap(nullptr, sizeof(ShmHeader), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  return memory == MAP_FAILED ? nullptr : static_cast<ShmHeader*>(memory);
}

TEST(ShmStateTest, ReaderInAnotherProcessNeverSeesATornState) {
  const std::string name = UniqueName("torn");
  ShmStateWriter writer(name);
  std::atomic<bool> stop{false};
  std::thread writing([&] {
    for (std::uint64_t counter = 1; !stop.load(std::memory_order_relaxed); ++counter) {
      writer.Write(testing::CounterState(counter));
      // About a microsecond between writes: a flat-out writer starves seqlock readers, who
      // retry each overlapping copy; writes still land in the middle of many copies.
      const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(1);
      while (std::chrono::steady_clock::now() < end) {
      }
    }
  });
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    execl(SHM_READER_PROBE, SHM_READER_PROBE, name.c_str(), "1.0", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string report;
  char buffer[256];
  for (ssize_t n; (n = read(out[0], buffer, sizeof(buffer))) > 0;) {
    report.append(buffer, static_cast<std::size_t>(n));
  }
  close(out[0]);
  int status = 0;
  waitpid(child, &status, 0);
  stop.store(true);
  writing.join();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << report;
  EXPECT_NE(report.find(" torn 0 backwards 0 "), std::string::npos) << report;
}

TEST(ShmStateTest, ReaderCopiesTheLatestStateAndTheWriterPid) {
  const std::string name = UniqueName("latest");
  ShmStateWriter writer(name);
  writer.Write(testing::CounterState(41));
  writer.Write(testing::CounterState(42));
  ShmStateReader reader(name);
  DaemonState state;
  reader.Read(&state);
  EXPECT_EQ(state.cycle, 42u);
  EXPECT_TRUE(testing::IsWhole(state));
  EXPECT_EQ(reader.writes(), 2u);
  EXPECT_EQ(reader.writer_pid(), getpid());
}

TEST(ShmStateTest, MissingSegmentIsRefusedWithTheReason) {
  EXPECT_EQ(ReaderError("/surefoot-test-absent"),
            "state segment /surefoot-test-absent: cannot open it (No such file or directory); is "
            "surefootd running?");
}

TEST(ShmStateTest, WriterRemovesTheSegmentWhenDestroyed) {
  const std::string name = UniqueName("removed");
  { ShmStateWriter writer(name); }
  EXPECT_NE(ReaderError(name).find("cannot open it"), std::string::npos);
}

TEST(ShmStateTest, VersionMismatchIsRefusedWithBothVersions) {
  const std::string name = UniqueName("version");
  ShmStateWriter writer(name);
  ShmHeader* header = MapHeader(name);
  ASSERT_NE(header, nullptr);
  header->version = kShmVersion + 1;
  EXPECT_EQ(ReaderError(name), "state segment " + name + ": written by state-segment version " +
                                   std::to_string(kShmVersion + 1) + ", this reader reads version " +
                                   std::to_string(kShmVersion) +
                                   ": use a reader built with the daemon's version");
  munmap(header, sizeof(ShmHeader));
}

TEST(ShmStateTest, LayoutMismatchIsRefused) {
  const std::string name = UniqueName("layout");
  ShmStateWriter writer(name);
  ShmHeader* header = MapHeader(name);
  ASSERT_NE(header, nullptr);
  header->layout_hash ^= 1;
  EXPECT_NE(ReaderError(name).find(") differs from this reader's (state "), std::string::npos);
  munmap(header, sizeof(ShmHeader));
}

TEST(ShmStateTest, ObjectWithoutTheMagicIsRefused) {
  const std::string name = UniqueName("magic");
  const int fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 4096), 0);
  close(fd);
  const std::string error = ReaderError(name);
  shm_unlink(name.c_str());
  EXPECT_NE(error.find("magic 0x0 is not Surefoot's 0x544f4f4645525553"), std::string::npos)
      << error;
}

TEST(ShmStateTest, NameWithASlashInsideIsRefused) {
  try {
    ShmStateWriter writer("/surefoot/state");
    FAIL() << "accepted a name with a second slash";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "state segment name \"/surefoot/state\" is invalid: \"/\" then "
                               "1..254 characters without \"/\"");
  }
}

}  // namespace
}  // namespace surefoot::daemon
