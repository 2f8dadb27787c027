#pragma once
/// @file
/// surefootd's wiring of the DDS bridge to the rest of the daemon (library surefoot::daemon_dds):
/// the robot snapshot from the rt loop's state and the supervisor's applied command, the e-stop
/// straight to RtScheduler::RequestEStop, and the validated commands to the Sequencer.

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

/// The hooks surefootd gives the bridge. `daemon` must be started before the bridge thread runs
/// and outlive the bridge; `commands` is the buffer the daemon was constructed with.
BridgeHooks DaemonBridgeHooks(Daemon& daemon, TripleBuffer<ValidatedCommand>* commands);

}  // namespace surefoot::daemon
