#pragma once

/// @file
/// Happens-before edges for ThreadSanitizer where the synchronisation is done by a library it
/// cannot see. Debian's oneTBB and Embree are not TSan-instrumented, so the fork and join that
/// a tbb::parallel_for guarantees (everything written before it is visible in its bodies, and
/// everything its bodies wrote is visible after it) are invisible to TSan, and every access
/// our loop bodies make to data the calling thread wrote would be reported as a race. These
/// calls state those edges, so that TSan checks the loop bodies against each other instead of
/// being told to ignore whole libraries. Outside a TSan build they compile to nothing.

#if defined(__SANITIZE_THREAD__)
#define ARTISAN_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define ARTISAN_THREAD_SANITIZER 1
#endif
#endif

#ifdef ARTISAN_THREAD_SANITIZER
#include <sanitizer/tsan_interface.h>
#endif

namespace artisan {

/// The calling thread's writes so far happen before any later `tsanAcquire(sync)`.
inline void tsanRelease([[maybe_unused]] const void* sync) {
#ifdef ARTISAN_THREAD_SANITIZER
  __tsan_release(const_cast<void*>(sync));
#endif
}

/// Everything released on `sync` so far happens before the calling thread's next access.
inline void tsanAcquire([[maybe_unused]] const void* sync) {
#ifdef ARTISAN_THREAD_SANITIZER
  __tsan_acquire(const_cast<void*>(sync));
#endif
}

/// A fork-join region run by a scheduler TSan cannot see: `fork()` on the calling thread
/// before the region, `enter()` and `leave()` around each task body, `join()` on the calling
/// thread after the region.
class TsanForkJoin {
 public:
  void fork() const { tsanRelease(&fork_); }
  void enter() const { tsanAcquire(&fork_); }
  void leave() const { tsanRelease(&join_); }
  void join() const { tsanAcquire(&join_); }

 private:
  char fork_ = 0;
  char join_ = 0;
};

}  // namespace artisan
