#include "mpc/sqp/policy.h"

#include <algorithm>

namespace surefoot::mpc {

Policy::Policy(int num_nodes)
    : times_(static_cast<std::size_t>(num_nodes), 0.0),
      states_(static_cast<std::size_t>(num_nodes), StateVector::Zero()),
      inputs_(static_cast<std::size_t>(num_nodes), InputVector::Zero()) {}

void Policy::Locate(double t, int* i, double* a) const {
  const int n = num_nodes();
  if (t <= times_.front()) {
    *i = 0;
    *a = 0.0;
    return;
  }
  if (t >= times_.back()) {
    *i = n - 2;
    *a = 1.0;
    return;
  }
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  *i = static_cast<int>(it - times_.begin()) - 1;
  const double t0 = times_[static_cast<std::size_t>(*i)];
  const double t1 = times_[static_cast<std::size_t>(*i + 1)];
  *a = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
}

StateVector Policy::CalcState(double t) const {
  int i = 0;
  double a = 0.0;
  Locate(t, &i, &a);
  const auto s = static_cast<std::size_t>(i);
  return (1.0 - a) * states_[s] + a * states_[s + 1];
}

InputVector Policy::CalcInput(double t) const {
  int i = 0;
  double a = 0.0;
  Locate(t, &i, &a);
  const auto s = static_cast<std::size_t>(i);
  return (1.0 - a) * inputs_[s] + a * inputs_[s + 1];
}

}  // namespace surefoot::mpc
