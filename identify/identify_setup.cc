// Setup of a fit: scaled coordinates, residual forms, the window-averaged
// evaluation grid, the runs' contexts and the Ceres problem.
#include <algorithm>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <map>

#include "identify_internal.h"

namespace railopt::identify::internal {

ResidualForm::ResidualForm(SpectralCost c, double edof) : cost(c), nu(edof) {
  log_bias = boost::math::digamma(nu / 2.0) - std::log(nu / 2.0);
  log_scale = 1.0 / std::sqrt(boost::math::trigamma(nu / 2.0));
}

double ResidualForm::operator()(double measured, double model) const {
  if (cost == SpectralCost::kLogSpectral) {
    return (std::log(measured) - std::log(model) - log_bias) * log_scale;
  }
  const double x = measured / model;
  const double deviance = std::max(0.0, nu * (x - std::log(x) - 1.0));
  return std::copysign(std::sqrt(deviance), x - 1.0);
}

BinLoss::BinLoss(RobustLoss loss, double scale) {
  if (loss == RobustLoss::kHuber) loss_ = std::make_unique<ceres::HuberLoss>(scale);
  if (loss == RobustLoss::kCauchy) loss_ = std::make_unique<ceres::CauchyLoss>(scale);
}

double BinLoss::operator()(double r) const {
  if (!loss_) return r;
  double rho[3];
  loss_->Evaluate(r * r, rho);
  return std::copysign(std::sqrt(std::max(0.0, rho[0])), r);
}

namespace {

// Hann spectral kernel in bins u (continuous approximation of |W|^2 of the
// periodic Hann window, normalized by its 1.5-bin noise bandwidth).
double HannKernel(double u) {
  if (std::fabs(u) < 1e-12) return 1.0 / 1.5;
  if (std::fabs(std::fabs(u) - 1.0) < 1e-12) return 0.25 / 1.5;
  const double pu = 3.141592653589793 * u;
  const double v = std::sin(pu) / (pu * (1.0 - u * u));
  return v * v / 1.5;
}

// Model points in increasing frequency (`index`: frequency in nHz -> point in
// order of first use); remaps the bins' indices to that order.
void SortGrid(const std::map<long long, size_t>& index, EvaluationGrid* grid) {
  std::vector<std::pair<long long, size_t>> sorted(index.begin(), index.end());
  std::vector<size_t> order(sorted.size());
  for (size_t i = 0; i < sorted.size(); ++i) {
    grid->f_hz.push_back(static_cast<double>(sorted[i].first) * 1e-9);
    order[sorted[i].second] = i;
  }
  for (auto& bin : grid->bins) {
    for (auto& [i, w] : bin) i = order[i];
  }
}

}  // namespace

EvaluationGrid MakeGrid(const std::vector<double>& frequency_hz, bool average) {
  EvaluationGrid grid;
  grid.bins.resize(frequency_hz.size());
  if (!average || frequency_hz.size() < 2) {
    grid.f_hz = frequency_hz;
    for (size_t k = 0; k < frequency_hz.size(); ++k) grid.bins[k] = {{k, 1.0}};
    return grid;
  }
  double df = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < frequency_hz.size(); ++k)
    df = std::min(df, frequency_hz[k] - frequency_hz[k - 1]);
  constexpr int kSteps = 4, kHalfWidth = 3;  // quarter-bin steps over +-3 bins
  std::map<long long, size_t> index;         // frequency (nHz) -> model point
  for (size_t k = 0; k < frequency_hz.size(); ++k) {
    double total = 0.0;
    for (int j = -kSteps * kHalfWidth; j <= kSteps * kHalfWidth; ++j) {
      const double u = static_cast<double>(j) / kSteps;
      // A one-sided estimate folds negative frequencies onto positive ones.
      double f = std::fabs(frequency_hz[k] + u * df);
      if (f < 1e-3 * df) f = 1e-3 * df;
      const long long key = std::llround(f * 1e9);
      auto it = index.find(key);
      if (it == index.end()) it = index.emplace(key, index.size()).first;
      const double w = HannKernel(u) * (std::abs(j) == kSteps * kHalfWidth ? 0.5 : 1.0);
      grid.bins[k].emplace_back(it->second, w);
      total += w;
    }
    for (auto& [i, w] : grid.bins[k]) w /= total;  // a flat spectrum is kept exactly
  }
  SortGrid(index, &grid);
  return grid;
}

bool RunContext::ModelPsd(const double* x, std::vector<std::vector<double>>* psd,
                          std::string* reason) const {
  evaluations->fetch_add(1, std::memory_order_relaxed);
  ParameterSet set = run->base;
  try {
    for (size_t i = 0; i < parameters->size(); ++i) {
      set.Set((*parameters)[i].key, (*coordinates)[i].FromScaled(x[i]), (*parameters)[i].where);
    }
  } catch (const UserError& e) {
    *reason = e.what();
    return false;
  }
  std::vector<std::vector<double>> points;
  if (model->Compute(set, grid.f_hz, outputs, &points, reason) != EvaluationStatus::kOk) {
    return false;
  }
  psd->assign(points.size(), std::vector<double>(run->frequency_hz.size(), 0.0));
  for (size_t c = 0; c < points.size(); ++c) {
    if (points[c].size() != grid.f_hz.size()) {
      *reason = "model returned a PSD of the wrong size";
      return false;
    }
    for (size_t k = 0; k < grid.bins.size(); ++k) {
      double v = 0.0;
      for (const auto& [i, w] : grid.bins[k]) v += w * points[c][i];
      if (!(v > 0.0) || !std::isfinite(v)) {
        *reason = "model PSD not positive and finite";
        return false;
      }
      (*psd)[c][k] = v;
    }
  }
  return true;
}

bool RunContext::Residuals(const double* x, double* out,
                           std::vector<std::vector<double>>* psd_out) const {
  std::vector<std::vector<double>> psd;
  std::string reason;
  if (!ModelPsd(x, &psd, &reason)) return false;
  size_t i = 0;
  for (size_t c = 0; c < run->channels.size(); ++c) {
    for (size_t k = 0; k < run->frequency_hz.size(); ++k) {
      out[i++] = form(run->channels[c].measured[k], psd[c][k]);
    }
  }
  if (psd_out) *psd_out = std::move(psd);
  return true;
}

FitSetup::FitSetup(const SpectralModel& model, const std::vector<FitRun>& runs,
                   const std::vector<FitParameter>& fit_parameters, const IdentifyOptions& options)
    : parameters(fit_parameters),
      coordinates(fit_parameters.size()),
      x(fit_parameters.size()),
      loss(options.loss, options.loss_scale) {
  for (size_t i = 0; i < parameters.size(); ++i) {
    coordinates[i] = Coordinate{parameters[i].lower, parameters[i].upper, parameters[i].log_scale};
    x[i] = coordinates[i].ToScaled(parameters[i].initial);
  }
  contexts.reserve(runs.size());
  for (const auto& run : runs) {
    RunContext c;
    c.model = &model;
    c.run = &run;
    c.parameters = &parameters;
    c.coordinates = &coordinates;
    for (const auto& channel : run.channels) c.outputs.push_back(channel.output);
    c.form = ResidualForm(options.cost, run.edof);
    c.loss = &loss;
    c.evaluations = &evaluations;
    c.grid = MakeGrid(run.frequency_hz,
                      options.window_average && options.bin_correlation == BinCorrelation::kHann);
    contexts.push_back(std::move(c));
  }
}

void CheckInitialValues(const FitSetup& setup) {
  // The fit cannot start from a failing model: say why, naming the run.
  for (const auto& c : setup.contexts) {
    std::vector<std::vector<double>> psd;
    std::string reason;
    if (!c.ModelPsd(setup.x.data(), &psd, &reason)) {
      throw UserError(
          SourceLocation{c.run->source, 0}, "parameters",
          "the model fails at the initial values for run '" + c.run->name + "': " + reason);
    }
  }
}

namespace {

// The Ceres functor of one run: its residuals after the robust loss.
struct RunFunctor {
  const RunContext* context;
  bool operator()(double const* const* x, double* residuals) const {
    if (!context->Residuals(x[0], residuals, nullptr)) return false;
    const int n = context->size();
    for (int i = 0; i < n; ++i) {
      residuals[i] = (*context->loss)(residuals[i]);
      if (!std::isfinite(residuals[i])) return false;
    }
    return true;
  }
};

}  // namespace

std::vector<ceres::ResidualBlockId> BuildProblem(const IdentifyOptions& options, FitSetup* setup,
                                                 ceres::Problem* problem) {
  const size_t n = setup->size();
  ceres::NumericDiffOptions numeric;
  numeric.relative_step_size = options.relative_step;
  std::vector<ceres::ResidualBlockId> blocks;
  for (const auto& c : setup->contexts) {
    ceres::DynamicCostFunction* cost = nullptr;
    if (options.derivatives == Derivatives::kCentral) {
      cost = new ceres::DynamicNumericDiffCostFunction<RunFunctor, ceres::CENTRAL>(
          new RunFunctor{&c}, ceres::TAKE_OWNERSHIP, numeric);
    } else {
      cost = new ceres::DynamicNumericDiffCostFunction<RunFunctor, ceres::RIDDERS>(
          new RunFunctor{&c}, ceres::TAKE_OWNERSHIP, numeric);
    }
    cost->AddParameterBlock(static_cast<int>(n));
    cost->SetNumResiduals(c.size());
    blocks.push_back(problem->AddResidualBlock(cost, nullptr, setup->x.data()));
  }
  for (size_t i = 0; i < n; ++i) {
    problem->SetParameterLowerBound(setup->x.data(), static_cast<int>(i), 1.0);
    problem->SetParameterUpperBound(setup->x.data(), static_cast<int>(i),
                                    setup->coordinates[i].ScaledUpper());
  }
  return blocks;
}

}  // namespace railopt::identify::internal
