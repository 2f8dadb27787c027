#pragma once
/// @file
/// Visual Foothold Adaptation (VFA; Villarreal et al., "Fast and Continuous Foothold Adaptation
/// for Dynamic Locomotion through CNNs", RA-L 2019, its heuristic criteria), as the paper uses it
/// (Sec. II-A, II-B.5, Fig. 3 and 9): for each reference foothold of a stride, the foothold
/// height map (15 x 15 cells of the elevation map around it), each cell classified safe or unsafe,
/// the safe cell closest to the reference, and the convex safe region around it as a 2D polygon
/// turned into the four half-spaces A p + b >= 0 of the foot-placement constraint (paper eq. 6,
/// the form of mpc::FootholdRegion in mpc/ocp/plan.h), with the region's surface normal.
///
/// A cell is judged as the touch-down point of the foot centre above it. The criteria, checked in
/// this order (the first that fails names the cell's verdict):
///  1. missing: no height in the map (or the cell is off the map);
///  2. uncertain: the height's standard deviation exceeds max_height_stddev_m (map uncertainty);
///  3. edge: within edge_radius_m of the cell, a height differs from the cell's by more than
///     edge_height_m, or is unknown (the foot would rest on or slide off an edge, or step into
///     what may be a drop);
///  4. rough: the largest residual of a plane fitted over the cells within roughness_radius_m
///     exceeds max_roughness_m (terrain roughness);
///  5. steep: that plane is tilted more than max_slope_rad from level;
///  6. unreachable: the foot centre is farther from the leg's thigh joint than
///     max_leg_extension_m (or nearer than min_leg_extension_m) with the base at its touch-down
///     pose;
///  7. leg collision: the calf (knee to foot, a capsule of shin_radius_m, the knee from the
///     leg's two-link geometry, bending backward as the Aliengo's) would meet the terrain;
///  8. swing collision: the foot (a sphere of foot_radius_m) would dip more than
///     swing_tolerance_m into the terrain on its way from lift-off, along the straight line plus
///     a bump of step_height_m (16 s^2 (1 - s)^2 at s of the way). Near lift-off and touch-down
///     this path is lower than the swing splines of mpc/ocp/swing_trajectory.h (whose horizontal
///     motion starts and ends at rest while the foot rises), so it errs on the cautious side.
/// The safe region is the largest rectangle of safe cells (axis-aligned in W) grown one row or
/// column at a time around the chosen cell: unlike the convex hull of the safe cells, it never
/// contains an unsafe cell. Its polygon is the union of those cells' squares, lifted onto the
/// plane fitted through their heights.
///
/// Blind walking disables the VFA; with the VFA on but no map, a map too old or a reference off
/// the map, the safe region is the whole plane (has_region false) and the foothold stays the
/// reference (paper Sec. II-B.5); the status says why.
///
/// Frames and units: W the controller's odometry frame (the map's), B the base; foot positions
/// are foot-sphere centres, as model::RobotData::p_BF. Everything here is plain data and pure
/// functions: Adapt allocates nothing, locks nothing and throws nothing.

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "terrain/elevation_map.h"

namespace surefoot::model {
class RobotModel;
}

namespace surefoot::terrain {

inline constexpr int kNumLegs = 4;  ///< FR, FL, RR, RL

/// The leg figures the VFA needs, from the URDF (MakeVfaLegs): a value.
struct VfaLeg {
  Eigen::Vector3d p_BThigh = Eigen::Vector3d::Zero();  ///< thigh joint at zero hip angle, m in B
  double thigh_length = 0.25;                          ///< thigh joint to knee, m
  double calf_length = 0.25;                           ///< knee to foot centre, m
};

/// The VFA's settings: a value. Defaults as in config/controller.yaml (section terrain.vfa, where
/// each has its source); ValidateVfaSettings gives the allowed ranges.
struct VfaSettings {
  static constexpr int kMaxWindowCells = 31;

  bool enabled = true;                ///< false: every adaptation is kDisabled (blind)
  double max_map_age_s = 0.5;         ///< a map older than this is not used, s
  int window_cells = 15;              ///< foothold height map cells per side, odd
  double max_height_stddev_m = 0.02;  ///< map uncertainty limit, m
  double edge_radius_m = 0.05;        ///< edge look-around radius, m
  double edge_height_m = 0.03;        ///< a height step larger than this is an edge, m
  double roughness_radius_m = 0.04;   ///< plane-fit radius, m
  double max_roughness_m = 0.02;      ///< largest residual to that plane, m
  double max_slope_rad = 0.35;        ///< steepest slope, rad
  double min_leg_extension_m = 0.15;  ///< thigh joint to foot centre, m
  double max_leg_extension_m = 0.46;  ///< (probing.max_leg_extension_m)
  double shin_radius_m = 0.02;        ///< calf capsule radius, m
  /// How far the terrain may rise above the swinging foot's lowest point before it counts as a
  /// collision, m: absorbs the map's noise near lift-off and touch-down.
  double swing_tolerance_m = 0.01;
  double step_height_m = 0.08;          ///< swing apex over the lift-off/touch-down line (gait)
  double foot_radius_m = 0.0265;        ///< foot sphere (URDF)
  std::array<VfaLeg, kNumLegs> legs{};  ///< (URDF: MakeVfaLegs)
};

/// Throws std::invalid_argument naming the field (as "terrain.vfa.window_cells"), its value and
/// the allowed range, for a setting out of range.
void ValidateVfaSettings(const VfaSettings& settings);

/// The thigh joints and link lengths of `model`'s legs (its LegGeometry).
std::array<VfaLeg, kNumLegs> MakeVfaLegs(const model::RobotModel& model);

/// The knee of `leg` with the base at X_WB and the foot centre at p_WF: the two-link leg from the
/// thigh joint in the plane normal to the thigh axis (y of B, at zero hip angle), the knee
/// toward -x of B, as the Aliengo's legs bend. m in W. Precondition: the foot within reach
/// (|p_WF - thigh joint| <= thigh + calf) and off the thigh axis; otherwise the knee returned
/// lies on the line to the foot, at the thigh's length.
Eigen::Vector3d CalcKneePosition(const VfaLeg& leg, const Eigen::Isometry3d& X_WB,
                                 const Eigen::Vector3d& p_WF);

/// Why a cell is unsafe (kSafe: it is not). In the order the criteria are checked.
enum class CellVerdict : std::uint8_t {
  kSafe = 0,
  kMissing,
  kUncertain,
  kEdge,
  kRough,
  kSteep,
  kUnreachable,
  kLegCollision,
  kSwingCollision,
};
inline constexpr int kNumCellVerdicts = 9;
/// "safe", "missing", ..., "swing_collision" (the JSON dump's names).
std::string_view ToString(CellVerdict verdict);

/// What an adaptation came to.
enum class AdaptStatus : std::uint8_t {
  kAdapted = 0,  ///< a safe cell was found; `region` holds its safe region
  kDisabled,     ///< VFA off (blind): the reference stands, no region
  kNoMap,        ///< no map (none received, or empty): no region
  kMapTooOld,    ///< the map's age is past max_map_age_s (or its stamp is that far ahead)
  kOffMap,       ///< the reference lies off the map: no region
  kNoSafeCell,   ///< no cell of the foothold height map is safe: no region
  kBadQuery,     ///< the query holds a NaN or a leg outside 0..3: no region
};
/// "adapted", "disabled", "no_map", "map_too_old", "off_map", "no_safe_cell", "bad_query".
std::string_view ToString(AdaptStatus status);

/// One reference foothold to adapt: a value.
struct FootholdQuery {
  int leg = 0;                                            ///< 0..3 (FR, FL, RR, RL)
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();      ///< reference touch-down, m in W
  Eigen::Vector3d p_liftoff_W = Eigen::Vector3d::Zero();  ///< where the swing starts, m in W
  /// Base pose at touch-down (the stride's target pose), for the leg's reach and its calf.
  Eigen::Isometry3d X_WB_touchdown = Eigen::Isometry3d::Identity();
};

/// A convex safe region: A p_WF + b >= 0, four half-spaces in 3D (paper eq. 6), each through an
/// edge of the polygon and containing the surface normal; the same meaning as
/// mpc::FootholdRegion. A value.
struct SafeRegion {
  Eigen::Matrix<double, 4, 3> A = Eigen::Matrix<double, 4, 3>::Zero();  ///< unit inward rows
  Eigen::Vector4d b = Eigen::Vector4d::Zero();                          ///< m
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< unit surface normal, upward
  /// The polygon's corners on the region's plane, counter-clockwise seen from above, m in W.
  std::array<Eigen::Vector3d, 4> vertices_W{};

  /// min_k (A_k p + b_k): >= 0 inside, the distance (m) to the nearest edge's half-space.
  double Margin(const Eigen::Vector3d& p_W) const { return (A * p_W + b).minCoeff(); }
};

/// One adaptation's result: a value of fixed size (copy-assigning allocates nothing).
/// The foothold height map is the window of map cells (u, v) in [0, window)^2 around the cell of
/// the reference, u along x and v along y of W; cell (u, v) is map cell (i0 + u, j0 + v), centred
/// at (x0 + u * resolution, y0 + v * resolution), stored at index u * window + v.
struct FootholdAdaptation {
  static constexpr int kMaxCells = VfaSettings::kMaxWindowCells * VfaSettings::kMaxWindowCells;

  AdaptStatus status = AdaptStatus::kNoMap;
  int leg = 0;
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();
  /// The foothold to aim for, m in W: the reference itself where its cell is safe, else the
  /// centre of the safe cell closest to it, at the region's surface plus a foot radius; the
  /// reference when there is no region.
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool has_region = false;  ///< false: the whole plane is allowed
  SafeRegion region;        ///< valid when has_region
  double map_age_s = 0.0;   ///< age of the map used, s (0 without a map)

  // The foothold height map (empty, window 0, unless the map was used).
  int window = 0;           ///< cells per side
  double resolution = 0.0;  ///< m
  double x0 = 0.0;          ///< m, centre of cell (0, 0) in W
  double y0 = 0.0;
  int i0 = 0;  ///< map cell of (0, 0)
  int j0 = 0;
  int chosen_u = -1;  ///< the chosen cell, -1 when none
  int chosen_v = -1;
  std::array<int, 4> region_cells{};       ///< u_min, u_max, v_min, v_max of the region's rectangle
  std::array<float, kMaxCells> heights{};  ///< m, NaN unknown
  std::array<CellVerdict, kMaxCells> verdicts{};
  int safe_cells = 0;

  CellVerdict verdict(int u, int v) const {
    return verdicts[static_cast<std::size_t>(u * window + v)];
  }
  double height(int u, int v) const { return heights[static_cast<std::size_t>(u * window + v)]; }
  double CellX(int u) const { return x0 + u * resolution; }
  double CellY(int v) const { return y0 + v * resolution; }
};

/// Adapts one reference foothold on `map` (nullptr: no map) at controller time `now` (the map's
/// clock), into `out`. Preconditions: `settings` valid (ValidateVfaSettings), `out` not null.
/// Real-time safe: no allocation, lock or exception.
void Adapt(const ElevationMap* map, const VfaSettings& settings, const FootholdQuery& query,
           std::chrono::nanoseconds now, FootholdAdaptation* out);

/// The same for several footholds (e.g. the four touch-downs of a stride): out[k] for query[k].
/// Precondition: out.size() >= queries.size().
void AdaptAll(const ElevationMap* map, const VfaSettings& settings,
              std::span<const FootholdQuery> queries, std::chrono::nanoseconds now,
              std::span<FootholdAdaptation> out);

}  // namespace surefoot::terrain
