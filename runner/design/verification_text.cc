// The text summary of a verification (the human report's part of it).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>

#include <railopt/core/format.h>
#include <railopt/runner/design/verification.h>
#include <railopt/runner/design/verify_rules.h>

namespace railopt::runner {
namespace {

// Up to this many designs, each is printed with every metric of both models;
// beyond, one line per design.
constexpr size_t kDesignsInFull = 4;

// Both models' metrics of one verified design, one row per metric: the search
// model's first, then those only the verify model reports.
void VerifiedDesignText(const VerifiedDesign& d, std::ostream& out) {
  out << "design " << d.role << ":";
  for (const auto& [key, value] : d.inputs) out << " " << key << " = " << ReportNumber(value, 6);
  out << "\n  " << (d.passed ? "passes" : "FAILS: " + d.failure_reason);
  if (d.verified_duration_min > 0.0) {
    out << " (" << ReportNumber(d.verified_duration_min, 4) << " min of track";
    if (std::isfinite(d.contact_rate_per_min))
      out << ", " << ReportNumber(d.contact_rate_per_min, 3) << " bump-stop contacts per min";
    if (std::isfinite(d.contact_rate_estimate_std_error_per_min))
      out << " counted, " << ReportNumber(d.contact_rate_estimate_per_min, 3) << " +- "
          << ReportNumber(d.contact_rate_estimate_std_error_per_min, 2) << " from the moments";
    out << ")";
  }
  out << (d.on_verified_front ? ", on the verified front" : "") << "\n";
  std::vector<std::string> names;
  for (const auto& [name, value] : d.search.items()) names.push_back(name);
  for (const auto& [name, value] : d.verify.metrics.items()) {
    if (d.search.Find(name) == nullptr) names.push_back(name);
  }
  size_t width = 6;
  for (const auto& name : names) width = std::max(width, name.size());
  const int w = static_cast<int>(width);
  out << "  " << std::left << std::setw(w) << "metric"
      << "  " << std::setw(14) << "search" << std::setw(14) << "verify" << std::setw(14)
      << "time figure"
      << "difference\n";
  for (const auto& name : names) {
    const double* search = d.search.Find(name);
    const double* verify = d.verify.metrics.Find(name);
    const double* time = d.time.Find(name);
    out << "  " << std::setw(w) << name << "  " << std::setw(14)
        << (search ? ReportNumber(*search, 6) : "-") << std::setw(14)
        << (verify ? ReportNumber(*verify, 6) : "-") << std::setw(14)
        << (time && d.paired ? ReportNumber(*time, 6) : "-");
    if (search && verify)
      out << ReportNumber(100.0 * RelativeDifference(*search, *verify), 3) << " %";
    out << "\n";
  }
}

// The rules the designs were judged by, and the verified front's size.
void RulesText(const Verification& v, std::ostream& out) {
  out << "  rules: " << (v.paired_seeds ? "paired seeds, " : "");
  if (v.duration_min > 0.0)
    out << v.realizations << " realizations for " << ReportNumber(v.duration_min, 4)
        << " min of track, ";
  out << "ride within " << ReportNumber(100.0 * v.ride_tolerance, 3) << " % of the claim";
  if (std::isfinite(v.max_contact_rate_per_min))
    out << ", at most " << ReportNumber(v.max_contact_rate_per_min, 3)
        << " bump-stop contacts per min (" << v.contact_limit_from << ")";
  out << "\n  " << v.passed << " of " << v.verified.size() << " designs pass";
  if (std::isfinite(v.verified_hypervolume))
    out << "; verified front's hypervolume " << ReportNumber(v.verified_hypervolume, 6);
  out << "\n";
}

void RefinementText(const Verification& v, std::ostream& out) {
  if (!v.refined) return;
  const Refinement& r = v.refinement;
  out << "  refinement: " << r.termination << " after "
      << (r.rounds.empty() ? 0 : r.rounds.back().round) << " of " << r.max_rounds << " rounds, "
      << ReportNumber(r.wall_time_s, 4) << " s\n";
  for (const auto& round : r.rounds) {
    out << "    round " << round.round << ": " << round.search_evaluations << " search, "
        << round.verify_evaluations << " verify evaluations (" << round.verify_replayed
        << " replayed), " << round.passed << " of " << round.designs
        << " pass, verified hypervolume " << ReportNumber(round.verified_hypervolume, 6);
    if (std::isfinite(round.relative_change))
      out << " (" << ReportNumber(100.0 * round.relative_change, 3) << " % change)";
    out << "\n";
  }
}

// One line per design: the verified front with its time-domain figures (and
// the claims), then the designs that fail with their reasons.
void CompactText(const Verification& v, std::ostream& out) {
  const std::vector<std::string>& shown = v.objectives.empty() ? v.ride_metrics : v.objectives;
  out << "  verified front (time-domain figure, claim), by its first figure:\n";
  std::vector<std::pair<std::vector<double>, const VerifiedDesign*>> front;
  for (const auto& d : v.verified) {
    if (d.on_verified_front) front.emplace_back(ObjectiveFigures(d, shown), &d);
  }
  std::stable_sort(front.begin(), front.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [figures, design] : front) {
    const VerifiedDesign& d = *design;
    out << "    " << d.role << ":";
    for (size_t k = 0; k < shown.size(); ++k) {
      out << " " << shown[k] << " " << ReportNumber(figures[k], 5) << " ("
          << ReportNumber(d.Claim(shown[k]), 5) << ")";
    }
    if (std::isfinite(d.contact_rate_per_min))
      out << ", " << ReportNumber(d.contact_rate_per_min, 3) << " contacts per min";
    out << "\n";
  }
  const long dominated = std::count_if(v.verified.begin(), v.verified.end(), [](const auto& d) {
    return d.passed && !d.on_verified_front;
  });
  if (dominated > 0) out << "  " << dominated << " more designs pass, dominated\n";
  if (v.passed == static_cast<long>(v.verified.size())) return;
  out << "  designs that fail:\n";
  for (const auto& d : v.verified) {
    if (!d.passed) out << "    " << d.role << ": " << d.failure_reason << "\n";
  }
}

}  // namespace

void WriteVerificationText(const Verification& v, std::ostream& out) {
  out << "verification: designs \"" << v.designs << "\" of model " << v.search_model << " on model "
      << v.verify_model << " (" << v.model_file << "): " << v.verified.size() << " designs, "
      << v.evaluated << " evaluated, " << v.replayed << " replayed, " << v.failed << " failed\n";
  if (!v.skipped_keys.empty()) {
    out << "  not applied to the verify model (no such key):";
    for (const auto& key : v.skipped_keys) out << " " << key;
    out << "\n";
  }
  if (!v.note.empty()) out << "  " << v.note << "\n";
  RulesText(v, out);
  RefinementText(v, out);
  if (v.verified.size() > kDesignsInFull) {
    CompactText(v, out);
    out << "  (every metric of each design: --json, or the report)\n";
    return;
  }
  for (const auto& d : v.verified) VerifiedDesignText(d, out);
}

}  // namespace railopt::runner
