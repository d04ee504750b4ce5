// Fuzzes the PCD reader (artisan::readPcdFromMemory, the code behind readPcd and `artisan
// model`): any bytes either give a well-formed scan or throw artisan::Error. Anything else
// (another exception, a crash, a sanitizer report, a huge allocation) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const artisan::OrganizedScan scan = artisan::readPcdFromMemory(bytes, "fuzz.pcd");
    ARTISAN_DEMAND(scan.width >= 1 && scan.height >= 1);
    ARTISAN_DEMAND(scan.p_FP.size() == scan.size());
    ARTISAN_DEMAND(scan.intensity.size() == scan.size());
    // Data cannot be larger than the input: every point takes at least one byte of it (ascii
    // and binary) or one 88th of a byte (LZF's best ratio).
    ARTISAN_DEMAND(scan.size() <= 88 * size);
    // The sensor pose is a finite rigid transform.
    ARTISAN_DEMAND(scan.X_FS.matrix().allFinite());
    const Eigen::Matrix3d R = scan.X_FS.linear();
    ARTISAN_DEMAND((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  } catch (const artisan::Error&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
