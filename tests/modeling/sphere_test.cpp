#include "artisan/modeling/sphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/fusion.h"
#include "artisan/modeling/reconstruct.h"
#include "synthetic_scan.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Points of the visible cap of a sphere seen from the origin, each with along-ray noise.
std::vector<Eigen::Vector3d> capPoints(const Eigen::Vector3d& c, double r, double sigma_m,
                                       unsigned seed, int n = 600) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  const double angular = std::asin(r / c.norm());
  const Eigen::Vector3d axis = c.normalized();
  const Eigen::Vector3d e1 = axis.unitOrthogonal();
  const Eigen::Vector3d e2 = axis.cross(e1);
  while (static_cast<int>(out.size()) < n) {
    const double a = uni(rng) * angular, b = uni(rng) * angular;
    const Eigen::Vector3d u = (axis + std::tan(a) * e1 + std::tan(b) * e2).normalized();
    const double t = sphereHitRange(Eigen::Vector3d::Zero(), u, c, r);
    const Eigen::Vector3d w = -c;
    if (std::pow(u.dot(w), 2) - (w.squaredNorm() - r * r) < 0) continue;  // a miss
    out.push_back((t + noise(rng)) * u);
  }
  return out;
}

TEST(SphereHitRange, HitsAndExtendsThroughTheSilhouette) {
  const Eigen::Vector3d c(5, 0, 0);
  EXPECT_NEAR(sphereHitRange(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), c, 0.25), 4.75,
              1e-12);
  // A ray tangent to the sphere: both branches meet at the tangent range.
  const double tangent_angle = std::asin(0.25 / 5.0);
  const Eigen::Vector3d u(std::cos(tangent_angle), std::sin(tangent_angle), 0);
  const double t_tan = std::sqrt(25.0 - 0.0625);
  EXPECT_NEAR(sphereHitRange(Eigen::Vector3d::Zero(), u, c, 0.25), t_tan, 1e-6);
  const Eigen::Vector3d u_miss =
      Eigen::Vector3d(std::cos(tangent_angle * 1.2), std::sin(tangent_angle * 1.2), 0);
  EXPECT_GT(sphereHitRange(Eigen::Vector3d::Zero(), u_miss, c, 0.25), t_tan);
}

TEST(QuadricSphere, SphereCapIsAnEllipsoidACylinderIsNot) {
  const auto pts = capPoints(Eigen::Vector3d(5, 0.3, 0.2), 0.25, 0.001, 1);
  const QuadricSphere qs = quadricSphere(pts, {});
  ASSERT_TRUE(qs.ok) << qs.reason;
  EXPECT_NEAR(qs.sphere.radius_m, 0.25, 0.02);
  // A cylinder's patch (axis z): one eigenvalue near zero.
  std::vector<Eigen::Vector3d> cyl;
  for (int i = 0; i < 400; ++i) {
    const double a = std::numbers::pi * (0.6 + 0.8 * (i % 20) / 19.0);
    cyl.emplace_back(5 + 0.2 * std::cos(a), 0.2 * std::sin(a), 0.05 * (i / 20) - 0.5);
  }
  EXPECT_FALSE(quadricSphere(cyl, {}).ok);
}

TEST(FitSphere, AlongRayFitRecoversRadiusAndCentre) {
  // r 0.25 m at 5 m, 5 mm noise (2 cm per frame averaged over 16 frames).
  const Eigen::Vector3d c(5, 0.3, 0.2);
  const double sigma = 0.005;
  const auto pts = capPoints(c, 0.25, sigma, 7);
  SpherePrimitive start{c + Eigen::Vector3d(0.05, -0.03, 0.02), 0.2};
  const SphereFitResult fit = fitSphere(pts, Eigen::Vector3d::Zero(), sigma, start, {});
  ASSERT_TRUE(fit.ok) << fit.reason;
  std::printf("sphere fit: radius error %+.2f mm (sigma %.2f mm), centre error %.2f mm\n",
              1000 * (fit.sphere.radius_m - 0.25), 1000 * fit.sigma_radius_m,
              1000 * (fit.sphere.center_F - c).norm());
  EXPECT_LT(std::abs(fit.sphere.radius_m - 0.25), 4 * fit.sigma_radius_m + 1e-4);
  EXPECT_LT((fit.sphere.center_F - c).norm(), 4 * fit.sigma_position_m + 1e-4);
  EXPECT_LT(fit.rms_m, 1.3 * sigma);
  EXPECT_GT(fit.sigma_radius_m, 0.0);
}

// The along-ray fit over a population (issue 6 asks the covariance to be checked, as the
// cylinder's is in uncertainty_test.cpp): 200 random spheres, r 10-40 cm, 4-8 m away, the
// paper's noise averaged over 16 frames (1.5 cm), as many points as a 256 x 256, 60 deg
// scanner puts on them. Mean signed radius error within 1 mm of zero; the true radius inside
// the nominal 95% interval 95% of the time (+-3 binomial sd over 200 trials: 90.4-99.6%).
TEST(FitSphere, UnbiasedRadiusAndHonestIntervalsOver200RandomSpheres) {
  constexpr int kTrials = 200;
  constexpr double kSigma = 0.015;
  constexpr double kPitch = (60.0 * kDeg) / 256.0;
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int fits = 0;
  int failed = 0;
  int covered = 0;
  double sum = 0;
  double sum_sq = 0;
  double centre_sum = 0;
  for (int k = 0; k < kTrials; ++k) {
    const double r = 0.10 + 0.30 * uni(rng);
    const double d = 4.0 + 4.0 * uni(rng);
    const double az = (uni(rng) - 0.5) * 0.6;
    const double el = (uni(rng) - 0.5) * 0.6;
    const Eigen::Vector3d c =
        d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double across_px = r / (d * kPitch);
    const int n = std::max(30, static_cast<int>(std::numbers::pi * across_px * across_px));
    const auto pts = capPoints(c, r, kSigma, static_cast<unsigned>(1000 + k), n);
    // Started off the truth as extraction's quadric would leave it.
    const SpherePrimitive start{c + Eigen::Vector3d(0.03, -0.02, 0.02), 0.9 * r};
    const SphereFitResult fit = fitSphere(pts, Eigen::Vector3d::Zero(), kSigma, start, {});
    if (!fit.ok) {
      ++failed;
      continue;
    }
    ++fits;
    const double err = fit.sphere.radius_m - r;
    sum += err;
    sum_sq += err * err;
    if (std::abs(err) <= 1.959964 * fit.sigma_radius_m) ++covered;
    centre_sum += (fit.sphere.center_F - c).norm();
  }
  ASSERT_GT(fits, 0);
  const double mean = sum / fits;
  const double sd = std::sqrt(std::max(0.0, (sum_sq - fits * mean * mean) / (fits - 1)));
  const double coverage = static_cast<double>(covered) / fits;
  std::printf(
      "fitSphere: %d fits (%d failed), mean signed radius error %+.2f mm (standard "
      "error %.2f mm, sd %.2f mm), 95%% coverage %.1f%%, mean centre error %.1f mm\n",
      fits, failed, 1e3 * mean, 1e3 * sd / std::sqrt(fits), 1e3 * sd, 100 * coverage,
      1e3 * centre_sum / fits);
  ASSERT_LT(3.0 * sd / std::sqrt(fits), 1e-3) << "too few trials to test a 1 mm bias";
  EXPECT_GE(fits, kTrials * 95 / 100);
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(coverage, 0.95, 3.0 * 0.0154);
}

TEST(FitSphere, BadInputIsAResultOrAClearError) {
  const auto pts = capPoints(Eigen::Vector3d(5, 0, 0), 0.25, 0.005, 3);
  EXPECT_THROW(fitSphere(pts, Eigen::Vector3d::Zero(), 0.0, {Eigen::Vector3d(5, 0, 0), 0.25}, {}),
               Error);
  SphereParams bad;
  bad.min_radius_m = 1.0;
  bad.max_radius_m = 0.5;
  EXPECT_THROW(
      fitSphere(pts, Eigen::Vector3d::Zero(), 0.005, {Eigen::Vector3d(5, 0, 0), 0.25}, bad), Error);
  const SphereFitResult few = fitSphere({pts[0], pts[1]}, Eigen::Vector3d::Zero(), 0.005,
                                        {Eigen::Vector3d(5, 0, 0), 0.25}, {});
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.reason.find("too few"), std::string::npos) << few.reason;
  std::vector<Eigen::Vector3d> nan = pts;
  nan[3].x() = std::nan("");
  EXPECT_FALSE(
      fitSphere(nan, Eigen::Vector3d::Zero(), 0.005, {Eigen::Vector3d(5, 0, 0), 0.25}, {}).ok);
}

using testing::Rectangle;
using testing::Scene;
using testing::SphericalScanner;

/// Floor and back wall, a scanner 1.2 m up looking at the object 5 m away (256 x 256, 60 deg).
Scene room() {
  Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 4, 4});
  scene.rectangles.push_back(
      {Eigen::Vector3d(8, 0, 2), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4, 2});
  return scene;
}

SphericalScanner scanner(double sigma_m) {
  SphericalScanner s;
  s.sigma_m = sigma_m;
  s.X_FS = testing::lookAt(Eigen::Vector3d(0, 0, 1.2), Eigen::Vector3d(5, 0, 0.8));
  return s;
}

std::vector<const Primitive*> spheres(const ModelResult& r) {
  std::vector<const Primitive*> out;
  for (const Primitive& p : r.primitives) {
    if (std::holds_alternative<SpherePrimitive>(p.shape)) out.push_back(&p);
  }
  return out;
}

// The task's case: a sphere of r 0.25 m at 5 m, 2 cm noise per frame, 16 frames.
TEST(Reconstruct, FindsASphereAtTwoCentimetreNoise) {
  Scene scene = room();
  const Eigen::Vector3d c(5, 0.2, 1.0);
  scene.spheres.push_back({c, 0.25});
  const auto frames = testing::scanFrames(scene, scanner(0.02), 16, 11);
  const ModelResult r = reconstruct(frames, {});
  const auto found = spheres(r);
  std::string why;
  for (const RejectedCandidate& rc : r.rejected) {
    if (rc.point_count >= 50) {
      why += "\n  region " + std::to_string(rc.region) + " (" + std::to_string(rc.point_count) +
             " points) " + rc.kind + ": " + rc.reason;
    }
  }
  ASSERT_EQ(found.size(), 1u) << "rejected:" << why;
  const auto& s = std::get<SpherePrimitive>(found[0]->shape);
  std::printf("sphere: r %.4f m (true 0.25, sigma %.4f), centre error %.1f mm, %zu points\n",
              s.radius_m, found[0]->sigma_radius_m, 1000 * (s.center_F - c).norm(),
              found[0]->point_count);
  EXPECT_NEAR(s.radius_m, 0.25, 0.01);
  EXPECT_LT((s.center_F - c).norm(), 0.02);
}

// A pipe is not a sphere, and a plain room has none.
TEST(Reconstruct, NoSphereFromCylindersOrPlanes) {
  Scene scene = room();
  scene.cylinders.push_back({Eigen::Vector3d(5, -1, 0.8), Eigen::Vector3d::UnitY(), 0.13, 2});
  scene.cylinders.push_back({Eigen::Vector3d(5.5, 0.8, 0), Eigen::Vector3d::UnitZ(), 0.08, 2});
  const auto frames = testing::scanFrames(scene, scanner(0.02), 16, 12);
  const ModelResult r = reconstruct(frames, {});
  EXPECT_TRUE(spheres(r).empty());
}

// Multi-view fusion: the ball of FindsASphereAtTwoCentimetreNoise seen from a second pose (3.6 m
// to the side) is one sphere, refit on both views' points along each point's own ray.
TEST(FuseViews, OneBallFromTwoPosesIsOneSphereRefitOnBoth) {
  Scene scene = room();
  const Eigen::Vector3d c(5, 0.2, 1.0);
  scene.spheres.push_back({c, 0.25});
  SphericalScanner side = scanner(0.02);
  side.X_FS = testing::lookAt(Eigen::Vector3d(2.0, -3.0, 1.2), c);
  const std::vector<ViewModel> views{
      reconstructView(testing::scanFrames(scene, scanner(0.02), 16, 11), {}, "front"),
      reconstructView(testing::scanFrames(scene, side, 16, 13), {}, "side")};
  std::vector<const Primitive*> per_view;
  for (const ViewModel& v : views) {
    for (const Primitive& p : v.primitives) {
      if (std::holds_alternative<SpherePrimitive>(p.shape)) per_view.push_back(&p);
    }
  }
  ASSERT_EQ(per_view.size(), 2u) << "one sphere in each view";
  const FusionResult fused = fuseViews(views);
  std::vector<const FusedPrimitive*> balls;
  for (const FusedPrimitive& f : fused.primitives) {
    if (std::holds_alternative<SpherePrimitive>(f.primitive.shape)) balls.push_back(&f);
  }
  for (const std::string& note : fused.notes) std::printf("note: %s\n", note.c_str());
  ASSERT_EQ(balls.size(), 1u) << "the two views' spheres are one ball";
  const FusedPrimitive& ball = *balls[0];
  EXPECT_EQ(ball.members.size(), 2u);
  EXPECT_EQ(ball.primitive.point_count, ball.points.size());
  const auto& s = std::get<SpherePrimitive>(ball.primitive.shape);
  std::printf(
      "fused sphere: radius error %+.2f mm (sigma %.2f; the views %+.2f +- %.2f, %+.2f +- "
      "%.2f), centre error %.1f mm, %zu points\n",
      1000 * (s.radius_m - 0.25), 1000 * ball.primitive.sigma_radius_m,
      1000 * (std::get<SpherePrimitive>(per_view[0]->shape).radius_m - 0.25),
      1000 * per_view[0]->sigma_radius_m,
      1000 * (std::get<SpherePrimitive>(per_view[1]->shape).radius_m - 0.25),
      1000 * per_view[1]->sigma_radius_m, 1000 * (s.center_F - c).norm(), ball.points.size());
  EXPECT_GT(ball.points.size(), per_view[0]->point_count);
  EXPECT_GT(ball.points.size(), per_view[1]->point_count);
  EXPECT_NEAR(s.radius_m, 0.25, 0.01);
  EXPECT_LT((s.center_F - c).norm(), 0.02);
  // Two views constrain the ball better than either alone.
  EXPECT_LT(ball.primitive.sigma_radius_m,
            std::min(per_view[0]->sigma_radius_m, per_view[1]->sigma_radius_m));
  EXPECT_LT(ball.primitive.sigma_position_m,
            std::min(per_view[0]->sigma_position_m, per_view[1]->sigma_position_m));
}

}  // namespace
}  // namespace artisan::modeling
