#pragma once
// Failure kinds of fbm (see STYLE.md, "API shape"):
//  1. bad user input or configuration -> throw fbm::Error (the CLI turns it into exit code 2);
//  2. algorithmic outcomes            -> data in a Result, never an exception;
//  3. broken internal invariants      -> FBM_CHECK, which aborts with file and line.

#include <stdexcept>
#include <string>

namespace fbm {

// Bad input from a user: the message names the file (or option), the field and what was expected,
// and fits on one line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

namespace internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition);
}  // namespace internal

}  // namespace fbm

// Aborts with file, line and the failed condition. For invariants only, never for user input.
#define FBM_CHECK(condition)                                           \
  do {                                                                 \
    if (!(condition)) {                                                \
      ::fbm::internal::CheckFailed(__FILE__, __LINE__, #condition);    \
    }                                                                  \
  } while (false)
