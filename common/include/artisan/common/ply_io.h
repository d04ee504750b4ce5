#pragma once
/// @file
/// Reading unorganized point clouds from PLY files (Stanford polygon format, version 1.0), and
/// writing them: DESIGN.md "it also reads unorganized PCD/PLY clouds where a stage can use
/// them" (e.g. `artisan plan --obstacle-points`, `artisan model --unexplained-points`).
///
/// Reader: `format ascii 1.0`, `binary_little_endian 1.0` or `binary_big_endian 1.0`; any
/// elements in any order, each property any PLY scalar type (char/int8 ... double/float64) or
/// a list (faces); `comment` and `obj_info` lines are ignored. The `vertex` element must have
/// scalar properties x, y and z; `intensity` (or `scalar_intensity`, `reflectance`) is kept when
/// present (NaN otherwise); every other property and element is skipped. The cloud is returned
/// as a one-row OrganizedScan (height 1, width = vertex count, X_FS = identity), the same as an
/// unorganized PCD. NaN coordinates are kept (no return, as in PCD); an infinite coordinate is
/// an error. Bytes after the last element other than whitespace are an error (a wrong count).
///
/// Every problem throws artisan::Error with one line "<file>: <problem>"; claimed sizes are
/// checked against the bytes actually present before anything is allocated.
///
/// PLY has no standard for a sensor pose; a cloud read from PLY has no viewpoint. There is no
/// Debian-packaged PLY library other than through PCL (bench-only here) or assimp (a mesh
/// importer that drops unknown properties and whose errors cannot be reported per vertex), so
/// this strict reader is the project's own, and is fuzzed (fuzz/ply_fuzzer.cpp).

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "artisan/common/organized_scan.h"

namespace artisan {

struct PlyReadLimits {
  /// Largest vertex count accepted. Default 10^8 (at most 2^31 - 1: a scan's width is an int).
  std::size_t max_points = 100'000'000;
  /// Largest header (bytes up to and including `end_header`). Default 1 MiB.
  std::size_t max_header_bytes = 1 << 20;
};

/// Reads the vertices of a PLY file as an unorganized cloud. scan.source = path.
OrganizedScan readPly(const std::filesystem::path& path, const PlyReadLimits& limits = {});

/// The same reader over content in memory, with `source` naming it in messages.
OrganizedScan readPlyFromMemory(std::string_view bytes, const std::string& source,
                                const PlyReadLimits& limits = {});

/// Reads an unorganized (or organized) cloud from .ply or .pcd by its extension; the points
/// with finite coordinates, in the file's frame. Throws artisan::Error for other extensions.
std::vector<Eigen::Vector3d> readCloudPoints(const std::filesystem::path& path);

/// Writes `p_F` as a binary little-endian PLY (vertex x y z float32), atomically. Throws
/// artisan::Error for a non-finite point or when the file cannot be written.
void writePly(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& p_F);

}  // namespace artisan
