#pragma once
/// @file
/// The simulated terrain: the ground plane and one field (steps, tilting planks, loose rocks,
/// crushable foam) built in an ODE world from a TerrainSpec (sim/terrain_spec.h) and a seed, its
/// per-step mechanics (plank springs, foam crushing), its contact surfaces, and its ground truth.
///
/// Use, per physics step of dt seconds:
///     terrain->PreStep(dt);                     // spring torques, crush logic
///     dSpaceCollide(space, ..., near_callback); // uses IsTerrainGeom / FindSurface
///     dWorldQuickStep(world, dt);
/// Frames: W, z up, x along the course (sim/terrain_spec.h). SI units.
///
/// Collision filtering: terrain geoms carry the ODE category bits below (bits 8..11). Terrain parts
/// that must not touch each other (planks against the beam and decks, foam blocks against the
/// ground) are filtered by their collide bits, which ODE's spaces honour before calling the near
/// callback. Robot geoms may keep ODE's default bits (all ones) or use any bits outside
/// kTerrainCategoryMask; they collide with every terrain geom.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <ode/ode.h>

#include "sim/terrain_spec.h"

namespace surefoot::sim {

inline constexpr unsigned long kTerrainStaticCategory = 1ul << 8;  ///< ground, beam, decks, steps, solid blocks
inline constexpr unsigned long kTerrainPlankCategory = 1ul << 9;   ///< tilting planks (dynamic)
inline constexpr unsigned long kTerrainRockCategory = 1ul << 10;   ///< loose rocks (dynamic)
inline constexpr unsigned long kTerrainFoamCategory = 1ul << 11;   ///< crushable blocks (dynamic)
inline constexpr unsigned long kTerrainCategoryMask = 0xF00ul;

/// Contact properties of a terrain surface: a value. The near callback combines it with the robot's.
struct ContactSurface {
  double friction = 0.5;  ///< Coulomb coefficient
  double stiffness = 0.0; ///< N/m of contact penetration; 0 = rigid (the world's ERP/CFM apply)
  double damping = 0.0;   ///< N s/m; used when stiffness > 0
};

/// ODE surface parameters for one of `contact_count` (>= 1) contact points that dCollide gave for
/// one geom pair, at step size `dt` (s): friction with ODE's Approx1 friction pyramid, and, for a
/// soft surface, the ERP/CFM pair that gives each point k = stiffness / contact_count and
/// c = damping / contact_count (ERP = dt k / (dt k + c), CFM = 1 / (dt k + c)), so that the pair
/// together has the surface's stiffness and damping (ODE's points act in parallel).
dSurfaceParameters MakeSurfaceParameters(const ContactSurface& surface, double dt,
                                         int contact_count);

/// Ground truth of one plank (evaluation only; never for control unless a flag asks for it).
struct PlankTruth {
  int index = 0;             ///< 2 * row + side (sim/terrain_spec.h)
  int row = 0;
  int side = 0;              ///< 0 right (y < 0), 1 left (y > 0)
  double stiffness = 0.0;    ///< N/m, sampled
  double preload = 0.0;      ///< N, sampled
  double lever = 0.0;        ///< m, hinge to far end
  double tilt = 0.0;         ///< rad, now (0 = level, > 0 far end down)
  double max_tilt = 0.0;     ///< rad, the largest tilt since Build
  bool tilted = false;       ///< max_tilt has passed the spec's tilted_threshold
};

/// Ground truth of one block of a foam field (solid or crushable).
struct BlockTruth {
  int index = 0;             ///< row * cols + col
  bool crushable = false;
  double threshold = 0.0;    ///< N, sampled (crushable only)
  double crush_depth = 0.0;  ///< m, sampled (crushable only)
  double load = 0.0;         ///< N, the filtered load the lock measured last (crushable only)
  double sink = 0.0;         ///< m the block has gone down (>= 0)
  bool broken = false;
};

/// Ground truth of one loose rock.
struct RockTruth {
  int index = 0;
  bool sphere = false;
  double mass = 0.0;                                   ///< kg, sampled
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      ///< m: box edges, or the diameter thrice
  Eigen::Vector3d p_W_initial = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       ///< centre now
  double displacement = 0.0;                           ///< m, |p_W - p_W_initial|
};

/// Ground truth of the whole terrain: a value.
struct TerrainTruth {
  std::vector<PlankTruth> planks;  ///< present planks, in index order (missing ones absent)
  std::vector<int> missing_planks; ///< indices, ascending
  std::vector<BlockTruth> blocks;  ///< in index order
  std::vector<RockTruth> rocks;
  int tilted_planks = 0;
  int broken_blocks = 0;
};

/// The terrain in one ODE world: an identity (non-copyable, non-movable). It owns its bodies,
/// joints and geoms and destroys them with itself: destroy it before its world and space.
class Terrain {
 public:
  /// Builds the ground plane z = 0 and the field of `spec` in `world` and `space`, drawing every
  /// Range of the spec from a generator seeded with `seed` (same seed, same terrain).
  /// Preconditions: dInitODE2 was called; world and space are valid.
  /// Throws std::invalid_argument, naming the field and value, for a spec that cannot be built (a
  /// spec from LoadScenario always can; one written in code may not, e.g. more rocks than fit).
  static std::unique_ptr<Terrain> Build(const TerrainSpec& spec, std::uint64_t seed,
                                        dWorldID world, dSpaceID space);

  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;
  ~Terrain();

  /// Call before each physics step of `dt` s (> 0): applies the plank spring torques, updates the
  /// tilt record, filters the foam loads and releases the blocks that break. Allocates nothing.
  void PreStep(double dt);

  /// The ground truth now. Allocates (evaluation only, not for the real-time loop).
  TerrainTruth truth() const { TerrainTruth t; CalcTruth(&t); return t; }
  /// The ground truth now into `out`; reuses its storage (no allocation once it has the sizes).
  void CalcTruth(TerrainTruth* out) const;

  /// True for every geom this terrain made (O(log n), no allocation).
  bool IsTerrainGeom(dGeomID geom) const { return FindSurface(geom) != nullptr; }
  /// The contact surface of a terrain geom, or nullptr for any other geom (O(log n)).
  const ContactSurface* FindSurface(dGeomID geom) const;
  /// Every geom of the terrain (the ground plane first), for ray casting.
  std::span<const dGeomID> geoms() const { return geoms_; }

  /// Height (m) of the undisturbed terrain top at (x, y) in W, as built: the highest of the ground,
  /// the field's surfaces (planks level, missing planks absent) and the rocks at their initial
  /// poses. For start placement and evaluation.
  double NominalHeightAt(double x, double y) const;

  /// True when the point p_WF (a foot centre, in W) lies under a present plank: within the plank's
  /// outline and below its underside, both in the plank's current frame. A foot there is trapped.
  bool IsUnderPlank(const Eigen::Vector3d& p_WF) const;

  /// The index (2 row + side) of the present plank whose box is `geom`, or -1 for any other
  /// geom. O(planks), allocates nothing.
  int PlankIndexOf(dGeomID geom) const;

  /// Inset, m, of the region beneath a plank from the plank's outline: a link pressed against a
  /// plank's edge penetrates it by a few millimetres without being beneath it.
  static constexpr double kBeneathInset = 0.01;

  /// Whether `geom` (any placeable geom outside the terrain, e.g. a robot link's) reaches beneath
  /// present plank `index`: intersects the region below its underside inside its outline, the
  /// prism of the plank's outline inset by kBeneathInset on every side, from the underside 1 m
  /// down, in the plank's current frame (an exact ODE collision test against a box that moves
  /// with the plank and is in no space). Returns false for an index that is not a present plank.
  /// Allocates nothing.
  bool ReachesBeneathPlank(int index, dGeomID geom) const;

 private:
  struct Plank;
  struct Block;
  struct Rock;
  struct Footprint;
  Terrain(const TerrainSpec& spec, std::uint64_t seed, dWorldID world, dSpaceID space);
  void BuildSteps(const StepsSpec& spec);
  void BuildPlanks(const PlankFieldSpec& spec);
  void BuildRocks(const RockFieldSpec& spec);
  void BuildFoam(const FoamFieldSpec& spec);
  void BuildDecks(const DeckSpec& deck, double field_start_x, double field_end_x, double top,
                  double gap);
  dGeomID AddStaticBox(double cx, double cy, double top, double size_x, double size_y, double bottom = 0.0);
  void AddGeom(dGeomID geom, int surface);
  void AddFootprint(const Footprint& footprint);

  dWorldID world_;
  dSpaceID space_;
  std::uint64_t seed_;
  std::vector<dGeomID> geoms_;
  std::vector<std::pair<dGeomID, int>> surface_of_;  // sorted by geom after Build
  std::vector<ContactSurface> surfaces_;
  std::vector<Plank> planks_;
  std::vector<int> missing_planks_;
  std::vector<Block> blocks_;
  std::vector<Rock> rocks_;
  std::vector<Footprint> footprints_;
  double tilted_threshold_ = 0.0;
  double crush_window_ = 0.0;
  double crushed_resistance_ = 0.0;
};

}  // namespace surefoot::sim
