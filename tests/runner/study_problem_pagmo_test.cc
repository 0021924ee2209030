// A study as a problem for pagmo (include/railopt/runner/design/study_problem.h): pagmo takes it as
// a user-defined problem, and pagmo's NSGA-II on it finds the front railopt's own NSGA-II finds at
// the same budget. Built only when pagmo is installed (Debian libpagmo-dev, a test-time peer).
#include <railopt/runner/design/study_problem.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/problems/unconstrain.hpp>

#include <railopt/optim/nsga2.h>
#include <railopt/optim/pareto.h>

namespace railopt::runner {
namespace {

// The chapter 3 gain study: 2 variables, 2 objectives, 2 constraints, about
// 0.3 ms an evaluation.
const std::string kGainFront = "studies/pareto-ride-power.toml";
const std::vector<double> kGainFrontReference = {0.08, 12.0};  // its [objectives] reference_point
constexpr unsigned kFrontPopulation = 40;                      // its [optimizer] population
constexpr unsigned kFrontEvaluations = 1000;  // half its [optimizer] max_evaluations: seconds

TEST(StudyProblemPagmo, PagmoTakesItAsAUserDefinedProblem) {
  const pagmo::problem problem{StudyProblem(kGainFront)};
  EXPECT_EQ(problem.get_nobj(), 2u);
  EXPECT_EQ(problem.get_nic(), 2u);
  EXPECT_EQ(problem.get_nec(), 0u);
  EXPECT_EQ(problem.get_lb(), (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(problem.get_ub(), (std::vector<double>{1.0, 1.0}));
  ASSERT_TRUE(problem.has_batch_fitness());
  const std::vector<double> points = {0.1, 0.2, 0.5, 0.5, 0.9, 0.05};
  const std::vector<double> batch = pagmo::member_bfe{}(problem, points);
  ASSERT_EQ(batch.size(), 3u * 4u);
  for (size_t i = 0; i < 3; ++i) {
    const std::vector<double> f = problem.fitness({points[2 * i], points[2 * i + 1]});
    for (size_t j = 0; j < 4; ++j) EXPECT_EQ(batch[4 * i + j], f[j]);
  }
}

// pagmo's NSGA-II with railopt's operator settings (SBX 0.9 and eta 15,
// polynomial mutation 1/n and eta 20). It takes no constraints: pagmo's
// `unconstrain` adds kViolationWeight times each constraint's violation to
// both objectives, so that a violation of 1e-3 (the constraints are relative
// to their bounds) costs more than the whole front's spread in the first
// objective, and the search is led towards feasibility (under its "death
// penalty" every infeasible design looks alike: at 2000 evaluations seed 1
// ended with no feasible design). The front is the feasible non-dominated members
// of the final population, judged on the study's own constraints.
constexpr double kViolationWeight = 1000.0;

double PagmoFrontHypervolume(const StudyProblem& study, unsigned seed) {
  const pagmo::problem constrained{study};
  const pagmo::problem problem{pagmo::unconstrain{
      constrained, "weighted", std::vector<double>(study.get_nic(), kViolationWeight)}};
  pagmo::population population{problem, pagmo::bfe{}, kFrontPopulation, seed};
  pagmo::nsga2 algorithm(kFrontEvaluations / kFrontPopulation - 1, 0.9, 15.0,
                         1.0 / static_cast<double>(study.dimension()), 20.0, seed);
  algorithm.set_bfe(pagmo::bfe{});
  population = algorithm.evolve(population);
  EXPECT_EQ(population.get_problem().get_fevals(), kFrontEvaluations);
  const std::vector<optim::FitnessResult> final = study.Evaluate(population.get_x());
  const optim::ParetoFront front =
      optim::ParetoFront::FromEvaluations(population.get_x(), final, study.constraint_tolerance());
  return front.feasible ? optim::Hypervolume(front.objectives, kGainFrontReference) : 0.0;
}

double RailoptFrontHypervolume(const StudyProblem& study, unsigned seed) {
  optim::Nsga2Options options;
  options.population = kFrontPopulation;
  options.max_evaluations = kFrontEvaluations;
  options.seed = seed;
  options.reference_point = kGainFrontReference;
  options.threads = 2;
  const optim::ParetoSummary run = optim::Nsga2(study.problem(), options).Run();
  EXPECT_EQ(run.evaluations, static_cast<int>(kFrontEvaluations));
  return run.hypervolume;
}

// The margin, from 12 seeds of each at this budget (2026-12-25): the
// hypervolume's seed-to-seed spread is 0.22 % (pagmo) and 0.43 % (railopt) of
// its mean, so the mean over 4 seeds of their relative difference has a
// standard deviation of 0.24 %; its mean was +0.36 % (pagmo's a little
// larger), a single seed's difference spread 0.48 %. 1.5 % on the mean and 3 %
// on each seed are both more than 4 standard deviations beyond that, yet a
// broken constraint mapping or objective sign is far outside them (pagmo's
// death penalty lost seed 1 entirely: -25 % on the mean).
TEST(StudyProblemPagmo, PagmoNsga2FindsRailoptsFrontAtEqualBudget) {
  const StudyProblem study(kGainFront, {}, Coordinates::kUnitBox, 2);
  constexpr unsigned kSeeds = 4;
  std::vector<double> pagmo_hv, railopt_hv;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    pagmo_hv.push_back(PagmoFrontHypervolume(study, seed));
    railopt_hv.push_back(RailoptFrontHypervolume(study, seed));
    std::printf("seed %u: hypervolume pagmo %.6f railopt %.6f\n", seed, pagmo_hv.back(),
                railopt_hv.back());
  }
  double pagmo_sum = 0.0, railopt_sum = 0.0;
  for (unsigned k = 0; k < kSeeds; ++k) {
    EXPECT_NEAR(pagmo_hv[k] / railopt_hv[k], 1.0, 0.03) << "seed " << k + 1;
    pagmo_sum += pagmo_hv[k];
    railopt_sum += railopt_hv[k];
  }
  EXPECT_NEAR(pagmo_sum / railopt_sum, 1.0, 0.015) << "mean over " << kSeeds << " seeds";
}

}  // namespace
}  // namespace railopt::runner
