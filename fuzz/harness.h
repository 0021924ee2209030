// What every fuzz target shares (docs/fuzzing.md): the harness contract. A
// UserError is bad input reported as the project's standard asks (file, line,
// key), so it is an accepted outcome; any other exception escapes the harness
// and libFuzzer (or the replay driver) reports it as a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <railopt/core/error.h>

namespace railopt::fuzz {

// The fuzzer's bytes as text.
inline std::string_view Text(const uint8_t* data, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Runs `body`, accepting a UserError and nothing else.
template <typename Body>
void AcceptUserErrors(Body&& body) {
  try {
    body();
  } catch (const UserError&) {
    // Bad input, correctly reported.
  }
}

}  // namespace railopt::fuzz

// Each target defines it; libFuzzer (or replay_main.cc) calls it once per input.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
