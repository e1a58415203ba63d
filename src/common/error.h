// Errors. Bad user input throws frdp::UserError (the CLI maps it to exit code 2) with a
// message that names the offending value and what would be right; broken internal
// invariants use FRDP_ASSERT, which throws frdp::InternalError.
//
//   FRDP_THROW_UNLESS(n >= 2, "axis '" + name + "' needs n >= 2 nodes, got " + std::to_string(n));
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace frdp {

/// Bad input from a user: a model, grid, parameter, file or option that is wrong.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken invariant inside frdp: a bug, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void ThrowInternal(const char* cond, const char* file, int line);
}  // namespace internal

/// Formats its arguments with operator<< into one string.
template <typename... Args>
std::string Str(const Args&... args) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << args);
  return os.str();
}

/// A number in at most `digits` significant digits ("0.4", not "0.40000000000000002").
inline std::string Short(double v, int digits = 6) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace frdp

#define FRDP_THROW_UNLESS(cond, msg)        \
  do {                                      \
    if (!(cond)) throw ::frdp::UserError(msg); \
  } while (0)

#define FRDP_ASSERT(cond)                                                  \
  do {                                                                     \
    if (!(cond)) ::frdp::internal::ThrowInternal(#cond, __FILE__, __LINE__); \
  } while (0)
