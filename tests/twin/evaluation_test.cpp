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

}  // namespace
}  // namespace artisan::twin
