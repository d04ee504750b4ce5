// The support refinement (modeling/support.h): a cylinder whose segmented region took in the
// pixels of a tee's branch comes out too wide; refit on the pixels its own model explains, it
// comes back to the truth. Synthetic scans (tests/modeling/testbed.h), fixed seeds.
#include "artisan/modeling/support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/range_image.h"
#include "testbed.h"

namespace artisan::modeling {
namespace {

constexpr double kPaperSigmaM = 0.06;  // per frame
constexpr int kFrames = 16;

RangeImage averagedTestbed(std::uint64_t seed) {
  const testing::Testbed tb = testing::makeTestbed(kPaperSigmaM);
  const auto frames = testing::scanFrames(tb.scene, tb.scanner, kFrames, seed);
  return averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
}

/// Pipe B of the testbed (horizontal along y at 5 m, A rising from it at y = 0.4) as a biased
/// extraction leaves it: 12 mm too wide with its front surface where the data put it.
/// An extracted cylinder "cyl-1" of `points` region points, its extent +-half_length_m.
Primitive cylinderPrimitive(const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
                            double radius_m, double half_length_m, std::size_t points) {
  CylinderPrimitive c;
  c.axis_direction_F = axis;
  c.radius_m = radius_m;
  c.axis_point_F = point;
  c.extent_min_m = -half_length_m;
  c.extent_max_m = half_length_m;
  Primitive p;
  p.id = "cyl-1";
  p.shape = c;
  p.point_count = points;
  return p;
}

Primitive biasedPipeB() {
  return cylinderPrimitive(Eigen::Vector3d::UnitY(), Eigen::Vector3d(5.0 + 0.012, 0.0, 0.0),
                           testing::kRadiusB + 0.012, 1.3, 900);
}

TEST(SupportRefinement, BiasedPipeOfATeeComesBackToItsRadius) {
  double sum_abs = 0;
  constexpr int kSeeds = 4;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RangeImage image = averagedTestbed(static_cast<std::uint64_t>(seed));
    std::vector<Primitive> prims{biasedPipeB()};
    const auto report = refineCylinderSupport(prims, image, kPaperSigmaM / std::sqrt(kFrames), {});
    ASSERT_EQ(report.size(), 1u);
    ASSERT_TRUE(report[0].refit) << "seed " << seed;
    const auto& c = std::get<CylinderPrimitive>(prims[0].shape);
    const double err = c.radius_m - testing::kRadiusB;
    std::printf("seed %d: support %zu px, radius %.1f mm -> %.1f mm (true %.1f), sigma %.1f mm\n",
                seed, report[0].support_points, 1e3 * report[0].radius_before_m, 1e3 * c.radius_m,
                1e3 * testing::kRadiusB, 1e3 * prims[0].sigma_radius_m);
    // 1.5 cm averaged noise on a pipe 8 pixels across: the fit's sigma is about 1 mm.
    EXPECT_LT(std::abs(err), 0.004) << "seed " << seed;
    EXPECT_LT(std::abs(c.axis_direction_F.dot(Eigen::Vector3d::UnitY())) - 1.0, 1e-9);
    EXPECT_LT(std::abs(c.axis_point_F.x() - 5.0), 0.005) << "seed " << seed;
    EXPECT_EQ(report[0].pixels.size(), report[0].support_points);
    sum_abs += std::abs(err);
  }
  EXPECT_LT(sum_abs / kSeeds, 0.002);
}

// silhouette_sensitivity: the estimate is the same; its radius and position sigmas also hold
// the shift a refit on the pipe's core alone makes, and the true radius lies within their 95%
// interval on every seed.
TEST(SupportRefinement, SigmasCarryWhatTheSilhouetteRaysDo) {
  constexpr int kSeeds = 4;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RangeImage image = averagedTestbed(static_cast<std::uint64_t>(seed));
    const double sigma_m = kPaperSigmaM / std::sqrt(kFrames);
    SupportRefinementParams plain;
    plain.silhouette_sensitivity = false;
    std::vector<Primitive> without{biasedPipeB()};
    std::vector<Primitive> with{biasedPipeB()};
    const auto r0 = refineCylinderSupport(without, image, sigma_m, plain);
    const auto r1 = refineCylinderSupport(with, image, sigma_m, {});
    ASSERT_TRUE(r0.size() == 1 && r1.size() == 1 && r0[0].refit && r1[0].refit) << seed;
    const auto& c0 = std::get<CylinderPrimitive>(without[0].shape);
    const auto& c1 = std::get<CylinderPrimitive>(with[0].shape);
    EXPECT_EQ(c0.radius_m, c1.radius_m) << "the estimate itself must not change";
    EXPECT_TRUE(std::isnan(r0[0].radius_core_m));
    ASSERT_TRUE(std::isfinite(r1[0].radius_core_m)) << "pipe B's core holds its radius";
    EXPECT_LE(r1[0].silhouette_radius_shift_m, std::abs(r1[0].radius_core_m - c1.radius_m));
    EXPECT_NEAR(with[0].sigma_radius_m,
                std::hypot(without[0].sigma_radius_m, r1[0].silhouette_radius_shift_m), 1e-12);
    EXPECT_NEAR(with[0].sigma_position_m,
                std::hypot(without[0].sigma_position_m, r1[0].silhouette_position_shift_m), 1e-12);
    const double err = c1.radius_m - testing::kRadiusB;
    std::printf("seed %d: radius error %+.1f mm, sigma %.1f mm -> %.1f mm (core %.1f mm)\n", seed,
                1e3 * err, 1e3 * without[0].sigma_radius_m, 1e3 * with[0].sigma_radius_m,
                1e3 * r1[0].radius_core_m);
    EXPECT_LE(std::abs(err), 1.96 * with[0].sigma_radius_m) << "seed " << seed;
  }
}

TEST(SupportRefinement, PlanesAreLeftAloneAndDisabledDoesNothing) {
  const RangeImage image = averagedTestbed(1);
  Primitive plane;
  plane.shape = PlanePrimitive{Eigen::Vector3d(-1, 0, 0), -6.0, {}};
  std::vector<Primitive> prims{plane, biasedPipeB()};
  SupportRefinementParams off;
  off.enabled = false;
  EXPECT_TRUE(refineCylinderSupport(prims, image, 0.015, off).empty());
  EXPECT_DOUBLE_EQ(std::get<CylinderPrimitive>(prims[1].shape).radius_m, testing::kRadiusB + 0.012);
  const auto report = refineCylinderSupport(prims, image, 0.015, {});
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].primitive, 1u);
  EXPECT_DOUBLE_EQ(std::get<PlanePrimitive>(prims[0].shape).offset_m, -6.0);
}

TEST(SupportRefinement, ACylinderWithNothingUnderItIsKeptAsItWas) {
  const RangeImage image = averagedTestbed(1);
  Primitive p = biasedPipeB();
  auto& c = std::get<CylinderPrimitive>(p.shape);
  c.axis_point_F = Eigen::Vector3d(3.0, 5.0, 2.0);  // out of the field of view
  std::vector<Primitive> prims{p};
  const auto report = refineCylinderSupport(prims, image, 0.015, {});
  ASSERT_EQ(report.size(), 1u);
  EXPECT_FALSE(report[0].refit);
  EXPECT_TRUE(report[0].pixels.empty());
  EXPECT_EQ(std::get<CylinderPrimitive>(prims[0].shape).axis_point_F, c.axis_point_F);
}

// A "cylinder" whose front lies in the flat background wall (a false candidate): its support is
// the wall, and the refit flattens it into a cylinder metres wide. The refit is not kept.
TEST(SupportRefinement, ARefitThatLosesThePipeIsNotKept) {
  const RangeImage image = averagedTestbed(1);
  constexpr double kRadiusM = 0.05;
  const Primitive p = cylinderPrimitive(
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d(6.0 + kRadiusM, -1.0, 0.3), kRadiusM, 0.3, 60);
  SupportRefinementParams unguarded;
  unguarded.max_radius_ratio = 1e9;
  std::vector<Primitive> loose{p};
  const auto drift = refineCylinderSupport(loose, image, 0.015, unguarded);
  ASSERT_EQ(drift.size(), 1u);
  std::printf("unguarded: refit %d, radius %.3f m -> %.3f m\n", drift[0].refit,
              drift[0].radius_before_m, drift[0].radius_after_m);
  ASSERT_TRUE(drift[0].refit && drift[0].radius_after_m > 2 * kRadiusM)
      << "the case no longer drifts: the test shows nothing";
  std::vector<Primitive> prims{p};
  const auto report = refineCylinderSupport(prims, image, 0.015, {});
  ASSERT_EQ(report.size(), 1u);
  const double r = std::get<CylinderPrimitive>(prims[0].shape).radius_m;
  EXPECT_LE(r, 2 * kRadiusM);
  EXPECT_GE(r, 0.5 * kRadiusM);
}

RangeImage averagedTestbedFrom(const Eigen::Vector3d& eye, std::uint64_t seed) {
  testing::Testbed tb = testing::makeTestbed(kPaperSigmaM);
  tb.scanner.X_FS = testing::lookAt(eye, Eigen::Vector3d(5.0, 0.0, 0.0));
  const auto frames = testing::scanFrames(tb.scene, tb.scanner, kFrames, seed);
  return averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
}

// refineCylinderOnViews: pipe B, 12 mm too wide, measured on the pixels its model explains in
// two views 35 degrees apart (the testbed's own and one from the left), against the refit on
// the first view alone. Both views see it, and the two-view fit is the tighter.
TEST(SupportRefinement, OnViewsMeasuresTheCylinderOnEveryViewThatSeesIt) {
  constexpr int kSeeds = 4;
  const double sigma_m = kPaperSigmaM / std::sqrt(kFrames);
  double sum_abs = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RangeImage front = averagedTestbed(static_cast<std::uint64_t>(seed));
    const RangeImage left =
        averagedTestbedFrom(Eigen::Vector3d(0.8, -3.3, 0.3), static_cast<std::uint64_t>(seed + 10));
    const CylinderPrimitive start = std::get<CylinderPrimitive>(biasedPipeB().shape);
    const MultiViewSupportFit both = refineCylinderOnViews(
        start, {{&front, sigma_m}, {&left, sigma_m}}, {}, 100, SupportRefinementParams{});
    const MultiViewSupportFit one =
        refineCylinderOnViews(start, {{&front, sigma_m}}, {}, 100, SupportRefinementParams{});
    ASSERT_TRUE(both.ok) << both.reason;
    ASSERT_TRUE(one.ok) << one.reason;
    ASSERT_EQ(both.pixels.size(), 2u);
    const double err = both.fit.cylinder.radius_m - testing::kRadiusB;
    std::printf(
        "seed %d: %zu + %zu px, radius %+.1f mm (sigma %.2f mm); front alone %+.1f mm "
        "(sigma %.2f mm)\n",
        seed, both.pixels[0].size(), both.pixels[1].size(), 1e3 * err,
        1e3 * both.fit.sigma_radius_m, 1e3 * (one.fit.cylinder.radius_m - testing::kRadiusB),
        1e3 * one.fit.sigma_radius_m);
    EXPECT_GT(both.pixels[0].size(), 300u);
    EXPECT_GT(both.pixels[1].size(), 300u);
    EXPECT_EQ(both.points.size(), both.pixels[0].size() + both.pixels[1].size());
    EXPECT_LT(both.fit.sigma_radius_m, one.fit.sigma_radius_m);
    EXPECT_LT(std::abs(err), 0.003) << "seed " << seed;
    sum_abs += std::abs(err);
  }
  EXPECT_LT(sum_abs / kSeeds, 0.0015);
}

// A pixel that another cylinder explains better is left to it: pipe A's model, started 12 mm
// too wide, meets the rays of B's top where A rises from it; with B as its rival those pixels
// stay B's.
TEST(SupportRefinement, APixelAnotherCylinderExplainsBetterIsLeftToIt) {
  const RangeImage image = averagedTestbed(3);
  const double sigma_m = kPaperSigmaM / std::sqrt(kFrames);
  // A from the bottom of its extent into B's axis, as a view's fit leaves it.
  const Primitive a = cylinderPrimitive(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(5.0, 0.4, 0.6),
                                        testing::kRadiusA + 0.012, 0.6, 150);
  const CylinderPrimitive b = std::get<CylinderPrimitive>(biasedPipeB().shape);
  CylinderPrimitive b_true = b;
  b_true.radius_m = testing::kRadiusB;
  b_true.axis_point_F = Eigen::Vector3d(5.0, 0.0, 0.0);
  const CylinderPrimitive start = std::get<CylinderPrimitive>(a.shape);
  SupportRefinementParams no_rivals;
  no_rivals.leave_pixels_to_rivals = false;
  const MultiViewSupportFit alone =
      refineCylinderOnViews(start, {{&image, sigma_m}}, {b_true}, 50, no_rivals);
  const MultiViewSupportFit rivals =
      refineCylinderOnViews(start, {{&image, sigma_m}}, {b_true}, 50, SupportRefinementParams{});
  ASSERT_TRUE(alone.ok) << alone.reason;
  ASSERT_TRUE(rivals.ok) << rivals.reason;
  std::printf("pipe A: %zu px, radius %+.1f mm without B as a rival; %zu px, %+.1f mm with\n",
              alone.points.size(), 1e3 * (alone.fit.cylinder.radius_m - testing::kRadiusA),
              rivals.points.size(), 1e3 * (rivals.fit.cylinder.radius_m - testing::kRadiusA));
  EXPECT_LT(rivals.points.size(), alone.points.size());
  EXPECT_LT(std::abs(rivals.fit.cylinder.radius_m - testing::kRadiusA), 0.004);
  // A cylinder along the same line is no rival (a duplicate or a piece of the same pipe).
  CylinderPrimitive duplicate = start;
  duplicate.radius_m = testing::kRadiusA;
  const MultiViewSupportFit with_duplicate =
      refineCylinderOnViews(start, {{&image, sigma_m}}, {duplicate}, 50, SupportRefinementParams{});
  ASSERT_TRUE(with_duplicate.ok);
  EXPECT_EQ(with_duplicate.points.size(), alone.points.size());
  EXPECT_THROW(refineCylinderOnViews(start, {{nullptr, sigma_m}}, {}, 50, {}), Error);
}

// A pipe (r 13 cm, along y at 5.5 m) in front of a wall 1 m behind it, seen between two posts
// 0.5 m in front of it at y = -0.5 and +0.5: segmentation gives the middle piece only. Its
// extent is carried on behind the posts to the pipe's ends (-1.5 and +0.9 m), no farther (the
// wall is seen beyond them), and not past a valve body on the axis.
TEST(SupportRefinement, ExtentIsCarriedOnThroughWhatHidesThePipe) {
  testing::Scene scene;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const double r = 0.13;
  scene.cylinders.push_back({Eigen::Vector3d(5.5, -1.5, 0), y, r, 2.4});  // y from -1.5 to 0.9
  scene.rectangles.push_back({Eigen::Vector3d(6.5, 0, 0), y, z, 3.0, 3.0});
  scene.rectangles.push_back({Eigen::Vector3d(5.0, -0.5, 0), y, z, 0.08, 1.0});
  scene.rectangles.push_back({Eigen::Vector3d(5.0, 0.5, 0), y, z, 0.08, 1.0});
  testing::SphericalScanner scanner;
  scanner.sigma_m = kPaperSigmaM;
  scanner.X_FS = testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  const auto frames = testing::scanFrames(scene, scanner, kFrames, 5);
  const RangeImage image =
      averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
  const double sigma_m = kPaperSigmaM / 4;
  CylinderPrimitive middle;
  middle.axis_point_F = Eigen::Vector3d(5.5, 0, 0);
  middle.axis_direction_F = y;
  middle.radius_m = r;
  middle.extent_min_m = -0.35;
  middle.extent_max_m = 0.35;
  const auto [lo, hi] = extentThroughOcclusions(image, sigma_m, middle, {}, {});
  std::printf("extent carried on to [%.3f, %.3f] m (truth [-1.5, 0.9])\n", lo, hi);
  // Within a step (a radius) of the true ends.
  EXPECT_NEAR(lo, -1.5, r);
  EXPECT_NEAR(hi, 0.9, r);
  // Off: the model's own extent.
  SupportRefinementParams off;
  off.max_occluded_extension_m = 0;
  const auto own = extentThroughOcclusions(image, sigma_m, middle, {}, off);
  EXPECT_EQ(own.first, -0.35);
  EXPECT_EQ(own.second, 0.35);
  // A body on the axis at y = -1.0 (half size 0.2 m) stops the walk at its near side.
  const auto stopped = extentThroughOcclusions(
      image, sigma_m, middle, {CompactBody{Eigen::Vector3d(5.5, -1.0, 0), 0.2}}, {});
  EXPECT_GT(stopped.first, -0.8 - 1e-9);
  EXPECT_NEAR(stopped.second, 0.9, r);
  off = {};
  off.max_occluded_extension_m = -1;
  EXPECT_THROW(extentThroughOcclusions(image, sigma_m, middle, {}, off), Error);
}

TEST(SupportRefinement, BadParamsAreErrors) {
  const RangeImage image = averagedTestbed(1);
  std::vector<Primitive> prims{biasedPipeB()};
  SupportRefinementParams p;
  p.gate_sigma = 0;
  EXPECT_THROW(refineCylinderSupport(prims, image, 0.015, p), Error);
  p = {};
  p.rounds = 0;
  EXPECT_THROW(refineCylinderSupport(prims, image, 0.015, p), Error);
  p = {};
  p.min_support_fraction = 1.5;
  EXPECT_THROW(refineCylinderSupport(prims, image, 0.015, p), Error);
  p = {};
  p.max_radius_ratio = 1.0;
  EXPECT_THROW(refineCylinderSupport(prims, image, 0.015, p), Error);
  EXPECT_THROW(refineCylinderSupport(prims, image, std::nan(""), {}), Error);
  EXPECT_THROW(refineCylinderSupport(prims, image, -1.0, {}), Error);
}

}  // namespace
}  // namespace artisan::modeling
