#include "mpc/to/transcription.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::mpc {
namespace {

constexpr int kN = StrideTranscription::kNodeVariables;
using NodeMask = Eigen::Matrix<bool, kN, kN>;
using BlockMask = Eigen::Matrix<bool, ConstraintValues::kMaxRows, kN>;

// Patterns come from the union of this many random linearisations per node: a structurally
// non-zero entry is exactly zero at a random point with probability zero.
constexpr int kPatternSamples = 2;
constexpr unsigned kPatternSeed = 20250417;

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A point near the node's references: momentum, pose and joints within a few centimetres and
// radians, forces within tens of newtons, joint rates within half a radian per second.
void SamplePoint(const NodeParams& p, std::mt19937* rng, StateVector* x, InputVector* u) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < kStateDim; ++i) (*x)(i) = p.x_ref(i) + 0.05 * unit(*rng);
  for (int i = 0; i < kInputDim; ++i) {
    (*u)(i) = p.u_ref(i) + (i < idx::kJointVelocities ? 30.0 : 0.5) * unit(*rng);
  }
}

// Entry (r, c) of the node-local Jacobian [d/dx | d/du] of a constraint block.
double BlockEntry(const ConstraintValues& c, int r, int col) {
  return col < kStateDim ? c.dhdx(r, col) : c.dhdu(r, col - kStateDim);
}

}  // namespace

StrideTranscription::StrideTranscription(const OptimalControlProblem& problem,
                                         const InequalityTreatment& treatment)
    : problem_(problem), treatment_(treatment) {
  ClassifyTerms();
}

void StrideTranscription::ClassifyTerms() {
  for (const auto& e : problem_.equalities) {
    TermUse use;
    use.term = e.get();
    use.equality = true;
    term_uses_.push_back(use);
  }
  for (const auto& s : problem_.inequalities) {
    TermUse use;
    use.term = s.term.get();
    use.barrier = &s.barrier;
    use.soft = !treatment_.hard || Contains(treatment_.soft_names, s.term->name());
    use.bound_candidate = !use.soft;
    term_uses_.push_back(use);
  }
}

StateVector StrideTranscription::StateOf(const double* z, int k) {
  return Eigen::Map<const StateVector>(z + StateOffset(k));
}

InputVector StrideTranscription::InputOf(const double* z, int k) {
  return Eigen::Map<const InputVector>(z + InputOffset(k));
}

void StrideTranscription::Setup(double t0, const StateVector& x0, int num_intervals, double h) {
  std::ostringstream msg;
  if (num_intervals < 1) {
    msg << "StrideTranscription: " << num_intervals << " intervals, need >= 1";
  } else if (!std::isfinite(h) || !(h > 0.0)) {
    msg << "StrideTranscription: interval " << h << " s is out of range (allowed: > 0, finite)";
  } else if (!x0.allFinite() || !std::isfinite(t0)) {
    msg << "StrideTranscription: the initial time or state is not finite";
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());

  t0_ = t0;
  h_ = h;
  num_intervals_ = num_intervals;
  x0_ = x0;
  const int n = num_variables();
  const auto nodes = static_cast<std::size_t>(num_intervals + 1);
  params_.resize(nodes);
  for (int k = 0; k <= num_intervals; ++k) {
    problem_.plan.Sample(problem_.model, time(k), &params_[static_cast<std::size_t>(k)]);
  }
  z_lower_.assign(static_cast<std::size_t>(n), -kInfinity);
  z_upper_.assign(static_cast<std::size_t>(n), kInfinity);
  for (int i = 0; i < kStateDim; ++i) {
    z_lower_[static_cast<std::size_t>(i)] = x0(i);
    z_upper_[static_cast<std::size_t>(i)] = x0(i);
  }
  nodes_.assign(nodes, Node{});
  blocks_.clear();
  jac_rows_.clear();
  jac_cols_.clear();
  jac_local_.clear();
  hess_rows_.clear();
  hess_cols_.clear();
  hess_local_.clear();
  g_lower_.clear();
  g_upper_.clear();
  num_constraints_ = 0;
  std::mt19937 rng(kPatternSeed);
  for (int k = 0; k <= num_intervals; ++k) BuildNode(k, &rng);

  z_.assign(static_cast<std::size_t>(n), 0.0);
  GetInitialGuess(z_.data());
  g_.assign(static_cast<std::size_t>(num_constraints_), 0.0);
  gradient_.assign(static_cast<std::size_t>(n), 0.0);
  jac_values_.assign(jac_rows_.size(), 0.0);
  hess_values_.assign(hess_rows_.size(), 0.0);
  values_valid_ = false;
  derivatives_valid_ = false;
}

bool StrideTranscription::TryAsBounds(int k, const TermUse& use, std::mt19937* rng) {
  const NodeParams& p = params(k);
  const int rows = use.term->CalcNumRows(p);
  if (rows == 0) return true;
  const bool terminal = k == num_intervals_;
  // Two points: the references and a random one. Each row must be s z_c + b at both.
  StateVector x0 = p.x_ref;
  InputVector u0 = terminal ? InputVector::Zero() : p.u_ref;
  problem_.model.CalcKinematics(x0, u0, true, &kin_);
  use.term->Calc(NodeContext{p, x0, u0, kin_}, true, &constraint_);
  std::array<int, ConstraintValues::kMaxRows> col{};
  std::array<double, ConstraintValues::kMaxRows> slope{}, offset{};
  for (int r = 0; r < rows; ++r) {
    int nonzeros = 0;
    for (int c = 0; c < kN; ++c) {
      const double v = BlockEntry(constraint_, r, c);
      if (v != 0.0) {
        ++nonzeros;
        col[static_cast<std::size_t>(r)] = c;
        slope[static_cast<std::size_t>(r)] = v;
      }
    }
    if (nonzeros != 1) return false;
    const int c = col[static_cast<std::size_t>(r)];
    const double z_c = c < kStateDim ? x0(c) : u0(c - kStateDim);
    offset[static_cast<std::size_t>(r)] = constraint_.value(r) - slope[static_cast<std::size_t>(r)] * z_c;
  }
  StateVector x1;
  InputVector u1;
  SamplePoint(p, rng, &x1, &u1);
  if (terminal) u1.setZero();
  problem_.model.CalcKinematics(x1, u1, false, &kin_);
  use.term->Calc(NodeContext{p, x1, u1, kin_}, false, &constraint_);
  for (int r = 0; r < rows; ++r) {
    const auto s = static_cast<std::size_t>(r);
    const double z_c = col[s] < kStateDim ? x1(col[s]) : u1(col[s] - kStateDim);
    const double predicted = slope[s] * z_c + offset[s];
    if (std::abs(constraint_.value(r) - predicted) > 1e-9 * (1.0 + std::abs(predicted))) return false;
  }
  for (int r = 0; r < rows; ++r) {
    const auto s = static_cast<std::size_t>(r);
    if (k == 0 && col[s] < kStateDim) continue;  // x_0 is fixed
    const auto zi = static_cast<std::size_t>(StateOffset(k) + col[s]);
    const double bound = -offset[s] / slope[s];
    if (slope[s] > 0.0) {
      z_lower_[zi] = std::max(z_lower_[zi], bound);
    } else {
      z_upper_[zi] = std::min(z_upper_[zi], bound);
    }
  }
  return true;
}

void StrideTranscription::BuildNode(int k, std::mt19937* rng) {
  const bool terminal = k == num_intervals_;
  const NodeParams& p = params(k);
  Node& node = nodes_[static_cast<std::size_t>(k)];
  const double t = p.t;

  // Costs and soft barriers.
  const auto& cost_list = terminal ? problem_.final_costs : problem_.costs;
  for (std::size_t i = 0; i < cost_list.size(); ++i) {
    if (cost_list[i]->activity().IsActiveAt(t)) node.costs.push_back(static_cast<int>(i));
  }
  // General constraint blocks, soft terms and bounds.
  node.block_begin = static_cast<int>(blocks_.size());
  if (!terminal) {
    node.dyn_row = num_constraints_;
    num_constraints_ += kStateDim;
    g_lower_.insert(g_lower_.end(), kStateDim, 0.0);
    g_upper_.insert(g_upper_.end(), kStateDim, 0.0);
  }
  for (std::size_t i = 0; i < term_uses_.size(); ++i) {
    const TermUse& use = term_uses_[i];
    if (!use.term->activity().IsActiveAt(t)) continue;
    if (use.soft) {
      if (!terminal && use.term->CalcNumRows(p) > 0) node.soft_terms.push_back(static_cast<int>(i));
      continue;
    }
    if (use.equality && terminal) continue;
    const bool state_only = !use.term->depends_on_input();
    // Hard state-only inequalities: not at the fixed x_0; the only ones at x_N.
    if (!use.equality && ((k == 0 && state_only) || (terminal && !state_only))) continue;
    if (use.bound_candidate && TryAsBounds(k, use, rng)) continue;
    const int rows = use.term->CalcNumRows(p);
    if (rows == 0) continue;
    Block b;
    b.term_use = static_cast<int>(i);
    b.row = num_constraints_;
    b.rows = rows;
    blocks_.push_back(b);
    num_constraints_ += rows;
    g_lower_.insert(g_lower_.end(), static_cast<std::size_t>(rows), 0.0);
    g_upper_.insert(g_upper_.end(), static_cast<std::size_t>(rows), use.equality ? 0.0 : kInfinity);
  }
  node.block_end = static_cast<int>(blocks_.size());

  // Patterns: the union of non-zeros over random linearisations.
  Eigen::Matrix<bool, kStateDim, kN> dyn_mask;
  dyn_mask.setConstant(false);
  NodeMask hess_mask;
  hess_mask.setConstant(false);
  std::vector<BlockMask> block_masks(static_cast<std::size_t>(node.block_end - node.block_begin));
  for (auto& m : block_masks) m.setConstant(false);
  for (int sample = 0; sample < kPatternSamples; ++sample) {
    StateVector x;
    InputVector u;
    SamplePoint(p, rng, &x, &u);
    if (terminal) u.setZero();
    problem_.model.CalcKinematics(x, u, true, &kin_);
    const NodeContext ctx{p, x, u, kin_};
    if (!terminal) {
      problem_.model.CalcFlowMapDerivatives(x, u, kin_, &dfdx_, &dfdu_);
      dyn_mask.leftCols<kStateDim>() = dyn_mask.leftCols<kStateDim>().array() || (dfdx_.array() != 0.0);
      dyn_mask.rightCols<kInputDim>() = dyn_mask.rightCols<kInputDim>().array() || (dfdu_.array() != 0.0);
    }
    cost_approx_.SetZero();
    for (int c : node.costs) {
      cost_list[static_cast<std::size_t>(c)]->AddQuadraticApproximation(ctx, 1.0, &cost_approx_);
    }
    for (int s : node.soft_terms) {
      const TermUse& use = term_uses_[static_cast<std::size_t>(s)];
      use.term->AddBarrierApproximation(ctx, *use.barrier, 1.0, &constraint_, &cost_approx_);
    }
    hess_mask.topLeftCorner<kStateDim, kStateDim>() =
        hess_mask.topLeftCorner<kStateDim, kStateDim>().array() || (cost_approx_.dfdxx.array() != 0.0);
    hess_mask.bottomLeftCorner<kInputDim, kStateDim>() =
        hess_mask.bottomLeftCorner<kInputDim, kStateDim>().array() || (cost_approx_.dfdux.array() != 0.0);
    hess_mask.bottomRightCorner<kInputDim, kInputDim>() =
        hess_mask.bottomRightCorner<kInputDim, kInputDim>().array() || (cost_approx_.dfduu.array() != 0.0);
    for (int bi = node.block_begin; bi < node.block_end; ++bi) {
      const Block& b = blocks_[static_cast<std::size_t>(bi)];
      term_uses_[static_cast<std::size_t>(b.term_use)].term->Calc(ctx, true, &constraint_);
      BlockMask& m = block_masks[static_cast<std::size_t>(bi - node.block_begin)];
      for (int r = 0; r < b.rows; ++r) {
        for (int c = 0; c < kN; ++c) m(r, c) = m(r, c) || BlockEntry(constraint_, r, c) != 0.0;
      }
    }
  }
  const int z_node = StateOffset(k);
  const int n_local = terminal ? kStateDim : kN;
  node.dyn_entry_begin = static_cast<int>(jac_rows_.size());
  if (!terminal) {
    for (int r = 0; r < kStateDim; ++r) {
      for (int c = 0; c < kN; ++c) {
        if (!(dyn_mask(r, c) || c == r)) continue;
        jac_rows_.push_back(node.dyn_row + r);
        jac_cols_.push_back(z_node + c);
        jac_local_.push_back(r * kN + c);
      }
    }
    for (int r = 0; r < kStateDim; ++r) {
      jac_rows_.push_back(node.dyn_row + r);
      jac_cols_.push_back(StateOffset(k + 1) + r);
      jac_local_.push_back(-1);
    }
  }
  node.dyn_entry_end = static_cast<int>(jac_rows_.size());
  for (int bi = node.block_begin; bi < node.block_end; ++bi) {
    Block& b = blocks_[static_cast<std::size_t>(bi)];
    const BlockMask& m = block_masks[static_cast<std::size_t>(bi - node.block_begin)];
    b.entry_begin = static_cast<int>(jac_rows_.size());
    for (int r = 0; r < b.rows; ++r) {
      for (int c = 0; c < n_local; ++c) {
        if (!m(r, c)) continue;
        jac_rows_.push_back(b.row + r);
        jac_cols_.push_back(z_node + c);
        jac_local_.push_back(r * kN + c);
      }
    }
    b.entry_end = static_cast<int>(jac_rows_.size());
  }
  node.hess_entry_begin = static_cast<int>(hess_rows_.size());
  for (int r = 0; r < n_local; ++r) {
    for (int c = 0; c <= r; ++c) {
      if (!(hess_mask(r, c) || hess_mask(c, r))) continue;
      hess_rows_.push_back(z_node + r);
      hess_cols_.push_back(z_node + c);
      hess_local_.push_back(r * kN + c);
    }
  }
  node.hess_entry_end = static_cast<int>(hess_rows_.size());
}

void StrideTranscription::GetBounds(double* z_lower, double* z_upper, double* g_lower,
                                    double* g_upper) const {
  std::copy(z_lower_.begin(), z_lower_.end(), z_lower);
  std::copy(z_upper_.begin(), z_upper_.end(), z_upper);
  std::copy(g_lower_.begin(), g_lower_.end(), g_lower);
  std::copy(g_upper_.begin(), g_upper_.end(), g_upper);
}

void StrideTranscription::GetInitialGuess(double* z) const {
  for (int k = 0; k <= num_intervals_; ++k) {
    const NodeParams& p = params(k);
    Eigen::Map<StateVector>(z + StateOffset(k)) = k == 0 ? x0_ : p.x_ref;
    if (k < num_intervals_) Eigen::Map<InputVector>(z + InputOffset(k)) = p.u_ref;
  }
}

void StrideTranscription::GetJacobianStructure(int* rows, int* cols) const {
  std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
  std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
}

void StrideTranscription::GetHessianStructure(int* rows, int* cols) const {
  std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
  std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
}

void StrideTranscription::SetPoint(const double* z) {
  std::copy(z, z + num_variables(), z_.begin());
  values_valid_ = false;
  derivatives_valid_ = false;
}

double StrideTranscription::CalcCost() {
  if (!values_valid_) EvaluateValues();
  return cost_;
}

void StrideTranscription::CalcCostGradient(double* gradient) {
  if (!derivatives_valid_) EvaluateDerivatives();
  std::copy(gradient_.begin(), gradient_.end(), gradient);
}

void StrideTranscription::CalcConstraints(double* g) {
  if (!values_valid_) EvaluateValues();
  std::copy(g_.begin(), g_.end(), g);
}

void StrideTranscription::CalcConstraintJacobian(double* values) {
  if (!derivatives_valid_) EvaluateDerivatives();
  std::copy(jac_values_.begin(), jac_values_.end(), values);
}

void StrideTranscription::CalcHessian(double obj_factor, double* values) {
  if (!derivatives_valid_) EvaluateDerivatives();
  for (std::size_t i = 0; i < hess_values_.size(); ++i) values[i] = obj_factor * hess_values_[i];
}

void StrideTranscription::EvaluateValues() {
  cost_ = 0.0;
  for (int k = 0; k <= num_intervals_; ++k) LinearizeNode(k, false);
  values_valid_ = true;
}

void StrideTranscription::EvaluateDerivatives() {
  cost_ = 0.0;
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
  for (int k = 0; k <= num_intervals_; ++k) LinearizeNode(k, true);
  values_valid_ = true;
  derivatives_valid_ = true;
}

void StrideTranscription::LinearizeNode(int k, bool derivatives) {
  const bool terminal = k == num_intervals_;
  const Node& node = nodes_[static_cast<std::size_t>(k)];
  const NodeParams& p = params(k);
  const StateVector x = StateOf(z_.data(), k);
  const InputVector u = terminal ? InputVector::Zero() : InputOf(z_.data(), k);
  problem_.model.CalcKinematics(x, u, derivatives, &kin_);
  const NodeContext ctx{p, x, u, kin_};
  const double scale = terminal ? 1.0 : h_;

  if (!terminal) {
    const StateVector f = problem_.model.CalcFlowMap(u, kin_);
    Eigen::Map<StateVector>(g_.data() + node.dyn_row) = x + h_ * f - StateOf(z_.data(), k + 1);
    if (derivatives) {
      problem_.model.CalcFlowMapDerivatives(x, u, kin_, &dfdx_, &dfdu_);
      for (int e = node.dyn_entry_begin; e < node.dyn_entry_end; ++e) {
        const int local = jac_local_[static_cast<std::size_t>(e)];
        double v = -1.0;
        if (local >= 0) {
          const int r = local / kN;
          const int c = local % kN;
          v = c < kStateDim ? h_ * dfdx_(r, c) + (r == c ? 1.0 : 0.0) : h_ * dfdu_(r, c - kStateDim);
        }
        jac_values_[static_cast<std::size_t>(e)] = v;
      }
    }
  }

  const auto& cost_list = terminal ? problem_.final_costs : problem_.costs;
  if (derivatives) {
    cost_approx_.SetZero();
    for (int c : node.costs) {
      cost_list[static_cast<std::size_t>(c)]->AddQuadraticApproximation(ctx, scale, &cost_approx_);
    }
    for (int s : node.soft_terms) {
      const TermUse& use = term_uses_[static_cast<std::size_t>(s)];
      use.term->AddBarrierApproximation(ctx, *use.barrier, scale, &constraint_, &cost_approx_);
    }
    cost_ += cost_approx_.value;
    Eigen::Map<StateVector>(gradient_.data() + StateOffset(k)) = cost_approx_.dfdx;
    if (!terminal) Eigen::Map<InputVector>(gradient_.data() + InputOffset(k)) = cost_approx_.dfdu;
    for (int e = node.hess_entry_begin; e < node.hess_entry_end; ++e) {
      const int local = hess_local_[static_cast<std::size_t>(e)];
      const int r = local / kN;
      const int c = local % kN;
      double v = 0.0;
      if (r < kStateDim) {
        v = cost_approx_.dfdxx(r, c);
      } else if (c < kStateDim) {
        v = cost_approx_.dfdux(r - kStateDim, c);
      } else {
        v = cost_approx_.dfduu(r - kStateDim, c - kStateDim);
      }
      hess_values_[static_cast<std::size_t>(e)] = v;
    }
  } else {
    double v = 0.0;
    for (int c : node.costs) v += cost_list[static_cast<std::size_t>(c)]->CalcValue(ctx);
    v *= scale;
    for (int s : node.soft_terms) {
      const TermUse& use = term_uses_[static_cast<std::size_t>(s)];
      v += use.term->CalcBarrierValue(ctx, *use.barrier, scale, &constraint_);
    }
    cost_ += v;
  }

  for (int bi = node.block_begin; bi < node.block_end; ++bi) {
    const Block& b = blocks_[static_cast<std::size_t>(bi)];
    term_uses_[static_cast<std::size_t>(b.term_use)].term->Calc(ctx, derivatives, &constraint_);
    Eigen::Map<Eigen::VectorXd>(g_.data() + b.row, b.rows) = constraint_.value.head(b.rows);
    if (!derivatives) continue;
    for (int e = b.entry_begin; e < b.entry_end; ++e) {
      const int local = jac_local_[static_cast<std::size_t>(e)];
      jac_values_[static_cast<std::size_t>(e)] = BlockEntry(constraint_, local / kN, local % kN);
    }
  }
}

}  // namespace surefoot::mpc
