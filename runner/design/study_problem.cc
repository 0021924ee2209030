#include <railopt/runner/design/study_problem.h>

#include <railopt/core/error.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/run_context.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/study_scenarios.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {

struct StudyProblem::Definition {
  std::string path;
  std::string name;
  optim::DesignSpace space;
  std::vector<std::string> objective_names;
  std::vector<optim::ObjectiveTerm> terms;  // an optimize study's weighted sum
  std::vector<optim::MetricConstraint> constraints;
  double constraint_tolerance = 1.0e-6;
};

namespace {

// The goals the study's kind searches with: a pareto study minimizes its
// [objectives] metrics together (its [objective] terms only name the weighted
// optimum it reports beside the front), an optimize study its weighted sum.
optim::Goals SearchGoals(const DesignStudy& design) {
  if (!design.objectives.empty()) return {{}, design.constraints, design.objectives};
  return {design.terms, design.constraints, {}};
}

const DesignStudy& CheckedDesign(const StudySpec& spec, const std::string& path) {
  const DesignStudy* design = spec.design();
  if (design == nullptr || (design->objectives.empty() && design->terms.empty())) {
    throw UserError(SourceLocation{path, 0}, "study.kind",
                    path + " is a " + std::string(spec.kind->name()) +
                        " study: a problem needs the objectives of an optimize or pareto study");
  }
  return *design;
}

}  // namespace

StudyProblem::StudyProblem(const std::string& study, const std::vector<Assignment>& sets,
                           Coordinates coordinates, int threads)
    : coordinates_(coordinates), threads_(threads) {
  RunOptions options;
  options.overrides = sets;
  options.threads = threads;
  options.show_progress = false;
  const std::unique_ptr<StudySpec> spec = ParseStudy(ReadStudySource(study), options);
  const DesignStudy& design = CheckedDesign(*spec, study);
  const ResolvedModel resolved = Resolve(design.model_study, design.set);
  problem_ =
      MakeDesignProblem(design, resolved, SearchGoals(design), threads, SourceLocation{study, 0});
  auto definition = std::make_shared<Definition>();
  definition->path = study;
  definition->name = spec->name;
  definition->space = design.space;
  definition->objective_names =
      design.objectives.empty() ? std::vector<std::string>{"objective"} : design.objectives;
  if (design.objectives.empty()) definition->terms = design.terms;
  definition->constraints = design.constraints;
  definition->constraint_tolerance = design.constraint_tolerance;
  definition_ = std::move(definition);
}

StudyProblem::StudyProblem() : definition_(std::make_shared<Definition>()) {}

StudyProblem::StudyProblem(const StudyProblem& other)
    : definition_(other.definition_),
      problem_(other.problem_ ? other.problem_->Clone() : nullptr),
      coordinates_(other.coordinates_),
      threads_(other.threads_) {}

StudyProblem& StudyProblem::operator=(const StudyProblem& other) {
  if (this != &other) *this = StudyProblem(other);
  return *this;
}

StudyProblem::StudyProblem(StudyProblem&&) noexcept = default;
StudyProblem& StudyProblem::operator=(StudyProblem&&) noexcept = default;
StudyProblem::~StudyProblem() = default;

const optim::Problem& StudyProblem::problem() const {
  if (!problem_) throw UserError("an empty StudyProblem (default-constructed) has no problem");
  return *problem_;
}

std::size_t StudyProblem::dimension() const { return definition_->space.size(); }
const optim::DesignSpace& StudyProblem::space() const { return definition_->space; }
const std::vector<std::string>& StudyProblem::objective_names() const {
  return definition_->objective_names;
}
const std::vector<optim::ObjectiveTerm>& StudyProblem::terms() const { return definition_->terms; }
const std::vector<optim::MetricConstraint>& StudyProblem::constraints() const {
  return definition_->constraints;
}
double StudyProblem::constraint_tolerance() const { return definition_->constraint_tolerance; }
const std::string& StudyProblem::study_path() const { return definition_->path; }
std::size_t StudyProblem::get_nobj() const { return definition_->objective_names.size(); }
std::size_t StudyProblem::get_nic() const { return definition_->constraints.size(); }
std::string StudyProblem::get_name() const { return "railopt study " + definition_->name; }

std::pair<std::vector<double>, std::vector<double>> StudyProblem::get_bounds() const {
  const size_t n = dimension();
  if (coordinates_ == Coordinates::kUnitBox) {
    return {std::vector<double>(n, 0.0), std::vector<double>(n, 1.0)};
  }
  std::pair<std::vector<double>, std::vector<double>> bounds;
  for (const auto& variable : definition_->space.variables()) {
    bounds.first.push_back(variable.lower);
    bounds.second.push_back(variable.upper);
  }
  return bounds;
}

std::vector<double> StudyProblem::ToValues(const std::vector<double>& x) const {
  return coordinates_ == Coordinates::kUnitBox ? definition_->space.FromUnit(x) : x;
}

std::vector<double> StudyProblem::FromValues(const std::vector<double>& values) const {
  return coordinates_ == Coordinates::kUnitBox ? definition_->space.ToUnit(values) : values;
}

std::vector<double> StudyProblem::UnitPoint(const std::vector<double>& x) const {
  if (x.size() != dimension()) {
    throw UserError("a point of " + get_name() + " has " + std::to_string(dimension()) +
                    " coordinates, got " + std::to_string(x.size()));
  }
  return coordinates_ == Coordinates::kUnitBox ? x : definition_->space.ToUnit(x);
}

optim::FitnessResult StudyProblem::Evaluate(const std::vector<double>& x) const {
  return problem().Fitness(UnitPoint(x));
}

std::vector<optim::FitnessResult> StudyProblem::Evaluate(
    const std::vector<std::vector<double>>& points) const {
  std::vector<std::vector<double>> unit;
  unit.reserve(points.size());
  for (const auto& x : points) unit.push_back(UnitPoint(x));
  return optim::BatchEvaluator(problem(), threads_).Evaluate(unit);
}

std::vector<double> StudyProblem::FitnessVector(const optim::FitnessResult& result) const {
  std::vector<double> f;
  f.reserve(get_nobj() + get_nic());
  if (!result.ok()) {
    f.assign(get_nobj(), optim::kFailedObjective);
    f.resize(get_nobj() + get_nic(), optim::kFailedConstraint);
    return f;
  }
  if (get_nobj() == 1) {
    f.push_back(result.objective);
  } else {
    f = result.objectives;
  }
  f.insert(f.end(), result.constraints.begin(), result.constraints.end());
  return f;
}

std::vector<double> StudyProblem::fitness(const std::vector<double>& x) const {
  return FitnessVector(Evaluate(x));
}

std::vector<double> StudyProblem::batch_fitness(const std::vector<double>& points) const {
  const size_t n = dimension();
  if (n == 0 || points.size() % n != 0) {
    throw UserError("batch_fitness of " + get_name() + ": " + std::to_string(points.size()) +
                    " values are not whole points of " + std::to_string(n) + " coordinates");
  }
  std::vector<std::vector<double>> list;
  for (size_t start = 0; start < points.size(); start += n) {
    list.emplace_back(points.begin() + static_cast<std::ptrdiff_t>(start),
                      points.begin() + static_cast<std::ptrdiff_t>(start + n));
  }
  std::vector<double> flat;
  for (const auto& result : Evaluate(list)) {
    const std::vector<double> f = FitnessVector(result);
    flat.insert(flat.end(), f.begin(), f.end());
  }
  return flat;
}

}  // namespace railopt::runner
