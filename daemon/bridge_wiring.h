#pragma once
/// @file
/// surefootd's wiring of the DDS bridge to the rest of the daemon (library surefoot::daemon_dds):
/// the robot snapshot from the rt loop's state and the supervisor's outcomes, the e-stop and the
/// walking operator's stop straight to RtScheduler::RequestEStop and RequestStop, and the
/// validated commands to the Sequencer.

#include <cstdint>

#include "daemon/daemon.h"
#include "daemon/dds_bridge.h"

namespace surefoot::daemon {

/// The bridge's view of one rt state: mode (OperatorModeOf), joints, IMU orientation and rate,
/// loop timing and faults (text from DescribeFaults, "" when none). What the daemon does not
/// estimate yet (base position and velocity, foot forces, external wrench) is NaN, contacts
/// false.
void FillSnapshot(const DaemonState& state, const LoopTiming& mpc,
                  std::uint64_t applied_command_id, RobotSnapshot* out);
/// The same, with the supervisor's superseded command id.
void FillSnapshot(const DaemonState& state, const LoopTiming& mpc,
                  std::uint64_t applied_command_id, std::uint64_t superseded_command_id,
                  RobotSnapshot* out);

/// One item of the probing walk's record (Locomotion::records) as the bridge publishes it: a
/// probe report, or an event with its IDL kind and a line of text.
void ToRecordData(const ProbingRecord& record, ProbingRecordData* out);

/// The hooks surefootd gives the bridge. `daemon` must be started before the bridge's threads
/// run (Start) and outlive the bridge; e-stops may come before (Daemon::RequestEStop). `commands`
/// is the queue the daemon was constructed with.
BridgeHooks DaemonBridgeHooks(Daemon& daemon, CommandQueue* commands);

}  // namespace surefoot::daemon
