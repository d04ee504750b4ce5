#pragma once
/// @file
/// Cooperative cancellation of long work: Ctrl-C (SIGINT), SIGTERM and a wall-clock time limit.
///
/// One process-wide state: a flag that a signal handler sets (a lock-free atomic, so the
/// handler is async-signal-safe) and an optional deadline. Long loops call throwIfCancelled()
/// at points where stopping is clean (between frames, stages, views, path segments); it throws
/// artisan::Cancelled, which unwinds to `artisan`'s main. Nothing half-written survives: every
/// file is written atomically (atomic_file.h) and the command line removes the files a
/// cancelled command had already written (cli/cli_util.h OutputGuard).
///
/// Cancelled is not an artisan::Error: the input was fine, the work was stopped.

#include <stdexcept>
#include <string>
#include <string_view>

namespace artisan {

enum class CancelReason {
  kNone,         ///< carry on
  kInterrupted,  ///< SIGINT (Ctrl-C) or SIGTERM arrived, or requestCancel() was called
  kTimedOut,     ///< the time limit set by setTimeLimit() has passed
};

/// Thrown by throwIfCancelled(). what() is one line naming the reason and the work stopped.
class Cancelled : public std::runtime_error {
 public:
  Cancelled(CancelReason reason, const std::string& what)
      : std::runtime_error(what), reason_(reason) {}
  [[nodiscard]] CancelReason reason() const { return reason_; }

 private:
  CancelReason reason_;
};

/// SIGINT and SIGTERM request cancellation. The first signal only sets the flag (work stops at
/// the next clean point); the handler then restores the default action, so a second Ctrl-C
/// kills the process at once.
void installInterruptHandlers();

/// Stops long work `seconds` from now (wall clock); seconds <= 0 or infinite clears the limit.
/// Throws artisan::Error for NaN.
void setTimeLimit(double seconds);

/// The time limit set last, in seconds (0: none).
double timeLimitSeconds();

/// As if Ctrl-C had arrived (tests; a GUI's stop button).
void requestCancel();

/// Clears the flag and the time limit (tests).
void resetCancellation();

/// Why work should stop now, if it should. Cheap: one atomic load, plus a clock read when a
/// time limit is set.
CancelReason cancelReason();

/// Throws Cancelled when cancelReason() is not kNone; `during` names the work in the message,
/// e.g. "interrupted (Ctrl-C or SIGTERM) during planar segmentation".
void throwIfCancelled(std::string_view during);

}  // namespace artisan
