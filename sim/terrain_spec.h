#pragma once
/// @file
/// What a scenario file says about its terrain (config/scenarios/*.yaml, section `terrain`), as
/// plain values. Terrain::Build (sim/terrain.h) turns a spec plus a seed into ODE bodies; every
/// `Range` is sampled there, once per object, so one seed gives one terrain.
///
/// Frames and units: W is the world frame, z up, x along the course (the robot walks towards +x),
/// y to the robot's left; the ground is the plane z = 0. SI units (m, kg, N, s, rad).
///
/// All types here are values. LoadScenario (sim/scenario.h) validates every field; the ranges it
/// allows are stated beside each field.

#include <cstdint>
#include <variant>
#include <vector>

namespace surefoot::sim {

/// A parameter drawn uniformly from [min, max] per object when the terrain is built; a scalar in
/// the file gives min == max. Invariant (checked by the loader): min <= max.
struct Range {
  double min = 0.0;
  double max = 0.0;
};

/// Ground only.
struct FlatSpec {};

/// Fixed decks flush with a raised field, before and after it, so that the robot can start on level
/// ground at the field's height and leave it on the far side. Centred on y = 0.
struct DeckSpec {
  double length_before = 1.0;  ///< m along x, before the field; 0 = none. [0, 10]
  double length_after = 1.0;   ///< m along x, after the field; 0 = none. [0, 10]
  double width = 0.8;          ///< m along y. [0.1, 10]
};

/// A staircase up to a plateau with a patch of rough blocks on it (all static boxes).
/// Steps begin at `start_x`; step k's top is the sum of the first k sampled rises.
struct StepsSpec {
  Range start_x{1.0, 1.0};         ///< m, x of the first step's near edge. [0, 100]
  double width = 1.0;              ///< m along y, centred on y = 0. [0.1, 10]
  int step_count = 3;              ///< [1, 50]
  Range step_run{0.3, 0.3};        ///< m along x per step. [0.05, 2]
  Range step_rise{0.05, 0.05};     ///< m per step, up. [0, 0.3]
  double plateau_length = 2.0;     ///< m along x after the last step. [0, 20]
  double rough_start = 0.5;        ///< m into the plateau where the rough patch begins. [0, plateau_length]
  double rough_length = 1.0;       ///< m along x; 0 = none. [0, plateau_length - rough_start]
  double rough_cell = 0.15;        ///< m, edge of one square block. [0.02, 1]
  Range rough_height{-0.03, 0.03}; ///< m, block top relative to the plateau top (blocks
                                   ///< whose top would not be above the ground are left out). [-0.3, 0.3]
};

/// The paper's tilting-plank platform (Sec. III): planks 250 mm along the course by 200 mm across,
/// in `rows` rows, one plank each side of a central beam that runs along x under y = 0.
///
/// Seen from above (x to the right, y up), one row:
///
///     y = +(gap/2 + plank_width)  +---------------------+  far end: spring (left plank, side 1)
///                                 |   tilting part      |
///     y = +beam_width/2  ........ |.....hinge axis......|  (beam edge)
///                                 |   over the beam     |
///     y = +gap/2                  +---------------------+
///     y = -gap/2                  +---------------------+
///                                 |   over the beam     |
///     y = -beam_width/2  ........ |.....hinge axis......|
///                                 |   tilting part      |
///     y = -(gap/2 + plank_width)  +---------------------+  far end: spring (right plank, side 0)
///
/// Each plank is a lever hinged at the beam edge (axis along x, at the plank's underside): the part
/// over the beam rests on it and carries any load; the spring at the far end, preloaded, holds the
/// plank level until a load F at distance d outboard of the hinge gives F d + W > preload * L
/// (L = lever from hinge to far end, W the plank's own weight moment), then the plank tilts down
/// (far end first) by theta = (F d + W - preload L) / (stiffness L^2), up to `max_tilt` where the
/// frame stops it. A foot
/// that slides off a tilted plank ends up under it when the spring lifts it back: trapped.
/// Gaps of a few millimetres make the top a flat, seemingly seamless surface in an elevation map.
/// Plank index = 2 * row + side, row 0 nearest the start, side 0 right (y < 0), 1 left (y > 0).
struct PlankFieldSpec {
  Range start_x{1.0, 1.0};           ///< m, near edge of row 0. [0, 100]
  int rows = 4;                      ///< [1, 100]
  double plank_length = 0.25;        ///< m along x. [0.05, 2]
  double plank_width = 0.20;         ///< m along y (the lever). [0.05, 2]
  double plank_thickness = 0.018;    ///< m. [0.005, 0.2]
  Range plank_mass{0.6, 0.6};        ///< kg. [0.05, 50]
  double gap = 0.005;                ///< m between neighbouring planks (rows and sides). [0, 0.1]
  double beam_width = 0.10;          ///< m; planks rest on the beam for |y| < beam_width / 2. [0, 2 plank_width)
  double top_height = 0.12;          ///< m, plank top above the ground. [plank_thickness, 2]
  Range spring_stiffness{1000, 1000};///< N/m at the far end. [0, 1e6]
  Range spring_preload{45, 45};      ///< N at the far end with the plank level. [0, 1e4]
  Range spring_damping{5, 5};        ///< N s/m at the far end. [0, 1e4]
  double max_tilt = 0.5;             ///< rad, where the frame stops the far end. (0, 1.5]
  double tilted_threshold = 0.035;   ///< rad; ground truth counts a plank as tilted past this. (0, max_tilt]
  std::vector<int> missing;          ///< plank indices removed. each in [0, 2 rows)
  double missing_share = 0.0;        ///< share of the other planks removed at random (seeded). [0, 1]
  DeckSpec deck;
};

/// Loose rocks (boxes and spheres) resting on the ground in a rectangle, one per cell of a jittered
/// grid so that none overlap when they are placed.
struct RockFieldSpec {
  Range start_x{1.0, 1.0};   ///< m, near edge of the rectangle. [0, 100]
  double length = 2.0;       ///< m along x. [0.1, 50]
  double width = 1.0;        ///< m along y, centred on y = 0. [0.1, 50]
  int count = 30;            ///< must fit the grid of cells of side sqrt(2) size.max + 0.01. [1, 2000]
  Range size{0.05, 0.12};    ///< m, box edge (each axis drawn alone) or sphere diameter. [0.01, 1]
  Range mass{0.3, 2.0};      ///< kg per rock. [0.01, 100]
  double sphere_share = 0.2; ///< share of rocks that are spheres (the others boxes). [0, 1]
  double rolling_damping = 0.02;  ///< ODE angular damping scale of each rock, per step. [0, 1]
};

/// A field of blocks flush at one height; some are crushable foam that holds a load below its
/// threshold and gives way above it, the others solid. Block index = row * cols + col, row 0 nearest
/// the start, col 0 at the right (most negative y).
///
/// A crushable block is a body on a vertical slider, locked until the load it carries (the
/// slider's reaction force less the block's weight, low-pass filtered with time constant
/// `crush_window`) exceeds `crush_threshold`; then it is released and sinks by up to `crush_depth`
/// against a constant crushed-foam resistance, and stays down (crushed foam does not spring back).
struct FoamFieldSpec {
  Range start_x{1.0, 1.0};          ///< m, near edge of row 0. [0, 100]
  int rows = 4;                     ///< along x. [1, 100]
  int cols = 3;                     ///< along y, centred on y = 0. [1, 100]
  double block_size = 0.25;         ///< m, edge along x and y. [0.02, 2]
  double gap = 0.005;               ///< m between blocks. [0, 0.5]
  double height = 0.10;             ///< m, top above the ground. [0.01, 2]
  double crushable_share = 0.5;     ///< share of blocks that are foam (seeded). [0, 1]
  Range crush_threshold{60, 120};   ///< N, load a foam block holds. [0, 1e5]
  double crush_window = 0.02;       ///< s, time constant of the load filter. [0.001, 1]
  Range crush_depth{0.03, 0.06};    ///< m a broken block sinks at most. (0, height]
  double crushed_resistance = 10.0; ///< N, force a broken block still resists with. [0, 1e4]
  double block_mass = 0.2;          ///< kg of a foam block. [0.01, 100]
  double contact_stiffness = 2e4;   ///< N/m, foam contact surface (softer than the rigid default). [1e2, 1e8]
  double contact_damping = 200.0;   ///< N s/m, foam contact surface. [0, 1e6]
  DeckSpec deck;
};

/// The terrain of one scenario: ground (the plane z = 0) plus one kind of field.
struct TerrainSpec {
  double friction = 0.5;  ///< Coulomb coefficient of every terrain surface. [0, 5]
  std::variant<FlatSpec, StepsSpec, PlankFieldSpec, RockFieldSpec, FoamFieldSpec> field;
};

}  // namespace surefoot::sim
