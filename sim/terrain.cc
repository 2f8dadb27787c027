#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/terrain_random.h"

namespace surefoot::sim {

namespace {

constexpr int kRigidSurface = 0;
// m: how far below a plank's underside the region "beneath" it reaches (well past the ground).
constexpr double kBeneathDepth = 1.0;
constexpr int kFoamSurface = 1;
// Parts held by joints (planks, foam) or lying flush with each other (beam, decks, blocks) must
// not push on each other: their contacts would fight the joints. Rocks and the robot touch all.
constexpr unsigned long kFixedPartsCollide =
    ~(kTerrainStaticCategory | kTerrainPlankCategory | kTerrainFoamCategory);
constexpr unsigned long kRockCollide = ~0ul;
// A second, independent stream for per-object parameters, so that changing which planks are
// missing or which blocks are foam leaves the other objects' sampled parameters unchanged.
constexpr std::uint64_t kParameterStream = 0x5851F42D4C957F2Dull;

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

[[noreturn]] void Refuse(const std::string& what) {
  throw std::invalid_argument("terrain: " + what);
}

// Draws `count` distinct indices of [0, n) (partial Fisher-Yates); the first `count` entries of
// the returned permutation.
std::vector<int> DrawDistinct(int n, int count, TerrainRng& rng) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  for (int k = 0; k < count; ++k) {
    const int j = k + rng.Index(n - k);
    std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(j)]);
  }
  order.resize(static_cast<std::size_t>(count));
  return order;
}

void CheckBuildable(const StepsSpec& s) {
  if (s.rough_start + s.rough_length > s.plateau_length) {
    Refuse("steps: rough_start + rough_length = " + Num(s.rough_start + s.rough_length) +
           " exceeds plateau_length " + Num(s.plateau_length));
  }
}

void CheckBuildable(const PlankFieldSpec& s) {
  if (s.rows < 1) Refuse("planks: rows " + std::to_string(s.rows) + " must be >= 1");
  if (s.plank_thickness >= s.top_height) {
    Refuse("planks: plank_thickness " + Num(s.plank_thickness) + " must be below top_height " +
           Num(s.top_height));
  }
  if (s.beam_width / 2.0 >= s.gap / 2.0 + s.plank_width) {
    Refuse("planks: beam_width " + Num(s.beam_width) + " leaves no tilting part (must be < " +
           Num(s.gap + 2.0 * s.plank_width) + ")");
  }
  for (const int index : s.missing) {
    if (index < 0 || index >= 2 * s.rows) {
      Refuse("planks: missing plank index " + std::to_string(index) + " outside [0, " +
             std::to_string(2 * s.rows - 1) + "]");
    }
  }
}

double RockCell(const RockFieldSpec& s) { return std::numbers::sqrt2 * s.size.max + 0.01; }

void CheckBuildable(const RockFieldSpec& s) {
  const double cell = RockCell(s);
  const long fit = static_cast<long>(std::floor(s.length / cell)) *
                   static_cast<long>(std::floor(s.width / cell));
  if (s.count > fit) {
    Refuse("rocks: count " + std::to_string(s.count) + " does not fit: at most " +
           std::to_string(fit) + " rocks of size up to " + Num(s.size.max) + " m fit in " +
           Num(s.length) + " x " + Num(s.width) + " m");
  }
}

void CheckBuildable(const FoamFieldSpec& s) {
  if (s.crush_depth.max > s.height) {
    Refuse("foam: crush_depth max " + Num(s.crush_depth.max) + " exceeds block height " +
           Num(s.height));
  }
}

void CheckBuildable(const FlatSpec&) {}

}  // namespace

struct Terrain::Plank {
  PlankTruth truth;  // sampled parameters and tilt record
  double damping = 0.0;
  dBodyID body = nullptr;
  dGeomID geom = nullptr;
  dJointID hinge = nullptr;
  dGeomID beneath = nullptr;  // the region below the underside (ReachesBeneathPlank); no space
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
};

struct Terrain::Block {
  BlockTruth truth;
  double mass = 0.0;
  dBodyID body = nullptr;  // crushable blocks only
  dJointID slider = nullptr;
  dJointFeedback feedback{};
};

struct Terrain::Rock {
  RockTruth truth;
  dBodyID body = nullptr;
};

// The top of one object as built, seen from above: an oriented rectangle or a sphere.
struct Terrain::Footprint {
  double cx = 0.0, cy = 0.0;
  double cos_yaw = 1.0, sin_yaw = 0.0;
  double half_x = 0.0, half_y = 0.0;  // sphere: radius in half_x
  double top = 0.0;                   // sphere: centre height
  bool sphere = false;

  // -infinity outside the footprint.
  double HeightAt(double x, double y) const {
    const double dx = x - cx;
    const double dy = y - cy;
    if (sphere) {
      const double d2 = dx * dx + dy * dy;
      const double r2 = half_x * half_x;
      return d2 <= r2 ? top + std::sqrt(r2 - d2) : -INFINITY;
    }
    const double lx = cos_yaw * dx + sin_yaw * dy;
    const double ly = -sin_yaw * dx + cos_yaw * dy;
    return (std::abs(lx) <= half_x && std::abs(ly) <= half_y) ? top : -INFINITY;
  }
};

dSurfaceParameters MakeSurfaceParameters(const ContactSurface& surface, double dt,
                                         int contact_count) {
  dSurfaceParameters p{};
  p.mode = dContactApprox1;
  p.mu = surface.friction;
  if (surface.stiffness > 0.0) {
    const double share = 1.0 / std::max(1, contact_count);
    const double denominator = share * (dt * surface.stiffness + surface.damping);
    p.mode |= dContactSoftERP | dContactSoftCFM;
    p.soft_erp = share * dt * surface.stiffness / denominator;
    p.soft_cfm = 1.0 / denominator;
  }
  return p;
}

std::unique_ptr<Terrain> Terrain::Build(const TerrainSpec& spec, std::uint64_t seed, dWorldID world,
                                        dSpaceID space) {
  std::visit([](const auto& field) { CheckBuildable(field); }, spec.field);
  return std::unique_ptr<Terrain>(new Terrain(spec, seed, world, space));
}

Terrain::Terrain(const TerrainSpec& spec, std::uint64_t seed, dWorldID world, dSpaceID space)
    : world_(world), space_(space), seed_(seed) {
  surfaces_.push_back(ContactSurface{spec.friction, 0.0, 0.0});
  dGeomID ground = dCreatePlane(space_, 0.0, 0.0, 1.0, 0.0);
  dGeomSetCategoryBits(ground, kTerrainStaticCategory);
  dGeomSetCollideBits(ground, kFixedPartsCollide);
  AddGeom(ground, kRigidSurface);

  struct Visitor {
    Terrain* self;
    void operator()(const FlatSpec&) const {}
    void operator()(const StepsSpec& s) const { self->BuildSteps(s); }
    void operator()(const PlankFieldSpec& s) const { self->BuildPlanks(s); }
    void operator()(const RockFieldSpec& s) const { self->BuildRocks(s); }
    void operator()(const FoamFieldSpec& s) const { self->BuildFoam(s); }
  };
  std::visit(Visitor{this}, spec.field);
  std::sort(surface_of_.begin(), surface_of_.end(),
            [](const auto& a, const auto& b) { return std::less<dGeomID>{}(a.first, b.first); });
}

Terrain::~Terrain() {
  for (Plank& p : planks_) dJointDestroy(p.hinge);
  for (Block& b : blocks_) {
    if (b.slider != nullptr) dJointDestroy(b.slider);
  }
  for (dGeomID g : geoms_) dGeomDestroy(g);
  for (Plank& p : planks_) dGeomDestroy(p.beneath);
  for (Plank& p : planks_) dBodyDestroy(p.body);
  for (Block& b : blocks_) {
    if (b.body != nullptr) dBodyDestroy(b.body);
  }
  for (Rock& r : rocks_) dBodyDestroy(r.body);
}

void Terrain::AddGeom(dGeomID geom, int surface) {
  geoms_.push_back(geom);
  surface_of_.emplace_back(geom, surface);
}

void Terrain::AddFootprint(const Footprint& footprint) { footprints_.push_back(footprint); }

dGeomID Terrain::AddStaticBox(double cx, double cy, double top, double size_x, double size_y,
                              double bottom) {
  dGeomID box = dCreateBox(space_, size_x, size_y, top - bottom);
  dGeomSetPosition(box, cx, cy, 0.5 * (top + bottom));
  dGeomSetCategoryBits(box, kTerrainStaticCategory);
  dGeomSetCollideBits(box, kFixedPartsCollide);
  AddGeom(box, kRigidSurface);
  Footprint f;
  f.cx = cx;
  f.cy = cy;
  f.half_x = 0.5 * size_x;
  f.half_y = 0.5 * size_y;
  f.top = top;
  AddFootprint(f);
  return box;
}

void Terrain::BuildDecks(const DeckSpec& deck, double field_start_x, double field_end_x,
                         double top, double gap) {
  if (deck.length_before > 0.0) {
    AddStaticBox(field_start_x - gap - 0.5 * deck.length_before, 0.0, top, deck.length_before,
                 deck.width);
  }
  if (deck.length_after > 0.0) {
    AddStaticBox(field_end_x + gap + 0.5 * deck.length_after, 0.0, top, deck.length_after,
                 deck.width);
  }
}

void Terrain::BuildSteps(const StepsSpec& s) {
  TerrainRng rng(seed_);
  double x = rng.Sample(s.start_x);
  double top = 0.0;
  for (int k = 0; k < s.step_count; ++k) {
    const double run = rng.Sample(s.step_run);
    top += rng.Sample(s.step_rise);
    if (top > 0.0) AddStaticBox(x + 0.5 * run, 0.0, top, run, s.width);
    x += run;
  }
  const double plateau_end = x + s.plateau_length;
  if (top <= 0.0) return;  // no rise: the "plateau" is the ground
  if (s.rough_length <= 0.0) {
    if (s.plateau_length > 0.0) AddStaticBox(x + 0.5 * s.plateau_length, 0.0, top, s.plateau_length, s.width);
    return;
  }
  const double rough_begin = x + s.rough_start;
  const double rough_end = rough_begin + s.rough_length;
  if (s.rough_start > 0.0) AddStaticBox(x + 0.5 * s.rough_start, 0.0, top, s.rough_start, s.width);
  const double after = plateau_end - rough_end;
  if (after > 0.0) AddStaticBox(rough_end + 0.5 * after, 0.0, top, after, s.width);
  // The patch is tiled exactly, with cells as close to rough_cell as the patch allows.
  const int nx = std::max(1, static_cast<int>(std::lround(s.rough_length / s.rough_cell)));
  const int ny = std::max(1, static_cast<int>(std::lround(s.width / s.rough_cell)));
  const double cell_x = s.rough_length / nx;
  const double cell_y = s.width / ny;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double block_top = top + rng.Sample(s.rough_height);
      if (block_top <= 0.0) continue;
      AddStaticBox(rough_begin + (i + 0.5) * cell_x, -0.5 * s.width + (j + 0.5) * cell_y, block_top,
                   cell_x, cell_y);
    }
  }
}

void Terrain::BuildPlanks(const PlankFieldSpec& s) {
  TerrainRng layout(seed_);
  TerrainRng params(seed_ ^ kParameterStream);
  tilted_threshold_ = s.tilted_threshold;
  const double x0 = layout.Sample(s.start_x);
  const double pitch = s.plank_length + s.gap;
  const double x_end = x0 + s.rows * pitch - s.gap;
  const int n = 2 * s.rows;

  std::vector<bool> missing(static_cast<std::size_t>(n), false);
  for (const int index : s.missing) missing[static_cast<std::size_t>(index)] = true;
  std::vector<int> present;
  for (int i = 0; i < n; ++i) {
    if (!missing[static_cast<std::size_t>(i)]) present.push_back(i);
  }
  const int extra = static_cast<int>(std::lround(s.missing_share * static_cast<double>(present.size())));
  for (const int k : DrawDistinct(static_cast<int>(present.size()), extra, layout)) {
    missing[static_cast<std::size_t>(present[static_cast<std::size_t>(k)])] = true;
  }

  const double beam_top = s.top_height - s.plank_thickness;
  if (s.beam_width > 0.0) AddStaticBox(0.5 * (x0 + x_end), 0.0, beam_top, x_end - x0, s.beam_width);
  BuildDecks(s.deck, x0, x_end, s.top_height, s.gap);

  const double y_inner = 0.5 * s.gap;
  const double y_outer = y_inner + s.plank_width;
  const double y_hinge = std::max(0.5 * s.beam_width, y_inner);
  planks_.reserve(static_cast<std::size_t>(n));
  for (int index = 0; index < n; ++index) {
    // Sampled for every plank, present or not, so each plank keeps its values whatever is missing.
    const double stiffness = params.Sample(s.spring_stiffness);
    const double preload = params.Sample(s.spring_preload);
    const double damping = params.Sample(s.spring_damping);
    const double mass = params.Sample(s.plank_mass);
    if (missing[static_cast<std::size_t>(index)]) {
      missing_planks_.push_back(index);
      continue;
    }
    const int row = index / 2;
    const int side = index % 2;
    const double sign = side == 0 ? -1.0 : 1.0;
    const double xc = x0 + row * pitch + 0.5 * s.plank_length;
    const double yc = sign * 0.5 * (y_inner + y_outer);
    const double zc = s.top_height - 0.5 * s.plank_thickness;

    Plank p;
    p.truth.index = index;
    p.truth.row = row;
    p.truth.side = side;
    p.truth.stiffness = stiffness;
    p.truth.preload = preload;
    p.truth.lever = y_outer - y_hinge;
    p.damping = damping;
    p.half_size = 0.5 * Eigen::Vector3d(s.plank_length, s.plank_width, s.plank_thickness);

    p.body = dBodyCreate(world_);
    dBodySetPosition(p.body, xc, yc, zc);
    dMass m;
    dMassSetBoxTotal(&m, mass, s.plank_length, s.plank_width, s.plank_thickness);
    dBodySetMass(p.body, &m);
    dBodySetAutoDisableFlag(p.body, 0);  // the spring torque must act every step
    p.geom = dCreateBox(space_, s.plank_length, s.plank_width, s.plank_thickness);
    dGeomSetBody(p.geom, p.body);
    dGeomSetCategoryBits(p.geom, kTerrainPlankCategory);
    dGeomSetCollideBits(p.geom, kFixedPartsCollide);
    AddGeom(p.geom, kRigidSurface);

    // Hinge at the beam edge, on the plank's underside; the axis is chosen so that a positive
    // angle lowers the far end. The low stop at 0 is the beam under the inner part.
    p.hinge = dJointCreateHinge(world_, nullptr);
    dJointAttach(p.hinge, p.body, nullptr);
    dJointSetHingeAnchor(p.hinge, xc, sign * y_hinge, beam_top);
    dJointSetHingeAxis(p.hinge, -sign, 0.0, 0.0);
    dJointSetHingeParam(p.hinge, dParamLoStop, 0.0);
    dJointSetHingeParam(p.hinge, dParamHiStop, s.max_tilt);
    dJointSetHingeParam(p.hinge, dParamBounce, 0.0);
    // The region beneath the plank, for ground truth only: in no space, so it never collides.
    p.beneath = dCreateBox(nullptr, s.plank_length - 2.0 * kBeneathInset,
                           s.plank_width - 2.0 * kBeneathInset, kBeneathDepth);
    dGeomSetBody(p.beneath, p.body);
    dGeomSetOffsetPosition(p.beneath, 0.0, 0.0, -0.5 * (s.plank_thickness + kBeneathDepth));
    planks_.push_back(p);

    Footprint f;
    f.cx = xc;
    f.cy = yc;
    f.half_x = p.half_size.x();
    f.half_y = p.half_size.y();
    f.top = s.top_height;
    AddFootprint(f);
  }
}

void Terrain::BuildRocks(const RockFieldSpec& s) {
  TerrainRng rng(seed_);
  const double x0 = rng.Sample(s.start_x);
  const double cell = RockCell(s);
  const int nx = static_cast<int>(std::floor(s.length / cell));
  const int ny = static_cast<int>(std::floor(s.width / cell));
  const std::vector<int> cells = DrawDistinct(nx * ny, s.count, rng);
  rocks_.reserve(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int ix = cells[k] / ny;
    const int iy = cells[k] % ny;
    Rock rock;
    rock.truth.index = static_cast<int>(k);
    rock.truth.sphere = rng.Uniform() < s.sphere_share;
    if (rock.truth.sphere) {
      rock.truth.size.setConstant(rng.Sample(s.size));
    } else {
      rock.truth.size = Eigen::Vector3d(rng.Sample(s.size), rng.Sample(s.size), rng.Sample(s.size));
    }
    const Eigen::Vector3d& size = rock.truth.size;
    const double radius_xy = rock.truth.sphere ? 0.5 * size.x() : 0.5 * std::hypot(size.x(), size.y());
    const double slack = std::max(0.0, 0.5 * cell - radius_xy);
    const double px = x0 + (ix + 0.5) * cell + slack * (2.0 * rng.Uniform() - 1.0);
    const double py = -0.5 * s.width + (iy + 0.5) * cell + slack * (2.0 * rng.Uniform() - 1.0);
    const double yaw = rock.truth.sphere ? 0.0 : 2.0 * std::numbers::pi * rng.Uniform();
    rock.truth.mass = rng.Sample(s.mass);
    rock.truth.p_W_initial = Eigen::Vector3d(px, py, 0.5 * size.z());
    rock.truth.p_W = rock.truth.p_W_initial;

    rock.body = dBodyCreate(world_);
    dBodySetPosition(rock.body, px, py, 0.5 * size.z());
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0.0, 0.0, 1.0, yaw);
    dBodySetRotation(rock.body, R);
    dMass m;
    dGeomID geom = nullptr;
    if (rock.truth.sphere) {
      dMassSetSphereTotal(&m, rock.truth.mass, 0.5 * size.x());
      geom = dCreateSphere(space_, 0.5 * size.x());
    } else {
      dMassSetBoxTotal(&m, rock.truth.mass, size.x(), size.y(), size.z());
      geom = dCreateBox(space_, size.x(), size.y(), size.z());
    }
    dBodySetMass(rock.body, &m);
    // ODE has no rolling resistance on its own: without damping a round rock rolls forever.
    dBodySetAngularDamping(rock.body, s.rolling_damping);
    dGeomSetBody(geom, rock.body);
    dGeomSetCategoryBits(geom, kTerrainRockCategory);
    dGeomSetCollideBits(geom, kRockCollide);
    AddGeom(geom, kRigidSurface);
    rocks_.push_back(rock);

    Footprint f;
    f.cx = px;
    f.cy = py;
    f.sphere = rock.truth.sphere;
    f.cos_yaw = std::cos(yaw);
    f.sin_yaw = std::sin(yaw);
    f.half_x = 0.5 * size.x();
    f.half_y = 0.5 * size.y();
    f.top = rock.truth.sphere ? 0.5 * size.z() : size.z();
    AddFootprint(f);
  }
}

void Terrain::BuildFoam(const FoamFieldSpec& s) {
  TerrainRng layout(seed_);
  TerrainRng params(seed_ ^ kParameterStream);
  crush_window_ = s.crush_window;
  crushed_resistance_ = s.crushed_resistance;
  surfaces_.push_back(ContactSurface{surfaces_[kRigidSurface].friction, s.contact_stiffness,
                                     s.contact_damping});
  const double x0 = layout.Sample(s.start_x);
  const double pitch = s.block_size + s.gap;
  const int n = s.rows * s.cols;
  std::vector<bool> crushable(static_cast<std::size_t>(n), false);
  const int foam_count = static_cast<int>(std::lround(s.crushable_share * n));
  for (const int index : DrawDistinct(n, foam_count, layout)) {
    crushable[static_cast<std::size_t>(index)] = true;
  }

  blocks_.reserve(static_cast<std::size_t>(n));
  for (int index = 0; index < n; ++index) {
    const int row = index / s.cols;
    const int col = index % s.cols;
    const double xc = x0 + row * pitch + 0.5 * s.block_size;
    const double yc = (col - 0.5 * (s.cols - 1)) * pitch;
    Block b;
    b.truth.index = index;
    b.truth.crushable = crushable[static_cast<std::size_t>(index)];
    const double threshold = params.Sample(s.crush_threshold);
    const double depth = params.Sample(s.crush_depth);
    if (!b.truth.crushable) {
      AddStaticBox(xc, yc, s.height, s.block_size, s.block_size);
      blocks_.push_back(b);
      continue;
    }
    b.truth.threshold = threshold;
    b.truth.crush_depth = depth;
    b.mass = s.block_mass;
    b.body = dBodyCreate(world_);
    dBodySetPosition(b.body, xc, yc, 0.5 * s.height);
    dMass m;
    dMassSetBoxTotal(&m, s.block_mass, s.block_size, s.block_size, s.height);
    dBodySetMass(b.body, &m);
    dBodySetAutoDisableFlag(b.body, 0);
    dGeomID geom = dCreateBox(space_, s.block_size, s.block_size, s.height);
    dGeomSetBody(geom, b.body);
    dGeomSetCategoryBits(geom, kTerrainFoamCategory);
    dGeomSetCollideBits(geom, kFixedPartsCollide);
    AddGeom(geom, kFoamSurface);
    // Locked (both stops at 0) until it breaks; the joint's reaction is the load it carries.
    b.slider = dJointCreateSlider(world_, nullptr);
    dJointAttach(b.slider, b.body, nullptr);
    dJointSetSliderAxis(b.slider, 0.0, 0.0, 1.0);
    dJointSetSliderParam(b.slider, dParamLoStop, 0.0);
    dJointSetSliderParam(b.slider, dParamHiStop, 0.0);
    blocks_.push_back(b);

    Footprint f;
    f.cx = xc;
    f.cy = yc;
    f.half_x = 0.5 * s.block_size;
    f.half_y = 0.5 * s.block_size;
    f.top = s.height;
    AddFootprint(f);
  }
  // The feedback records live in blocks_, which no longer grows: their addresses are stable.
  for (Block& b : blocks_) {
    if (b.slider != nullptr) dJointSetFeedback(b.slider, &b.feedback);
  }
  BuildDecks(s.deck, x0, x0 + s.rows * pitch - s.gap, s.height, s.gap);
}

void Terrain::PreStep(double dt) {
  for (Plank& p : planks_) {
    const double theta = dJointGetHingeAngle(p.hinge);
    const double rate = dJointGetHingeAngleRate(p.hinge);
    const double lever = p.truth.lever;
    // The spring pushes the far end up: preload plus linear rate, with a damper beside it.
    const double torque = -(p.truth.preload * lever + p.truth.stiffness * lever * lever * theta +
                            p.damping * lever * lever * rate);
    dJointAddHingeTorque(p.hinge, torque);
    p.truth.max_tilt = std::max(p.truth.max_tilt, theta);
  }
  if (blocks_.empty()) return;
  dVector3 gravity;
  dWorldGetGravity(world_, gravity);
  const double alpha = dt / (crush_window_ + dt);  // first-order low-pass, stable for any dt
  for (Block& b : blocks_) {
    if (b.body == nullptr || b.truth.broken) continue;
    // The lock holds the block against its load and its own weight.
    const double load = b.feedback.f1[2] + b.mass * gravity[2];
    b.truth.load += alpha * (load - b.truth.load);
    if (b.truth.load > b.truth.threshold) {
      b.truth.broken = true;
      dJointSetSliderParam(b.slider, dParamLoStop, -b.truth.crush_depth);
      // A motor held at zero speed with limited force: crushed foam yields at a constant force
      // and does not spring back.
      dJointSetSliderParam(b.slider, dParamVel, 0.0);
      dJointSetSliderParam(b.slider, dParamFMax, crushed_resistance_);
    }
  }
}

void Terrain::CalcTruth(TerrainTruth* out) const {
  out->planks.resize(planks_.size());
  out->tilted_planks = 0;
  for (std::size_t i = 0; i < planks_.size(); ++i) {
    PlankTruth& t = out->planks[i];
    t = planks_[i].truth;
    t.tilt = dJointGetHingeAngle(planks_[i].hinge);
    t.tilted = t.max_tilt > tilted_threshold_;
    out->tilted_planks += t.tilted ? 1 : 0;
  }
  out->missing_planks.assign(missing_planks_.begin(), missing_planks_.end());
  out->blocks.resize(blocks_.size());
  out->broken_blocks = 0;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    BlockTruth& t = out->blocks[i];
    t = blocks_[i].truth;
    t.sink = blocks_[i].slider != nullptr ? std::max(0.0, -dJointGetSliderPosition(blocks_[i].slider)) : 0.0;
    out->broken_blocks += t.broken ? 1 : 0;
  }
  out->rocks.resize(rocks_.size());
  for (std::size_t i = 0; i < rocks_.size(); ++i) {
    RockTruth& t = out->rocks[i];
    t = rocks_[i].truth;
    const dReal* p = dBodyGetPosition(rocks_[i].body);
    t.p_W = Eigen::Vector3d(p[0], p[1], p[2]);
    t.displacement = (t.p_W - t.p_W_initial).norm();
  }
}

const ContactSurface* Terrain::FindSurface(dGeomID geom) const {
  const auto it = std::lower_bound(
      surface_of_.begin(), surface_of_.end(), geom,
      [](const std::pair<dGeomID, int>& entry, dGeomID g) { return std::less<dGeomID>{}(entry.first, g); });
  if (it == surface_of_.end() || it->first != geom) return nullptr;
  return &surfaces_[static_cast<std::size_t>(it->second)];
}

double Terrain::NominalHeightAt(double x, double y) const {
  double height = 0.0;  // the ground
  for (const Footprint& f : footprints_) height = std::max(height, f.HeightAt(x, y));
  return height;
}

bool Terrain::IsUnderPlank(const Eigen::Vector3d& p_WF) const {
  for (const Plank& p : planks_) {
    dVector3 p_PF;  // in the plank's body frame, origin at its centre
    dBodyGetPosRelPoint(p.body, p_WF.x(), p_WF.y(), p_WF.z(), p_PF);
    if (std::abs(p_PF[0]) <= p.half_size.x() && std::abs(p_PF[1]) <= p.half_size.y() &&
        p_PF[2] < -p.half_size.z()) {
      return true;
    }
  }
  return false;
}

int Terrain::PlankIndexOf(dGeomID geom) const {
  for (const Plank& p : planks_) {
    if (p.geom == geom) return p.truth.index;
  }
  return -1;
}

bool Terrain::ReachesBeneathPlank(int index, dGeomID geom) const {
  const auto it = std::lower_bound(planks_.begin(), planks_.end(), index,
                                   [](const Plank& p, int i) { return p.truth.index < i; });
  if (it == planks_.end() || it->truth.index != index) return false;
  // Neither geom need be in a space that ODE has brought up to date since the bodies moved:
  // asking for a position recomputes a geom's pose from its body and offset.
  dGeomGetPosition(it->beneath);
  dGeomGetPosition(geom);
  dContactGeom contact;
  return dCollide(it->beneath, geom, 1, &contact, sizeof(dContactGeom)) > 0;
}

}  // namespace surefoot::sim
