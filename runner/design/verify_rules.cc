#include <railopt/runner/design/verify_rules.h>

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/poisson.hpp>

#include <railopt/core/format.h>
#include <railopt/optim/pareto.h>

namespace railopt::runner {
namespace {

bool PositiveFinite(const double* value) {
  return value != nullptr && std::isfinite(*value) && *value > 0.0;
}

void Fail(const std::string& rule, const std::string& reason, VerifiedDesign* d) {
  if (std::find(d->failures.begin(), d->failures.end(), rule) == d->failures.end())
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

// The probability of `count` or more contacts over `minutes` of track from a
// design whose rate is exactly `limit` (a Poisson count).
double ExcessProbability(double count, double limit, double minutes) {
  const double expected = limit * minutes;
  if (count <= 0.0) return 1.0;
  if (!(expected > 0.0)) return 0.0;
  const boost::math::poisson_distribution<double> at_limit(expected);
  return boost::math::cdf(boost::math::complement(at_limit, std::ceil(count) - 1.0));
}

// Contacts fail a design only on evidence that its rate exceeds the limit
// (docs/optimization.md, "Pass or fail"): the rate from the run's stroke
// moments (Rice) lies above the limit at the one-sided confidence
// 1 - kContactEvidenceLevel, or the counted contacts are more than a rate at
// the limit produces with that probability.
void JudgeContacts(const VerifyRules& rules, VerifiedDesign* d) {
  const double* contacts = d->verify.metrics.Find(TrackRecordKeys::kContacts);
  const double* estimate = d->verify.metrics.Find(TrackRecordKeys::kContactRateEstimate);
  const double* error = d->verify.metrics.Find(TrackRecordKeys::kContactRateEstimateError);
  if (estimate != nullptr) d->contact_rate_estimate_per_min = *estimate;
  if (error != nullptr) d->contact_rate_estimate_std_error_per_min = *error;
  if (contacts == nullptr || !(rules.minutes_per_realization > 0.0)) return;
  d->contact_rate_per_min = *contacts / rules.minutes_per_realization;
  const double limit = rules.max_contact_rate_per_min;
  if (!std::isfinite(limit)) return;
  const std::string against =
      " the limit " + ReportNumber(limit, 3) + " per min (" + rules.contact_limit_from + ")";
  const double total = *contacts * static_cast<double>(rules.realizations);
  const double p = ExcessProbability(total, limit, d->verified_duration_min);
  if (p < kContactEvidenceLevel) {
    Fail("contact-rate",
         "bump-stop contacts: " + ReportNumber(total, 4) + " over " +
             ReportNumber(d->verified_duration_min, 4) + " min of track (" +
             ReportNumber(d->contact_rate_per_min, 3) + " per min), more than a rate at" + against +
             " gives with probability " + ReportNumber(p, 2),
         d);
  }
  if (estimate == nullptr || error == nullptr || !std::isfinite(*error)) return;
  const double z = boost::math::quantile(boost::math::normal(), 1.0 - kContactEvidenceLevel);
  if (*estimate - z * *error > limit) {
    Fail("contact-rate",
         "bump-stop contact rate from the stroke moments: " + ReportNumber(*estimate, 3) + " +- " +
             ReportNumber(*error, 2) + " per min, above" + against + " at " +
             ReportNumber(100.0 * (1.0 - kContactEvidenceLevel), 3) + " % confidence",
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
  d->contact_rate_estimate_per_min = std::numeric_limits<double>::quiet_NaN();
  d->contact_rate_estimate_std_error_per_min = std::numeric_limits<double>::quiet_NaN();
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
