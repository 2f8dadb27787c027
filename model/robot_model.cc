#include "model/robot_model.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "model/spatial.h"

namespace surefoot::model {

namespace {

constexpr std::array<std::string_view, kNumLegs> kLegNames{"FR", "FL", "RR", "RL"};
constexpr std::array<std::string_view, kNumJoints> kJointNames{
    "FR_hip_joint", "FR_thigh_joint", "FR_calf_joint", "FL_hip_joint", "FL_thigh_joint",
    "FL_calf_joint", "RR_hip_joint", "RR_thigh_joint", "RR_calf_joint", "RL_hip_joint",
    "RL_thigh_joint", "RL_calf_joint"};

// Tolerance of the structural checks on the leg geometry (URDF numbers are written to ~1e-6).
constexpr double kGeometryTolerance = 1e-9;

std::string Format(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string Format(const Vector3& v) {
  return "(" + Format(v.x()) + " " + Format(v.y()) + " " + Format(v.z()) + ")";
}

bool AllFinite(const Vector3& v) { return v.allFinite(); }

std::string JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

Isometry3 ToIsometry(const urdf::Pose& pose) {
  Isometry3 X = Isometry3::Identity();
  X.translation() = Vector3(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

// urdfdom reports problems through console_bridge, sometimes while still returning a model (a
// non-numeric mass becomes 0). Every error it logs is treated as fatal and handed to the caller.
class ErrorCollector final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors_.empty()) errors_ += "; ";
    errors_ += text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

// Bounds of a URDF we parse at all: far above any quadruped's (the Aliengo has 13 links with
// the feet and 5 levels), far below what exhausts a stack (tinyxml2 and the link tree recurse).
constexpr std::size_t kMaxUrdfBytes = 4u << 20;
constexpr int kMaxXmlDepth = 32;
constexpr int kMaxLinks = 256;
constexpr int kMaxJoints = 256;
constexpr int kMaxTreeDepth = 64;

// Scans the XML before any parser sees it: nesting depth of elements and the number of <link>
// and <joint> elements (comments, processing instructions, CDATA and DOCTYPE skipped; quoted
// attribute values may hold '>'). Throws std::runtime_error naming the bound exceeded.
void CheckXmlBounds(std::string_view xml, const std::string& source) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ": " + what);
  };
  if (xml.size() > kMaxUrdfBytes) {
    fail("URDF of " + std::to_string(xml.size()) + " bytes is too large: at most " +
         std::to_string(kMaxUrdfBytes) + " bytes");
  }
  int depth = 0;
  int links = 0;
  int joints = 0;
  std::size_t i = 0;
  auto skip_past = [&](std::string_view end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string_view::npos ? xml.size() : at + end.size();
  };
  while ((i = xml.find('<', i)) != std::string_view::npos) {
    const std::string_view rest = xml.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?")) {
      skip_past("?>");
    } else if (rest.starts_with("<!")) {
      skip_past(">");
    } else if (rest.starts_with("</")) {
      --depth;
      skip_past(">");
    } else {
      // A start tag: to its '>' outside quotes; "/>" closes it at once.
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      const std::string_view tag = xml.substr(i + 1, j - i - 1);
      const std::size_t name_end = tag.find_first_of(" \t\r\n/>");
      const std::string_view name = tag.substr(0, name_end);
      if (name == "link") ++links;
      if (name == "joint") ++joints;
      const bool self_closing = !tag.empty() && tag.back() == '/';
      if (!self_closing && ++depth > kMaxXmlDepth) {
        fail("XML elements nested more than " + std::to_string(kMaxXmlDepth) +
             " deep (at byte " + std::to_string(i) + "): not a URDF this program reads");
      }
      i = j + 1;
    }
  }
  if (links > kMaxLinks) {
    fail(std::to_string(links) + " <link> elements: at most " + std::to_string(kMaxLinks));
  }
  if (joints > kMaxJoints) {
    fail(std::to_string(joints) + " <joint> elements: at most " + std::to_string(kMaxJoints));
  }
}

urdf::ModelInterfaceSharedPtr ParseUrdf(std::string_view xml, const std::string& source) {
  CheckXmlBounds(xml, source);
  // console_bridge's handler and level are process-wide: one parse at a time.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  ErrorCollector collector;
  const console_bridge::LogLevel previous_level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&collector);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string exception_text;
  try {
    urdf_model = urdf::parseURDF(std::string(xml));
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(previous_level);

  std::string problem = collector.errors();
  if (!exception_text.empty()) problem += (problem.empty() ? "" : "; ") + exception_text;
  if (!urdf_model && problem.empty()) problem = "no robot found";
  if (!problem.empty()) {
    throw std::runtime_error(source + ": malformed URDF (urdfdom: " + problem + ")");
  }
  return urdf_model;
}

}  // namespace

std::string_view LegName(int leg) {
  if (leg < 0 || leg >= kNumLegs) std::abort();
  return kLegNames[static_cast<std::size_t>(leg)];
}

std::string_view JointName(int joint) {
  if (joint < 0 || joint >= kNumJoints) std::abort();
  return kJointNames[static_cast<std::size_t>(joint)];
}

RobotData::RobotData(const RobotModel& /*model*/) {
  X_WBody.fill(Isometry3::Identity());
  X_BBody.fill(Isometry3::Identity());
  p_WF.fill(Vector3::Zero());
  p_BF.fill(Vector3::Zero());
  J_BF_leg.fill(Matrix3::Zero());
  J_WF.fill(Matrix3x18::Zero());
  M.setZero();
  tau.setZero();
  p_WCm.setZero();
  A_G.setZero();
  scratch_X_PBody.fill(Isometry3::Identity());
  scratch_v.fill(Vector6::Zero());
  scratch_a.fill(Vector6::Zero());
  scratch_f.fill(Vector6::Zero());
  scratch_Ic.fill(Matrix6::Zero());
  scratch_S.fill(Vector6::Zero());
}

/// Builds a RobotModel from a parsed urdfdom tree, validating as it goes.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const urdf::ModelInterface& urdf_model, std::string source)
      : urdf_(urdf_model), source_(std::move(source)) {}

  RobotModel Build() {
    model_.name_ = urdf_.getName();
    model_.source_ = source_;
    FindBaseAndLegJoints();
    RejectOtherMovingJoints();
    ComputeRootPoses(urdf_.getRoot(), Isometry3::Identity());
    AssignLinksToBodies();
    for (int b = 0; b < kNumBodies; ++b) BuildBody(b);
    for (int leg = 0; leg < kNumLegs; ++leg) BuildLeg(leg);
    ReadTrunkBox();
    ReadCollisionShapes();
    return model_;
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const {
    throw std::runtime_error(source_ + ": " + problem);
  }

  void FindBaseAndLegJoints() {
    base_link_ = urdf_.getLink("trunk");
    if (!base_link_) base_link_ = urdf_.getRoot();
    if (!base_link_) Fail("no root link");
    for (int j = 0; j < kNumJoints; ++j) {
      const std::string name(JointName(j));
      urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
      if (!joint) Fail("missing leg joint '" + name + "'");
      if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
        Fail("leg joint '" + name + "' has type " + JointTypeName(joint->type) +
             "; leg joints must be revolute or continuous");
      }
      leg_joints_[static_cast<std::size_t>(j)] = joint;
      body_of_moving_link_[joint->child_link_name] = 1 + j;
    }
  }

  void RejectOtherMovingJoints() const {
    for (const auto& [name, joint] : urdf_.joints_) {
      if (joint->type == urdf::Joint::FIXED) continue;
      bool is_leg_joint = false;
      for (const auto& leg_joint : leg_joints_) is_leg_joint |= (leg_joint == joint);
      if (!is_leg_joint) {
        Fail("joint '" + name + "' has type " + JointTypeName(joint->type) +
             "; only the 12 leg joints may move (every other joint must be fixed)");
      }
    }
    if (const auto& parent_joint = base_link_->parent_joint;
        parent_joint && parent_joint->type != urdf::Joint::FIXED) {
      Fail("base link '" + base_link_->name + "' is moved by joint '" + parent_joint->name +
           "'; the base must be the root link or fixed to it");
    }
  }

  // Pose of every link in the root link's frame at q = 0, depth-first from the root (with a
  // stack of its own: the tree's depth is bounded, the C++ stack is not asked).
  void ComputeRootPoses(const urdf::LinkConstSharedPtr& root, const Isometry3& X_RootRoot) {
    struct Pending {
      urdf::LinkConstSharedPtr link;
      Isometry3 X_RootLink;
      int depth;
    };
    std::vector<Pending> stack{{root, X_RootRoot, 0}};
    while (!stack.empty()) {
      Pending pending = std::move(stack.back());
      stack.pop_back();
      const urdf::LinkConstSharedPtr& link = pending.link;
      if (!link) Fail("a joint names a child link that does not exist");
      if (pending.depth > kMaxTreeDepth) {
        Fail("link '" + link->name + "' is " + std::to_string(pending.depth) +
             " joints from the root: at most " + std::to_string(kMaxTreeDepth));
      }
      if (!X_RootLink_.emplace(link->name, pending.X_RootLink).second) {
        Fail("link '" + link->name + "' is reached twice (the links do not form a tree)");
      }
      link_order_.push_back(link);
      // Children pushed last first, so that they are visited in their order (as recursion did).
      for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
        const auto& joint = *it;
        const Isometry3 X_LinkChild = ToIsometry(joint->parent_to_joint_origin_transform);
        if (!X_LinkChild.matrix().allFinite()) {
          Fail("joint '" + joint->name + "' has a non-finite origin");
        }
        stack.push_back({urdf_.getLink(joint->child_link_name), pending.X_RootLink * X_LinkChild,
                         pending.depth + 1});
      }
    }
  }

  // A link belongs to the body of the nearest ancestor (or itself) moved by a leg joint; links
  // with no such ancestor are rigidly part of the base.
  void AssignLinksToBodies() {
    for (const auto& link : link_order_) {
      int body = 0;
      for (urdf::LinkConstSharedPtr l = link; l; l = l->getParent()) {
        if (auto it = body_of_moving_link_.find(l->name); it != body_of_moving_link_.end()) {
          body = it->second;
          break;
        }
      }
      body_of_link_[link->name] = body;
    }
  }

  std::string FrameLinkName(int b) const {
    return b == 0 ? base_link_->name : leg_joints_[static_cast<std::size_t>(b - 1)]->child_link_name;
  }

  Isometry3 X_RootBody(int b) const { return X_RootLink_.at(FrameLinkName(b)); }

  void CheckInertial(const urdf::Link& link) const {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "': ";
    if (!std::isfinite(in.mass) || in.mass <= 0.0) {
      Fail(where + "mass " + Format(in.mass) + " kg; it must be finite and > 0");
    }
    const Vector3 c(in.origin.position.x, in.origin.position.y, in.origin.position.z);
    if (!AllFinite(c)) Fail(where + "centre of mass " + Format(c) + " is not finite");
    Matrix3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) {
      Fail(where + "inertia (ixx iyy izz ixy ixz iyz) = (" + Format(in.ixx) + " " + Format(in.iyy) +
           " " + Format(in.izz) + " " + Format(in.ixy) + " " + Format(in.ixz) + " " +
           Format(in.iyz) + ") is not finite");
    }
    const Vector3 moments = Eigen::SelfAdjointEigenSolver<Matrix3>(I).eigenvalues();  // ascending
    const double min_eigenvalue = moments.minCoeff();
    const std::string inertia = "inertia (ixx iyy izz ixy ixz iyz) = (" + Format(in.ixx) + " " +
                                Format(in.iyy) + " " + Format(in.izz) + " " + Format(in.ixy) +
                                " " + Format(in.ixz) + " " + Format(in.iyz) + ")";
    if (!(min_eigenvalue > 0.0)) {
      Fail(where + inertia + " is not positive definite (smallest eigenvalue " +
           Format(min_eigenvalue) + " kg m^2)");
    }
    // No rigid body has a principal moment above the sum of the other two (its mass would lie
    // off its own axes): the triangle inequality, with a tolerance for rounding.
    if (moments[2] > (moments[0] + moments[1]) * (1.0 + 1e-9)) {
      Fail(where + inertia + " breaks the triangle inequality of a rigid body: principal moments " +
           Format(moments[0]) + ", " + Format(moments[1]) + ", " + Format(moments[2]) +
           " kg m^2, and the largest must not exceed the sum of the other two");
    }
  }

  // Merges the body's own link and every fixed link attached to it into one spatial inertia in the
  // body frame (parallel-axis theorem), and places the joint in the parent body.
  void BuildBody(int b) {
    Body& body = model_.bodies_[static_cast<std::size_t>(b)];
    const std::string frame_link = FrameLinkName(b);
    body.name = frame_link;
    const urdf::LinkConstSharedPtr frame = urdf_.getLink(frame_link);
    if (!frame->inertial) {
      Fail("link '" + frame_link + "'" +
           (b == 0 ? std::string(" (the base)")
                   : " (moved by joint '" + leg_joints_[static_cast<std::size_t>(b - 1)]->name + "')") +
           " has no <inertial>");
    }
    const Isometry3 X_BodyRoot = X_RootBody(b).inverse();

    struct Part {
      double mass;
      Vector3 p_BodyCm;
      Matrix3 I_Cm;  // about the part's CoM, in body axes
    };
    std::vector<Part> parts;
    for (const auto& link : link_order_) {
      if (body_of_link_.at(link->name) != b) continue;
      if (link->name != frame_link) {
        body.merged += (body.merged.empty() ? "" : ",") + link->name;
      }
      if (!link->inertial) continue;
      CheckInertial(*link);
      const urdf::Inertial& in = *link->inertial;
      const Isometry3 X_BodyInertial = X_BodyRoot * X_RootLink_.at(link->name) * ToIsometry(in.origin);
      Matrix3 I_Inertial;
      I_Inertial << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Matrix3& R = X_BodyInertial.linear();
      parts.push_back({in.mass, X_BodyInertial.translation(), R * I_Inertial * R.transpose()});
      model_.total_mass_ += in.mass;
    }
    SpatialInertia& total = body.inertia;
    for (const Part& p : parts) {
      total.mass += p.mass;
      total.p_BCm += p.mass * p.p_BodyCm;
    }
    total.p_BCm /= total.mass;
    for (const Part& p : parts) {
      const Vector3 d = p.p_BodyCm - total.p_BCm;
      total.I_BCm += p.I_Cm + p.mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
    }
    body.I_spatial = spatial::SpatialInertiaMatrix(total);

    if (b == 0) return;
    const urdf::JointConstSharedPtr& joint = leg_joints_[static_cast<std::size_t>(b - 1)];
    body.joint_name = joint->name;
    const int parent_body = body_of_link_.at(joint->parent_link_name);
    body.parent = parent_body;
    body.X_PJ = X_RootBody(parent_body).inverse() * X_RootLink_.at(frame_link);
    const Vector3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!AllFinite(axis) || axis.norm() < 1e-9) {
      Fail("joint '" + joint->name + "': axis " + Format(axis) + " is not a direction");
    }
    body.axis_J = axis.normalized();
    ReadLimits(b - 1, *joint);
  }

  void ReadLimits(int j, const urdf::Joint& joint) {
    JointLimits& limits = model_.limits_[static_cast<std::size_t>(j)];
    if (!joint.limits) {
      Fail("joint '" + joint.name + "' has no <limit effort=... velocity=...>");
    }
    if (joint.type == urdf::Joint::REVOLUTE) {
      limits.lower = joint.limits->lower;
      limits.upper = joint.limits->upper;
      if (!std::isfinite(limits.lower) || !std::isfinite(limits.upper) ||
          !(limits.lower < limits.upper)) {
        Fail("joint '" + joint.name + "': position limits [" + Format(limits.lower) + ", " +
             Format(limits.upper) + "] rad; they must be finite with lower < upper");
      }
    } else {
      limits.lower = -std::numeric_limits<double>::infinity();
      limits.upper = std::numeric_limits<double>::infinity();
    }
    limits.velocity = joint.limits->velocity;
    limits.effort = joint.limits->effort;
    if (!std::isfinite(limits.velocity) || limits.velocity <= 0.0) {
      Fail("joint '" + joint.name + "': velocity limit " + Format(limits.velocity) +
           " rad/s; it must be finite and > 0");
    }
    if (!std::isfinite(limits.effort) || limits.effort <= 0.0) {
      Fail("joint '" + joint.name + "': effort limit " + Format(limits.effort) +
           " N m; it must be finite and > 0");
    }
  }

  void CheckLegStructure(int leg) const {
    constexpr std::array<std::string_view, kJointsPerLeg> kAxisNames{"(1 0 0)", "(0 1 0)", "(0 1 0)"};
    const std::array<Vector3, kJointsPerLeg> kAxes{Vector3::UnitX(), Vector3::UnitY(), Vector3::UnitY()};
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int b = BodyIndex(leg, j);
      const Body& body = model_.body(b);
      const int expected_parent = j == 0 ? 0 : b - 1;
      if (body.parent != expected_parent) {
        Fail("joint '" + body.joint_name + "' hangs from link '" + model_.body(body.parent).name +
             "'; it must be attached to '" + model_.body(expected_parent).name + "'");
      }
      if (!body.X_PJ.linear().isIdentity(kGeometryTolerance)) {
        Fail("joint '" + body.joint_name + "': its frame is rotated relative to '" +
             model_.body(expected_parent).name + "' at q = 0; the leg model needs rpy = 0");
      }
      if (!body.axis_J.isApprox(kAxes[static_cast<std::size_t>(j)], kGeometryTolerance)) {
        Fail("joint '" + body.joint_name + "': axis " + Format(body.axis_J) + "; the leg model needs " +
             std::string(kAxisNames[static_cast<std::size_t>(j)]));
      }
    }
  }

  void BuildLeg(int leg) {
    CheckLegStructure(leg);
    const std::string foot_name = std::string(LegName(leg)) + "_foot";
    const urdf::LinkConstSharedPtr foot = urdf_.getLink(foot_name);
    if (!foot) Fail("missing foot link '" + foot_name + "'");
    const int calf = BodyIndex(leg, 2);
    if (body_of_link_.at(foot_name) != calf) {
      Fail("foot link '" + foot_name + "' is attached to '" +
           model_.body(body_of_link_.at(foot_name)).name + "'; it must be fixed to '" +
           model_.body(calf).name + "'");
    }
    double radius = -1.0;
    for (const auto& collision : foot->collision_array) {
      if (collision->geometry && collision->geometry->type == urdf::Geometry::SPHERE) {
        const auto& origin = collision->origin.position;
        if (Vector3(origin.x, origin.y, origin.z).norm() > kGeometryTolerance) {
          Fail("foot link '" + foot_name + "': the contact sphere must be centred on the foot frame");
        }
        radius = static_cast<const urdf::Sphere&>(*collision->geometry).radius;
        break;
      }
    }
    if (radius < 0.0) Fail("foot link '" + foot_name + "' has no sphere collision");
    if (!std::isfinite(radius) || radius <= 0.0) {
      Fail("foot link '" + foot_name + "': sphere radius " + Format(radius) + " m; it must be > 0");
    }
    if (leg == 0) {
      model_.foot_radius_ = radius;
    } else if (std::abs(radius - model_.foot_radius_) > kGeometryTolerance) {
      Fail("foot link '" + foot_name + "': sphere radius " + Format(radius) + " m differs from " +
           Format(model_.foot_radius_) + " m of '" + std::string(LegName(0)) + "_foot'");
    }
    const Vector3 p_CalfFoot = (X_RootBody(calf).inverse() * X_RootLink_.at(foot_name)).translation();
    model_.p_calf_foot_[static_cast<std::size_t>(leg)] = p_CalfFoot;

    const Vector3 p_HipThigh = model_.body(BodyIndex(leg, 1)).X_PJ.translation();
    const Vector3 p_ThighCalf = model_.body(BodyIndex(leg, 2)).X_PJ.translation();
    const auto fail_offset = [&](const std::string& what, const Vector3& p, const std::string& form) {
      Fail(what + " at " + Format(p) + "; the leg model needs " + form);
    };
    if (std::abs(p_HipThigh.x()) > kGeometryTolerance || std::abs(p_HipThigh.z()) > kGeometryTolerance) {
      fail_offset("joint '" + model_.body(BodyIndex(leg, 1)).joint_name + "' origin", p_HipThigh, "(0 d 0)");
    }
    if (p_ThighCalf.head<2>().norm() > kGeometryTolerance || !(p_ThighCalf.z() < 0.0)) {
      fail_offset("joint '" + model_.body(BodyIndex(leg, 2)).joint_name + "' origin", p_ThighCalf,
                  "(0 0 -l) with l > 0");
    }
    if (p_CalfFoot.head<2>().norm() > kGeometryTolerance || !(p_CalfFoot.z() < 0.0)) {
      fail_offset("foot link '" + foot_name + "'", p_CalfFoot, "(0 0 -l) with l > 0");
    }
    LegGeometry& geometry = model_.legs_[static_cast<std::size_t>(leg)];
    geometry.p_BHip = model_.p_BHip(leg);
    geometry.hip_to_thigh_y = p_HipThigh.y();
    geometry.thigh_length = -p_ThighCalf.z();
    geometry.calf_length = -p_CalfFoot.z();
  }

  void ReadTrunkBox() {
    for (const auto& collision : base_link_->collision_array) {
      if (collision->geometry && collision->geometry->type == urdf::Geometry::BOX) {
        const auto& dim = static_cast<const urdf::Box&>(*collision->geometry).dim;
        model_.trunk_box_size_ = Vector3(dim.x, dim.y, dim.z);
        const auto& p = collision->origin.position;
        model_.p_b_trunk_box_ = Vector3(p.x, p.y, p.z);
        return;
      }
    }
  }

  // Every <collision> of every link, placed in the frame of the body the link moves with.
  void ReadCollisionShapes() {
    for (const auto& link : link_order_) {
      const int b = body_of_link_.at(link->name);
      const Isometry3 X_BodyLink = X_RootBody(b).inverse() * X_RootLink_.at(link->name);
      for (std::size_t i = 0; i < link->collision_array.size(); ++i) {
        const urdf::Collision& collision = *link->collision_array[i];
        const std::string where =
            "link '" + link->name + "': collision " + std::to_string(i) + ": ";
        if (!collision.geometry) Fail(where + "has no geometry");
        CollisionShape shape;
        shape.body = b;
        shape.link = link->name;
        const Isometry3 X_LinkShape = ToIsometry(collision.origin);
        if (!X_LinkShape.matrix().allFinite()) Fail(where + "origin is not finite");
        shape.X_BodyShape = X_BodyLink * X_LinkShape;
        switch (collision.geometry->type) {
          case urdf::Geometry::BOX: {
            const auto& dim = static_cast<const urdf::Box&>(*collision.geometry).dim;
            shape.type = CollisionShape::Type::kBox;
            shape.size = Vector3(dim.x, dim.y, dim.z);
            break;
          }
          case urdf::Geometry::SPHERE:
            shape.type = CollisionShape::Type::kSphere;
            shape.size = Vector3(static_cast<const urdf::Sphere&>(*collision.geometry).radius, 0, 0);
            break;
          case urdf::Geometry::CYLINDER: {
            const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
            shape.type = CollisionShape::Type::kCylinder;
            shape.size = Vector3(cylinder.radius, cylinder.length, 0.0);
            break;
          }
          default:
            Fail(where + "is a mesh; only box, sphere and cylinder collisions are supported");
        }
        const int used = shape.type == CollisionShape::Type::kBox      ? 3
                         : shape.type == CollisionShape::Type::kCylinder ? 2
                                                                          : 1;
        for (int k = 0; k < used; ++k) {
          if (!std::isfinite(shape.size[k]) || shape.size[k] <= 0.0) {
            std::string sizes;
            for (int m = 0; m < used; ++m) sizes += (m ? " " : "") + Format(shape.size[m]);
            Fail(where + "size (" + sizes + ") m; every size must be finite and > 0");
          }
        }
        model_.collision_shapes_.push_back(shape);
      }
    }
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  RobotModel model_;
  urdf::LinkConstSharedPtr base_link_;
  std::array<urdf::JointConstSharedPtr, kNumJoints> leg_joints_;
  std::map<std::string, int> body_of_moving_link_;
  std::map<std::string, int> body_of_link_;
  std::map<std::string, Isometry3> X_RootLink_;
  std::vector<urdf::LinkConstSharedPtr> link_order_;  // depth-first from the root
};

RobotModel RobotModel::LoadFromFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::runtime_error("cannot open URDF '" + path.string() + "': " +
                             (std::filesystem::exists(path, error) ? "not a regular file"
                                                                   : "no such file"));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file.is_open()) {
    throw std::runtime_error("cannot open URDF '" + path.string() + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw std::runtime_error("cannot read URDF '" + path.string() + "'");
  return LoadFromString(text.str(), path.string());
}

RobotModel RobotModel::LoadFromString(std::string_view urdf_xml, std::string_view source) {
  const std::string source_name(source);
  const urdf::ModelInterfaceSharedPtr urdf_model = ParseUrdf(urdf_xml, source_name);
  return RobotModelBuilder(*urdf_model, source_name).Build();
}

}  // namespace surefoot::model
