#include <railopt/runner/base/json_value.h>

#include <nlohmann/json.hpp>

namespace railopt::runner {

JsonValue::JsonValue() : value_(std::make_unique<nlohmann::json>(nlohmann::json::object())) {}
JsonValue::JsonValue(nlohmann::json value)
    : value_(std::make_unique<nlohmann::json>(std::move(value))) {}
JsonValue::JsonValue(const JsonValue& other)
    : value_(std::make_unique<nlohmann::json>(*other.value_)) {}
// A moved-from value is an empty object again, never a null pointer.
JsonValue::JsonValue(JsonValue&& other) noexcept : JsonValue() { value_.swap(other.value_); }
JsonValue& JsonValue::operator=(const JsonValue& other) {
  *value_ = *other.value_;
  return *this;
}
JsonValue& JsonValue::operator=(JsonValue&& other) noexcept {
  value_.swap(other.value_);
  return *this;
}
JsonValue::~JsonValue() = default;

}  // namespace railopt::runner
