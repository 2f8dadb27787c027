#pragma once
/// @file
/// The ODE world every simulated part lives in: one dWorld (double precision), one collision space,
/// the contact joint group and the near callback, stepped at a fixed rate (1 kHz by default).
///
/// The space is ODE's simple space (every pair's bits and bounding boxes tested): ODE's hash space
/// allocates its cell table in every collide (std::vector growth in dxHashSpace::collide), the
/// simple space nothing, and with the tens of geoms of a robot on one terrain field its pass
/// costs no more (bench/bench_sim.cc: 19 against 17 simulated s per CPU s standing on planks).
///
/// Who owns what: the World owns the dWorld, the dSpace and the contacts. The robot
/// (sim/robot_sim.h) and the terrain (sim/terrain.h) create their bodies and geoms inside it and
/// must be destroyed before it (destroying the space destroys every geom left in it).
///
/// Collisions: geoms whose category bits include kRobotCategory and lie within
/// kRobotCategoryMask belong to the robot; every other geom is terrain. Which robot geoms may
/// touch one another is the robot's choice, made with its geoms' category and collide bits (ODE
/// lets a pair through when either geom's category meets the other's collide bits); a robot pair
/// that gets through collides unless its two bodies are the same or joined by a joint (adjacent
/// links). Bodies joined by a non-contact joint (a plank on its hinge) do not collide either.
/// Contacts are soft (ERP/CFM from a stiffness and a damping) with Coulomb friction
/// (dContactApprox1: the friction pyramid scaled by the normal force). The terrain may give each
/// of its geoms its own surface (SetSurfaceFunction); contacts of the robot with itself use
/// WorldConfig::contact.
///
/// Every contact of a tracked robot geom with the terrain is recorded with its point, normal and
/// force (robot_contacts()), so that ground truth can say which part touched what, and how hard.
///
/// Threads: a world may be built on one thread and stepped on another (ODE's per-thread data is
/// allocated on first use), but only one thread may use it at a time.
///
/// Determinism: dWorldQuickStep reorders constraints with ODE's process-global random generator;
/// the constructor seeds it, so a run repeats exactly as long as one world is stepped at a time
/// per process.

#include <ode/ode.h>

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace surefoot::sim {

/// Category bit that every robot geom carries. A robot geom's category bits lie within
/// kRobotCategoryMask (bits 20..30); any other geom is terrain (ODE's default bits, all ones,
/// included). Bits 20..29 are the robot's own, to choose which of its parts may touch (RobotSim).
inline constexpr unsigned long kRobotCategory = 1ul << 30;
inline constexpr unsigned long kRobotCategoryMask = ((1ul << 31) - 1) & ~((1ul << 20) - 1);

/// Whether `geom` is one of the robot's (kRobotCategory set, no category bit outside
/// kRobotCategoryMask).
bool IsRobotGeom(dGeomID geom);

/// One contact point of a tracked robot geom with the terrain in the last step: a value.
struct RobotContact {
  int tracked = -1;         ///< World::TrackContacts index of the robot geom
  dGeomID other = nullptr;  ///< the terrain geom
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point in W, m
  /// Contact normal in W, unit, pointing from the terrain geom into the robot's (ODE's convention:
  /// moving the robot geom along it by `depth` separates the two).
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
  double depth = 0.0;  ///< penetration, m
  /// Force of this contact on the robot's body, in W, N (ODE's joint feedback, after the step).
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
};

/// Softness and friction of a contact point, as physical figures: a value. ODE's soft ERP and CFM
/// follow from them and the time step (MakeSurface).
struct ContactParams {
  double friction = 0.5;             ///< Coulomb coefficient mu, >= 0 (paper: 0.5)
  double stiffness_n_per_m = 1.0e5;  ///< normal stiffness per contact point, > 0
  double damping_n_s_per_m = 2.0e3;  ///< normal damping per contact point, >= 0
};

/// The ODE surface of ContactParams for the time step `dt` (s): soft ERP = dt k / (dt k + c),
/// soft CFM = 1 / (dt k + c), dContactApprox1, mu.
dSurfaceParameters MakeSurface(const ContactParams& params, double dt);

/// Physics settings: a value. Validate() says what is out of range.
struct WorldConfig {
  std::chrono::nanoseconds time_step{std::chrono::milliseconds(1)};  ///< 0.1 ms .. 10 ms
  bool quick_step = false;     ///< dWorldQuickStep (iterative); false: dWorldStep (exact LCP)
  int solver_iterations = 20;  ///< dWorldQuickStep iterations, 1 .. 1000
  double gravity_mps2 = 9.81;  ///< magnitude, along -z of W, 0 .. 20
  ContactParams contact;       ///< surface of contacts the terrain does not describe
  int max_contacts_per_pair = 4;  ///< contact points one geom pair may create, 1 .. 64
  /// Whether the robot's non-adjacent links collide with one another (legs with other legs, the
  /// trunk with thighs, calves and feet); adjacent links never do (RobotSim, sim/robot_sim.h).
  bool self_collision = true;
};

/// Throws std::invalid_argument naming the field, its value and the allowed range.
void Validate(const WorldConfig& config);

/// The simulated world: an identity (non-copyable, non-movable).
class World {
 public:
  /// Up to this many robot contact points per step get force feedback (the rest still act).
  static constexpr int kMaxFeedbackContacts = 256;

  /// Calls dInitODE2 once per process, validates `config` (throws std::invalid_argument), creates
  /// an empty world and a simple space, and seeds ODE's random generator with `seed`.
  World(const WorldConfig& config, std::uint64_t seed);
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World();

  dWorldID ode_world() const { return world_; }
  dSpaceID space() const { return space_; }
  const WorldConfig& config() const { return config_; }
  /// Physics time step, s.
  double dt() const { return dt_; }
  /// Simulated time since construction: number of steps times the step.
  std::chrono::nanoseconds time() const { return time_; }
  std::int64_t step_count() const { return steps_; }

  /// Chooses the surface of a colliding pair. It is called once per pair that touches, with the
  /// number of contact points dCollide gave for it and `surface` preset to the default: for a
  /// robot pair (robot_pair true; `first` is the robot's geom, `second` the terrain's) the soft
  /// WorldConfig::contact per point, for a terrain pair a rigid contact (the world's ERP/CFM)
  /// with WorldConfig::contact.friction. It may change it. Called during Step; it must not
  /// allocate.
  using SurfaceFunction = std::function<void(dGeomID first, dGeomID second, bool robot_pair,
                                             int contact_count, dSurfaceParameters* surface)>;
  void SetSurfaceFunction(SurfaceFunction function);

  /// Functions called with dt (s) before each step's collision detection (motor torques, terrain
  /// springs), or after the step (state read-back), in the order they were added. Each Add returns
  /// an id for RemoveHook; whoever adds a hook removes it before it goes away.
  using StepHook = std::function<void(double dt)>;
  int AddPreStepHook(StepHook hook);
  int AddPostStepHook(StepHook hook);
  void RemoveHook(int id);

  /// A static plane z = height_m (flat ground), terrain category. Returns its geom.
  dGeomID AddGroundPlane(double height_m);

  /// Records, from the next step on, the contact forces acting on `geom` (a robot geom attached
  /// to a body). Returns the index for contact_force()/contact_count().
  int TrackContacts(dGeomID geom);
  /// Sum of the contact forces on the tracked geom's body from the last step's contacts of that
  /// geom, in W, N (the ground reaction force, from ODE's joint feedback).
  const Eigen::Vector3d& contact_force(int tracked) const;
  /// Number of contact points of the tracked geom in the last step.
  int contact_count(int tracked) const;
  /// All contact points created in the last step (robot and terrain).
  int num_contacts() const { return num_contacts_; }
  /// Contact points of the robot with itself in the last step (included in num_contacts()).
  int num_self_contacts() const { return num_self_contacts_; }
  /// The last step's contacts of tracked robot geoms with the terrain, at most
  /// kMaxFeedbackContacts (the rest act but are not recorded; see dropped_contacts()).
  std::span<const RobotContact> robot_contacts() const {
    return {robot_contacts_.data(), static_cast<std::size_t>(num_feedback_)};
  }
  /// Contacts of tracked geoms in the last step that found no feedback slot.
  int dropped_contacts() const { return dropped_contacts_; }

  /// One physics step: pre-step hooks, collision, dWorldQuickStep (or dWorldStep), contact
  /// feedback, post-step hooks. Allocates nothing itself (hooks may; the robot's and terrain's
  /// do not: tests/sim/terrain_alloc_test.cc).
  void Step();

 private:
  struct Tracked {
    dGeomID geom = nullptr;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    int count = 0;
  };
  static void NearCallback(void* data, dGeomID o1, dGeomID o2);
  void Collide(dGeomID o1, dGeomID o2);
  int FindTracked(dGeomID geom) const;

  WorldConfig config_;
  double dt_ = 0.0;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dSurfaceParameters robot_surface_{};
  dSurfaceParameters terrain_surface_{};
  SurfaceFunction surface_function_;
  std::vector<std::pair<int, StepHook>> pre_step_;
  std::vector<std::pair<int, StepHook>> post_step_;
  int next_hook_id_ = 1;
  std::vector<Tracked> tracked_;
  std::vector<dContact> contact_buffer_;
  std::array<dJointFeedback, kMaxFeedbackContacts> feedback_{};
  std::array<RobotContact, kMaxFeedbackContacts> robot_contacts_{};  // parallel to feedback_
  int num_feedback_ = 0;
  int num_contacts_ = 0;
  int num_self_contacts_ = 0;
  int dropped_contacts_ = 0;
  std::chrono::nanoseconds time_{0};
  std::int64_t steps_ = 0;
};

}  // namespace surefoot::sim
