// surefoot-model: loads a URDF as Surefoot's RobotModel and prints what the controller will use.
// Exit status: 0 success, 1 the URDF was refused, 2 usage error.

#include <cstdio>
#include <exception>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>

#include "model/algorithms.h"
#include "model/robot_model.h"

namespace {

using surefoot::model::Vector3;

constexpr std::string_view kUsage =
    "usage: surefoot-model [--help] URDF\n"
    "\n"
    "Loads URDF as Surefoot's rigid-body model of the quadruped and prints it: the 13 bodies of the\n"
    "dynamic tree (with the fixed links merged into each), the 12 leg joints with their axes and\n"
    "limits, the total mass, and, at the nominal stance (hip, thigh, calf) = (0, 0.67, -1.3) rad\n"
    "with the base level, the centre of mass, the foot positions and the standing height (trunk\n"
    "origin above flat ground = -min foot z + foot radius).\n"
    "\n"
    "Exit status: 0 success, 1 the URDF was refused (the reason is on stderr), 2 usage error.\n";

std::string Vec(const Vector3& v, int precision = 4) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << "(" << std::setw(precision + 3) << v.x()
      << ", " << std::setw(precision + 3) << v.y() << ", " << std::setw(precision + 3) << v.z() << ")";
  return out.str();
}

void PrintModel(const surefoot::model::RobotModel& model) {
  namespace m = surefoot::model;
  std::cout << "model '" << model.name() << "' from " << model.source() << "\n\n";

  std::cout << "bodies (" << m::kNumBodies << ", fixed links merged into their moving parent; CoM in "
            << "the body frame, m):\n";
  for (int i = 0; i < m::kNumBodies; ++i) {
    const m::Body& body = model.body(i);
    std::cout << "  " << std::setw(2) << i << " " << std::left << std::setw(10) << body.name
              << std::right << " parent " << std::setw(2) << body.parent << "  mass " << std::fixed
              << std::setprecision(3) << std::setw(6) << body.inertia.mass << " kg  CoM "
              << Vec(body.inertia.p_BCm) << "  merged: " << (body.merged.empty() ? "-" : body.merged)
              << "\n";
  }

  std::cout << "\njoints (axis in the child frame; limits in rad, rad/s, N m):\n";
  for (int j = 0; j < m::kNumJoints; ++j) {
    const m::Body& body = model.body(1 + j);
    const m::JointLimits& limits = model.joint_limits(j);
    std::cout << "  " << std::left << std::setw(15) << m::JointName(j) << std::right << " axis "
              << Vec(body.axis_J, 0) << "  origin in " << std::left << std::setw(9)
              << model.body(body.parent).name << std::right << Vec(body.X_PJ.translation())
              << "  position [" << std::setprecision(4) << std::setw(7) << limits.lower << ", "
              << std::setw(7) << limits.upper << "]  velocity " << std::setprecision(2)
              << limits.velocity << "  effort " << std::setprecision(3) << limits.effort << "\n";
  }

  std::cout << "\ntotal mass: " << std::setprecision(3) << model.total_mass() << " kg\n";
  std::cout << "foot contact sphere radius: " << std::setprecision(4) << model.foot_radius() << " m\n";
  std::cout << "trunk collision box: " << Vec(model.trunk_box_size(), 3) << " m\n";

  const m::Vector12 q = m::NominalStanceJoints();
  const double height = m::CalcStandingHeight(model, q);
  m::Configuration config;
  config.q = q;
  config.X_WB.translation() = Vector3(0.0, 0.0, height);
  m::RobotData data(model);
  m::CalcForwardKinematics(model, config, &data);
  const Vector3& p_WCm = m::CalcCenterOfMass(model, &data);

  std::cout << "\nnominal stance (hip, thigh, calf) = (0, 0.67, -1.3) rad, base level on flat ground:\n";
  std::cout << "  standing height (trunk origin above ground): " << std::setprecision(4) << height
            << " m\n";
  std::cout << "  CoM in B " << Vec(p_WCm - config.X_WB.translation()) << " m, in W " << Vec(p_WCm)
            << " m\n";
  for (int leg = 0; leg < m::kNumLegs; ++leg) {
    std::cout << "  foot " << m::LegName(leg) << " in B " << Vec(data.p_BF[leg]) << " m, in W "
              << Vec(data.p_WF[leg]) << " m\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (!arg.empty() && arg[0] == '-') {
      std::cerr << "surefoot-model: unknown option '" << arg << "'\n" << kUsage;
      return 2;
    }
    if (!path.empty()) {
      std::cerr << "surefoot-model: one URDF expected, got '" << path << "' and '" << arg << "'\n"
                << kUsage;
      return 2;
    }
    path = arg;
  }
  if (path.empty()) {
    std::cerr << "surefoot-model: missing URDF argument\n" << kUsage;
    return 2;
  }
  try {
    PrintModel(surefoot::model::RobotModel::LoadFromFile(path));
  } catch (const std::exception& e) {
    std::cerr << "surefoot-model: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
