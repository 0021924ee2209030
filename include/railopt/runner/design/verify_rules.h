// The rules by which a verified design passes or fails (docs/optimization.md,
// "Pass or fail"), and the verified front of the designs that pass. Pure
// functions of a VerifiedDesign and the rules, so that a resumed study judges
// its replayed designs exactly as the first run did.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <railopt/runner/design/verification.h>

namespace railopt::runner {

// The names by which [verify] knows a time-domain verify model's track record
// (model vehicle-time, docs/vehicle-time.md): the keys verify.duration_min
// sets and reads, and the metric of bump-stop contacts. Kept here, once.
struct TrackRecordKeys {
  static constexpr const char* kRealizations = "track.realizations";
  static constexpr const char* kDuration = "sim.duration";       // s per realization
  static constexpr const char* kWarmup = "sim.warmup";           // s discarded of each
  static constexpr const char* kContacts = "bumpstop_contacts";  // per realization, both trucks
  // Rice's rate on the record's own stroke moments, and its standard error.
  static constexpr const char* kContactRateEstimate = "bumpstop_contact_rate_per_min";
  static constexpr const char* kContactRateEstimateError =
      "bumpstop_contact_rate_per_min.std_error";
  // The frequency-domain metric whose [[constraints]] max is the default limit.
  static constexpr const char* kContactRateMetric = "bumpstop_contact_rate_per_min";
};

// The evidence on which contacts fail a design: a one-sided test at 5 %
// (docs/optimization.md, "Pass or fail").
constexpr double kContactEvidenceLevel = 0.05;

struct VerifyRules {
  bool paired_seeds = false;
  double ride_tolerance = 0.05;
  std::vector<std::string> ride_metrics;
  double max_contact_rate_per_min = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  std::string contact_limit_from;
  double minutes_per_realization = 0.0;  // of statistics (0: the verify model has no record)
  long realizations = 0;
  std::string verify_model;  // for the reasons
};

// The time-domain figure of each metric the verify model reports: with paired
// seeds, m_time = m_search,ideal * m_verify / m_verify,ideal wherever the two
// reference runs report m positive and finite (the track's realization noise
// cancels in the ratio, and the frequency model's band is the claim's), else
// the verify model's own value.
Metrics TimeFigures(const VerifiedDesign& d);

// Sets d->time, contact_rate_per_min, verified_duration_min, passed,
// failure_reason and failures by the rules: the verify evaluation (and its
// paired runs) succeeded; the bump-stop contact rate is not shown above the
// limit (neither by the counted contacts nor by the moments' rate); each
// ride metric's time figure is at most (1 + tolerance) times the search's
// claim (VerifiedDesign::Claim).
void Judge(const VerifyRules& rules, VerifiedDesign* d);

// Each objective's figure of a verified design: its time-domain figure where
// the verify model reports it, else the search's claim.
std::vector<double> ObjectiveFigures(const VerifiedDesign& d,
                                     const std::vector<std::string>& objectives);

// Marks on_verified_front (passed and not dominated, in ObjectiveFigures, by
// another design that passed; every passing design when `objectives` is
// empty) and returns the front's hypervolume against `reference` (NaN without
// one, 0 when no design passed).
double MarkVerifiedFront(const std::vector<std::string>& objectives,
                         const std::vector<double>& reference,
                         std::vector<VerifiedDesign>* designs);

}  // namespace railopt::runner
