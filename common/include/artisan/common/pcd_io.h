#pragma once
/// @file
/// Reading and writing organized scans as PCD v0.7 files (DESIGN.md "Scan files").
///
/// Reader: FIELDS must contain x, y, z (TYPE F, SIZE 4 or 8, COUNT 1); `intensity` is optional
/// (any numeric type, COUNT 1; NaN where absent); every other field (rgb, rgba, normal_x,
/// curvature, label, `_` padding, ...) is skipped using its SIZE/TYPE/COUNT. WIDTH x HEIGHT is
/// the organized image (HEIGHT 1 = an unorganized cloud, read as a one-row scan). POINTS must
/// equal WIDTH*HEIGHT. VIEWPOINT tx ty tz qw qx qy qz is X_FS, the sensor pose in the file's
/// frame (identity when absent); the quaternion must be finite and non-zero and is normalised.
/// DATA ascii, binary and binary_compressed (PCL's LZF, field-major layout) are read.
/// x/y/z/intensity values are kept bit for bit (float32), NaN included; float64 fields are
/// rounded to float32.
///
/// Every problem throws artisan::Error with one line "<file>: <problem>".
///
/// Writer: FIELDS x y z intensity, float32, ascii (shortest round-trip decimal, so floats
/// survive exactly; NaN as "nan") or binary (little-endian), written atomically.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "artisan/common/organized_scan.h"

namespace artisan {

enum class PcdEncoding { kAscii, kBinary };

/// Guards against absurd headers: nothing is allocated for data before these checks (and a
/// check of the claimed size against the file's actual size) pass.
struct PcdReadLimits {
  /// Largest WIDTH*HEIGHT accepted. Default 10^8 points (1.6 GB of x y z intensity).
  std::size_t max_points = 100'000'000;
  /// Largest header (bytes up to and including the DATA line). Default 1 MiB.
  std::size_t max_header_bytes = 1 << 20;
};

/// Reads an organized (or HEIGHT 1 unorganized) PCD scan. scan.source = path.
OrganizedScan readPcd(const std::filesystem::path& path, const PcdReadLimits& limits = {});

/// The same reader over file content already in memory (for streams, archives and fuzzing):
/// same rules, same messages, with `source` in place of the file name; scan.source = source.
OrganizedScan readPcdFromMemory(std::string_view bytes, const std::string& source,
                                const PcdReadLimits& limits = {});

/// Writes `scan` (FIELDS x y z intensity float32, VIEWPOINT from scan.X_FS) atomically.
/// Throws artisan::Error if the scan's arrays do not match width*height or the file cannot be
/// written.
void writePcd(const std::filesystem::path& path, const OrganizedScan& scan,
              PcdEncoding encoding = PcdEncoding::kBinary);

}  // namespace artisan
