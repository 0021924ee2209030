// A JSON value held by value, for headers that should not include
// nlohmann/json.hpp: the study result (runner/study/run.h) is included by
// every kind and most of the runner, the JSON library by the files that read
// or write JSON only. Dereference it (*value, value->) where json.hpp is included.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>

namespace railopt::runner {

class JsonValue {
 public:
  JsonValue();                      // an empty object
  JsonValue(nlohmann::json value);  // NOLINT(google-explicit-constructor): a JSON value
  JsonValue(const JsonValue& other);
  JsonValue(JsonValue&& other) noexcept;
  JsonValue& operator=(const JsonValue& other);
  JsonValue& operator=(JsonValue&& other) noexcept;
  ~JsonValue();

  nlohmann::json& operator*() { return *value_; }
  const nlohmann::json& operator*() const { return *value_; }
  nlohmann::json* operator->() { return value_.get(); }
  const nlohmann::json* operator->() const { return value_.get(); }

 private:
  std::unique_ptr<nlohmann::json> value_;
};

}  // namespace railopt::runner
