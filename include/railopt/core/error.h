// Three tiers of errors (see docs/architecture.md):
//  1. an internal invariant that fails is a bug: RAILOPT_CHECK aborts with a message;
//  2. bad user input throws UserError, which names the file, line and key and the
//     valid range; the CLI maps it to exit code 2;
//  3. an expected numerical outcome (unstable design, integrator failure, NaN) is
//     not an exception at all but a status in the model's Evaluation.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace railopt {

// Where a user-supplied value came from: a file and line, or the command line.
struct SourceLocation {
  std::string file;  // path as the user gave it; "<command line>" for --set
  int line = 0;      // 1-based; 0 when unknown
  std::string ToString() const;
};

// Bad user input. what() reads "FILE:LINE: key 'KEY': MESSAGE".
class UserError : public std::runtime_error {
 public:
  UserError(const SourceLocation& where, const std::string& key, const std::string& message);
  explicit UserError(const std::string& message);

  const SourceLocation& where() const { return where_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string key_;
  std::string message_;
};

[[noreturn]] void InternalCheckFailed(const char* condition, const char* file, int line,
                                      const std::string& message);

}  // namespace railopt

// Internal invariant: a failure is a bug in railopt, never a user error.
#define RAILOPT_CHECK(condition, message)                                                        \
  do {                                                                                           \
    if (!(condition)) ::railopt::InternalCheckFailed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
