#include "sim/robot_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "model/algorithms.h"
#include "sim/terrain.h"

namespace surefoot::sim {
namespace {

// Joint end stops as a stiff spring-damper (through the stop's ERP/CFM) rather than a rigid
// constraint, so that hitting a limit is not an impulse.
constexpr double kStopStiffness = 5000.0;  // N m / rad
constexpr double kStopDamping = 20.0;      // N m s / rad

model::Matrix3 ToEigen(const dReal* R) {
  model::Matrix3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = R[4 * i + j];
  }
  return m;
}

void SetBodyPose(dBodyID body, const model::Isometry3& X_WLink, const model::Vector3& p_LinkCm) {
  const model::Vector3 p_WCm = X_WLink * p_LinkCm;
  dMatrix3 R;
  const model::Matrix3& R_WLink = X_WLink.linear();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[4 * i + j] = R_WLink(i, j);
    R[4 * i + 3] = 0.0;
  }
  dBodySetPosition(body, p_WCm.x(), p_WCm.y(), p_WCm.z());
  dBodySetRotation(body, R);
  dBodySetLinearVel(body, 0.0, 0.0, 0.0);
  dBodySetAngularVel(body, 0.0, 0.0, 0.0);
}

model::Vector3 ToEigen3(const dReal* v) { return {v[0], v[1], v[2]}; }

// Category bits of the robot's parts (inside kRobotCategoryMask, sim/world.h): the trunk, each
// leg's hip, and each leg's thigh, calf and foot together.
constexpr unsigned long kTrunkBit = 1ul << 20;
constexpr unsigned long HipBit(int leg) { return 1ul << (21 + leg); }
constexpr unsigned long LowerLegBit(int leg) { return 1ul << (25 + leg); }
constexpr unsigned long kAllHips = HipBit(0) | HipBit(1) | HipBit(2) | HipBit(3);
constexpr unsigned long kAllLowerLegs = LowerLegBit(0) | LowerLegBit(1) | LowerLegBit(2) | LowerLegBit(3);
constexpr unsigned long kTerrainBits = ~kRobotCategoryMask;

// Which robot parts a geom may touch besides the terrain (ODE lets a pair through when either
// category meets the other's collide bits; these are symmetric): other legs' hips and lower legs,
// and the trunk for lower legs. Never the adjacent links, nor the geom's own leg.
unsigned long CollideBits(int leg, LegPart part, bool self_collision) {
  if (!self_collision) return kTerrainBits;
  if (leg < 0) return kTerrainBits | kAllLowerLegs;
  const unsigned long other_legs = (kAllHips & ~HipBit(leg)) | (kAllLowerLegs & ~LowerLegBit(leg));
  if (part == LegPart::kHip) return kTerrainBits | other_legs;
  return kTerrainBits | other_legs | kTrunkBit;
}

unsigned long CategoryBits(int leg, LegPart part) {
  if (leg < 0) return kRobotCategory | kTrunkBit;
  return kRobotCategory | (part == LegPart::kHip ? HipBit(leg) : LowerLegBit(leg));
}

dGeomID CreateGeom(dSpaceID space, const model::CollisionShape& shape) {
  switch (shape.type) {
    case model::CollisionShape::Type::kBox:
      return dCreateBox(space, shape.size.x(), shape.size.y(), shape.size.z());
    case model::CollisionShape::Type::kSphere:
      return dCreateSphere(space, shape.size.x());
    case model::CollisionShape::Type::kCylinder:
      return dCreateCylinder(space, shape.size.x(), shape.size.y());
  }
  return nullptr;
}

}  // namespace

RobotSim::RobotSim(const model::RobotModel& model, World* world) : model_(model), world_(world) {
  model::RobotData data(model_);
  model::Configuration config;
  config.X_WB.translation() = model::Vector3(0.0, 0.0, 1.0);
  model::CalcForwardKinematics(model_, config, &data);

  for (int i = 0; i < model::kNumBodies; ++i) {
    const model::Body& link = model_.body(i);
    const model::SpatialInertia& inertia = link.inertia;
    dBodyID body = dBodyCreate(world_->ode_world());
    dMass mass;
    dMassSetParameters(&mass, inertia.mass, 0.0, 0.0, 0.0, inertia.I_BCm(0, 0), inertia.I_BCm(1, 1),
                       inertia.I_BCm(2, 2), inertia.I_BCm(0, 1), inertia.I_BCm(0, 2),
                       inertia.I_BCm(1, 2));
    dBodySetMass(body, &mass);
    SetBodyPose(body, data.X_WBody[static_cast<std::size_t>(i)], inertia.p_BCm);
    bodies_[static_cast<std::size_t>(i)] = body;
    total_mass_ += inertia.mass;
  }

  const double dt = world_->dt();
  const double stop_erp = dt * kStopStiffness / (dt * kStopStiffness + kStopDamping);
  const double stop_cfm = 1.0 / (dt * kStopStiffness + kStopDamping);
  for (int j = 0; j < model::kNumJoints; ++j) {
    const int child = j + 1;
    const model::Body& link = model_.body(child);
    const model::Isometry3& X_WChild = data.X_WBody[static_cast<std::size_t>(child)];
    dJointID hinge = dJointCreateHinge(world_->ode_world(), nullptr);
    // Body 1 = child: the hinge angle is then the child's rotation about the axis, as in the URDF.
    dJointAttach(hinge, body(child), body(link.parent));
    const model::Vector3 anchor = X_WChild.translation();
    const model::Vector3 axis = X_WChild.linear() * link.axis_J;
    dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(hinge, axis.x(), axis.y(), axis.z());
    // ODE measures hinge angles in (-pi, pi]; a range beyond that (the thigh's 225 deg) gets no
    // stops, since a wrapped angle would trip the opposite stop.
    const model::JointLimits& limits = model_.joint_limits(j);
    if (limits.lower > -std::numbers::pi && limits.upper < std::numbers::pi &&
        limits.lower < limits.upper) {
      dJointSetHingeParam(hinge, dParamLoStop, limits.lower);
      dJointSetHingeParam(hinge, dParamHiStop, limits.upper);
      dJointSetHingeParam(hinge, dParamStopERP, stop_erp);
      dJointSetHingeParam(hinge, dParamStopCFM, stop_cfm);
    }
    dJointSetHingeParam(hinge, dParamVel, 0.0);
    dJointSetHingeParam(hinge, dParamFMax, 0.0);
    joints_[static_cast<std::size_t>(j)] = hinge;
  }

  // One geom per URDF <collision>, placed relative to the body's CoM (the ODE body frame).
  const bool self_collision = world_->config().self_collision;
  for (const model::CollisionShape& shape : model_.collision_shapes()) {
    Geom g;
    if (shape.body > 0) {
      g.leg = (shape.body - 1) / model::kJointsPerLeg;
      const int joint_in_leg = (shape.body - 1) % model::kJointsPerLeg;
      const bool foot = shape.link == std::string(model::LegName(g.leg)) + "_foot";
      g.part = foot ? LegPart::kFoot : static_cast<LegPart>(joint_in_leg);
    }
    g.geom = CreateGeom(world_->space(), shape);
    dGeomSetBody(g.geom, body(shape.body));
    const model::Vector3 p_BodyCmGeom =
        shape.X_BodyShape.translation() - model_.body(shape.body).inertia.p_BCm;
    dGeomSetOffsetPosition(g.geom, p_BodyCmGeom.x(), p_BodyCmGeom.y(), p_BodyCmGeom.z());
    dMatrix3 R;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R[4 * i + j] = shape.X_BodyShape.linear()(i, j);
      R[4 * i + 3] = 0.0;
    }
    dGeomSetOffsetRotation(g.geom, R);
    dGeomSetCategoryBits(g.geom, CategoryBits(g.leg, g.part));
    dGeomSetCollideBits(g.geom, CollideBits(g.leg, g.part, self_collision));
    g.tracked = world_->TrackContacts(g.geom);
    if (g.leg < 0 && trunk_ == nullptr) trunk_ = g.geom;
    if (g.leg >= 0 && g.part == LegPart::kFoot &&
        shape.type == model::CollisionShape::Type::kSphere) {
      feet_[static_cast<std::size_t>(g.leg)] = g.geom;
    }
    if (g.tracked >= static_cast<int>(geom_of_tracked_.size())) {
      geom_of_tracked_.resize(static_cast<std::size_t>(g.tracked) + 1, -1);
    }
    geom_of_tracked_[static_cast<std::size_t>(g.tracked)] = static_cast<int>(geoms_.size());
    geoms_.push_back(g);
  }
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    if (feet_[static_cast<std::size_t>(leg)] == nullptr) {
      std::fprintf(stderr, "surefoot::sim::RobotSim: leg %d has no foot sphere\n", leg);
      std::abort();
    }
  }

  post_step_hook_ = world_->AddPostStepHook([this](double step) { UpdateTruth(step); });
  Place(config.X_WB, config.q);
}

RobotSim::~RobotSim() {
  world_->RemoveHook(post_step_hook_);
  for (const Geom& g : geoms_) dGeomDestroy(g.geom);
  for (dJointID joint : joints_) dJointDestroy(joint);
  for (dBodyID body : bodies_) dBodyDestroy(body);
}

void RobotSim::Place(const model::Isometry3& X_WB, const model::Vector12& q) {
  model::RobotData data(model_);
  model::Configuration config;
  config.X_WB = X_WB;
  config.q = q;
  model::CalcForwardKinematics(model_, config, &data);
  for (int i = 0; i < model::kNumBodies; ++i) {
    SetBodyPose(body(i), data.X_WBody[static_cast<std::size_t>(i)], model_.body(i).inertia.p_BCm);
  }
  for (int j = 0; j < model::kNumJoints; ++j) {
    raw_angle_[static_cast<std::size_t>(j)] = dJointGetHingeAngle(joint(j));
  }
  truth_.q = q;
  UpdateTruth(0.0);
}

std::vector<dGeomID> RobotSim::part_geoms(int leg, LegPart part) const {
  std::vector<dGeomID> out;
  for (const Geom& g : geoms_) {
    if (g.leg == leg && g.part == part) out.push_back(g.geom);
  }
  return out;
}

std::vector<dGeomID> RobotSim::geoms() const {
  std::vector<dGeomID> out;
  for (const Geom& g : geoms_) out.push_back(g.geom);
  return out;
}

void RobotSim::AddJointTorques(const model::Vector12& tau) {
  for (int j = 0; j < model::kNumJoints; ++j) dJointAddHingeTorque(joint(j), tau[j]);
}

void RobotSim::SetJointCoulombFriction(int joint_index, double torque_nm) {
  dJointSetHingeParam(joint(joint_index), dParamFMax, std::max(0.0, torque_nm));
}

void RobotSim::UpdateTruth(double dt) {
  dBodyID base = body(0);
  const model::Matrix3 R_WB = ToEigen(dBodyGetRotation(base));
  const model::Vector3 p_WBcm = ToEigen3(dBodyGetPosition(base));
  const model::Vector3 p_WB = p_WBcm - R_WB * model_.body(0).inertia.p_BCm;
  const model::Vector3 w_WB = ToEigen3(dBodyGetAngularVel(base));
  const model::Vector3 v_WB = ToEigen3(dBodyGetLinearVel(base)) + w_WB.cross(p_WB - p_WBcm);
  truth_.a_WB = dt > 0.0 ? model::Vector3((v_WB - truth_.v_WB) / dt) : model::Vector3::Zero();
  truth_.X_WB.linear() = R_WB;
  truth_.X_WB.translation() = p_WB;
  truth_.v_WB = v_WB;
  truth_.w_WB = w_WB;

  for (int j = 0; j < model::kNumJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double raw = dJointGetHingeAngle(joint(j));
    // ODE wraps to (-pi, pi]; accumulate the change so that q is continuous.
    truth_.q[j] += std::remainder(raw - raw_angle_[k], 2.0 * std::numbers::pi);
    raw_angle_[k] = raw;
    truth_.qd[j] = dJointGetHingeAngleRate(joint(j));
  }
  truth_.f_WTrunk.setZero();
  truth_.trunk_contacts = 0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    truth_.p_WF[k] = ToEigen3(dGeomGetPosition(feet_[k]));
    for (int part = 0; part < kNumLegParts; ++part) {
      truth_.part_contacts[k][static_cast<std::size_t>(part)] = 0;
      truth_.f_WPart[k][static_cast<std::size_t>(part)].setZero();
    }
  }
  for (const Geom& g : geoms_) {
    const int count = world_->contact_count(g.tracked);
    if (count == 0) continue;
    const Eigen::Vector3d& force = world_->contact_force(g.tracked);
    if (g.leg < 0) {
      truth_.trunk_contacts += count;
      truth_.f_WTrunk += force;
      continue;
    }
    const auto k = static_cast<std::size_t>(g.leg);
    const auto part = static_cast<std::size_t>(g.part);
    truth_.part_contacts[k][part] += count;
    truth_.f_WPart[k][part] += force;
  }
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const auto foot = static_cast<std::size_t>(LegPart::kFoot);
    truth_.f_WF[k] = truth_.f_WPart[k][foot];
    truth_.foot_contacts[k] = truth_.part_contacts[k][foot];
  }
  truth_.self_contacts = world_->num_self_contacts();
  UpdatePlanksOnLegs();
}

void RobotSim::UpdatePlanksOnLegs() {
  // Per leg, the planks touching it and the summed push of their contacts; a few at most.
  constexpr std::size_t kSlots = 8;
  struct Push {
    int plank = -1;
    double force_n = 0.0;
  };
  std::array<std::array<Push, kSlots>, model::kNumLegs> pushes{};
  std::array<std::size_t, model::kNumLegs> used{};
  if (terrain_ != nullptr) {
    for (const RobotContact& c : world_->robot_contacts()) {
      const int index = c.tracked < static_cast<int>(geom_of_tracked_.size())
                            ? geom_of_tracked_[static_cast<std::size_t>(c.tracked)]
                            : -1;
      if (index < 0) continue;
      const Geom& g = geoms_[static_cast<std::size_t>(index)];
      if (g.leg < 0) continue;
      const int plank = terrain_->PlankIndexOf(c.other);
      if (plank < 0) continue;
      const auto k = static_cast<std::size_t>(g.leg);
      std::size_t slot = 0;
      while (slot < used[k] && pushes[k][slot].plank != plank) ++slot;
      if (slot == used[k]) {
        if (used[k] == kSlots) continue;
        pushes[k][slot].plank = plank;
        ++used[k];
      }
      pushes[k][slot].force_n += std::max(0.0, c.f_W.dot(c.n_W));
    }
  }
  constexpr std::array<LegPart, kNumLegParts> kBeneathOrder{LegPart::kFoot, LegPart::kCalf,
                                                            LegPart::kThigh, LegPart::kHip};
  for (std::size_t k = 0; k < model::kNumLegs; ++k) {
    PlankOnLeg& out = truth_.plank_on_leg[k];
    out = PlankOnLeg{};
    for (std::size_t slot = 0; slot < used[k]; ++slot) {
      const Push& p = pushes[k][slot];
      if (p.force_n <= 0.0 || p.force_n <= out.force_n) continue;
      for (const LegPart part : kBeneathOrder) {
        bool beneath = false;
        for (const Geom& g : geoms_) {
          if (g.leg == static_cast<int>(k) && g.part == part &&
              terrain_->ReachesBeneathPlank(p.plank, g.geom)) {
            beneath = true;
            break;
          }
        }
        if (!beneath) continue;
        out.plank = p.plank;
        out.part = part;
        out.force_n = p.force_n;
        break;
      }
    }
  }
}

}  // namespace surefoot::sim
