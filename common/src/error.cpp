#include "artisan/common/error.h"

#include <cstdio>
#include <cstdlib>

namespace artisan::internal {

void demandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "artisan: internal error: DEMAND(%s) failed at %s:%d\n", condition, file,
               line);
  std::abort();
}

}  // namespace artisan::internal
