#include "sim/simulation.h"

#include <algorithm>
#include <cmath>

#include "model/algorithms.h"

namespace surefoot::sim {
namespace {

// Two springs (or dampers) in series; a zero-valued one is left out.
double Series(double a, double b) {
  if (a <= 0.0) return b;
  if (b <= 0.0) return a;
  return a * b / (a + b);
}

}  // namespace

Simulation::Simulation(const model::RobotModel& model, const SimConfig& config,
                       const TerrainSpec& terrain, const StartPose& start, const model::Vector12& q,
                       std::uint64_t seed)
    : model_(model), config_(config) {
  world_ = std::make_unique<World>(config_.world, seed);
  terrain_ = Terrain::Build(terrain, seed, world_->ode_world(), world_->space());
  // The terrain's springs act before the motors' torques are set (both before collision).
  terrain_hook_ = world_->AddPreStepHook([this](double dt) { terrain_->PreStep(dt); });
  world_->SetSurfaceFunction([this](dGeomID first, dGeomID second, bool robot_pair,
                                    int contact_count, dSurfaceParameters* surface) {
    ChooseSurface(first, second, robot_pair, contact_count, surface);
  });
  robot_ = std::make_unique<RobotSim>(model_, world_.get());
  robot_->SetTerrain(terrain_.get());  // planks bearing on legs, in the robot's truth
  hardware_ = std::make_unique<SimHardware>(MakeSimHardwareConfig(config_, model_), world_.get(),
                                            robot_.get(), seed);
  PlaceRobot(start, q);
}

Simulation::~Simulation() {
  hardware_.reset();
  robot_.reset();
  world_->RemoveHook(terrain_hook_);
  world_->SetSurfaceFunction(nullptr);
  terrain_.reset();
}

void Simulation::PlaceRobot(const StartPose& start, const model::Vector12& q) {
  model::Configuration config;
  config.X_WB.linear() = Eigen::AngleAxisd(start.yaw, model::Vector3::UnitZ()).toRotationMatrix();
  config.X_WB.translation() = model::Vector3(start.x, start.y, 0.0);
  config.q = q;
  model::RobotData data(model_);
  model::CalcForwardKinematics(model_, config, &data);
  // Stand the lowest foot on the highest terrain under any foot.
  double ground = -std::numeric_limits<double>::infinity();
  for (const model::Vector3& p_WF : data.p_WF) {
    ground = std::max(ground, terrain_->NominalHeightAt(p_WF.x(), p_WF.y()));
  }
  config.X_WB.translation().z() = ground + model::CalcStandingHeight(model_, q);
  robot_->Place(config.X_WB, q);
}

void Simulation::AdvanceTo(std::chrono::nanoseconds t) {
  while (world_->time() < t) world_->Step();
}

void Simulation::ChooseSurface(dGeomID first, dGeomID second, bool robot_pair, int contact_count,
                               dSurfaceParameters* surface) const {
  if (robot_pair) {
    const ContactSurface* ground = terrain_->FindSurface(second);
    if (ground == nullptr) return;
    const double share = 1.0 / std::max(1, contact_count);
    ContactParams contact = config_.world.contact;
    contact.friction = ground->friction;
    contact.stiffness_n_per_m = Series(contact.stiffness_n_per_m, share * ground->stiffness);
    contact.damping_n_s_per_m = Series(contact.damping_n_s_per_m, share * ground->damping);
    *surface = MakeSurface(contact, world_->dt());
    return;
  }
  const ContactSurface* a = terrain_->FindSurface(first);
  const ContactSurface* b = terrain_->FindSurface(second);
  // The softer surface decides (a foam block on anything), else the first found.
  const ContactSurface* chosen = a;
  if (chosen == nullptr || (b != nullptr && b->stiffness > 0.0 && a->stiffness <= 0.0)) chosen = b;
  if (chosen != nullptr) *surface = MakeSurfaceParameters(*chosen, world_->dt(), contact_count);
}

}  // namespace surefoot::sim
