// The names of an enum's values, written once in a table beside the enum and
// used wherever a value meets text: study files, JSON, CSV, the case database,
// messages. A table lists each value once; its order is the order in which the
// names are shown (a choice key's allowed values, an error's "expected ...").
//
// An enum read from a study file (a choice key, ParameterSet::Choice<E>) makes
// its table known by argument-dependent lookup, a function EnumNames(E) in the
// enum's namespace:
//
//   enum class ValveKind { kSpool, kBangBang };
//   inline constexpr EnumName<ValveKind> kValveKindNames[] = {
//       {ValveKind::kSpool, "spool"}, {ValveKind::kBangBang, "bang-bang"}};
//   constexpr std::span<const EnumName<ValveKind>> EnumNames(ValveKind) {
//     return kValveKindNames;
//   }
//
// An outcome written by one library (a study's status, an optimizer's
// termination) keeps its table in its .cc file behind its ToString, and a
// Parse function where a recorded name is read back.
#pragma once

#include <iterator>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <railopt/core/error.h>

namespace railopt {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// An enum with a table found by argument-dependent lookup (see the top).
template <typename E>
concept NamedEnum = std::is_enum_v<E> && requires(E value) {
  { EnumNames(value) } -> std::convertible_to<std::span<const EnumName<E>>>;
};

// The enum type of a table (an array or span of EnumName).
template <typename Names>
using EnumOf = std::remove_cvref_t<decltype(std::data(std::declval<const Names&>())->value)>;

// The name of `value`; a value missing from its table is a bug.
template <typename Names>
const char* EnumToName(const Names& names, EnumOf<Names> value) {
  for (const auto& entry : names) {
    if (entry.value == value) return entry.name;
  }
  RAILOPT_CHECK(false, "an enum value has no name in its table");
  return "";
}

// The value named `name`; none when the table has no such name.
template <typename Names>
std::optional<EnumOf<Names>> EnumFromName(const Names& names, std::string_view name) {
  for (const auto& entry : names) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// Every name, in the table's order.
template <typename Names>
std::vector<std::string> EnumNameList(const Names& names) {
  std::vector<std::string> list;
  for (const auto& entry : names) list.emplace_back(entry.name);
  return list;
}

}  // namespace railopt
