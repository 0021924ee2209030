// The solve of a fit: Ceres' Levenberg-Marquardt within the bounds, and the
// Jacobian at the solution for the covariance and the diagnostics.
#include "identify_internal.h"

namespace railopt::identify::internal {
namespace {

Eigen::MatrixXd DenseJacobian(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[static_cast<size_t>(r)]; i < crs.rows[static_cast<size_t>(r) + 1]; ++i) {
      j(r, crs.cols[static_cast<size_t>(i)]) = crs.values[static_cast<size_t>(i)];
    }
  }
  return j;
}

}  // namespace

void Solve(const IdentifyOptions& options, ceres::Problem* problem, IdentifySummary* summary) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.num_threads = options.threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver, problem, &ceres_summary);

  summary->initial_cost = ceres_summary.initial_cost;
  summary->final_cost = ceres_summary.final_cost;
  summary->iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary->converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary->termination =
      std::string(ceres::TerminationTypeToString(ceres_summary.termination_type)) + ": " +
      ceres_summary.message;
  summary->ceres_full_report = ceres_summary.FullReport();
  if (!ceres_summary.IsSolutionUsable()) {
    summary->warnings.push_back("Ceres did not return a usable solution: " + summary->termination);
  } else if (!summary->converged) {
    summary->warnings.push_back("the fit did not converge: " + summary->termination);
  }
}

Eigen::MatrixXd JacobianAtSolution(const std::vector<ceres::ResidualBlockId>& blocks,
                                   ceres::Problem* problem, IdentifySummary* summary) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.residual_blocks = blocks;
  double cost_at_solution = 0.0;
  std::vector<double> residual_values;
  ceres::CRSMatrix crs;
  const bool evaluated =
      problem->Evaluate(evaluate, &cost_at_solution, &residual_values, nullptr, &crs);
  summary->residuals = static_cast<int>(residual_values.size());
  return evaluated ? DenseJacobian(crs) : Eigen::MatrixXd();
}

}  // namespace railopt::identify::internal
