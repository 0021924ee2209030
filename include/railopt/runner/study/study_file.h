// Study files (TOML). A *model study* names a registered model and sets its
// parameters by dotted path; `include` lists parameter data files loaded first.
// Every value is checked against the model's schema: unknown key, wrong type,
// out-of-range value, non-finite number or a unit of the wrong dimension is a
// UserError naming the file, line and key.
//
//   [study]
//   model = "airmass"               # registered model name
//   name = "airmass"                # optional, default: the file's stem
//   description = "..."
//   include = ["data/table-4.5.1.toml"]
//   [actuator]
//   kf = 0.0003                     # in the key's unit (railopt keys lists it)
//   dead_volume = "2.5 in^3"        # or a string with a unit, converted
//
// Tables named `study` and `data` hold metadata in any file and are not parameters.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/model/parameter.h>

namespace railopt::runner {

// One `key = value` as written, before it is checked against a schema.
struct Assignment {
  std::string key;
  ParameterValue value;
  SourceLocation where;
};

struct ModelStudy {
  std::string path;        // as given
  std::string model_name;  // registered model
  std::string name;
  std::string description;
  std::vector<Assignment> assignments;  // includes first, then the file's own, in order
};

// Reads a model study file (kind "evaluate"). Throws UserError; for a study
// of another kind, "PATH is a pareto study; TAKER takes a model study such as
// its model, vehicle.toml".
ModelStudy LoadModelStudy(const std::string& path, std::string_view taker = "this");

// Parses `KEY=VALUE` of --set. VALUE is read as a TOML value (number, boolean,
// quoted string); anything else is taken as a bare string (`actuator.mode=ideal`).
Assignment ParseOverride(const std::string& text);

// A model with its parameters resolved: schema defaults, then the study's
// assignments, then overrides. Strings given for real parameters are read as
// "NUMBER UNIT" and converted to the key's unit.
struct ResolvedModel {
  std::unique_ptr<Model> model;
  ParameterSet parameters;
};
ResolvedModel Resolve(const ModelStudy& study, const std::vector<Assignment>& overrides);

// Applies one assignment (with unit conversion) to a parameter set.
void Apply(const Assignment& assignment, ParameterSet* parameters);

// Path of `relative` resolved against the directory of `file` (absolute paths pass).
std::string RelativeTo(const std::string& file, const std::string& relative);

}  // namespace railopt::runner
