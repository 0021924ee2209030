// The contact rule of [verify] on designs built by hand: contacts fail a
// design only on evidence that its rate exceeds the limit.
#include <railopt/runner/design/verify_rules.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace railopt {
namespace {

using runner::VerifiedDesign;
using runner::VerifyRules;

// 22 realizations of 55 s (20.17 min) at a limit of 0.1 per min: a design at
// the limit expects 2.02 contacts.
VerifyRules TwentyMinutes() {
  VerifyRules rules;
  rules.max_contact_rate_per_min = 0.1;
  rules.contact_limit_from = "[[constraints]] bumpstop_contact_rate_per_min";
  rules.minutes_per_realization = 55.0 / 60.0;
  rules.realizations = 22;
  rules.verify_model = "vehicle-time.toml";
  return rules;
}

// A verified design whose verify run counted `total` contacts over the 22
// realizations, with the moments' rate `estimate` +- `error` (NaN: absent).
VerifiedDesign Counted(double total, double estimate, double error) {
  VerifiedDesign d;
  d.verify.metrics.Add("bumpstop_contacts", total / 22.0);
  if (std::isfinite(estimate)) d.verify.metrics.Add("bumpstop_contact_rate_per_min", estimate);
  if (std::isfinite(error)) d.verify.metrics.Add("bumpstop_contact_rate_per_min.std_error", error);
  return d;
}

VerifiedDesign Judged(double total, double estimate, double error) {
  VerifiedDesign d = Counted(total, estimate, error);
  runner::Judge(TwentyMinutes(), &d);
  return d;
}

constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

TEST(VerifyRules, AFewContactsMoreThanTheLimitExpectsAreNotEvidence) {
  // 4 contacts in 20.17 min (0.198 per min): a rate at the limit gives 4 or
  // more with probability 0.146, above the 5 % level.
  const VerifiedDesign d = Judged(4.0, 0.08, 0.012);
  EXPECT_TRUE(d.passed) << d.failure_reason;
  EXPECT_NEAR(d.contact_rate_per_min, 4.0 / (22 * 55.0 / 60.0), 1e-12);
  EXPECT_EQ(d.contact_rate_estimate_per_min, 0.08);
  EXPECT_EQ(d.contact_rate_estimate_std_error_per_min, 0.012);
}

TEST(VerifyRules, ManyMoreContactsThanTheLimitExpectsFail) {
  // 7 or more from a mean of 2.02: probability 0.0047.
  const VerifiedDesign d = Judged(7.0, kAbsent, kAbsent);
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(d.failures, std::vector<std::string>{"contact-rate"});
  EXPECT_NE(d.failure_reason.find("more than a rate at the limit 0.1 per min"), std::string::npos)
      << d.failure_reason;
  EXPECT_NE(d.failure_reason.find("probability 0.0047"), std::string::npos) << d.failure_reason;
  // 5 contacts: probability 0.053, not yet evidence at 5 %.
  EXPECT_TRUE(Judged(5.0, kAbsent, kAbsent).passed);
  EXPECT_FALSE(Judged(6.0, kAbsent, kAbsent).passed);  // 0.017
}

TEST(VerifyRules, TheMomentsRateFailsADesignClearlyAboveTheLimit) {
  // 0.15 +- 0.01: the one-sided 95 % bound 0.134 is above 0.1.
  const VerifiedDesign above = Judged(2.0, 0.15, 0.01);
  EXPECT_FALSE(above.passed);
  EXPECT_EQ(above.failures, std::vector<std::string>{"contact-rate"});
  EXPECT_NE(above.failure_reason.find("from the stroke moments: 0.15 +- 0.01 per min"),
            std::string::npos)
      << above.failure_reason;
  // 0.11 +- 0.01: above the limit, but within 1.645 standard errors of it.
  EXPECT_TRUE(Judged(2.0, 0.11, 0.01).passed);
  // Both rules failing report the rule once and both reasons.
  const VerifiedDesign both = Judged(9.0, 0.3, 0.01);
  EXPECT_EQ(both.failures, std::vector<std::string>{"contact-rate"});
  EXPECT_NE(both.failure_reason.find("; "), std::string::npos) << both.failure_reason;
}

TEST(VerifyRules, NoContactLimitJudgesNoContacts) {
  VerifyRules rules = TwentyMinutes();
  rules.max_contact_rate_per_min = std::nan("");
  VerifiedDesign d = Counted(40.0, 2.0, 0.01);
  runner::Judge(rules, &d);
  EXPECT_TRUE(d.passed) << d.failure_reason;
}

}  // namespace
}  // namespace railopt
