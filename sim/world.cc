#include "sim/world.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace surefoot::sim {
namespace {

// ODE's collision code keeps per-thread data: the first World initialises the library, and every
// thread that builds or steps a world allocates its data once.
void InitOdeForThisThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) {
      std::fputs("surefoot::sim: dInitODE2 failed\n", stderr);
      std::abort();
    }
  });
  thread_local bool allocated = false;
  if (!allocated) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      std::fputs("surefoot::sim: dAllocateODEDataForThread failed\n", stderr);
      std::abort();
    }
    allocated = true;
  }
}

template <typename T>
void Require(bool ok, const char* field, T value, const char* range) {
  if (ok) return;
  std::ostringstream message;
  message << "sim world config: " << field << " = " << value << " is out of range (allowed "
          << range << ")";
  throw std::invalid_argument(message.str());
}

}  // namespace

bool IsRobotGeom(dGeomID geom) {
  const unsigned long bits = dGeomGetCategoryBits(geom);
  return (bits & kRobotCategory) != 0 && (bits & ~kRobotCategoryMask) == 0;
}

dSurfaceParameters MakeSurface(const ContactParams& params, double dt) {
  dSurfaceParameters surface{};
  surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  surface.mu = params.friction;
  const double denominator = dt * params.stiffness_n_per_m + params.damping_n_s_per_m;
  surface.soft_erp = dt * params.stiffness_n_per_m / denominator;
  surface.soft_cfm = 1.0 / denominator;
  return surface;
}

void Validate(const WorldConfig& config) {
  const double dt = std::chrono::duration<double>(config.time_step).count();
  Require(dt >= 1e-4 && dt <= 1e-2, "time_step_s", dt, "0.0001 .. 0.01");
  Require(config.solver_iterations >= 1 && config.solver_iterations <= 1000, "solver_iterations",
          config.solver_iterations, "1 .. 1000");
  Require(config.gravity_mps2 >= 0.0 && config.gravity_mps2 <= 20.0, "gravity_mps2",
          config.gravity_mps2, "0 .. 20");
  Require(config.contact.friction >= 0.0 && config.contact.friction <= 10.0, "contact.friction",
          config.contact.friction, "0 .. 10");
  Require(config.contact.stiffness_n_per_m > 0.0 && std::isfinite(config.contact.stiffness_n_per_m),
          "contact.stiffness_n_per_m", config.contact.stiffness_n_per_m, "> 0, finite");
  Require(
      config.contact.damping_n_s_per_m >= 0.0 && std::isfinite(config.contact.damping_n_s_per_m),
      "contact.damping_n_s_per_m", config.contact.damping_n_s_per_m, ">= 0, finite");
  Require(config.max_contacts_per_pair >= 1 && config.max_contacts_per_pair <= 64,
          "max_contacts_per_pair", config.max_contacts_per_pair, "1 .. 64");
}

World::World(const WorldConfig& config, std::uint64_t seed) : config_(config) {
  Validate(config_);
  InitOdeForThisThread();
  dt_ = std::chrono::duration<double>(config_.time_step).count();
  dRandSetSeed(static_cast<unsigned long>(seed));
  world_ = dWorldCreate();
  space_ = dSimpleSpaceCreate(nullptr);  // allocates nothing per collide (world.h)
  contacts_ = dJointGroupCreate(0);
  dWorldSetGravity(world_, 0.0, 0.0, -config_.gravity_mps2);
  // Global ERP/CFM act on the robot's hinges; contacts carry their own soft values.
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-9);
  dWorldSetQuickStepNumIterations(world_, config_.solver_iterations);
  dWorldSetAutoDisableFlag(world_, 0);
  dWorldSetContactSurfaceLayer(world_, 0.0);
  robot_surface_ = MakeSurface(config_.contact, dt_);
  terrain_surface_ = dSurfaceParameters{};
  terrain_surface_.mode = dContactApprox1;
  terrain_surface_.mu = config_.contact.friction;
  contact_buffer_.resize(static_cast<std::size_t>(config_.max_contacts_per_pair));
  tracked_.reserve(32);
}

World::~World() {
  dJointGroupDestroy(contacts_);
  dSpaceDestroy(space_);
  dWorldDestroy(world_);
}

void World::SetSurfaceFunction(SurfaceFunction function) {
  surface_function_ = std::move(function);
}
int World::AddPreStepHook(StepHook hook) {
  pre_step_.emplace_back(next_hook_id_, std::move(hook));
  return next_hook_id_++;
}

int World::AddPostStepHook(StepHook hook) {
  post_step_.emplace_back(next_hook_id_, std::move(hook));
  return next_hook_id_++;
}

void World::RemoveHook(int id) {
  std::erase_if(pre_step_, [id](const auto& entry) { return entry.first == id; });
  std::erase_if(post_step_, [id](const auto& entry) { return entry.first == id; });
}

dGeomID World::AddGroundPlane(double height_m) {
  return dCreatePlane(space_, 0.0, 0.0, 1.0, height_m);
}

int World::TrackContacts(dGeomID geom) {
  if (dGeomGetBody(geom) == nullptr) {
    std::fputs("surefoot::sim::World::TrackContacts: the geom has no body\n", stderr);
    std::abort();
  }
  tracked_.push_back(Tracked{geom, Eigen::Vector3d::Zero(), 0});
  return static_cast<int>(tracked_.size()) - 1;
}

const Eigen::Vector3d& World::contact_force(int tracked) const {
  return tracked_.at(static_cast<std::size_t>(tracked)).force;
}

int World::contact_count(int tracked) const {
  return tracked_.at(static_cast<std::size_t>(tracked)).count;
}

int World::FindTracked(dGeomID geom) const {
  for (std::size_t i = 0; i < tracked_.size(); ++i) {
    if (tracked_[i].geom == geom) return static_cast<int>(i);
  }
  return -1;
}

void World::NearCallback(void* data, dGeomID o1, dGeomID o2) {
  auto* self = static_cast<World*>(data);
  if (dGeomIsSpace(o1) || dGeomIsSpace(o2)) {
    dSpaceCollide2(o1, o2, data, &World::NearCallback);
    return;
  }
  self->Collide(o1, o2);
}

void World::Collide(dGeomID o1, dGeomID o2) {
  const bool robot1 = IsRobotGeom(o1);
  const bool robot2 = IsRobotGeom(o2);
  // The robot's geom goes first, so that feedback f1 is the force on the robot.
  if (robot2 && !robot1) std::swap(o1, o2);
  dBodyID b1 = dGeomGetBody(o1);
  dBodyID b2 = dGeomGetBody(o2);
  if (b1 == nullptr && b2 == nullptr) return;
  if (b1 == b2) return;
  // Joined bodies (adjacent links, a plank on its hinge) do not collide.
  if (b1 != nullptr && b2 != nullptr && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;

  const int n =
      dCollide(o1, o2, config_.max_contacts_per_pair, &contact_buffer_[0].geom, sizeof(dContact));
  if (n <= 0) return;
  if (robot1 && robot2) {  // the robot against itself: its own soft surface, no feedback
    for (int i = 0; i < n; ++i) {
      dContact& contact = contact_buffer_[static_cast<std::size_t>(i)];
      contact.surface = robot_surface_;
      dJointAttach(dJointCreateContact(world_, contacts_, &contact), b1, b2);
    }
    num_contacts_ += n;
    num_self_contacts_ += n;
    return;
  }
  const bool robot_pair = robot1 || robot2;
  dSurfaceParameters surface = robot_pair ? robot_surface_ : terrain_surface_;
  if (surface_function_) surface_function_(o1, o2, robot_pair, n, &surface);
  const int tracked = robot_pair ? FindTracked(o1) : -1;
  for (int i = 0; i < n; ++i) {
    dContact& contact = contact_buffer_[static_cast<std::size_t>(i)];
    contact.surface = surface;
    dJointID joint = dJointCreateContact(world_, contacts_, &contact);
    dJointAttach(joint, b1, b2);
    ++num_contacts_;
    if (tracked < 0) continue;
    if (num_feedback_ >= kMaxFeedbackContacts) {
      ++dropped_contacts_;
      continue;
    }
    const auto slot = static_cast<std::size_t>(num_feedback_++);
    dJointSetFeedback(joint, &feedback_[slot]);
    RobotContact& record = robot_contacts_[slot];
    record.tracked = tracked;
    record.other = o2;
    const dContactGeom& g = contact.geom;
    // dCollide's normal points into its first geom; o1 is the robot's.
    record.p_W = Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]);
    record.n_W = Eigen::Vector3d(g.normal[0], g.normal[1], g.normal[2]);
    record.depth = g.depth;
    ++tracked_[static_cast<std::size_t>(tracked)].count;
  }
}

void World::Step() {
  InitOdeForThisThread();
  for (const auto& entry : pre_step_) entry.second(dt_);
  for (Tracked& t : tracked_) {
    t.force.setZero();
    t.count = 0;
  }
  num_feedback_ = 0;
  num_contacts_ = 0;
  num_self_contacts_ = 0;
  dropped_contacts_ = 0;
  dSpaceCollide(space_, this, &World::NearCallback);
  // Geoms inside sub-spaces also collide with one another.
  const int top_level = dSpaceGetNumGeoms(space_);
  for (int i = 0; i < top_level; ++i) {
    dGeomID geom = dSpaceGetGeom(space_, i);
    if (dGeomIsSpace(geom))
      dSpaceCollide(reinterpret_cast<dSpaceID>(geom), this, &World::NearCallback);
  }
  if (config_.quick_step) {
    dWorldQuickStep(world_, dt_);
  } else {
    dWorldStep(world_, dt_);
  }
  for (int i = 0; i < num_feedback_; ++i) {
    const dJointFeedback& fb = feedback_[static_cast<std::size_t>(i)];
    RobotContact& record = robot_contacts_[static_cast<std::size_t>(i)];
    record.f_W = Eigen::Vector3d(fb.f1[0], fb.f1[1], fb.f1[2]);
    tracked_[static_cast<std::size_t>(record.tracked)].force += record.f_W;
  }
  dJointGroupEmpty(contacts_);
  ++steps_;
  time_ += config_.time_step;
  for (const auto& entry : post_step_) entry.second(dt_);
}

}  // namespace surefoot::sim
