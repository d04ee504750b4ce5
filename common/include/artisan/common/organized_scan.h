#pragma once
/// @file
/// The organized scan: Artisan's interchange type between the sensor (or a real scanner's
/// file) and the modeling core. See DESIGN.md "Scan files".

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace artisan {

/// An organized range scan in a frame F (the scan file's frame; the world W for simulated
/// scans). Row-major, row 0 at the top of the image.
struct OrganizedScan {
  int width = 0;   ///< columns
  int height = 0;  ///< rows
  /// p_FP per pixel, metres, in frame F. NaN components mark a pixel with no return.
  std::vector<Eigen::Vector3f> p_FP;
  /// Reflectance / intensity per pixel, unitless (sensor-specific scale). NaN where unknown.
  std::vector<float> intensity;
  /// Sensor pose in F (the PCD VIEWPOINT): maps sensor-frame coordinates to F.
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  /// Where the scan came from (file path or a generator's description), for messages.
  std::string source;

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(width) * height; }
  [[nodiscard]] std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * width + col;
  }
  [[nodiscard]] bool valid(std::size_t i) const {
    const Eigen::Vector3f& p = p_FP[i];
    return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
  }
  [[nodiscard]] std::size_t countValid() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p_FP.size(); ++i) n += valid(i) ? 1 : 0;
    return n;
  }
  /// Allocates width*height pixels, all with no return.
  static OrganizedScan empty(int width, int height) {
    OrganizedScan scan;
    scan.width = width;
    scan.height = height;
    const float nan = std::nanf("");
    scan.p_FP.assign(scan.size(), Eigen::Vector3f(nan, nan, nan));
    scan.intensity.assign(scan.size(), nan);
    return scan;
  }
};

}  // namespace artisan
