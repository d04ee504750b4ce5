#pragma once
/// @file
/// Artisan's three tiers of failure (see docs/notation.md):
///  1. bad input throws artisan::Error with the offending value in the message
///     (ARTISAN_THROW_UNLESS / ARTISAN_THROW);
///  2. a broken internal invariant aborts (ARTISAN_DEMAND);
///  3. `artisan`'s main has the one catch that prints a one-line error and exits non-zero.
/// Expected outcomes ("no path", "fit rejected") are result values, never exceptions.

#include <sstream>
#include <stdexcept>
#include <string>

namespace artisan {

/// The one exception type for bad input. what() is a single line.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] void demandFailed(const char* condition, const char* file, int line);

template <typename... Args>
std::string concat(const Args&... args) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << args);
  return out.str();
}
}  // namespace internal

}  // namespace artisan

/// Throws artisan::Error whose message is the streamed arguments.
#define ARTISAN_THROW(...) throw ::artisan::Error(::artisan::internal::concat(__VA_ARGS__))

/// Throws artisan::Error unless `condition` holds; the message is the streamed arguments,
/// which should name the offending value, e.g.
///   ARTISAN_THROW_UNLESS(radius_m > 0, path, ": radius must be > 0, got ", radius_m);
#define ARTISAN_THROW_UNLESS(condition, ...) \
  do {                                       \
    if (!(condition)) ARTISAN_THROW(__VA_ARGS__); \
  } while (false)

/// Aborts with a message when an internal invariant is broken (a bug, not bad input).
#define ARTISAN_DEMAND(condition)                                              \
  do {                                                                         \
    if (!(condition)) ::artisan::internal::demandFailed(#condition, __FILE__, __LINE__); \
  } while (false)
