// surefootctl top: the rt loop's full state from surefootd's shared-memory segment (no DDS),
// refreshed a few times a second.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string_view>
#include <thread>

#include "client/json_line.h"
#include "client/top.h"
#include "daemon/daemon_state.h"
#include "daemon/safety_supervisor.h"
#include "daemon/shm_state.h"

namespace surefoot::client {
namespace {

using std::chrono::nanoseconds;

constexpr const char* kJointNames[12] = {"FR hip", "FR thigh", "FR calf", "FL hip", "FL thigh",
                                         "FL calf", "RR hip", "RR thigh", "RR calf", "RL hip",
                                         "RL thigh", "RL calf"};

std::string_view CommandModeName(hal::CommandMode mode) {
  switch (mode) {
    case hal::CommandMode::kOff: return "off";
    case hal::CommandMode::kDamping: return "damping";
    case hal::CommandMode::kTorque: return "torque";
    case hal::CommandMode::kPd: return "pd";
  }
  return "unknown";
}

double Ms(nanoseconds duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

std::string JsonSummary(const daemon::DurationSummary& summary) {
  return JsonLine()
      .Add("p50_ns", std::int64_t{summary.p50.count()})
      .Add("p99_ns", std::int64_t{summary.p99.count()})
      .Add("max_ns", std::int64_t{summary.max.count()})
      .str();
}

std::string JsonFrame(const daemon::ShmStateReader& reader, const daemon::DaemonState& s) {
  std::string joints = "[";
  for (std::size_t j = 0; j < s.measured.joints.size(); ++j) {
    const hal::JointState& m = s.measured.joints[j];
    const hal::JointCommand& c = s.command.joints[j];
    if (j > 0) joints += ',';
    joints += JsonLine()
                  .Add("name", kJointNames[j])
                  .Add("q", m.position)
                  .Add("qd", m.velocity)
                  .Add("tau", m.torque)
                  .Add("temperature", m.temperature)
                  .Add("faults", std::uint32_t{m.faults})
                  .Add("command_mode", CommandModeName(c.mode))
                  .Add("q_des", c.position)
                  .Add("qd_des", c.velocity)
                  .Add("kp", c.kp)
                  .Add("kd", c.kd)
                  .Add("tau_ff", c.torque)
                  .str();
  }
  joints += ']';
  const hal::ImuState& imu = s.measured.imu;
  return JsonLine()
      .Add("type", "top")
      .Add("writer_pid", std::int64_t{reader.writer_pid()})
      .Add("writes", std::uint64_t{reader.writes()})
      .Add("cycle", std::uint64_t{s.cycle})
      .Add("time_ns", std::int64_t{s.time.count()})
      .Add("mode", daemon::ToString(s.mode))
      .Add("read_status", hal::ToString(s.read_status))
      .Add("write_status", hal::ToString(s.write_status))
      .Add("applied_intent", std::uint64_t{s.applied_intent})
      .AddRaw("safety", JsonLine()
                            .Add("damping", s.safety.damping)
                            .Add("reason", daemon::ToString(s.safety.reason))
                            .Add("reason_joint", s.safety.reason_joint)
                            .Add("faults", std::uint32_t{s.safety.faults})
                            .Add("fault_text", daemon::DescribeFaults(s.safety.faults))
                            .Add("clamped_joints", std::uint32_t{s.safety.clamped_joints})
                            .str())
      .AddRaw("rt", JsonLine()
                        .Add("period_ns", std::int64_t{s.timing.period.count()})
                        .Add("cycles", std::uint64_t{s.timing.cycles})
                        .Add("deadline_misses", std::uint64_t{s.timing.deadline_misses})
                        .AddRaw("cycle_time", JsonSummary(s.timing.cycle_time))
                        .AddRaw("period_error", JsonSummary(s.timing.period_error))
                        .str())
      .AddRaw("imu", JsonLine()
                         .Add("valid", imu.valid)
                         .Add("quaternion_WB", std::span<const double>(imu.quaternion_WB))
                         .Add("gyro_B", std::span<const double>(imu.gyro_B))
                         .Add("accel_B", std::span<const double>(imu.accel_B))
                         .str())
      .AddRaw("joints", joints)
      .str();
}

std::string TextFrame(const std::string& segment, const daemon::ShmStateReader& reader,
                      const daemon::DaemonState& s) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(3);
  text << "surefootd (pid " << reader.writer_pid() << "), segment " << segment << ": "
       << reader.writes() << " states\n";
  text << "mode " << daemon::ToString(s.mode) << "   cycle " << s.cycle << "   t "
       << static_cast<double>(s.time.count()) * 1e-9 << " s   hal read "
       << hal::ToString(s.read_status) << ", write " << hal::ToString(s.write_status) << "\n";
  text << "rt   period " << Ms(s.timing.period) << " ms, deadline misses " << s.timing.deadline_misses
       << ", period error p50/p99/max " << Ms(s.timing.period_error.p50) << "/"
       << Ms(s.timing.period_error.p99) << "/" << Ms(s.timing.period_error.max)
       << " ms, cycle time p50/p99/max " << Ms(s.timing.cycle_time.p50) << "/"
       << Ms(s.timing.cycle_time.p99) << "/" << Ms(s.timing.cycle_time.max) << " ms\n";
  text << "safety ";
  if (s.safety.damping) {
    text << "DAMPING (fault: " << daemon::ToString(s.safety.reason);
    if (s.safety.reason_joint >= 0) text << ", joint " << s.safety.reason_joint;
    text << "; latched: " << daemon::DescribeFaults(s.safety.faults) << ")";
  } else {
    text << "ok";
  }
  text << ", clamped joints 0x" << std::hex << s.safety.clamped_joints << std::dec << "\n";
  const hal::ImuState& imu = s.measured.imu;
  text << "imu  " << (imu.valid ? "valid" : "INVALID") << "  quat_WB (" << imu.quaternion_WB[0]
       << ", " << imu.quaternion_WB[1] << ", " << imu.quaternion_WB[2] << ", "
       << imu.quaternion_WB[3] << ")  gyro_B (" << imu.gyro_B[0] << ", " << imu.gyro_B[1] << ", "
       << imu.gyro_B[2] << ") rad/s\n";
  text << "joint          q rad   qd rad/s   tau N m   temp C  faults  command  q_des    kp     kd\n";
  for (std::size_t j = 0; j < s.measured.joints.size(); ++j) {
    const hal::JointState& m = s.measured.joints[j];
    const hal::JointCommand& c = s.command.joints[j];
    text << std::left << std::setw(10) << kJointNames[j] << std::right << std::setw(10)
         << m.position << std::setw(11) << m.velocity << std::setw(10) << m.torque
         << std::setprecision(1) << std::setw(9) << m.temperature << "  0x" << std::hex
         << std::setw(4) << std::setfill('0') << m.faults << std::dec << std::setfill(' ')
         << std::setprecision(3) << "  " << std::left << std::setw(8) << CommandModeName(c.mode)
         << std::right << std::setw(6) << c.position << std::setprecision(1) << std::setw(7)
         << c.kp << std::setw(7) << c.kd << std::setprecision(3) << "\n";
  }
  return text.str();
}

}  // namespace

int RunTop(const Options& options, std::ostream& out, std::ostream& err,
           const std::atomic<bool>& interrupted) {
  std::unique_ptr<daemon::ShmStateReader> reader;
  try {
    daemon::ValidateShmName(options.segment);
    reader = std::make_unique<daemon::ShmStateReader>(options.segment);
  } catch (const std::invalid_argument& error) {
    err << "surefootctl: --segment: " << error.what() << std::endl;
    return kExitUsage;
  } catch (const std::exception& error) {
    if (options.json) {
      out << JsonLine().Add("command", "top").Add("error", "no-segment").Add("text", error.what()).str()
          << std::endl;
    }
    err << "surefootctl: " << error.what() << std::endl;
    return kExitTimeout;
  }
  // A killed daemon leaves its last state behind: never show it as live. Stale when its writer
  // is no longer running, or when no new state arrives for half a second (the rt loop writes
  // one every cycle).
  auto stale = [&](std::uint64_t writes_before, std::string* why) {
    if (reader->truncated()) {
      *why = "the segment was truncated under this reader";
      return true;
    }
    if (!daemon::ProcessAlive(reader->writer_pid())) {
      *why = "its writer, surefootd pid " + std::to_string(reader->writer_pid()) +
             ", is no longer running: the state shown would be its last";
      return true;
    }
    if (reader->writes() == writes_before) {
      *why = "no new state from surefootd pid " + std::to_string(reader->writer_pid()) +
             " for 0.5 s (the rt loop is stopped or stalled)";
      return true;
    }
    return false;
  };
  auto report_stale = [&](const std::string& why) {
    if (options.json) {
      out << JsonLine().Add("command", "top").Add("error", "stale").Add("text", why).str()
          << std::endl;
    }
    err << "surefootctl: segment " << options.segment << " is stale: " << why << std::endl;
    return kExitTimeout;
  };
  {
    std::string why;
    const std::uint64_t before = reader->writes();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (stale(before, &why)) return report_stale(why);
  }
  // A terminal gets one screen, redrawn; a pipe gets every frame.
  const bool redraw = !options.json && isatty(STDOUT_FILENO) == 1;
  const auto period = std::chrono::duration_cast<nanoseconds>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  daemon::DaemonState state;
  for (int frames = 0; !interrupted.load() && (options.count == 0 || frames < options.count);
       ++frames) {
    if (frames > 0) {
      const std::uint64_t before = reader->writes();
      std::this_thread::sleep_for(period);
      std::string why;
      if (period >= std::chrono::milliseconds(500) && stale(before, &why)) return report_stale(why);
      if (!daemon::ProcessAlive(reader->writer_pid()) || reader->truncated()) {
        stale(before, &why);
        return report_stale(why);
      }
    }
    reader->Read(&state);
    if (options.json) {
      out << JsonFrame(*reader, state) << std::endl;
    } else {
      out << (redraw ? "\x1b[H\x1b[2J" : (frames > 0 ? "\n" : "")) << TextFrame(options.segment, *reader, state)
          << std::flush;
    }
  }
  return kExitOk;
}

}  // namespace surefoot::client
