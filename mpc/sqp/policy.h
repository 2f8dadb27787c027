#pragma once
/// @file
/// The MPC's output for the WBC: optimised state and input trajectories on the node times,
/// linearly interpolated in between (clamped outside the horizon).

#include <vector>

#include "mpc/ocp/types.h"

namespace surefoot::mpc {

/// A value, sized once (copy-assigning a policy of the same size does not allocate).
class Policy {
 public:
  Policy() = default;
  /// num_nodes >= 2 node times, states and inputs (the last input repeats the one before it).
  explicit Policy(int num_nodes);

  int num_nodes() const { return static_cast<int>(times_.size()); }
  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }
  /// State and input at time t (s, absolute); allocation-free.
  StateVector CalcState(double t) const;
  InputVector CalcInput(double t) const;

  std::vector<double>& times() { return times_; }
  const std::vector<double>& times() const { return times_; }
  std::vector<StateVector>& states() { return states_; }
  const std::vector<StateVector>& states() const { return states_; }
  std::vector<InputVector>& inputs() { return inputs_; }
  const std::vector<InputVector>& inputs() const { return inputs_; }

 private:
  // Index i and weight a of t between node i and i + 1.
  void Locate(double t, int* i, double* a) const;

  std::vector<double> times_;
  std::vector<StateVector> states_;
  std::vector<InputVector> inputs_;
};

}  // namespace surefoot::mpc
