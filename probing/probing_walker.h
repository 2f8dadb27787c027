#pragma once
/// @file
/// The probing walk in the MPC (paper Sec. II-C, II-D): the state machine (probing_machine.h)
/// decides, this renders its MotionPlan into the MPC's plan (mode schedule, swing splines, base
/// reference, the support-polygon and probing-force constraints, the surface normal of the friction
/// cones and foot constraints) and runs one real-time SQP iteration per call, as mpc::CrawlWalker
/// does for the MPC-only crawl. The stride TO is not run here: the machine's request goes to the
/// planner (StridePlanner on the daemon's planner thread) and its response comes back in Step.

#include <cstdint>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc/walk/crawl_walker.h"
#include "probing/probing_machine.h"
#include "probing/stride_planner.h"

namespace surefoot::probing {

/// The machine's geometry from the centroidal model at its nominal stance.
ProbingGeometry MakeProbingGeometry(const mpc::CentroidalModel& model);

/// The machine's input from the rt loop's estimate (feet, forces, contacts, CoM, the surface
/// plane) and the measured joints (each leg's extension). Real-time safe.
ProbingInput MakeProbingInput(const mpc::CentroidalModel& model,
                              const estimation::EstimatedState& estimate, double t);

/// An identity (non-copyable; the solver refers to the problem it owns).
class ProbingWalker {
 public:
  /// Builds the problem and the SQP (allocates). Throws std::invalid_argument naming the field for
  /// a bad mpc, gait or probing configuration.
  ProbingWalker(const mpc::CentroidalModel& model, const config::ControllerConfig& config);
  ProbingWalker(const ProbingWalker&) = delete;
  ProbingWalker& operator=(const ProbingWalker&) = delete;

  /// Starts a probing walk (or, while walking, sets the direction of the strides planned from
  /// now on). Real-time safe.
  void Walk(const ProbingInput& in, const Vector2& direction_B);
  /// The operator's stop or return-safe (see ProbingMachine). Real-time safe.
  void Stop(bool return_safe) { machine_.RequestStop(return_safe); }
  /// Ends the walk at once (see ProbingMachine::Abort). Real-time safe.
  void Abort(double t) { machine_.Abort(t); }

  /// One mpc cycle: the machine's step on `in` (with the planner's latest response, or null),
  /// the plan, one SQP iteration from x0, and the solution when usable. Real-time safe.
  mpc::SqpStatus Step(const ProbingInput& in, const mpc::StateVector& x0,
                      const StrideResponse* response);

  /// The machine's latest request with x0 and t0 filled in (id 0: none). Send each id once.
  const StrideRequest& request() const { return request_; }
  const mpc::MpcSolution& solution() const { return solution_; }
  const ProbingMachine& machine() const { return machine_; }
  bool walking() const { return machine_.walking(); }
  const mpc::SqpInfo& info() const { return solver_.info(); }
  const mpc::OptimalControlProblem& problem() const { return problem_; }

 private:
  void RebuildPlan(const ProbingInput& in, const mpc::StateVector& x0);

  config::GaitConfig gait_;
  mpc::OptimalControlProblem problem_;
  mpc::SqpSolver solver_;
  int iterations_on_replan_ = 1;  // MpcConfig::sqp_iterations_on_replan
  ProbingMachine machine_;
  std::uint64_t solved_revision_ = 0;  // the motion plan's revision at the last solve
  StrideRequest request_;
  mpc::MpcSolution solution_;
};

}  // namespace surefoot::probing
