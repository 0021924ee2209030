// `[verify] refine = true` of a pareto study: multi-fidelity refinement
// (docs/optimization.md, "Refinement"). Round 0 verifies the plain search's
// designs. Each later round fits, for every objective and constraint metric
// the verify model reports, a correction surface (optim::CorrectionSurface)
// of log(time figure / search value) over the unit box to every design
// verified so far, re-runs the search on the corrected problem
// (optim::CorrectedProblem) warm-started from the previous round's front, and
// verifies the new front's designs. The verified front is that of every
// design verified so far that passes; refinement stops when its hypervolume
// moves less than 1 % between rounds, or after refine_rounds rounds.
//
// Every round is recorded: the search's evaluations as the study's cases, the
// verifications in the state "verification" (with the rounds' figures) as
// each round ends. Since every step is a deterministic function of what it
// evaluated, a resumed study replays the rounds it recorded and continues the
// refinement where it was killed.
#pragma once

#include <functional>
#include <vector>

#include <railopt/optim/corrected_problem.h>
#include <railopt/optim/pareto.h>
#include <railopt/optim/problem.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/verify_study.h>

namespace railopt::runner {

// The study's search over `problem` for round `round` >= 1, warm-started from
// `warm_start` (the previous round's front, unit-box points).
using RoundSearch = std::function<optim::ParetoSummary(
    const optim::Problem& problem, int round, const std::vector<std::vector<double>>& warm_start)>;

// The verified hypervolume counts as settled below this relative change.
inline constexpr double kRefinementSettled = 0.01;

// Runs the refinement after the plain search `first` over `search_problem`
// (the study's recorded problem). Sets result->verification and returns the
// last round's search summary, its evaluation counts and wall time summed
// over every round.
optim::ParetoSummary RefineFront(const VerifySpec& spec, const DesignStudy& design,
                                 const optim::Problem& search_problem, optim::ParetoSummary first,
                                 const RoundSearch& search, const RunOptions& options,
                                 StudyRecording* recording, StudyResult* result);

// The corrections fitted to `designs` (each corrected metric with at least one
// sample: a verified design whose search value is at least the metric's floor
// and whose search value and time figure are both positive and finite), with
// their surfaces' figures in `surfaces`.
std::vector<optim::MetricCorrection> FitCorrections(
    const std::vector<CorrectedMetric>& metrics, const std::vector<VerifiedDesign>& designs,
    std::vector<RefinementRound::Surface>* surfaces);

}  // namespace railopt::runner
