#include "tests/wbc/ipopt_qp.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace surefoot::wbc::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The QP as an Ipopt NLP: constraints g(x) = [A_eq; A_in] x with g_l = g_u = b_eq for the
// equalities and g_l = b_in, g_u = +inf for the inequalities; dense Jacobian and Hessian.
class QpNlp : public Ipopt::TNLP {
 public:
  explicit QpNlp(const QpProblem& problem)
      : problem_(problem),
        n_(static_cast<Index>(problem.H.rows())),
        m_eq_(static_cast<Index>(problem.A_eq.rows())),
        m_(static_cast<Index>(problem.A_eq.rows() + problem.A_in.rows())) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;
    nnz_h_lag = n_ * (n_ + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    for (Index i = 0; i < m; ++i) {
      if (i < m_eq_) {
        g_l[i] = g_u[i] = problem_.b_eq[i];
      } else {
        g_l[i] = problem_.b_in[i - m_eq_];
        g_u[i] = 2e19;
      }
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(problem_.H * xv) + problem_.g.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = problem_.H * xv + problem_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    for (Index i = 0; i < m_; ++i) g[i] = ConstraintRow(i).dot(xv);
    return true;
  }

  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    Index k = 0;
    for (Index i = 0; i < m_; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = ConstraintRow(i)[j];
        }
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = obj_factor * problem_.H(i, j);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    objective_ = obj_value;
  }

  const Eigen::VectorXd& x() const { return x_; }
  double objective() const { return objective_; }

 private:
  Eigen::VectorXd ConstraintRow(Index i) const {
    if (i < m_eq_) return problem_.A_eq.row(i).transpose();
    return problem_.A_in.row(i - m_eq_).transpose();
  }

  const QpProblem& problem_;
  Index n_;
  Index m_eq_;
  Index m_;
  Eigen::VectorXd x_;
  double objective_ = 0.0;
};

}  // namespace

IpoptQpResult SolveWithIpopt(const QpProblem& problem) {
  Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(problem);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  // By default Ipopt relaxes every bound by 1e-8 (relative), which moves the objective of a QP
  // with large multipliers by more than the comparison tolerance.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  IpoptQpResult result;
  if (app->Initialize() != Ipopt::Solve_Succeeded) return result;
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  result.solved = status == Ipopt::Solve_Succeeded;
  result.infeasible = status == Ipopt::Infeasible_Problem_Detected;
  result.x = nlp->x();
  result.objective = nlp->objective();
  return result;
}

}  // namespace surefoot::wbc::testing
