#include <railopt/runner/design/refinement.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <railopt/optim/corrected_problem.h>
#include <railopt/runner/record/recording_problem.h>

namespace railopt::runner {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds a round's designs to every design verified so far: a design verified
// again (the same point) replaces its earlier entry, judged against its newer
// claim.
void Merge(std::vector<VerifiedDesign> designs, Verification* v) {
  for (auto& d : designs) {
    auto same = std::find_if(v->verified.begin(), v->verified.end(),
                             [&](const VerifiedDesign& e) { return e.point == d.point; });
    if (same != v->verified.end()) {
      *same = std::move(d);
    } else {
      v->verified.push_back(std::move(d));
    }
  }
}

// What a resumed run may replay: the record's verification and this run's.
Verification ReplaySource(const Verification& recorded, const Verification& current) {
  Verification both;
  both.verified = recorded.verified;
  both.verified.insert(both.verified.end(), current.verified.begin(), current.verified.end());
  return both;
}

// The state of the refinement after a round: counts, front, record.
void CloseRound(const VerifySpec& spec, RefinementRound round, const VerifyRound& verified,
                Verification* v, StudyRecording* recording, StudyResult* result) {
  round.designs = static_cast<long>(verified.designs.size());
  round.verify_evaluations = verified.evaluated;
  round.verify_replayed = verified.replayed;
  round.paired_search_evaluations = verified.paired_search_evaluated;
  Merge(verified.designs, v);
  v->evaluated += verified.evaluated;
  v->replayed += verified.replayed;
  v->failed += verified.failed;
  const double before = v->refinement.rounds.empty()
                            ? std::nan("")
                            : v->refinement.rounds.back().verified_hypervolume;
  v->verified_hypervolume = MarkVerifiedFront(spec.objectives, spec.reference_point, &v->verified);
  v->passed = std::count_if(v->verified.begin(), v->verified.end(),
                            [](const VerifiedDesign& d) { return d.passed; });
  round.passed = std::count_if(verified.designs.begin(), verified.designs.end(),
                               [](const VerifiedDesign& d) { return d.passed; });
  round.verified_hypervolume = v->verified_hypervolume;
  round.relative_change =
      before > 0.0 ? std::fabs(round.verified_hypervolume - before) / before : std::nan("");
  v->refinement.wall_time_s += round.wall_time_s;
  v->refinement.rounds.push_back(std::move(round));
  StoreVerification(*v, recording, result);
}

// Sums the evaluation counts and wall time of `earlier` into the last round's.
void AddCounts(const optim::ParetoSummary& earlier, optim::ParetoSummary* total) {
  total->evaluations += earlier.evaluations;
  total->repeated_evaluations += earlier.repeated_evaluations;
  total->failed_evaluations += earlier.failed_evaluations;
  total->generations += earlier.generations;
  total->wall_time_s += earlier.wall_time_s;
}

}  // namespace

std::vector<optim::MetricCorrection> FitCorrections(
    const std::vector<CorrectedMetric>& metrics, const std::vector<VerifiedDesign>& designs,
    std::vector<RefinementRound::Surface>* surfaces) {
  std::vector<optim::MetricCorrection> corrections;
  for (const auto& [metric, floor] : metrics) {
    std::vector<std::vector<double>> x;
    std::vector<double> y;
    for (const auto& d : designs) {
      const double* search = d.search.Find(metric);
      const double* time = d.time.Find(metric);
      if (search == nullptr || time == nullptr) continue;
      if (!(*search > 0.0 && *search >= floor && *time > 0.0 && std::isfinite(*search) &&
            std::isfinite(*time)))
        continue;
      x.push_back(d.point);
      y.push_back(std::log(*time / *search));
    }
    if (y.empty()) continue;
    optim::CorrectionSurface surface = optim::CorrectionSurface::Fit(x, y);
    surfaces->push_back(
        {metric, static_cast<long>(surface.samples()), surface.gamma(), surface.loo_rms()});
    corrections.push_back({metric, std::move(surface)});
  }
  return corrections;
}

optim::ParetoSummary RefineFront(const VerifySpec& spec, const DesignStudy& design,
                                 const optim::Problem& search_problem, optim::ParetoSummary first,
                                 const RoundSearch& search, const RunOptions& options,
                                 StudyRecording* recording, StudyResult* result) {
  const Verification recorded = RecordedVerification(*recording);
  Verification v = EmptyVerification(spec, design);
  StudyMonitor& monitor = *recording->monitor;
  optim::ParetoSummary last = std::move(first);
  std::vector<optim::ParetoSummary> earlier;
  double round_start_s = last.wall_time_s;
  for (int k = 0; k <= spec.refine_rounds; ++k) {
    const auto start = Clock::now();
    RefinementRound round;
    round.round = k;
    const long replayed_before = monitor.replayed.load();
    if (k > 0) {
      const std::vector<optim::MetricCorrection> corrections =
          FitCorrections(spec.corrected, v.verified, &round.surfaces);
      const optim::CorrectedProblem corrected(search_problem.Clone(), spec.objectives,
                                              design.constraints, corrections);
      if (options.show_progress)
        std::fprintf(stderr, "[railopt] refinement round %d: the search on corrected metrics\n", k);
      earlier.push_back(std::move(last));
      last = search(corrected, k, earlier.back().front.points);
      round_start_s = 0.0;
    }
    round.search_evaluations = last.evaluations;
    // Round 0's search ran before: everything replayed so far is its.
    round.search_replayed = monitor.replayed.load() - (k == 0 ? 0 : replayed_before);
    round.search_hypervolume = last.hypervolume;
    const std::string stop = StopReason(monitor, "");
    if (!stop.empty()) {
      v.refinement.termination = stop;
      v.note = "the refinement stopped (" + stop + ") in round " + std::to_string(k) +
               "; `railopt resume` continues it";
      break;
    }
    const auto designs = FrontDesignsToVerify(last.front, spec.objectives, spec);
    if (designs.empty()) {
      v.refinement.termination = "no-feasible-front";
      v.note =
          "round " + std::to_string(k) + "'s front holds no feasible design: nothing to verify";
      break;
    }
    const VerifyRound verified =
        EvaluateDesigns(spec, design, designs, k, ReplaySource(recorded, v), options, recording);
    round.wall_time_s = round_start_s + SecondsSince(start);
    if (verified.stopped) {
      v.refinement.termination = StopReason(monitor, "stopped");
      v.note = "the refinement stopped (" + v.refinement.termination + ") verifying round " +
               std::to_string(k) + "; `railopt resume` continues it";
      break;
    }
    CloseRound(spec, std::move(round), verified, &v, recording, result);
    const double change = v.refinement.rounds.back().relative_change;
    if (k > 0 && std::isfinite(change) && change < kRefinementSettled) {
      v.refinement.converged = true;
      v.refinement.termination = "converged";
      break;
    }
    if (k == spec.refine_rounds) v.refinement.termination = "max-rounds";
  }
  StoreVerification(v, recording, result);
  SetVerification(result, std::move(v));
  for (const auto& e : earlier) AddCounts(e, &last);
  return last;
}

}  // namespace railopt::runner
