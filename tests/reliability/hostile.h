#pragma once
/// Helpers for the hostile-input tests: scratch directories, files from bytes, simple synthetic
/// scans, and running the `artisan` binary. Independent of sensorsim/ and of the other modules'
/// test helpers on purpose.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "../test_files.h"
#include "artisan/common/organized_scan.h"

namespace artisan::reliability {

namespace fs = std::filesystem;

/// A fresh, empty folder for one test, unique per process.
inline fs::path scratchDir(const std::string& name) {
  return test_files::scratchDir("reliability", name);
}
using test_files::readBytes;
using test_files::writeBytes;

/// Every file in `dir`, recursively (to prove no temporary or partial file was left).
inline std::vector<std::string> listFiles(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) names.push_back(fs::relative(entry.path(), dir).string());
  }
  return names;
}

/// A PCD header for FIELDS x y z (float32) with the given size and DATA mode.
inline std::string pcdHeader(const std::string& width, const std::string& height,
                             const std::string& data, const std::string& points = "") {
  std::string h =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
      width + "\nHEIGHT " + height + "\nVIEWPOINT 0 0 0 1 0 0 0\n";
  if (!points.empty()) h += "POINTS " + points + "\n";
  return h + "DATA " + data + "\n";
}

/// A spherical-grid scan (the Perceptron's geometry, smaller): sensor at the origin looking
/// along +x, `size` x `size` pixels over 40 x 40 degrees, every ray hitting the plane x = 5 m
/// (a wall facing the sensor) with Gaussian range noise `sigma_m` from a locally seeded
/// generator. Pixels for which `keep(row, col)` is false have no return.
template <typename Keep>
OrganizedScan wallScan(int size, double sigma_m, unsigned seed, Keep keep) {
  OrganizedScan scan = OrganizedScan::empty(size, size);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  const double fov_rad = 40.0 * M_PI / 180.0;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      const double elevation = fov_rad * (0.5 - (r + 0.5) / size);
      const double azimuth = fov_rad * (0.5 - (c + 0.5) / size);
      const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const double range = 5.0 / d.x() + (sigma_m > 0 ? noise(rng) : 0.0);
      if (!keep(r, c)) continue;
      const std::size_t i = scan.index(r, c);
      scan.p_FP[i] = (range * d).cast<float>();
      scan.intensity[i] = 0.5f;
    }
  }
  scan.source = "wallScan";
  return scan;
}

inline OrganizedScan wallScan(int size, double sigma_m, unsigned seed) {
  return wallScan(size, sigma_m, seed, [](int, int) { return true; });
}

/// A world of one accepted plane, the wall y = 0 for x in [0.1, 3], z in [-1, 1]: it separates
/// planar3's start -1,0,0 from its goal 1,0,0 (robots/planar3.urdf), so no path exists.
inline const std::string kWallAcrossThePlanarArmWorld =
    R"({"format":"artisan-world","version":1,"primitives":[{"id":"wall-1",)"
    R"("type":"plane","normal":[0,1,0],"offset":0,"status":"accepted",)"
    R"("boundary":[[0.1,0,-1],[3,0,-1],[3,0,1],[0.1,0,1]]}]})";

#ifdef ARTISAN_CLI
struct CliResult {
  int exit_code = -1;
  std::string stderr_text;
};

/// Runs `artisan ARGS`, capturing stderr (stdout is discarded).
inline CliResult runCli(const std::string& args, const fs::path& scratch) {
  const fs::path err = scratch / ".stderr.txt";
  const std::string cmd =
      std::string(ARTISAN_CLI) + " " + args + " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stderr_text = readBytes(err);
  fs::remove(err);
  return result;
}

/// Exit `exit_code` and exactly one line on stderr, starting with `prefix` and containing each
/// of `parts`.
inline void expectOneLine(const CliResult& r, int exit_code, const std::string& prefix,
                          std::initializer_list<std::string> parts) {
  EXPECT_EQ(r.exit_code, exit_code) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.rfind(prefix, 0), 0u) << r.stderr_text;
  for (const std::string& part : parts)
    EXPECT_NE(r.stderr_text.find(part), std::string::npos) << r.stderr_text;
  const auto newline = r.stderr_text.find('\n');
  EXPECT_TRUE(newline == std::string::npos || newline + 1 == r.stderr_text.size()) << r.stderr_text;
}

/// Bad input: exit 1, one line "artisan: error: ..." containing `message`.
inline void expectBadInput(const CliResult& r, const std::string& message) {
  expectOneLine(r, 1, "artisan: error: ", {message});
}
#endif

}  // namespace artisan::reliability
