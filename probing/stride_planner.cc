#include "probing/stride_planner.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace surefoot::probing {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void RequireFinite(bool finite, const char* field) {
  if (finite) return;
  std::ostringstream msg;
  msg << "StrideRequest." << field << " is not finite";
  throw std::invalid_argument(msg.str());
}

}  // namespace

mpc::Plan MakeStridePlan(const mpc::CentroidalModel& model, const config::GaitConfig& gait,
                         const StrideRequest& request) {
  if (request.leg < 0 || request.leg > 3) {
    std::ostringstream msg;
    msg << "StrideRequest.leg = " << request.leg << " is out of range (allowed: 0..3)";
    throw std::invalid_argument(msg.str());
  }
  RequireFinite(std::isfinite(request.t0), "t0");
  RequireFinite(request.x0.allFinite(), "x0");
  RequireFinite(request.target_pose.allFinite(), "target_pose");
  RequireFinite(request.normal_W.allFinite() && request.normal_W.norm() > 0.5, "normal_W");
  for (const mpc::Vector3& p : request.p_ref_WF) RequireFinite(p.allFinite(), "p_ref_WF");

  const mpc::Vector3 n = request.normal_W.normalized();
  mpc::CrawlRequest crawl;
  crawl.first_leg = request.leg;
  crawl.num_swings = 4;
  const double yaw = request.x0(mpc::idx::kBaseEuler);
  crawl.base_displacement_B = Eigen::AngleAxisd(-yaw, mpc::Vector3::UnitZ()) *
                              (request.target_pose.head<3>() -
                               request.x0.segment<3>(mpc::idx::kBasePosition));
  crawl.use_given_touchdowns = true;
  const std::array<int, 4> order = mpc::CrawlLegOrder(request.leg);
  for (std::size_t j = 0; j < order.size(); ++j) {
    mpc::TouchdownTarget& td = crawl.touchdowns[j];
    td.p_WF = request.p_ref_WF[static_cast<std::size_t>(order[j])];
    td.normal_W = n;
    td.has_region = false;
  }
  mpc::Plan plan = mpc::MakeCrawlPlan(model, request.x0, request.t0, gait, crawl);
  plan.base_end = request.target_pose;
  for (mpc::Vector3& normal : plan.normal_W_initial) normal = n;
  // The envelope is the probing leg's; the TO itself has no probing constraints (paper II-B).
  plan.probing = mpc::ProbingSpec{};
  plan.probing.leg = request.leg;
  return plan;
}

StridePlanner::StridePlanner(const mpc::CentroidalModel& model, const config::MpcConfig& mpc,
                             const config::GaitConfig& gait, const mpc::ToSettings& settings)
    : gait_(gait), problem_(mpc::MakeLocomotionProblem(model, mpc)) {
  mpc::ToSettings s = settings;
  s.horizon_s = gait.stride_duration_s;
  optimizer_ = std::make_unique<mpc::StrideOptimizer>(problem_, s);
}

StridePlanner::~StridePlanner() = default;

void StridePlanner::Solve(const StrideRequest& request, StrideResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuSeconds();
  response->id = request.id;
  response->status = mpc::ToStatus::kInternalError;
  response->iterations = 0;
  try {
    problem_.plan = MakeStridePlan(problem_.model, gait_, request);
    response->status = optimizer_->Solve(request.t0, request.x0);
    response->iterations = optimizer_->info().iterations;
    if (response->usable()) {
      response->result = mpc::CalcStrideResult(problem_.model, problem_.plan,
                                               optimizer_->trajectory());
    }
  } catch (const std::exception&) {
    // A request the TO cannot take (or an envelope it cannot extract) is a failed plan: the
    // state machine stops the walk safely on a status that is not usable.
    response->status = mpc::ToStatus::kInvalidProblem;
  }
  response->solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  response->solve_cpu_s = ThreadCpuSeconds() - cpu_start;
}

}  // namespace surefoot::probing
