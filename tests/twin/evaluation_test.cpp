#include "artisan/twin/evaluation.h"

#include <gtest/gtest.h>

#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

scenes::Scene twoPipes() {
  scenes::Scene scene;
  scenes::Object a;
  a.name = "pipe-a";
  a.role = scenes::Role::kPipe;
  a.shape = scenes::Cylinder{0.048, 2.0, true};
  a.X_WO.translation() = Eigen::Vector3d(5, 0, 1);
  scene.objects.push_back(a);
  scenes::Object b = a;
  b.name = "pipe-b";
  b.shape = scenes::Cylinder{0.08, 2.0, true};
  b.X_WO.translation() = Eigen::Vector3d(5, 1, 1);
  scene.objects.push_back(b);
  scenes::Object wall;
  wall.name = "wall";
  wall.shape = scenes::Box{};
  scene.objects.push_back(wall);
  return scene;
}

WorldPrimitive cylinder(const std::string& id, Eigen::Vector3d point, Eigen::Vector3d dir,
                        double radius) {
  WorldPrimitive wp;
  wp.primitive.id = id;
  modeling::CylinderPrimitive c;
  c.axis_point_F = point;
  c.axis_direction_F = dir.normalized();
  c.radius_m = radius;
  c.radius_quadric_m = radius - 0.01;
  c.extent_min_m = -0.5;
  c.extent_max_m = 0.5;
  wp.primitive.shape = c;
  return wp;
}

TEST(Evaluation, MatchesCylindersAndReportsErrors) {
  WorldModel world;
  // Close to pipe-a: 2 cm off axis, tilted 2 degrees, radius 3 mm low.
  const double tilt = 2.0 * M_PI / 180.0;
  world.primitives.push_back(cylinder("cyl-1", Eigen::Vector3d(5.02, 0, 1.1),
                                      Eigen::Vector3d(std::sin(tilt), 0, std::cos(tilt)), 0.045));
  // Nowhere near a true pipe: a false cylinder.
  world.primitives.push_back(
      cylinder("cyl-2", Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 0.1));
  const EvaluationReport report = evaluateCylinders(world, twoPipes(), {500, 10, 900});
  ASSERT_EQ(report.cylinders.size(), 2u);
  const CylinderMatch& a = report.cylinders[0];
  EXPECT_EQ(a.primitive_id, "cyl-1");
  constexpr double kTol = 1e-9;  // closed-form geometry
  EXPECT_NEAR(a.radius_error_m, -0.003, kTol);
  EXPECT_NEAR(a.axis_angle_error_rad, tilt, kTol);
  // The extent middle is the axis point here; its distance from the true axis:
  EXPECT_NEAR(a.axis_offset_m, 0.02, kTol);
  EXPECT_EQ(report.cylinders[1].primitive, -1);
  EXPECT_FALSE(report.cylinders[1].visible) << "10 pixels is below min_visible_pixels";
  EXPECT_EQ(report.true_cylinders_visible, 1);
  EXPECT_EQ(report.true_cylinders_found, 1);
  // Without interior pixel counts, measurable is visible.
  EXPECT_TRUE(report.cylinders[0].measurable);
  EXPECT_FALSE(report.cylinders[1].measurable);
  EXPECT_EQ(report.true_cylinders_measurable, 1);
  EXPECT_EQ(report.true_cylinders_measurable_found, 1);
  ASSERT_EQ(report.false_cylinders.size(), 1u);
  EXPECT_EQ(report.false_cylinders[0], 1);
}

TEST(Evaluation, OneReconstructionMatchesOneTruth) {
  WorldModel world;
  world.primitives.push_back(
      cylinder("cyl-1", Eigen::Vector3d(5, 0.5, 1), Eigen::Vector3d(0, 0, 1), 0.06));
  // Equidistant (0.5 m) from both pipes: beyond the 5 cm / half-radius gate, so no match.
  const EvaluationReport report = evaluateCylinders(world, twoPipes());
  EXPECT_EQ(report.true_cylinders_found, 0);
  EXPECT_EQ(report.false_cylinders.size(), 1u);
}

TEST(Evaluation, RejectsMismatchedPixelCounts) {
  EXPECT_THROW(evaluateCylinders(WorldModel{}, twoPipes(), {1, 2}), Error);
}

// A 12 x 40 label image of twoPipes(): the wall (2) everywhere, pipe-a (0) in columns 2-3 (two
// pixels across: all silhouette), pipe-b (1) in columns 6-10 (five across).
std::vector<int> stripeLabels() {
  constexpr int kWidth = 12, kHeight = 40;
  std::vector<int> labels(kWidth * kHeight, 2);
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 2; col <= 3; ++col) labels[row * kWidth + col] = 0;
    for (int col = 6; col <= 10; ++col) labels[row * kWidth + col] = 1;
  }
  return labels;
}

TEST(Evaluation, InteriorPixelsAreThoseAwayFromEverySilhouette) {
  const LabelPixelCounts counts = countLabelPixels(stripeLabels(), 12, 40, 3);
  EXPECT_EQ(counts.labelled, (std::vector<int>{80, 200, 200}));
  // pipe-a: every pixel has the wall beside it. pipe-b: columns 7-9, rows 1-38 (the image's
  // border rows have no neighbours above or below). The wall: column 0 touches the border,
  // columns 1, 4, 5 and 11 a pipe; none is interior.
  EXPECT_EQ(counts.interior, (std::vector<int>{0, 3 * 38, 0}));
}

TEST(Evaluation, APipeAllSilhouetteIsVisibleButNotMeasurable) {
  WorldModel world;
  world.primitives.push_back(
      cylinder("cyl-1", Eigen::Vector3d(5, 0, 1), Eigen::Vector3d(0, 0, 1), 0.05));
  const EvaluationReport report =
      evaluateCylinders(world, twoPipes(), countLabelPixels(stripeLabels(), 12, 40, 3));
  ASSERT_EQ(report.cylinders.size(), 2u);
  EXPECT_TRUE(report.cylinders[0].visible);
  EXPECT_FALSE(report.cylinders[0].measurable) << "0 interior pixels";
  EXPECT_EQ(report.cylinders[0].primitive_id, "cyl-1");
  EXPECT_TRUE(report.cylinders[1].measurable);
  EXPECT_EQ(report.cylinders[1].interior_pixels, 114);
  EXPECT_EQ(report.true_cylinders_visible, 2);
  EXPECT_EQ(report.true_cylinders_found, 1);
  EXPECT_EQ(report.true_cylinders_measurable, 1);
  EXPECT_EQ(report.true_cylinders_measurable_found, 0);
}

TEST(Evaluation, BadLabelImagesAreErrors) {
  EXPECT_THROW(countLabelPixels(stripeLabels(), 12, 39, 3), Error);  // size
  EXPECT_THROW(countLabelPixels(stripeLabels(), 12, 40, 2), Error);  // label 2 of 2 objects
  EXPECT_THROW(countLabelPixels({}, 0, 0, 3), Error);
}

}  // namespace
}  // namespace artisan::twin

namespace artisan::twin {
namespace {

/// A 1-row "image" built from runs of (label, count).
std::vector<int> runs(std::initializer_list<std::pair<int, int>> parts) {
  std::vector<int> labels;
  for (auto [label, count] : parts) labels.insert(labels.end(), count, label);
  return labels;
}

TEST(Hoover, ClassifiesTheTextbookCases) {
  HooverParams params;
  params.min_truth_region_pixels = 1;
  // Truth: A(100) B(100) C(100) D(100) E(100).
  const auto truth = runs({{0, 100}, {1, 100}, {2, 100}, {3, 100}, {4, 100}});
  // Machine: A exact (correct); B split 50/50 (over-segmented); C and D in one region
  // (under-segmented); E unlabelled (missed); and a machine region over pixels that belong to
  // no truth region (noise).
  auto machine = runs({{10, 100}, {11, 50}, {12, 50}, {13, 200}, {-1, 100}});
  auto truth_with_void = truth;
  truth_with_void.insert(truth_with_void.end(), 40, -1);
  machine.insert(machine.end(), 40, 14);  // noise: a machine region on no truth region
  const HooverResult r = hooverMetrics(truth_with_void, machine, params);
  EXPECT_EQ(r.truth_regions, 5);
  EXPECT_EQ(r.machine_regions, 5);
  EXPECT_EQ(r.correct, 1);
  EXPECT_EQ(r.over_segmented, 1);
  EXPECT_EQ(r.under_segmented, 1);
  EXPECT_EQ(r.missed, 1);
  EXPECT_EQ(r.noise, 1);
  EXPECT_DOUBLE_EQ(r.correctRate(), 0.2);
}

TEST(Hoover, ToleranceDecidesACorrectDetection) {
  HooverParams params;
  params.min_truth_region_pixels = 1;
  // Machine region covers 85% of truth region 0 and nothing else: correct at T = 0.8,
  // missed at T = 0.9 (and the machine region is then noise).
  const auto truth = runs({{0, 100}});
  const auto machine = runs({{5, 85}, {-1, 15}});
  EXPECT_EQ(hooverMetrics(truth, machine, params).correct, 1);
  params.tolerance = 0.9;
  const HooverResult strict = hooverMetrics(truth, machine, params);
  EXPECT_EQ(strict.correct, 0);
  EXPECT_EQ(strict.missed, 1);
  EXPECT_EQ(strict.noise, 1);
}

TEST(Hoover, RejectsBadInput) {
  EXPECT_THROW(hooverMetrics({0, 1}, {0}), Error);
  HooverParams params;
  params.tolerance = 0.4;
  EXPECT_THROW(hooverMetrics({0}, {0}, params), Error);
}

}  // namespace
}  // namespace artisan::twin
