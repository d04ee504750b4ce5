#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "artisan/modeling/extraction.h"

namespace artisan::modeling {
namespace {

struct Case {
  const char* description;
  CylinderRefinement refinement;
  double sigma_m;
  double tolerance_m;  // on the radius
};

/// Points of a pipe seen from the origin with Gaussian noise along each ray: exactly the
/// measurement model of a scanner.
std::vector<Eigen::Vector3d> pipePoints(double radius, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d c(5.0, 0.0, 0.0);  // axis along y through (5, 0, 0)
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> pts;
  const double step = 0.0041;  // Perceptron angular spacing, rad
  for (double el = -0.03; el <= 0.03; el += step) {
    for (double az = -0.04; az <= 0.04; az += step) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::sin(az), std::sin(el)).normalized();
      const Eigen::Vector3d dp = d - d.dot(axis) * axis;
      const Eigen::Vector3d wp = -c + c.dot(axis) * axis;
      const double a = dp.squaredNorm();
      const double b = 2 * wp.dot(dp);
      const double cc = wp.squaredNorm() - radius * radius;
      const double disc = b * b - 4 * a * cc;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      pts.push_back((t + noise(rng)) * d);
    }
  }
  return pts;
}

TEST(FitCylinder, RecoversRadiusAlongRays) {
  const Case cases[] = {
      {"noise-free, orthogonal", CylinderRefinement::kOrthogonal, 1e-5, 1e-3},
      {"noise-free, along rays", CylinderRefinement::kAlongRay, 1e-5, 1e-3},
      // 6 cm / sqrt(16): one pipe, ~100 points: a few-mm radius sigma is expected.
      {"paper noise after averaging, along rays", CylinderRefinement::kAlongRay, 0.015, 0.02},
  };
  for (const Case& c : cases) {
    const double radius = 0.13;
    const auto pts = pipePoints(radius, c.sigma_m, 3);
    ExtractionParams params;
    params.refinement = c.refinement;
    const CylinderFitResult fit = fitCylinder(pts, Eigen::Vector3d::Zero(), c.sigma_m, params);
    ASSERT_TRUE(fit.ok) << c.description << ": " << fit.reason;
    EXPECT_NEAR(fit.cylinder.radius_m, radius, c.tolerance_m) << c.description;
    EXPECT_NEAR(std::abs(fit.cylinder.axis_direction_F.y()), 1.0, 0.01) << c.description;
    std::printf("%s: r=%.4f rq=%.4f rms=%.4f n=%zu\n", c.description, fit.cylinder.radius_m,
                fit.cylinder.radius_quadric_m, fit.rms_m, pts.size());
  }
}

}  // namespace
}  // namespace artisan::modeling
