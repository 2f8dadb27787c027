#include "mpc/ocp/term.h"

#include <sstream>
#include <stdexcept>

namespace surefoot::mpc {

void Activity::AddWindow(double t_begin, double t_end) {
  std::ostringstream msg;
  if (!(t_end > t_begin)) {
    msg << "Activity: window [" << t_begin << ", " << t_end << ") s is empty";
  } else if (num_windows_ >= kMaxWindows) {
    msg << "Activity: more than " << kMaxWindows << " windows";
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  windows_[static_cast<std::size_t>(2 * num_windows_)] = t_begin;
  windows_[static_cast<std::size_t>(2 * num_windows_ + 1)] = t_end;
  ++num_windows_;
}

bool Activity::IsActiveAt(double t) const {
  if (!enabled_) return false;
  if (num_windows_ == 0) return true;
  for (int i = 0; i < num_windows_; ++i) {
    if (t >= windows_[static_cast<std::size_t>(2 * i)] && t < windows_[static_cast<std::size_t>(2 * i + 1)]) {
      return true;
    }
  }
  return false;
}

void CostApproximation::SetZero() {
  value = 0.0;
  dfdx.setZero();
  dfdu.setZero();
  dfdxx.setZero();
  dfdux.setZero();
  dfduu.setZero();
}

double ConstraintTerm::CalcBarrierValue(const NodeContext& node, const RelaxedBarrier& barrier,
                                        double scale, ConstraintValues* scratch) const {
  Calc(node, false, scratch);
  double sum = 0.0;
  for (int r = 0; r < scratch->rows; ++r) sum += barrier.Value(scratch->value(r));
  return scale * sum;
}

void ConstraintTerm::AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier,
                                             double scale, ConstraintValues* scratch,
                                             CostApproximation* approx) const {
  Calc(node, true, scratch);
  const int n = scratch->rows;
  if (n == 0) return;
  // Rows of the Jacobians weighted by B''(h), kept in fixed-capacity buffers (no allocation).
  Eigen::Matrix<double, ConstraintValues::kMaxRows, kStateDim> wx;
  Eigen::Matrix<double, ConstraintValues::kMaxRows, kInputDim> wu;
  const bool with_x = depends_on_state();
  const bool with_u = depends_on_input();
  for (int r = 0; r < n; ++r) {
    const double h = scratch->value(r);
    approx->value += scale * barrier.Value(h);
    const double d1 = scale * barrier.Derivative(h);
    const double d2 = scale * barrier.SecondDerivative(h);
    if (with_x) {
      approx->dfdx.noalias() += d1 * scratch->dhdx.row(r).transpose();
      wx.row(r) = d2 * scratch->dhdx.row(r);
    }
    if (with_u) {
      approx->dfdu.noalias() += d1 * scratch->dhdu.row(r).transpose();
      wu.row(r) = d2 * scratch->dhdu.row(r);
    }
  }
  if (with_x) approx->dfdxx.noalias() += scratch->dhdx.topRows(n).transpose() * wx.topRows(n);
  if (with_u) approx->dfduu.noalias() += scratch->dhdu.topRows(n).transpose() * wu.topRows(n);
  if (with_x && with_u) approx->dfdux.noalias() += scratch->dhdu.topRows(n).transpose() * wx.topRows(n);
}

}  // namespace surefoot::mpc
