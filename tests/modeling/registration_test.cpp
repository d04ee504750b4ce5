// Pose refinement of one view against another (modeling/registration.h): the testbed seen from
// two poses, the second view's points moved by a known rigid error; ICP must find the
// correction. Synthetic scans at the paper's noise, 16 frames, fixed seeds.
#include "artisan/modeling/registration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "artisan/common/error.h"
#include "artisan/modeling/range_image.h"
#include "testbed.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

testing::Testbed testbedWithFloor() {
  testing::Testbed tb = testing::makeTestbed(0.06);
  // The floor 1.4 m below the scanner (z up).
  tb.scene.rectangles.push_back({Eigen::Vector3d(4.0, 0, -1.4), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d::UnitY(), 3.0, 3.0});
  // A side wall on the left: a cell has walls, and translation along y needs one.
  tb.scene.rectangles.push_back({Eigen::Vector3d(4.0, 2.2, 0.0), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d::UnitZ(), 3.0, 2.0});
  return tb;
}

RangeImage averagedFrom(const testing::Testbed& tb, const Eigen::Isometry3d& X_FS,
                        std::uint64_t seed) {
  testing::SphericalScanner scanner = tb.scanner;
  scanner.X_FS = X_FS;
  const auto frames = testing::scanFrames(tb.scene, scanner, 16, seed);
  return averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
}

/// The image as it would be given with its sensor pose off by `error` (points and origin moved).
RangeImage moved(RangeImage image, const Eigen::Isometry3d& error) {
  image.p_FS = error * image.p_FS;
  const Eigen::Matrix3f r = error.linear().cast<float>();
  for (auto& u : image.ray_F) {
    if (u.allFinite()) u = r * u;
  }
  return image;
}

TEST(Registration, RecoversAKnownPoseError) {
  const testing::Testbed tb = testbedWithFloor();
  const RangeImage fixed = averagedFrom(tb, tb.scanner.X_FS, 1);
  const Eigen::Isometry3d X_FS2 =
      testing::lookAt(Eigen::Vector3d(0.6, -1.8, 0.3), Eigen::Vector3d(5.0, 0.0, -0.2));
  const RangeImage truth = averagedFrom(tb, X_FS2, 2);
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(1.5 * kDeg, Eigen::Vector3d(0.3, -0.2, 1.0).normalized())
                       .toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.04, -0.03, 0.02);
  const Registration reg = registerViews(fixed, moved(truth, error));
  ASSERT_TRUE(reg.ok) << reg.reason;
  const Eigen::Isometry3d residual = reg.X_FF * error;  // identity when exact
  const double angle = Eigen::AngleAxisd(residual.linear()).angle();
  // The residual pose error at the scene (5 m away): rotation x lever plus translation.
  const double at_scene_m = (residual * Eigen::Vector3d(5, 0, 0) - Eigen::Vector3d(5, 0, 0)).norm();
  std::printf(
      "correction %.1f mm, %.3f deg; residual %.3f deg, %.1f mm at 5 m; rms %.1f mm over "
      "%zu pairs, %d iterations\n",
      1e3 * reg.translation_m, reg.rotation_rad / kDeg, angle / kDeg, 1e3 * at_scene_m,
      1e3 * reg.rms_m, reg.correspondences, reg.iterations);
  EXPECT_NEAR(reg.rotation_rad, 1.5 * kDeg, 0.2 * kDeg);
  // 1.5 cm averaged noise, thousands of pairs: the pose is good to a few mm at the scene.
  EXPECT_LT(angle, 0.1 * kDeg);
  EXPECT_LT(at_scene_m, 0.01);
}

TEST(Registration, SameViewTwiceNeedsNoCorrection) {
  const testing::Testbed tb = testbedWithFloor();
  const RangeImage a = averagedFrom(tb, tb.scanner.X_FS, 3);
  const RangeImage b = averagedFrom(tb, tb.scanner.X_FS, 4);  // other noise
  const Registration reg = registerViews(a, b);
  ASSERT_TRUE(reg.ok) << reg.reason;
  EXPECT_LT(reg.rotation_rad, 0.05 * kDeg);
  EXPECT_LT(reg.translation_m, 0.005);
}

TEST(Registration, AWallAloneDoesNotFixThePoseAndSaysSo) {
  testing::Testbed tb = testing::makeTestbed(0.06);
  tb.scene.cylinders.clear();  // the wall only: three degrees of freedom are free
  const RangeImage a = averagedFrom(tb, tb.scanner.X_FS, 5);
  const RangeImage b = averagedFrom(tb, tb.scanner.X_FS, 6);
  const Registration reg = registerViews(a, b);
  EXPECT_FALSE(reg.ok);
  EXPECT_NE(reg.reason.find("does not fix the pose"), std::string::npos) << reg.reason;
  EXPECT_TRUE(reg.X_FF.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Registration, NoOverlapAndBadParams) {
  const testing::Testbed tb = testbedWithFloor();
  const RangeImage a = averagedFrom(tb, tb.scanner.X_FS, 7);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0, 50);
  const Registration reg = registerViews(a, moved(a, far));
  EXPECT_FALSE(reg.ok);
  EXPECT_NE(reg.reason.find("overlap"), std::string::npos) << reg.reason;
  RegistrationParams p;
  p.max_iterations = 0;
  EXPECT_THROW(registerViews(a, a, p), Error);
  p = {};
  p.min_information_ratio = 0;
  EXPECT_THROW(registerViews(a, a, p), Error);
  p = {};
  p.max_correspondence_m = -1;
  EXPECT_THROW(registerViews(a, a, p), Error);
}

}  // namespace
}  // namespace artisan::modeling
