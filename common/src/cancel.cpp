#include "artisan/common/cancel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>

#include "artisan/common/error.h"

namespace artisan {
namespace {

using Clock = std::chrono::steady_clock;

// Lock-free, so safe to store from a signal handler.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> g_has_deadline{false};
std::atomic<Clock::rep> g_deadline_ticks{0};
std::atomic<double> g_limit_s{0.0};

extern "C" void onInterrupt(int signal_number) {
  g_interrupted.store(true, std::memory_order_relaxed);
  std::signal(signal_number, SIG_DFL);  // a second signal takes the default action
}

}  // namespace

void installInterruptHandlers() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

void setTimeLimit(double seconds) {
  ARTISAN_THROW_UNLESS(!std::isnan(seconds), "time limit must be a number of seconds, got NaN");
  if (!(seconds > 0) || std::isinf(seconds)) {
    g_has_deadline.store(false);
    g_limit_s.store(0.0);
    return;
  }
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                         std::min(seconds, 1e9)));  // 30 years: no overflow of the tick count
  g_deadline_ticks.store(deadline.time_since_epoch().count());
  g_limit_s.store(seconds);
  g_has_deadline.store(true);
}

double timeLimitSeconds() { return g_limit_s.load(); }

void requestCancel() { g_interrupted.store(true); }

void resetCancellation() {
  g_interrupted.store(false);
  g_has_deadline.store(false);
  g_limit_s.store(0.0);
}

CancelReason cancelReason() {
  if (g_interrupted.load(std::memory_order_relaxed)) return CancelReason::kInterrupted;
  if (g_has_deadline.load(std::memory_order_relaxed) &&
      Clock::now().time_since_epoch().count() >= g_deadline_ticks.load(std::memory_order_relaxed))
    return CancelReason::kTimedOut;
  return CancelReason::kNone;
}

void throwIfCancelled(std::string_view during) {
  const CancelReason reason = cancelReason();
  if (reason == CancelReason::kNone) return;
  std::string what = reason == CancelReason::kInterrupted
                         ? "interrupted (Ctrl-C or SIGTERM)"
                         : internal::concat("timed out (time limit ", g_limit_s.load(), " s)");
  what += " during ";
  what += during;
  throw Cancelled(reason, what);
}

}  // namespace artisan
