// Designs of a robustness sweep: every real and integer key of a model's
// schema is one dimension of a Latin hypercube over the span the sweep gives
// it (the key's valid range, or an envelope about its default where the range
// is open to infinity: docs/robustness.md), and every choice and flag key is
// drawn uniformly from its values by a seeded generator.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <railopt/model/parameter.h>

namespace railopt::robustness {

// How the unit interval maps onto one key's span.
struct KeySpan {
  enum class Scale {
    kLinear,     // lower + u (upper - lower)
    kLog,        // lower (upper / lower)^u, 0 < lower < upper
    kSignedLog,  // +-magnitude, magnitude log-uniform in [lower, upper]; half each sign
  };
  Scale scale = Scale::kLinear;
  double lower = 0.0;
  double upper = 1.0;
  // Share of the unit interval (at its start) mapped to an exact 0: the closed
  // bound of a non-negative key, the centre of a signed one.
  double zero_share = 0.0;
  double At(double u) const;
};

// A span fixed by the sweep rather than derived from the schema: the keys that
// only set run cost (docs/robustness.md says which and why).
struct CostBound {
  double lower = 0.0;
  double upper = 0.0;
  bool log = false;
};

struct SamplerOptions {
  std::uint64_t seed = 1;
  // Half-width, in decades, of the envelope about the default of a key whose
  // range is open to infinity (a default of 0 counts as 1 in the key's unit).
  double envelope_decades = 3.0;
  std::map<std::string, CostBound> cost_bounds;
  // Path keys set in every design (fixture files for the "measured" choices).
  std::map<std::string, std::string> paths;
  // Choice keys held at one value (a sweep of one branch of a model).
  std::map<std::string, std::string> fixed_choices;
};

// The span of a real or integer key (the cost bound when one is given).
KeySpan SpanOf(const ParameterSpec& spec, const SamplerOptions& options);

// One design: a value for every swept key, in schema order.
using Design = std::vector<std::pair<std::string, ParameterValue>>;

// `count` designs of `schema`: a Latin hypercube over its real and integer
// keys, seeded choices and flags, the given path keys. Every value is inside
// its key's valid range (ParameterSpec::Check).
std::vector<Design> SampleDesigns(const ParameterSchema& schema, size_t count,
                                  const SamplerOptions& options);

// The design as `--set key=value` arguments that `railopt run` takes.
std::string SetArguments(const Design& design);

}  // namespace railopt::robustness
