// Values as the JSON documents write them: a parameter value as its own JSON
// type, a number that is not finite as null (JSON has no NaN).
#pragma once

#include <nlohmann/json.hpp>

#include <railopt/model/model.h>
#include <railopt/model/parameter.h>

namespace railopt::runner {

nlohmann::json ValueJson(const ParameterValue& value);
nlohmann::json NumberJson(double value);
// {"name": value, ...} in the model's order, NaN as null.
nlohmann::json MetricsJson(const Metrics& metrics);

}  // namespace railopt::runner
