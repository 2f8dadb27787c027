#pragma once
/// @file
/// The stride TO as the probing walk uses it (paper Sec. II-B, II-D steps 2-3): a request from
/// the state machine's SEND step (the probing leg, the target base pose, the reference
/// touch-downs of the probing leg and the three after it, the state to start from) and the
/// planner's response (the probing foothold, every touch-down and the GRF envelope). Both are
/// fixed-size values, so that they pass through the daemon's wait-free hand-offs.
///
/// StridePlanner runs the request on Ipopt (mpc::StrideOptimizer): it allocates and takes tens of
/// milliseconds, so it runs on the daemon's normal-priority planner thread (or, in lock-step, in
/// simulated time with its measured latency), never on the rt or mpc thread.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>

#include "config/controller_config.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "mpc/ocp/problem.h"
#include "mpc/to/grf_envelope.h"
#include "mpc/to/stride_optimizer.h"

namespace surefoot::probing {

/// What SEND asks of the TO: a value.
struct StrideRequest {
  std::uint64_t id = 0;  ///< 0: no request; increases by one per request of one machine
  double t0 = 0.0;       ///< s, the state's time
  mpc::StateVector x0 = mpc::StateVector::Zero();  ///< centroidal state at t0
  int leg = -1;          ///< the probing leg: the stride's first swing
  /// Target base pose at the end of the stride: (p_WB, yaw, pitch, roll), m and rad.
  mpc::Vector6 target_pose = mpc::Vector6::Zero();
  /// Reference touch-down of each leg (the probing leg's: the point to probe), m, in W.
  std::array<mpc::Vector3, 4> p_ref_WF{};
  mpc::Vector3 normal_W = mpc::Vector3::UnitZ();  ///< local surface normal
};

/// The TO's answer: a value.
struct StrideResponse {
  std::uint64_t id = 0;  ///< the request answered
  mpc::ToStatus status = mpc::ToStatus::kInternalError;
  int iterations = 0;
  double solve_time_s = 0.0;  ///< wall-clock time of the solve
  double solve_cpu_s = 0.0;   ///< CPU time of the solving thread (what a loaded machine leaves out)
  mpc::StrideResult result;   ///< valid when mpc::IsUsable(status)
  bool usable() const { return mpc::IsUsable(status); }
};

/// The crawl plan of a request: the stride from x0 at t0 with the request's leg first, its base
/// moving linearly to the target pose, the touch-downs at the references (on the surface normal).
/// Throws std::invalid_argument for an out-of-range request (leg outside 0..3, a non-finite
/// number) or gait.
mpc::Plan MakeStridePlan(const mpc::CentroidalModel& model, const config::GaitConfig& gait,
                         const StrideRequest& request);

/// An identity: the locomotion problem and one Ipopt application. Not real-time: allocates.
class StridePlanner {
 public:
  /// Throws std::invalid_argument naming the field for a bad mpc or gait configuration.
  StridePlanner(const mpc::CentroidalModel& model, const config::MpcConfig& mpc,
                const config::GaitConfig& gait, const mpc::ToSettings& settings = {});
  StridePlanner(const StridePlanner&) = delete;
  StridePlanner& operator=(const StridePlanner&) = delete;
  ~StridePlanner();

  /// Solves `request` into *response (never throws: a bad request or an Ipopt failure is a
  /// status other than usable, with the reason in info().message).
  void Solve(const StrideRequest& request, StrideResponse* response);

  const mpc::ToInfo& info() const { return optimizer_->info(); }
  const mpc::StrideTrajectory& trajectory() const { return optimizer_->trajectory(); }
  const mpc::OptimalControlProblem& problem() const { return problem_; }

 private:
  config::GaitConfig gait_;
  mpc::OptimalControlProblem problem_;
  std::unique_ptr<mpc::StrideOptimizer> optimizer_;
};

}  // namespace surefoot::probing
