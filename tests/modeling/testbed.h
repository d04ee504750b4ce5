#pragma once
/// The paper's experimental testbed (Figures 3-4, Table 1), rebuilt from its description: a flat
/// background F, pipes A (r 4.8 cm) and B (r 8.0 cm) forming a T-joint, and pipe C (r 13.0 cm)
/// beneath them, partly occluded, at 5-6 m from a Perceptron-like scanner (256 x 256, 60 deg).

#include "synthetic_scan.h"

namespace artisan::modeling::testing {

inline constexpr double kRadiusA = 0.048;
inline constexpr double kRadiusB = 0.080;
inline constexpr double kRadiusC = 0.130;

struct Testbed {
  Scene scene;
  SphericalScanner scanner;
  Eigen::Vector3d wall_normal{-1, 0, 0};  ///< towards the sensor
  double wall_offset_m = -6.0;            ///< n.x = d
};

/// World z up, the scanner at the origin looking along +x. `sigma_m` per frame.
inline Testbed makeTestbed(double sigma_m) {
  Testbed t;
  // F: the wall behind, 6 m away.
  t.scene.rectangles.push_back(
      {Eigen::Vector3d(6.0, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4.0, 4.0});
  // B: horizontal along y at 5.0 m; A: vertical, from B's axis upwards (the T-joint).
  t.scene.cylinders.push_back(
      {Eigen::Vector3d(5.0, -1.4, 0.0), Eigen::Vector3d::UnitY(), kRadiusB, 2.8});
  t.scene.cylinders.push_back(
      {Eigen::Vector3d(5.0, 0.4, 0.0), Eigen::Vector3d::UnitZ(), kRadiusA, 1.3});
  // C: beneath, behind B, partly occluded by it.
  t.scene.cylinders.push_back(
      {Eigen::Vector3d(5.5, -1.4, -0.22), Eigen::Vector3d::UnitY(), kRadiusC, 2.8});
  t.scanner.sigma_m = sigma_m;
  t.scanner.X_FS = lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  return t;
}

}  // namespace artisan::modeling::testing
