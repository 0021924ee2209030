// The text reports of a fit (IdentifySummary::BriefReport, FullReport).
#include "identify_internal.h"

namespace railopt::identify {

using internal::Number;

std::string IdentifySummary::BriefReport() const {
  std::ostringstream out;
  out << "identify: " << (converged ? "converged" : "NOT converged") << ", " << iterations
      << " iterations, " << model_evaluations << " model evaluations, final cost "
      << Number(final_cost, 6) << ", reduced chi-square " << Number(reduced_chi_square, 4) << "\n";
  for (const auto& p : parameters) {
    out << "  " << p.key << " = " << Number(p.value, 6) << " +- " << Number(p.std_error, 3) << "  ["
        << Number(p.interval_lower, 5) << ", " << Number(p.interval_upper, 5) << "]"
        << (p.at_bound ? "  (at bound)" : "") << "\n";
  }
  for (const auto& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

std::string IdentifySummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport();
  out << "termination: " << termination << "\n";
  out << "residuals: " << residuals << " (chi-square degrees of freedom "
      << Number(chi_square_dof, 5) << ": " << Number(effective_parameters, 4)
      << " effective parameters)"
      << ", initial cost " << Number(initial_cost, 6) << ", condition number "
      << Number(condition_number, 4) << ", wall time " << Number(wall_time_s, 3) << " s\n";
  out << "singular values (normalized Jacobian):";
  for (double s : singular_values) out << " " << Number(s, 4);
  out << "\n";
  if (correlation.size() > 0) {
    out << "correlation matrix:\n";
    for (Eigen::Index i = 0; i < correlation.rows(); ++i) {
      out << "  " << std::setw(28) << std::left << parameters[static_cast<size_t>(i)].key
          << std::right;
      for (Eigen::Index j = 0; j < correlation.cols(); ++j)
        out << std::setw(9) << Number(correlation(i, j), 3);
      out << "\n";
    }
  }
  for (size_t r = 0; r < channel_correlation.size(); ++r) {
    out << "run " << r << ": channel residual correlation " << Number(channel_correlation[r], 3)
        << "\n";
  }
  for (const auto& c : channels) {
    out << "  " << c.run << "/" << c.channel << " (" << c.output << "): residual rms "
        << Number(c.residual_rms, 4) << " over " << c.frequency_hz.size() << " bins\n";
  }
  out << ceres_full_report;
  return out.str();
}

}  // namespace railopt::identify
