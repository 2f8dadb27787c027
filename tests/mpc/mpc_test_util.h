#pragma once
// Fixtures shared by the mpc tests: the Aliengo model from config/aliengo.urdf, its centroidal
// model at the nominal stance, and an MpcConfig with tracking weights (controller.yaml's values
// are the loader's business; these are the tests' own, stated here once).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "config/controller_config.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "tests/testing/aliengo.h"

namespace surefoot::mpc::testing {

using surefoot::testing::Aliengo;

inline const CentroidalModel& AliengoCentroidal() {
  static const CentroidalModel model(Aliengo(), model::NominalStanceJoints());
  return model;
}

inline config::MpcConfig TestMpcConfig() {
  config::MpcConfig mpc;
  // Of the size OCS2's legged_robot example uses for ANYmal.
  mpc.q_momentum = {15.0, 15.0, 100.0, 10.0, 30.0, 30.0};
  mpc.q_base = {1000.0, 1000.0, 1500.0, 100.0, 300.0, 300.0};
  mpc.q_joint = 20.0;
  mpc.r_force = 1e-3;
  mpc.r_joint_velocity = 0.1;
  mpc.w_foot_position = 500.0;
  mpc.w_foot_velocity = 5.0;
  return mpc;
}

/// Standing on flat ground at the nominal joints, base height so that the feet are at z = 0.
inline StateVector NominalStandingState() {
  const CentroidalModel& m = AliengoCentroidal();
  const model::Vector12 q = model::NominalStanceJoints();
  Vector3 p_BF;
  Matrix3 J;
  m.leg(0).Calc(q.segment<3>(0), &p_BF, &J);
  return m.MakeState(Vector3(0.0, 0.0, -p_BF.z()), Vector3::Zero(), q);
}

/// Largest distance (m) along the surface normal between a foot that `plan` has in stance and its
/// foothold, over the nodes of a trajectory (times[k], states[k]).
inline double CalcMaxStanceFootHeightError(const Plan& plan, const std::vector<double>& times,
                                           const std::vector<StateVector>& states) {
  const CentroidalModel& m = AliengoCentroidal();
  double worst = 0.0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    NodeParams params;
    plan.Sample(m, times[k], &params);
    NodeKinematics kin;
    m.CalcKinematics(states[k], InputVector::Zero(), false, &kin);
    for (std::size_t l = 0; l < kNumFeet; ++l) {
      if (!params.contact[l]) continue;
      worst = std::max(worst, std::abs(params.normal_W[l].dot(kin.p_WF[l] - params.p_WF_ref[l])));
    }
  }
  return worst;
}

}  // namespace surefoot::mpc::testing
