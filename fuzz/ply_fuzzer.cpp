// Fuzzes the PLY reader (artisan::readPlyFromMemory, the code behind readPly, `artisan plan
// --obstacle-points`): any bytes either give a well-formed cloud or throw artisan::Error.
// Anything else (another exception, a crash, a sanitizer report, a huge allocation) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "artisan/common/error.h"
#include "artisan/common/ply_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const artisan::OrganizedScan scan = artisan::readPlyFromMemory(bytes, "fuzz.ply");
    ARTISAN_DEMAND(scan.height == 1 || scan.size() == 0);
    ARTISAN_DEMAND(scan.p_FP.size() == scan.size());
    ARTISAN_DEMAND(scan.intensity.size() == scan.size());
    // Every vertex takes at least one byte of the input.
    ARTISAN_DEMAND(scan.size() <= size);
    for (const Eigen::Vector3f& p : scan.p_FP) {
      for (int c = 0; c < 3; ++c) ARTISAN_DEMAND(!std::isinf(p[c]));
    }
  } catch (const artisan::Error&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
