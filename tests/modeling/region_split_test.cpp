// The consensus region split (modeling/region_split.h): a region holding a pipe and the post it
// rests on (one quadric region, as the testbed's pipe B and its posts come out at the paper's
// noise) gives its pipe back as a region of its own. Synthetic scans, fixed seeds.
#include "artisan/modeling/region_split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "artisan/common/error.h"
#include "artisan/modeling/range_image.h"
#include "synthetic_scan.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPipeRadiusM = 0.08;
constexpr double kSigmaM = 0.02;  // per frame
constexpr int kFrames = 4;        // 1 cm averaged

testing::SphericalScanner scanner() {
  testing::SphericalScanner s;
  s.width = 128;
  s.height = 128;
  s.fov_h_rad = s.fov_v_rad = 30 * kDeg;
  s.sigma_m = kSigmaM;
  s.X_FS = testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  return s;
}

/// A wall at 6 m, a horizontal pipe along y at 5 m and a 10 cm square post under it whose top
/// touches the pipe.
testing::Scene pipeOnAPost() {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(6.0, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 2.0, 2.0});
  scene.cylinders.push_back(
      {Eigen::Vector3d(5.0, -0.8, 0.0), Eigen::Vector3d::UnitY(), kPipeRadiusM, 1.6});
  testing::Box post;
  post.X.translation() = Eigen::Vector3d(5.0, 0.3, -0.08 - 0.42);
  post.size = Eigen::Vector3d(0.1, 0.1, 0.84);
  scene.boxes.push_back(post);
  return scene;
}

bool onPipe(const Eigen::Vector3d& p) {
  return std::abs(std::hypot(p.x() - 5.0, p.z()) - kPipeRadiusM) < 0.04 && std::abs(p.y()) < 0.8;
}
bool onPost(const Eigen::Vector3d& p) {
  return std::abs(p.x() - 5.0) < 0.09 && std::abs(p.y() - 0.3) < 0.09 && p.z() < -0.07;
}

struct Fixture {
  GridMesh mesh;
  QuadricSegmentation quadrics;
  std::size_t pipe_points = 0;
  std::size_t post_points = 0;
};

/// The mesh of the averaged, smoothed scan with one quadric region 0 made of the pipe's and
/// the post's vertices (by the truth), everything else unlabelled.
Fixture pipeAndPostInOneRegion() {
  const auto frames = testing::scanFrames(pipeOnAPost(), scanner(), kFrames, 11);
  const RangeImage averaged =
      averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
  const double sigma_m = kSigmaM / std::sqrt(kFrames);
  Fixture f;
  f.mesh = buildMesh(smoothRange(averaged, sigma_m, {}), sigma_m, {});
  f.quadrics.labels.assign(f.mesh.size(), -1);
  QuadricRegion region;
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    if (!f.mesh.vertex(i)) continue;
    const Eigen::Vector3d& p = f.mesh.p_FP[i];
    const bool pipe = onPipe(p);
    const bool post = !pipe && onPost(p);
    if (!pipe && !post) continue;
    f.quadrics.labels[i] = 0;
    ++region.count;
    f.pipe_points += pipe;
    f.post_points += post;
  }
  f.quadrics.regions.push_back(region);
  return f;
}

TEST(RegionSplit, APipeMergedWithItsPostComesBackAsItsOwnRegion) {
  Fixture f = pipeAndPostInOneRegion();
  std::printf("region: %zu pipe + %zu post points\n", f.pipe_points, f.post_points);
  ASSERT_GT(f.pipe_points, 200u);
  ASSERT_GT(f.post_points, 60u);
  RegionSplitParams params;
  params.enabled = true;
  const auto splits = splitMixedRegions(f.mesh, f.quadrics, {0}, params, {});
  ASSERT_EQ(splits.size(), 1u);
  const RegionSplit& s = splits[0];
  std::size_t pipe_in_new = 0;
  std::size_t in_new = 0;
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    if (f.quadrics.labels[i] != s.new_region) continue;
    ++in_new;
    pipe_in_new += onPipe(f.mesh.p_FP[i]);
  }
  std::printf("split: %zu points (%zu on the pipe), r %.4f m; %zu left\n", s.cylinder_points,
              pipe_in_new, s.radius_m, s.remainder_points);
  EXPECT_EQ(s.region, 0);
  EXPECT_EQ(s.new_region, 1);
  ASSERT_EQ(f.quadrics.regions.size(), 2u);
  EXPECT_EQ(f.quadrics.regions[1].count, s.cylinder_points);
  EXPECT_EQ(in_new, s.cylinder_points);
  EXPECT_EQ(s.cylinder_points + s.remainder_points, f.pipe_points + f.post_points);
  // The split-off part is the pipe: nearly all of it and little else. The consensus radius is
  // fitted on the smoothed vertices (smoothing flattens curvature: extraction refits it on the
  // unsmoothed points), so only its size is checked here: within 30%.
  EXPECT_GE(static_cast<double>(pipe_in_new), 0.95 * static_cast<double>(in_new));
  EXPECT_GE(static_cast<double>(pipe_in_new), 0.8 * static_cast<double>(f.pipe_points));
  EXPECT_NEAR(s.radius_m, kPipeRadiusM, 0.3 * kPipeRadiusM);
}

TEST(RegionSplit, DisabledOrNoCandidatesChangesNothing) {
  Fixture f = pipeAndPostInOneRegion();
  const std::vector<int> before = f.quadrics.labels;
  EXPECT_TRUE(splitMixedRegions(f.mesh, f.quadrics, {0}, {}, {}).empty());  // off by default
  RegionSplitParams on;
  on.enabled = true;
  EXPECT_TRUE(splitMixedRegions(f.mesh, f.quadrics, {}, on, {}).empty());
  EXPECT_EQ(f.quadrics.labels, before);
  EXPECT_EQ(f.quadrics.regions.size(), 1u);
}

TEST(RegionSplit, BadParamsAndLabelsAreErrors) {
  Fixture f = pipeAndPostInOneRegion();
  RegionSplitParams p;
  p.enabled = true;
  p.hypotheses = 0;
  EXPECT_THROW(splitMixedRegions(f.mesh, f.quadrics, {0}, p, {}), Error);
  p = {};
  p.min_remainder_fraction = 1.0;
  EXPECT_THROW(splitMixedRegions(f.mesh, f.quadrics, {0}, p, {}), Error);
  p = {};
  p.inlier_sigma = std::nan("");
  EXPECT_THROW(splitMixedRegions(f.mesh, f.quadrics, {0}, p, {}), Error);
  p = {};
  p.enabled = true;
  EXPECT_THROW(splitMixedRegions(f.mesh, f.quadrics, {5}, p, {}), Error);
}

}  // namespace
}  // namespace artisan::modeling
