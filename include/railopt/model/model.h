// One evaluation interface for every model (vehicle in the frequency domain,
// pneumatic simulations in the time domain, ...). Parameters in; named metrics
// (unit in the name) and optional tables (time traces, spectra) out, or a failure
// status with a reason. The optimizer, sweeps, Pareto search and identification
// speak to models only through this interface (identification through its
// optional output spectra, spectral(): model/spectral.h).
//
// A Model is structure: immutable once built, and declares its thread safety. The
// evaluation state lives inside Evaluate() (or in a per-thread workspace the model
// owns), never in shared mutable members (cf. Drake System/Context).
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <railopt/model/parameter.h>

namespace railopt {

class SpectralModel;  // model/spectral.h

// pagmo2's classification. kConstant: Evaluate() may be called concurrently on
// one instance. kBasic: one instance per thread (the batch evaluator copies it
// with Clone()). kNone: no concurrency at all (the evaluator refuses to thread it).
enum class ThreadSafety { kNone, kBasic, kConstant };

// Expected numerical outcomes: a status, not an exception (tier 3 errors).
enum class EvaluationStatus {
  kOk,
  kUnstable,           // closed loop or passive system unstable at this design
  kIntegratorFailure,  // time integration failed (step size underflow, too many steps)
  kNonFinite,          // a NaN or infinity appeared in the states or metrics
  kInfeasibleDesign,   // parameters valid one by one but not together
  kNotConverged,       // an iterative solution (equivalent linearization) did not converge
  kTimeout,            // the study's per-evaluation time limit passed (core/deadline.h)
  // Not a model's outcome: a point a driver skipped because its run was
  // stopped (optim::FitnessResult::NotEvaluated()).
  kNotEvaluated,
};
// The names cases, CSV and the case database carry: "ok", "unstable",
// "integrator-failure", "non-finite", "infeasible-design", "not-converged",
// "timeout", "not-evaluated".
const char* ToString(EvaluationStatus status);
std::optional<EvaluationStatus> ParseEvaluationStatus(std::string_view name);

// A named column table: time traces, spectra. Column names carry units
// ("time_s", "force_lb").
struct Table {
  std::string name;  // "trace", "psd", ...
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[column][row]
  // Lines written as "# line" before the header of the table's CSV (metadata such
  // as "averages = 20", which the CSV readers of src/signal/ keep).
  std::vector<std::string> comments;
  size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};

// Metrics in the order the model reports them. Names carry units.
//
// A model that reports the same names in the same order on every evaluation
// passes that list (its metric_names()) to the constructor: while the Add()
// calls follow it, the names are shared, not copied, so an evaluation's
// metrics cost one vector of values and no string allocation, and releasing a
// batch of results (on the thread that gathers them, after the parallel
// loop) frees one block per result. An Add() that departs from the list is
// still correct: from there on the names are owned.
//
// A declared metric that an evaluation's configuration does not compute (the
// critical speed when its search is off, the air flow of an ideal actuator)
// is absent: AddAbsent() keeps its slot with NaN as its value, which the
// outputs write as null (JSON), an empty cell (CSV), "n/a" (text, HTML) and
// NaN (Python). A computed value that is not finite fails the evaluation
// instead (AllFinite()), so in a successful evaluation NaN means absent.
class Metrics {
 public:
  using NameList = std::vector<std::string>;
  Metrics() = default;
  // `expected` must not repeat a name (checked: internal invariant).
  explicit Metrics(std::shared_ptr<const NameList> expected);
  static std::shared_ptr<const NameList> MakeNameList(NameList names);

  void Add(std::string_view name, double value);
  // A declared metric this evaluation does not compute (NaN in its slot).
  void AddAbsent(std::string_view name);
  // A value copied from the metrics of a successful evaluation, or read back
  // from its record (a case database, a result sent between processes): NaN
  // there is absent.
  void AddRecorded(std::string_view name, double value);
  static bool IsAbsent(double value) { return std::isnan(value); }
  size_t size() const { return values_.size(); }
  const std::string& name(size_t i) const;
  double value(size_t i) const { return values_[i]; }
  const std::vector<double>& values() const { return values_; }
  // True while every Add() has followed the list given to the constructor.
  bool shares_names() const { return expected_ != nullptr && own_names_.empty(); }

  // for (const auto& [name, value] : metrics.items())
  class ItemRange {
   public:
    class Iterator {
     public:
      Iterator(const Metrics* m, size_t i) : m_(m), i_(i) {}
      std::pair<const std::string&, double> operator*() const {
        return {m_->name(i_), m_->value(i_)};
      }
      Iterator& operator++() {
        ++i_;
        return *this;
      }
      bool operator!=(const Iterator& other) const { return i_ != other.i_; }

     private:
      const Metrics* m_;
      size_t i_;
    };
    explicit ItemRange(const Metrics* m) : m_(m) {}
    Iterator begin() const { return {m_, 0}; }
    Iterator end() const { return {m_, m_->size()}; }
    size_t size() const { return m_->size(); }

   private:
    const Metrics* m_;
  };
  ItemRange items() const { return ItemRange(this); }

  // nullptr if absent.
  const double* Find(std::string_view name) const;
  double Get(std::string_view name) const;  // checks presence (internal invariant)
  // Every value Add()ed is finite (an absent metric has no value to check);
  // else the first that is not, in *first_bad.
  bool AllFinite(std::string* first_bad) const;

 private:
  static constexpr size_t kNone = static_cast<size_t>(-1);
  // The first values_.size() names are expected_'s while own_names_ is empty;
  // after a departure own_names_ holds them all.
  std::shared_ptr<const NameList> expected_;
  NameList own_names_;
  std::vector<double> values_;
  size_t first_not_finite_ = kNone;  // the first Add() of a value that is not finite
};

struct Evaluation {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;  // why it failed, for the user
  Metrics metrics;
  std::vector<Table> tables;
  bool ok() const { return status == EvaluationStatus::kOk; }

  static Evaluation Failure(EvaluationStatus status, std::string reason);
};

// What would make a model compute a metric that a parameter set leaves
// absent: the key, and the setting of it that computes the metric, as a
// study file writes it ("solver.compute_critical_speed = true").
struct MetricRequirement {
  std::string key;
  std::string setting;
};

struct EvaluationOptions {
  // Record time traces / spectra as tables (costly; off for optimization).
  bool record_tables = false;
};

class Model {
 public:
  virtual ~Model() = default;
  virtual std::string_view name() const = 0;
  virtual std::string_view description() const = 0;
  virtual const ParameterSchema& schema() const = 0;
  virtual ThreadSafety thread_safety() const = 0;
  // Names of the metrics Evaluate() reports (known before evaluating, so that an
  // objective naming an unknown metric is rejected before the first evaluation).
  virtual std::vector<std::string> metric_names() const = 0;

  // Whether Evaluate() computes the declared `metric` for `parameters`, known
  // before evaluating: false for a metric this configuration leaves absent
  // (Metrics::AddAbsent), with what would compute it in *needed (may be
  // null). An evaluation can still leave a metric absent that depends on its
  // result (a mode the car does not have). Default: every declared metric.
  virtual bool ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                              MetricRequirement* needed) const;

  // Checks parameters against each other (a single parameter's range is already
  // checked by ParameterSet); throws UserError naming the key. Called once per
  // design before Evaluate().
  virtual void Validate(const ParameterSet& parameters) const;

  // Never throws for a numerical outcome: returns a failed Evaluation instead.
  virtual Evaluation Evaluate(const ParameterSet& parameters,
                              const EvaluationOptions& options) const = 0;

  // Exact derivatives of metrics with respect to real parameters, where the
  // model has them (analytic or automatic differentiation). Fills
  // (*jacobian)[i][j] = d metrics[i] / d keys[j], the parameter in its key's unit.
  // Returns false when the model cannot give exact derivatives for every
  // (metric, key) pair asked (the caller then uses finite differences), or when
  // the evaluation fails.
  virtual bool MetricGradients(const ParameterSet& parameters, const std::vector<std::string>& keys,
                               const std::vector<std::string>& metrics,
                               std::vector<std::vector<double>>* jacobian) const;
  // Whether MetricGradients() can answer for these keys (known before evaluating).
  virtual bool HasMetricGradients(const std::vector<std::string>& keys) const;

  // Output PSDs on a caller's frequency grid (model/spectral.h), where the model
  // offers them: what an identification from measured PSDs fits. nullptr (the
  // default) for a model without them. The object belongs to the model and
  // lives as long as it; its methods may be called concurrently whatever
  // thread_safety() says.
  virtual const SpectralModel* spectral() const { return nullptr; }

  virtual std::unique_ptr<Model> Clone() const = 0;
};

// UserError at `where`, key `key`, when `model` does not compute `metric`
// for `parameters`: "ROLE `METRIC` is not computed by this configuration:
// set SETTING" (ROLE: "objective", "constraint", ...; `context` is added in
// parentheses after the metric when not empty, e.g. a scenario's name).
void RequireComputedMetric(const Model& model, const ParameterSet& parameters,
                           const std::string& metric, std::string_view role,
                           const SourceLocation& where, const std::string& key,
                           std::string_view context = {});

}  // namespace railopt
