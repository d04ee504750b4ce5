#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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
/// `azimuth_half_rad` sets the length of pipe seen (0.04: 0.4 m at 5 m).
std::vector<Eigen::Vector3d> pipePoints(double radius, double sigma, unsigned seed,
                                        double azimuth_half_rad = 0.04) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d c(5.0, 0.0, 0.0);  // axis along y through (5, 0, 0)
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> pts;
  const double step = 0.0041;  // Perceptron angular spacing, rad
  for (double el = -0.03; el <= 0.03; el += step) {
    for (double az = -azimuth_half_rad; az <= azimuth_half_rad; az += step) {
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

// A 1" pipe (r 1.27 cm) 5 m away is one or two pixels wide: its points are a strip along the
// axis, which every cylinder tangent to it explains, so the fit may settle at any radius. The
// radius-sigma test rejects it rather than report the radius it happened to reach.
TEST(FitCylinder, AStripOfPointsDoesNotDetermineTheRadius) {
  const double radius = 0.0127;
  const double sigma = 0.015;  // the paper's 6 cm after 16-frame averaging
  ExtractionParams params;
  params.refinement = CylinderRefinement::kAlongRay;
  ExtractionParams unchecked = params;
  unchecked.max_radius_sigma_ratio = std::numeric_limits<double>::infinity();
  int undetermined = 0;
  int wrong_without_test = 0;
  constexpr int kSeeds = 10;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const auto pts = pipePoints(radius, sigma, seed, 0.2);
    ASSERT_GE(pts.size(), 60u);
    const CylinderFitResult fit = fitCylinder(pts, Eigen::Vector3d::Zero(), sigma, params);
    if (fit.ok) {
      // Accepted only near the true radius.
      EXPECT_LE(std::abs(fit.cylinder.radius_m - radius), radius) << "seed " << seed;
    } else if (fit.reason.rfind("radius not determined", 0) == 0) {
      ++undetermined;
    }
    const CylinderFitResult loose = fitCylinder(pts, Eigen::Vector3d::Zero(), sigma, unchecked);
    if (loose.ok && std::abs(loose.cylinder.radius_m - radius) > radius) ++wrong_without_test;
  }
  std::printf(
      "strip of a 1\" pipe, %d seeds: %d rejected as undetermined; without the test %d "
      "accepted with the radius off by more than 100%%\n",
      kSeeds, undetermined, wrong_without_test);
  // The case shows something: without the test some fits are accepted far off.
  EXPECT_GT(wrong_without_test, 0);
  EXPECT_GT(undetermined, 0);
}

}  // namespace
}  // namespace artisan::modeling
