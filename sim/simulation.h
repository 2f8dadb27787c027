#pragma once
/// @file
/// One simulated robot on one terrain, assembled: the World, the scenario's Terrain, the RobotSim
/// and its SimHardware, stepped together. The scenario runner and the daemon's in-process
/// simulator (`surefootd --hal sim`) both build one; the controller talks to hardware() only.
///
/// Per physics step: terrain springs and crushing (Terrain::PreStep), the motors executing the
/// latched command (SimHardware), collision and dWorldQuickStep, then the robot's ground truth.
/// Contacts of the robot with the terrain use the terrain's friction and the robot's soft foot
/// contact (WorldConfig::contact), in series with the terrain's own softness where it has one
/// (foam); terrain against terrain uses the terrain's surfaces.

#include <chrono>
#include <cstdint>
#include <memory>

#include "model/robot_model.h"
#include "sim/robot_sim.h"
#include "sim/scenario.h"
#include "sim/sim_config.h"
#include "sim/sim_hardware.h"
#include "sim/terrain.h"
#include "sim/world.h"

namespace surefoot::sim {

/// An identity (non-copyable). `model` must outlive it.
class Simulation {
 public:
  /// Builds the world from `config`, the terrain of `terrain` and the robot, seeded with `seed`
  /// (world, terrain and sensors each draw from it), with the robot standing at `start` in the
  /// joint pose `q` (its lowest foot touching the highest terrain under its feet). The hardware
  /// is constructed, not initialised. Throws std::invalid_argument for an invalid config.
  Simulation(const model::RobotModel& model, const SimConfig& config, const TerrainSpec& terrain,
             const StartPose& start, const model::Vector12& q, std::uint64_t seed);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  /// Puts the robot at `start` standing in pose `q` on the terrain, at rest.
  void PlaceRobot(const StartPose& start, const model::Vector12& q);

  /// One physics step (WorldConfig::time_step).
  void Step() { world_->Step(); }
  /// Steps until the world's time reaches `t` (no step if it already has).
  void AdvanceTo(std::chrono::nanoseconds t);

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  Terrain& terrain() { return *terrain_; }
  const Terrain& terrain() const { return *terrain_; }
  RobotSim& robot() { return *robot_; }
  const RobotSim& robot() const { return *robot_; }
  SimHardware& hardware() { return *hardware_; }
  const SimConfig& config() const { return config_; }

 private:
  void ChooseSurface(dGeomID first, dGeomID second, bool robot_pair, int contact_count,
                     dSurfaceParameters* surface) const;

  const model::RobotModel& model_;
  SimConfig config_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Terrain> terrain_;
  std::unique_ptr<RobotSim> robot_;
  std::unique_ptr<SimHardware> hardware_;
  int terrain_hook_ = 0;
};

}  // namespace surefoot::sim
