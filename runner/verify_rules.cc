#include <railopt/runner/verify_rules.h>

#include <cmath>

#include <railopt/core/format.h>
#include <railopt/optim/pareto.h>

namespace railopt::runner {
namespace {

bool PositiveFinite(const double* value) {
  return value != nullptr && std::isfinite(*value) && *value > 0.0;
}

void Fail(const std::string& rule, const std::string& reason, VerifiedDesign* d) {
  d->failures.push_back(rule);
  d->failure_reason += (d->failure_reason.empty() ? "" : "; ") + reason;
}

// The evaluations a design's figures come from; false (with the failure set)
// when one of them failed.
bool EvaluationsSucceeded(const VerifyRules& rules, VerifiedDesign* d) {
  if (!d->evaluated) {
    Fail("not-evaluated", "not evaluated: the study stopped first", d);
    return false;
  }
  if (!d->verify.ok()) {
    Fail("evaluation",
         "failed on " + rules.verify_model + " (" + ToString(d->verify.status) +
             "): " + d->verify.reason,
         d);
    return false;
  }
  if (!rules.paired_seeds) return true;
  if (!d->paired_verify.ok() || !d->paired_search.ok()) {
    const Evaluation& failed = d->paired_verify.ok() ? d->paired_search : d->paired_verify;
    Fail("evaluation",
         std::string("the paired reference run on the ") +
             (d->paired_verify.ok() ? "search" : "verify") + " model failed (" +
             ToString(failed.status) + "): " + failed.reason,
         d);
    return false;
  }
  return true;
}

void JudgeContacts(const VerifyRules& rules, VerifiedDesign* d) {
  const double* contacts = d->verify.metrics.Find(TrackRecordKeys::kContacts);
  if (contacts == nullptr || !(rules.minutes_per_realization > 0.0)) return;
  d->contact_rate_per_min = *contacts / rules.minutes_per_realization;
  if (!std::isfinite(rules.max_contact_rate_per_min)) return;
  if (!(d->contact_rate_per_min <= rules.max_contact_rate_per_min)) {
    const double total = *contacts * static_cast<double>(rules.realizations);
    Fail("contact-rate",
         "bump-stop contacts: " + ReportNumber(d->contact_rate_per_min, 3) + " per min (" +
             ReportNumber(total, 4) + " over " + ReportNumber(d->verified_duration_min, 4) +
             " min of track), above the limit " + ReportNumber(rules.max_contact_rate_per_min, 3) +
             " per min (" + rules.contact_limit_from + ")",
         d);
  }
}

void JudgeRide(const VerifyRules& rules, VerifiedDesign* d) {
  for (const auto& metric : rules.ride_metrics) {
    const double claim = d->Claim(metric);
    const double* time = d->time.Find(metric);
    if (time == nullptr || !std::isfinite(*time) || !std::isfinite(claim)) {
      Fail("ride", "ride: " + metric + " not reported by both models", d);
      continue;
    }
    if (*time <= (1.0 + rules.ride_tolerance) * claim) continue;
    Fail("ride",
         "ride: " + metric + " " + ReportNumber(*time, 4) + " in the time domain" +
             (rules.paired_seeds ? " (paired seeds)" : "") + " is " +
             ReportNumber(100.0 * (*time / claim - 1.0), 3) + " % above the search's claim " +
             ReportNumber(claim, 4) + " (tolerance " +
             ReportNumber(100.0 * rules.ride_tolerance, 3) + " %)",
         d);
  }
}

}  // namespace

Metrics TimeFigures(const VerifiedDesign& d) {
  Metrics time;
  for (const auto& [name, value] : d.verify.metrics.items()) {
    double figure = value;
    if (d.paired) {
      const double* ideal_time = d.paired_verify.metrics.Find(name);
      const double* ideal_search = d.paired_search.metrics.Find(name);
      if (PositiveFinite(ideal_time) && PositiveFinite(ideal_search) && std::isfinite(value))
        figure = *ideal_search * (value / *ideal_time);
    }
    time.Add(name, figure);
  }
  return time;
}

void Judge(const VerifyRules& rules, VerifiedDesign* d) {
  d->passed = false;
  d->failure_reason.clear();
  d->failures.clear();
  d->time = Metrics();
  d->contact_rate_per_min = std::numeric_limits<double>::quiet_NaN();
  d->verified_duration_min =
      rules.minutes_per_realization * static_cast<double>(rules.realizations);
  if (!EvaluationsSucceeded(rules, d)) return;
  d->time = TimeFigures(*d);
  JudgeContacts(rules, d);
  JudgeRide(rules, d);
  d->passed = d->failures.empty();
}

std::vector<double> ObjectiveFigures(const VerifiedDesign& d,
                                     const std::vector<std::string>& objectives) {
  std::vector<double> figures;
  for (const auto& metric : objectives) {
    const double* time = d.time.Find(metric);
    figures.push_back(time != nullptr && std::isfinite(*time) ? *time : d.Claim(metric));
  }
  return figures;
}

double MarkVerifiedFront(const std::vector<std::string>& objectives,
                         const std::vector<double>& reference,
                         std::vector<VerifiedDesign>* designs) {
  std::vector<std::vector<double>> figures;
  for (const auto& d : *designs) figures.push_back(ObjectiveFigures(d, objectives));
  std::vector<std::vector<double>> front;
  for (size_t i = 0; i < designs->size(); ++i) {
    VerifiedDesign& d = (*designs)[i];
    d.on_verified_front = d.passed;
    for (size_t j = 0; j < designs->size() && d.on_verified_front && !objectives.empty(); ++j) {
      if ((*designs)[j].passed && optim::Dominates(figures[j], figures[i]))
        d.on_verified_front = false;
    }
    if (d.on_verified_front) front.push_back(figures[i]);
  }
  if (reference.empty()) return std::numeric_limits<double>::quiet_NaN();
  return front.empty() ? 0.0 : optim::Hypervolume(front, reference);
}

}  // namespace railopt::runner
