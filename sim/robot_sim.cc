#include "sim/robot_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/algorithms.h"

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

  const auto make_robot_geom = [](dGeomID geom, dBodyID owner, const model::Vector3& p_BodyGeom) {
    dGeomSetBody(geom, owner);
    dGeomSetOffsetPosition(geom, p_BodyGeom.x(), p_BodyGeom.y(), p_BodyGeom.z());
    dGeomSetCategoryBits(geom, kRobotCategory);
    dGeomSetCollideBits(geom, ~kRobotCategory);
  };
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const int calf = model::BodyIndex(leg, 2);
    dGeomID foot = dCreateSphere(world_->space(), model_.foot_radius());
    make_robot_geom(foot, body(calf), model_.p_CalfFoot(leg) - model_.body(calf).inertia.p_BCm);
    feet_[static_cast<std::size_t>(leg)] = foot;
    foot_tracked_[static_cast<std::size_t>(leg)] = world_->TrackContacts(foot);
  }
  const model::Vector3& box = model_.trunk_box_size();
  trunk_ = dCreateBox(world_->space(), box.x(), box.y(), box.z());
  make_robot_geom(trunk_, body(0), model_.p_BTrunkBox() - model_.body(0).inertia.p_BCm);
  trunk_tracked_ = world_->TrackContacts(trunk_);

  post_step_hook_ = world_->AddPostStepHook([this](double step) { UpdateTruth(step); });
  Place(config.X_WB, config.q);
}

RobotSim::~RobotSim() {
  world_->RemoveHook(post_step_hook_);
  for (dGeomID geom : feet_) dGeomDestroy(geom);
  dGeomDestroy(trunk_);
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
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    truth_.p_WF[k] = ToEigen3(dGeomGetPosition(feet_[k]));
    truth_.f_WF[k] = world_->contact_force(foot_tracked_[k]);
    truth_.foot_contacts[k] = world_->contact_count(foot_tracked_[k]);
  }
  truth_.f_WTrunk = world_->contact_force(trunk_tracked_);
  truth_.trunk_contacts = world_->contact_count(trunk_tracked_);
}

}  // namespace surefoot::sim
