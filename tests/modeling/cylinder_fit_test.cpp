#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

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

/// The rays' hits on the front face (x = 5 - half_width) of a square post below the pipe of
/// pipePoints (axis y through (5, 0, 0)): y within [y0, y0 + 2 half_width], z from the pipe's
/// bottom down to z_low, with the same range noise. A strip of it merged into a pipe's region.
std::vector<Eigen::Vector3d> postPoints(double pipe_radius, double half_width, double y0,
                                        double z_low, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Eigen::Vector3d> pts;
  const double x_face = 5.0 - half_width;
  const double step = 0.0041;
  for (double el = -0.2; el <= 0.0; el += step) {
    for (double az = -0.2; az <= 0.2; az += step) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::sin(az), std::sin(el)).normalized();
      const double t = x_face / d.x();
      const Eigen::Vector3d p = t * d;
      if (p.y() < y0 || p.y() > y0 + 2 * half_width || p.z() > -pipe_radius || p.z() < z_low) {
        continue;
      }
      pts.push_back((t + noise(rng)) * d);
    }
  }
  return pts;
}

// Testbed seed 1 at the paper's noise: pipe B's region also held a 42-pixel strip of the post
// below it, and the least-squares fit went to a radius of 562 m. The trimmed fit leaves the
// strip out and finds the pipe; the strip's points are the ones it marks as strays.
TEST(FitCylinderTrimmed, LeavesOutAPostStripMergedIntoThePipe) {
  const double radius = 0.08;
  const double sigma = 0.015;  // 6 cm / sqrt(16)
  ExtractionParams params;
  int standard_lost = 0;
  constexpr int kSeeds = 5;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    std::vector<Eigen::Vector3d> pts = pipePoints(radius, sigma, seed, 0.2);
    const std::size_t n_pipe = pts.size();
    const auto post = postPoints(radius, 0.05, 0.3, -0.6, sigma, 100 + seed);
    pts.insert(pts.end(), post.begin(), post.end());
    const double stray_fraction = static_cast<double>(post.size()) / pts.size();
    ASSERT_GT(stray_fraction, 0.10);
    ASSERT_LT(stray_fraction, 0.25);
    // Extraction passes the mesh's normals: here the surfaces' own (radial, and the face's).
    std::vector<Eigen::Vector3d> normals;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d d(pts[i].x() - 5.0, 0.0, pts[i].z());
      normals.push_back(i < n_pipe ? d.normalized() : Eigen::Vector3d(-1.0, 0.0, 0.0));
    }
    const CylinderFitResult standard =
        fitCylinder(pts, Eigen::Vector3d::Zero(), sigma, params, &normals);
    if (!standard.ok || std::abs(standard.cylinder.radius_m - radius) > 0.02) ++standard_lost;
    const CylinderFitResult fit =
        fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), sigma, params, &normals);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.reason;
    std::printf("seed %u: %zu pipe + %zu post points; least squares %s r %.4f; trimmed r %.4f\n",
                seed, n_pipe, post.size(), standard.ok ? "ok" : standard.reason.c_str(),
                standard.cylinder.radius_m, fit.cylinder.radius_m);
    // The clean pipe's own tolerance at this noise (RecoversRadiusAlongRays): 2 cm; 1 cm here.
    EXPECT_NEAR(fit.cylinder.radius_m, radius, 0.01) << "seed " << seed;
    EXPECT_GT(std::abs(fit.cylinder.axis_direction_F.y()), std::cos(2.0 * M_PI / 180.0));
    ASSERT_EQ(fit.inlier.size(), pts.size());
    std::size_t pipe_in = 0;
    std::size_t post_in = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) (i < n_pipe ? pipe_in : post_in) += fit.inlier[i];
    EXPECT_GE(pipe_in, static_cast<std::size_t>(0.95 * n_pipe)) << "seed " << seed;
    EXPECT_LE(post_in, post.size() / 10) << "seed " << seed;
  }
  // The case shows something: least squares loses the pipe.
  EXPECT_GT(standard_lost, 0);
}

// Strays past an end: the pipe's region runs on into a bend (tests/e2e/elbow.yaml: the
// horizontal pipe's region holds the start of its elbow). Past y = 0.7 m the surface drops
// away as a bend of major radius 0.25 m does. The trimmed fit leaves those points out but
// would run its cylinder on into the bend; it is rejected, and kept only with the test off.
TEST(FitCylinderTrimmed, StraysContinuingPastAnEndAreABendNotACrossing) {
  const double radius = 0.08;
  const double sigma = 0.015;
  std::vector<Eigen::Vector3d> pts = pipePoints(radius, sigma, 3, 0.2);
  std::size_t bent = 0;
  for (Eigen::Vector3d& p : pts) {
    if (p.y() <= 0.7) continue;
    p.z() -= (p.y() - 0.7) * (p.y() - 0.7) / (2 * 0.25);
    ++bent;
  }
  ASSERT_GT(bent, 20u);
  ExtractionParams params;
  const CylinderFitResult fit = fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), sigma, params);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.reason.find("continue past an end"), std::string::npos) << fit.reason;
  // With the test off the cylinder is kept, and the bend's inliers have pulled it: its radius
  // (measured 0.114 m for 0.08) and its extent, which runs on past y = 0.8 m into the bend.
  params.trimmed_end_zone_fraction = 0.0;
  const CylinderFitResult kept = fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), sigma, params);
  ASSERT_TRUE(kept.ok) << kept.reason;
  const CylinderPrimitive& c = kept.cylinder;
  const double far_y = std::max(c.axis_point_F.y() + c.extent_min_m * c.axis_direction_F.y(),
                                c.axis_point_F.y() + c.extent_max_m * c.axis_direction_F.y());
  EXPECT_GT(far_y, 0.8);
  EXPECT_GT(std::abs(c.radius_m - radius), 0.01);
}

// A few strays at an end are the pipe's own mixed pixels (a return half on the pipe's end,
// half on what lies behind), not a bend: the testbed's pipe A at the paper's noise had 2 of
// 174 points so, both at its ends. Below ExtractionParams::trimmed_end_min_strays the end test
// leaves the fit alone; at 1 it would reject it.
TEST(FitCylinderTrimmed, AFewMixedPixelsAtAnEndAreNoBend) {
  const double radius = 0.08;
  const double sigma = 0.015;
  std::vector<Eigen::Vector3d> pts = pipePoints(radius, sigma, 3, 0.2);
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pts[a].y() > pts[b].y(); });
  for (int k = 0; k < 2; ++k) pts[order[k]] *= 1.0 + 0.15 / pts[order[k]].norm();  // 15 cm behind
  ExtractionParams params;
  const CylinderFitResult fit = fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), sigma, params);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.cylinder.radius_m, radius, 0.01);
  EXPECT_EQ(fit.inlier[order[0]] + fit.inlier[order[1]], 0) << "the two strays are left out";
  params.trimmed_end_min_strays = 1;
  const CylinderFitResult strict = fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), sigma, params);
  EXPECT_FALSE(strict.ok);
  EXPECT_NE(strict.reason.find("continue past an end"), std::string::npos) << strict.reason;
}

TEST(FitCylinderTrimmed, BadParamsThrowWithTheValue) {
  const auto pts = pipePoints(0.08, 0.015, 1, 0.2);
  ExtractionParams params;
  params.min_trimmed_inlier_fraction = 1.5;
  try {
    (void)fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), 0.015, params);
    FAIL() << "no throw";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  params = {};
  params.trimmed_end_zone_fraction = 0.5;
  EXPECT_THROW((void)fitCylinderTrimmed(pts, Eigen::Vector3d::Zero(), 0.015, params),
               std::exception);
}

// A flat face with strays is no cylinder, trimmed or not.
TEST(FitCylinderTrimmed, APlaneIsStillNoCylinder) {
  const double sigma = 0.015;
  const auto face = postPoints(0.0, 0.25, -0.25, -1.0, sigma, 7);
  ASSERT_GT(face.size(), 200u);
  const CylinderFitResult fit = fitCylinderTrimmed(face, Eigen::Vector3d::Zero(), sigma, {});
  EXPECT_FALSE(fit.ok) << "r " << fit.cylinder.radius_m;
}

}  // namespace
}  // namespace artisan::modeling
