#include "ipopt_run.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <limits>

#include <railopt/optim/run_context.h>

namespace railopt::optim {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// min f(z) s.t. g(z) <= 0, 0 <= z <= 1. Failed evaluations return false, which
// makes Ipopt cut its step back: a failed point is avoided, not fatal. Once the
// run is stopped every evaluation returns false without evaluating, and the
// next intermediate callback ends the run.
class UnitBoxNlp final : public Ipopt::TNLP {
 public:
  UnitBoxNlp(RunContext* context, std::vector<double> z0, size_t inequalities, size_t equalities)
      : context_(context),
        z0_(std::move(z0)),
        m_(inequalities + equalities),
        m_ineq_(inequalities) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(z0_.size());
    m = static_cast<Index>(m_);
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0.0;
      x_u[i] = 1.0;
    }
    for (Index i = 0; i < m; ++i) {
      const bool equality = static_cast<size_t>(i) >= m_ineq_;
      g_l[i] = equality ? 0.0 : -1.0e19;  // -1e19 is Ipopt's "minus infinity"
      g_u[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = z0_[static_cast<size_t>(i)];
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const auto& f = context_->Evaluate(std::vector<double>(x, x + n));
    if (!f.ok()) return false;
    obj_value = f.objective;
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const std::vector<double> z(x, x + n);
    if (!context_->Evaluate(z).ok()) return false;
    std::vector<double> exact;
    if (context_->ExactGradient(z, &exact, nullptr)) {
      for (Index i = 0; i < n; ++i) grad_f[i] = exact[static_cast<size_t>(i)];
      return true;
    }
    const auto gradient = context_->ObjectiveGradient(z, [](const FitnessResult& r) {
      return r.ok() ? r.objective : std::numeric_limits<double>::quiet_NaN();
    });
    if (context_->stopped()) return false;  // the stencil was cut short
    for (Index i = 0; i < n; ++i) {
      grad_f[i] = gradient[static_cast<size_t>(i)];
      if (!std::isfinite(grad_f[i])) return false;
    }
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const auto& f = context_->Evaluate(std::vector<double>(x, x + n));
    if (!f.ok()) return false;
    for (Index i = 0; i < m; ++i) g[i] = Row(f, static_cast<size_t>(i));
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) {
          i_row[k] = i;
          j_col[k] = j;
        }
      }
      return true;
    }
    const std::vector<double> z(x, x + n);
    if (!context_->Evaluate(z).ok()) return false;
    auto jacobian = context_->ConstraintJacobian(z);
    for (auto& row : context_->EqualityJacobian(z)) jacobian.push_back(std::move(row));
    if (context_->stopped()) return false;
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        values[k] = jacobian[static_cast<size_t>(i)][static_cast<size_t>(j)];
        if (std::abs(values[k]) >= 0.5 * kFailedConstraint) return false;
      }
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // false stops Ipopt (User_Requested_Stop): the budget is spent, or the
    // problem asks the run to stop.
    return !context_->BudgetExhausted() && !context_->StopRequested();
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}

 private:
  double Row(const FitnessResult& f, size_t i) const {
    return i < m_ineq_ ? f.constraints[i] : f.equalities[i - m_ineq_];
  }

  RunContext* context_;
  std::vector<double> z0_;
  size_t m_;
  size_t m_ineq_;
};

RunTermination IpoptTermination(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return RunTermination::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level:
      return RunTermination::kFtolReached;
    case Ipopt::Infeasible_Problem_Detected:
      return RunTermination::kInfeasibleProblem;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return RunTermination::kXtolReached;
    case Ipopt::User_Requested_Stop:
    case Ipopt::Maximum_Iterations_Exceeded:
      return RunTermination::kBudgetExhausted;
    case Ipopt::Restoration_Failed:
      return RunTermination::kRestorationFailed;
    case Ipopt::Error_In_Step_Computation:
      return RunTermination::kStepComputationError;
    case Ipopt::Invalid_Number_Detected:
      return RunTermination::kInvalidNumber;
    default:
      return RunTermination::kFailure;
  }
}

}  // namespace

StartSummary RunIpopt(const Problem& instance, const std::vector<double>& lower,
                      const std::vector<double>& upper, const std::vector<double>& z0, int budget,
                      const OptimizerOptions& options, int start_index,
                      const BatchEvaluator* batch) {
  RunContext context(instance, lower, upper, budget, options, batch);
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new UnitBoxNlp(&context, z0, instance.constraint_count(),
                                                    instance.equality_constraint_count());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", std::max(1e-8, options.ftol_rel));
  app->Options()->SetNumericValue("constr_viol_tol", std::max(1e-10, options.constraint_tolerance));
  app->Options()->SetIntegerValue("max_iter", std::max(10, budget));
  StartSummary summary;
  summary.index = start_index;
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (context.StopRequested()) {
    summary.termination = RunTermination::kStopped;  // not started
  } else if (status == Ipopt::Solve_Succeeded) {
    status = app->OptimizeTNLP(nlp);
    // However Ipopt reacted to the skipped points, the stop request ended the run.
    summary.termination = context.stopped() ? RunTermination::kStopped : IpoptTermination(status);
  } else {
    summary.termination = RunTermination::kInitializationFailed;
  }
  summary.initial_x = context.ToProblem(z0);
  summary.best_x = context.ToProblem(context.best_z().empty() ? z0 : context.best_z());
  summary.best = context.best();
  summary.evaluations = context.evaluations();
  summary.failed_evaluations = context.failed_evaluations();
  return summary;
}

}  // namespace railopt::optim
