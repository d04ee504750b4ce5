// ThreadSanitizer canary (built only with ARTISAN_SANITIZE=thread; run by scripts/ci-sanitizers).
// It checks that the TSan set-up can see a race in a tbb::parallel_for body at all, with
// oneTBB uninstrumented: `tsan_canary clean` fills disjoint rows after stating the fork and
// join as the ray casting does (must exit 0), `tsan_canary racy` also adds every row's size
// to one shared int (TSan must report it and exit non-zero).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "artisan/common/thread_sanitizer.h"

int main(int argc, char** argv) {
  const bool racy = argc == 2 && std::strcmp(argv[1], "racy") == 0;
  if (argc != 2 || (!racy && std::strcmp(argv[1], "clean") != 0)) {
    std::fprintf(stderr, "usage: tsan_canary clean|racy\n");
    return 2;
  }
  constexpr int kRows = 512, kCols = 256;
  long checksum = 0;
  for (int repeat = 0; repeat < 20; ++repeat) {
    std::vector<int> image(static_cast<std::size_t>(kRows) * kCols, 0);
    int shared_rows = 0;
    const artisan::TsanForkJoin sync;
    sync.fork();
    tbb::task_arena arena(tbb::task_arena::automatic);
    arena.execute([&] {
      sync.enter();
      tbb::parallel_for(tbb::blocked_range<int>(0, kRows), [&](const tbb::blocked_range<int>& r) {
        sync.enter();
        for (int row = r.begin(); row != r.end(); ++row) {
          for (int col = 0; col < kCols; ++col) {
            image[static_cast<std::size_t>(row) * kCols + col] = row + col + repeat;
          }
        }
        if (racy) shared_rows += static_cast<int>(r.size());
        sync.leave();
      });
      sync.leave();
    });
    sync.join();
    for (const int v : image) checksum += v;
    checksum += shared_rows;
  }
  std::printf("tsan_canary %s: checksum %ld\n", racy ? "racy" : "clean", checksum);
  return 0;
}
