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

// Patterns come from the union of this many random linearisations per kind of node: a
// structurally non-zero entry is exactly zero at a random point with probability zero.
constexpr int kPatternSamples = 2;
constexpr unsigned kPatternSeed = 20250417;
// Forward-difference step of the exact Hessian, relative to max(1, |z_j|): about the square root
// of the round-off of the analytic gradients, which is where the difference error is smallest.
constexpr double kHessianStep = 1e-7;
// The Hessian's pattern comes from differences with a larger step, so that curvature stands far
// above the round-off of structurally zero entries (about 1e-16 of the gradient's size).
constexpr double kPatternStep = 1e-3;
constexpr double kPatternThreshold = 1e-11;

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Entry (r, c) of the node-local Jacobian [d/dx | d/du] of a constraint block.
double BlockEntry(const ConstraintValues& c, int r, int col) {
  return col < kStateDim ? c.dhdx(r, col) : c.dhdu(r, col - kStateDim);
}

double HessianStep(double z) { return kHessianStep * std::max(1.0, std::abs(z)); }

}  // namespace

StrideTranscription::StrideTranscription(const OptimalControlProblem& problem,
                                         const InequalityTreatment& treatment,
                                         TranscriptionHessian hessian)
    : problem_(problem), treatment_(treatment), hessian_(hessian), rng_(kPatternSeed) {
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
  hess_rows_.clear();
  hess_cols_.clear();
  g_lower_.clear();
  g_upper_.clear();
  num_constraints_ = 0;
  for (int k = 0; k <= num_intervals; ++k) BuildNode(k);

  z_.assign(static_cast<std::size_t>(n), 0.0);
  GetInitialGuess(z_.data());
  g_.assign(static_cast<std::size_t>(num_constraints_), 0.0);
  gradient_.assign(static_cast<std::size_t>(n), 0.0);
  jac_values_.assign(jac_rows_.size(), 0.0);
  hess_values_.assign(hess_rows_.size(), 0.0);
  values_valid_ = false;
  derivatives_valid_ = false;
}

void StrideTranscription::SamplePoint(const NodeParams& p, bool terminal, StateVector* x,
                                      InputVector* u) {
  // Near the references: momentum, pose and joints within a few centimetres and radians, forces
  // within tens of newtons, joint rates within half a radian per second.
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < kStateDim; ++i) (*x)(i) = p.x_ref(i) + 0.05 * unit(rng_);
  for (int i = 0; i < kInputDim; ++i) {
    (*u)(i) = p.u_ref(i) + (i < idx::kJointVelocities ? 30.0 : 0.5) * unit(rng_);
  }
  if (terminal) u->setZero();
}

NodeParams StrideTranscription::RandomizedParams(const NodeParams& p) {
  // The same kind of node (flags kept) with generic continuous data, so that the patterns hold for
  // every node of the kind: an axis-aligned normal or region of one node would hide entries
  // that another node of the same kind needs.
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  NodeParams r = p;
  for (int i = 0; i < kStateDim; ++i) r.x_ref(i) += 0.05 * unit(rng_);
  for (int i = 0; i < kInputDim; ++i) r.u_ref(i) += unit(rng_);
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    r.p_WF_ref[l] += 0.05 * Vector3(unit(rng_), unit(rng_), unit(rng_));
    r.v_WF_ref[l] += 0.2 * Vector3(unit(rng_), unit(rng_), unit(rng_));
    r.normal_W[l] = Vector3(0.2 * unit(rng_), 0.2 * unit(rng_), 1.0).normalized();
    for (int i = 0; i < 4; ++i) {
      r.region[l].A.row(i) = Vector3(unit(rng_), unit(rng_), unit(rng_)).transpose();
      r.region[l].b(i) = unit(rng_);
    }
  }
  r.f_probe_W = 50.0 * Vector3(unit(rng_), unit(rng_), 1.0 + unit(rng_));
  return r;
}

bool StrideTranscription::TryAsBounds(int k, const TermUse& use) {
  const NodeParams& p = params(k);
  const int rows = use.term->CalcNumRows(p);
  if (rows == 0) return true;
  const bool terminal = k == num_intervals_;
  // Two points: the references and a random one. Each row must be s z_c + b at both.
  const StateVector x0 = p.x_ref;
  const InputVector u0 = terminal ? InputVector::Zero() : p.u_ref;
  problem_.model.CalcKinematics(x0, u0, true, &kin_);
  use.term->Calc(NodeContext{p, x0, u0, kin_}, true, &constraint_);
  std::array<int, ConstraintValues::kMaxRows> col{};
  std::array<double, ConstraintValues::kMaxRows> slope{}, offset{};
  for (int r = 0; r < rows; ++r) {
    const auto s = static_cast<std::size_t>(r);
    int nonzeros = 0;
    for (int c = 0; c < kN; ++c) {
      const double v = BlockEntry(constraint_, r, c);
      if (v != 0.0) {
        ++nonzeros;
        col[s] = c;
        slope[s] = v;
      }
    }
    if (nonzeros != 1) return false;
    const double z_c = col[s] < kStateDim ? x0(col[s]) : u0(col[s] - kStateDim);
    offset[s] = constraint_.value(r) - slope[s] * z_c;
  }
  StateVector x1;
  InputVector u1;
  SamplePoint(p, terminal, &x1, &u1);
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

void StrideTranscription::BuildNode(int k) {
  const bool terminal = k == num_intervals_;
  const NodeParams& p = params(k);
  Node& node = nodes_[static_cast<std::size_t>(k)];
  const double t = p.t;

  // The kind of node: its flags and what every term does here.
  std::vector<int> signature;
  signature.push_back(terminal ? 1 : 0);
  int contact_bits = 0, region_bits = 0;
  for (int l = 0; l < kNumFeet; ++l) {
    contact_bits |= p.contact[static_cast<std::size_t>(l)] ? (1 << l) : 0;
    region_bits |= p.has_region[static_cast<std::size_t>(l)] ? (1 << l) : 0;
  }
  signature.insert(signature.end(), {contact_bits, region_bits, p.support_polygon_excluded_leg,
                                     p.probing_force_leg});

  const auto& cost_list = terminal ? problem_.final_costs : problem_.costs;
  for (std::size_t i = 0; i < cost_list.size(); ++i) {
    const bool active = cost_list[i]->activity().IsActiveAt(t);
    if (active) node.costs.push_back(static_cast<int>(i));
    signature.push_back(active ? 1 : 0);
  }
  node.block_begin = static_cast<int>(blocks_.size());
  if (!terminal) {
    node.dyn_row = num_constraints_;
    num_constraints_ += kStateDim;
    g_lower_.insert(g_lower_.end(), kStateDim, 0.0);
    g_upper_.insert(g_upper_.end(), kStateDim, 0.0);
  }
  for (std::size_t i = 0; i < term_uses_.size(); ++i) {
    const TermUse& use = term_uses_[i];
    int code = 0;  // 0: absent, 1: soft, 2: bounds, 3 + rows: a general block
    const int rows = use.term->activity().IsActiveAt(t) ? use.term->CalcNumRows(p) : 0;
    const bool state_only = !use.term->depends_on_input();
    if (rows == 0) {
      code = 0;
    } else if (use.soft) {
      if (!terminal) {
        node.soft_terms.push_back(static_cast<int>(i));
        code = 1;
      }
    } else if (use.equality) {
      if (!terminal) code = 3 + rows;
    } else if ((k == 0 && state_only) || (terminal && !state_only)) {
      code = 0;  // hard state-only inequalities: not at the fixed x_0; the only ones at x_N
    } else if (use.bound_candidate && TryAsBounds(k, use)) {
      code = 2;
    } else {
      code = 3 + rows;
    }
    signature.push_back(code);
    if (code < 3) continue;
    blocks_.push_back(Block{static_cast<int>(i), num_constraints_, rows});
    num_constraints_ += rows;
    g_lower_.insert(g_lower_.end(), static_cast<std::size_t>(rows), 0.0);
    g_upper_.insert(g_upper_.end(), static_cast<std::size_t>(rows), use.equality ? 0.0 : kInfinity);
  }
  node.block_end = static_cast<int>(blocks_.size());
  node.kind = FindOrMakeKind(k, signature);
  const NodeKind& kind = kinds_[static_cast<std::size_t>(node.kind)];

  // Global entries in the order the evaluations write them.
  const int z_node = StateOffset(k);
  node.jac_begin = static_cast<int>(jac_rows_.size());
  if (!terminal) {
    for (int local : kind.dyn_local) {
      jac_rows_.push_back(node.dyn_row + local / kN);
      jac_cols_.push_back(z_node + local % kN);
    }
    for (int r = 0; r < kStateDim; ++r) {
      jac_rows_.push_back(node.dyn_row + r);
      jac_cols_.push_back(StateOffset(k + 1) + r);
    }
  }
  for (int bi = node.block_begin; bi < node.block_end; ++bi) {
    const Block& b = blocks_[static_cast<std::size_t>(bi)];
    for (int local : kind.block_local[static_cast<std::size_t>(bi - node.block_begin)]) {
      jac_rows_.push_back(b.row + local / kN);
      jac_cols_.push_back(z_node + local % kN);
    }
  }
  node.hess_begin = static_cast<int>(hess_rows_.size());
  for (int local : kind.hess_local) {
    hess_rows_.push_back(z_node + local / kN);
    hess_cols_.push_back(z_node + local % kN);
  }
}

int StrideTranscription::FindOrMakeKind(int k, const std::vector<int>& signature) {
  for (std::size_t i = 0; i < kinds_.size(); ++i) {
    if (kinds_[i].signature == signature) return static_cast<int>(i);
  }
  NodeKind kind;
  kind.signature = signature;
  MakePatterns(k, &kind);
  kinds_.push_back(std::move(kind));
  return static_cast<int>(kinds_.size() - 1);
}

void StrideTranscription::MakePatterns(int k, NodeKind* kind) {
  const bool terminal = k == num_intervals_;
  const Node& node = nodes_[static_cast<std::size_t>(k)];
  const int num_blocks = node.block_end - node.block_begin;
  const int n_local = terminal ? kStateDim : kN;
  const auto& cost_list = terminal ? problem_.final_costs : problem_.costs;

  Eigen::Matrix<bool, kStateDim, kN> dyn_mask;
  dyn_mask.setConstant(false);
  NodeMask gn_mask;
  gn_mask.setConstant(false);
  std::vector<BlockMask> block_masks(static_cast<std::size_t>(num_blocks));
  for (auto& m : block_masks) m.setConstant(false);
  NodeMask fd_mask;
  fd_mask.setConstant(false);
  std::vector<double> lambda(static_cast<std::size_t>(num_constraints_), 0.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  for (int sample = 0; sample < kPatternSamples; ++sample) {
    const NodeParams p = RandomizedParams(params(k));
    StateVector x;
    InputVector u;
    SamplePoint(params(k), terminal, &x, &u);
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
    gn_mask.topLeftCorner<kStateDim, kStateDim>() =
        gn_mask.topLeftCorner<kStateDim, kStateDim>().array() || (cost_approx_.dfdxx.array() != 0.0);
    gn_mask.bottomLeftCorner<kInputDim, kStateDim>() =
        gn_mask.bottomLeftCorner<kInputDim, kStateDim>().array() || (cost_approx_.dfdux.array() != 0.0);
    gn_mask.bottomRightCorner<kInputDim, kInputDim>() =
        gn_mask.bottomRightCorner<kInputDim, kInputDim>().array() || (cost_approx_.dfduu.array() != 0.0);
    for (int bi = 0; bi < num_blocks; ++bi) {
      const Block& b = blocks_[static_cast<std::size_t>(node.block_begin + bi)];
      term_uses_[static_cast<std::size_t>(b.term_use)].term->Calc(ctx, true, &constraint_);
      BlockMask& m = block_masks[static_cast<std::size_t>(bi)];
      for (int r = 0; r < b.rows; ++r) {
        for (int c = 0; c < n_local; ++c) m(r, c) = m(r, c) || BlockEntry(constraint_, r, c) != 0.0;
      }
    }
    if (hessian_ != TranscriptionHessian::kExact) continue;
    // The exact Hessian's pattern: differences of the Lagrangian's gradient, column by column,
    // with random multipliers.
    for (double& l : lambda) l = unit(rng_);
    const NodeGradient g0 = CalcNodeLagrangianGradient(k, p, x, u, 1.0, lambda.data());
    const double threshold = kPatternThreshold * (1.0 + g0.cwiseAbs().maxCoeff());
    for (int j = 0; j < n_local; ++j) {
      StateVector xp = x;
      InputVector up = u;
      const double step = kPatternStep * std::max(1.0, std::abs(j < kStateDim ? x(j) : u(j - kStateDim)));
      if (j < kStateDim) {
        xp(j) += step;
      } else {
        up(j - kStateDim) += step;
      }
      const NodeGradient diff = CalcNodeLagrangianGradient(k, p, xp, up, 1.0, lambda.data()) - g0;
      fd_mask.col(j) = fd_mask.col(j).array() || (diff.cwiseAbs().array() > threshold);
    }
  }
  for (int r = 0; r < kStateDim; ++r) {
    for (int c = 0; c < kN; ++c) {
      if (dyn_mask(r, c) || c == r) kind->dyn_local.push_back(r * kN + c);
    }
  }
  kind->block_local.resize(static_cast<std::size_t>(num_blocks));
  for (int bi = 0; bi < num_blocks; ++bi) {
    const Block& b = blocks_[static_cast<std::size_t>(node.block_begin + bi)];
    const BlockMask& m = block_masks[static_cast<std::size_t>(bi)];
    for (int r = 0; r < b.rows; ++r) {
      for (int c = 0; c < n_local; ++c) {
        if (m(r, c)) kind->block_local[static_cast<std::size_t>(bi)].push_back(r * kN + c);
      }
    }
  }
  if (hessian_ == TranscriptionHessian::kNone) return;
  NodeMask mask = hessian_ == TranscriptionHessian::kExact ? fd_mask : gn_mask;
  mask = mask.array() || mask.transpose().array();
  for (int r = 0; r < n_local; ++r) {
    for (int c = 0; c <= r; ++c) {
      if (mask(r, c)) kind->hess_local.push_back(r * kN + c);
    }
  }
  if (hessian_ != TranscriptionHessian::kExact) return;

  // Perturbations for the exact Hessian. Dense columns (coupled to more than half of the
  // variables, such as the base orientation) are perturbed one at a time; the others share an
  // evaluation when no sparse row couples two of them, their entries in dense rows coming from
  // the dense columns by symmetry.
  std::array<bool, kN> dense{};
  std::array<int, kN> group_of{};
  group_of.fill(-1);
  for (int j = 0; j < n_local; ++j) {
    dense[static_cast<std::size_t>(j)] = mask.col(j).head(n_local).count() > n_local / 2;
    if (dense[static_cast<std::size_t>(j)]) {
      group_of[static_cast<std::size_t>(j)] = static_cast<int>(kind->groups.size());
      kind->groups.push_back({j});
    }
  }
  const int first_sparse_group = static_cast<int>(kind->groups.size());
  for (int j = 0; j < n_local; ++j) {
    if (dense[static_cast<std::size_t>(j)]) continue;
    bool any_sparse_row = false;
    for (int r = 0; r < n_local; ++r) any_sparse_row = any_sparse_row || (mask(r, j) && !dense[static_cast<std::size_t>(r)]);
    if (!any_sparse_row) continue;  // all its entries come from dense columns
    int g = first_sparse_group;
    for (; g < static_cast<int>(kind->groups.size()); ++g) {
      bool clash = false;
      for (int other : kind->groups[static_cast<std::size_t>(g)]) {
        for (int r = 0; r < n_local && !clash; ++r) {
          clash = !dense[static_cast<std::size_t>(r)] && mask(r, j) && mask(r, other);
        }
        if (clash) break;
      }
      if (!clash) break;
    }
    if (g == static_cast<int>(kind->groups.size())) kind->groups.emplace_back();
    kind->groups[static_cast<std::size_t>(g)].push_back(j);
    group_of[static_cast<std::size_t>(j)] = g;
  }
  for (int local : kind->hess_local) {
    const int r = local / kN;
    const int c = local % kN;
    int source_col = c;
    int source_row = r;
    if (!dense[static_cast<std::size_t>(c)] && dense[static_cast<std::size_t>(r)]) {
      source_col = r;  // by symmetry, from the dense column
      source_row = c;
    }
    kind->fd_eval.push_back(group_of[static_cast<std::size_t>(source_col)]);
    kind->fd_row.push_back(source_row);
    kind->fd_col.push_back(source_col);
  }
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

std::string StrideTranscription::DescribeConstraint(int row) const {
  std::ostringstream msg;
  for (int k = 0; k <= num_intervals_; ++k) {
    const Node& node = nodes_[static_cast<std::size_t>(k)];
    const auto where = [&]() -> std::ostringstream& {
      msg << "node " << k << " (t = " << time(k) << " s) ";
      return msg;
    };
    if (node.dyn_row >= 0 && row >= node.dyn_row && row < node.dyn_row + kStateDim) {
      where() << "dynamics row " << row - node.dyn_row;
      return msg.str();
    }
    for (int bi = node.block_begin; bi < node.block_end; ++bi) {
      const Block& b = blocks_[static_cast<std::size_t>(bi)];
      if (row >= b.row && row < b.row + b.rows) {
        where() << term_uses_[static_cast<std::size_t>(b.term_use)].term->name() << " row " << row - b.row;
        return msg.str();
      }
    }
  }
  msg << "row " << row << " (not a row of this NLP)";
  return msg.str();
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

void StrideTranscription::CalcHessian(double obj_factor, const double* lambda, double* values) {
  if (hessian_ == TranscriptionHessian::kGaussNewton) {
    if (!derivatives_valid_) EvaluateDerivatives();
    for (std::size_t i = 0; i < hess_values_.size(); ++i) values[i] = obj_factor * hess_values_[i];
    return;
  }
  for (int k = 0; k <= num_intervals_; ++k) {
    const Node& node = nodes_[static_cast<std::size_t>(k)];
    const NodeKind& kind = kinds_[static_cast<std::size_t>(node.kind)];
    const NodeParams& p = params(k);
    const StateVector x = StateOf(z_.data(), k);
    const InputVector u = k < num_intervals_ ? InputOf(z_.data(), k) : InputVector::Zero();
    const NodeGradient g0 = CalcNodeLagrangianGradient(k, p, x, u, obj_factor, lambda);
    for (std::size_t g = 0; g < kind.groups.size(); ++g) {
      StateVector xp = x;
      InputVector up = u;
      for (int j : kind.groups[g]) {
        if (j < kStateDim) {
          xp(j) += HessianStep(x(j));
        } else {
          up(j - kStateDim) += HessianStep(u(j - kStateDim));
        }
      }
      fd_diff_.col(static_cast<Eigen::Index>(g)) =
          CalcNodeLagrangianGradient(k, p, xp, up, obj_factor, lambda) - g0;
    }
    for (std::size_t e = 0; e < kind.fd_eval.size(); ++e) {
      const int j = kind.fd_col[e];
      const double step = HessianStep(j < kStateDim ? x(j) : u(j - kStateDim));
      values[static_cast<std::size_t>(node.hess_begin) + e] = fd_diff_(kind.fd_row[e], kind.fd_eval[e]) / step;
    }
  }
}

StrideTranscription::NodeGradient StrideTranscription::CalcNodeLagrangianGradient(
    int k, const NodeParams& p, const StateVector& x, const InputVector& u, double obj_factor,
    const double* lambda) {
  const bool terminal = k == num_intervals_;
  const Node& node = nodes_[static_cast<std::size_t>(k)];
  problem_.model.CalcKinematics(x, u, true, &kin_);
  const NodeContext ctx{p, x, u, kin_};
  NodeGradient grad = NodeGradient::Zero();
  if (!terminal) {
    problem_.model.CalcFlowMapDerivatives(x, u, kin_, &dfdx_, &dfdu_);
    const Eigen::Map<const StateVector> l_dyn(lambda + node.dyn_row);
    grad.head<kStateDim>().noalias() += h_ * dfdx_.transpose() * l_dyn;
    grad.tail<kInputDim>().noalias() += h_ * dfdu_.transpose() * l_dyn;
  }
  const auto& cost_list = terminal ? problem_.final_costs : problem_.costs;
  const double scale = obj_factor * (terminal ? 1.0 : h_);
  if (scale != 0.0) {
    cost_approx_.SetZero();
    for (int c : node.costs) {
      const CostTerm& cost = *cost_list[static_cast<std::size_t>(c)];
      if (gradient_only_costs_) {
        cost.AddGradient(ctx, scale, &cost_approx_);
      } else {
        cost.AddQuadraticApproximation(ctx, scale, &cost_approx_);
      }
    }
    for (int s : node.soft_terms) {
      const TermUse& use = term_uses_[static_cast<std::size_t>(s)];
      use.term->AddBarrierApproximation(ctx, *use.barrier, scale, &constraint_, &cost_approx_);
    }
    grad.head<kStateDim>() += cost_approx_.dfdx;
    if (!terminal) grad.tail<kInputDim>() += cost_approx_.dfdu;
  }
  for (int bi = node.block_begin; bi < node.block_end; ++bi) {
    const Block& b = blocks_[static_cast<std::size_t>(bi)];
    term_uses_[static_cast<std::size_t>(b.term_use)].term->Calc(ctx, true, &constraint_);
    const Eigen::Map<const Eigen::VectorXd> l_b(lambda + b.row, b.rows);
    grad.head<kStateDim>().noalias() += constraint_.dhdx.topRows(b.rows).transpose() * l_b;
    if (!terminal) grad.tail<kInputDim>().noalias() += constraint_.dhdu.topRows(b.rows).transpose() * l_b;
  }
  return grad;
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
  const NodeKind& kind = kinds_[static_cast<std::size_t>(node.kind)];
  const NodeParams& p = params(k);
  const StateVector x = StateOf(z_.data(), k);
  const InputVector u = terminal ? InputVector::Zero() : InputOf(z_.data(), k);
  problem_.model.CalcKinematics(x, u, derivatives, &kin_);
  const NodeContext ctx{p, x, u, kin_};
  const double scale = terminal ? 1.0 : h_;
  std::size_t e = static_cast<std::size_t>(node.jac_begin);

  if (!terminal) {
    const StateVector f = problem_.model.CalcFlowMap(u, kin_);
    Eigen::Map<StateVector>(g_.data() + node.dyn_row) = x + h_ * f - StateOf(z_.data(), k + 1);
    if (derivatives) {
      problem_.model.CalcFlowMapDerivatives(x, u, kin_, &dfdx_, &dfdu_);
      for (int local : kind.dyn_local) {
        const int r = local / kN;
        const int c = local % kN;
        jac_values_[e++] = c < kStateDim ? h_ * dfdx_(r, c) + (r == c ? 1.0 : 0.0)
                                         : h_ * dfdu_(r, c - kStateDim);
      }
      for (int r = 0; r < kStateDim; ++r) jac_values_[e++] = -1.0;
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
    if (hessian_ == TranscriptionHessian::kGaussNewton) {
      std::size_t he = static_cast<std::size_t>(node.hess_begin);
      for (int local : kind.hess_local) {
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
        hess_values_[he++] = v;
      }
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
    for (int local : kind.block_local[static_cast<std::size_t>(bi - node.block_begin)]) {
      jac_values_[e++] = BlockEntry(constraint_, local / kN, local % kN);
    }
  }
}

}  // namespace surefoot::mpc
