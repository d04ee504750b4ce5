// The consensus region split and the merge back-off (modeling/region_split.h): a region
// holding a pipe and the post it rests on (one quadric region, as the testbed's pipe B and its
// posts come out at the paper's noise) gives its pipe back as a region of its own. Synthetic
// scans, fixed seeds.
#include "artisan/modeling/region_split.h"

#include <gtest/gtest.h>

#include <algorithm>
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

/// The planar segmentation of the pipe-on-a-post scan, and a quadric segmentation made by hand
/// from it: region 0 joins the pipe's patches, then the post's, then the two sets, then one
/// more pipe patch (so the last merge is not the one between the objects). Every other patch
/// is a region of its own.
struct MergedFixture {
  GridMesh mesh;
  PlanarSegmentation planar;
  QuadricSegmentation quadrics;
  std::vector<int> pipe_patches, post_patches;
};

MergedFixture pipeAndPostMergedByHand() {
  const auto frames = testing::scanFrames(pipeOnAPost(), scanner(), kFrames, 11);
  const RangeImage averaged =
      averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
  const double sigma_m = kSigmaM / std::sqrt(kFrames);
  MergedFixture f;
  f.mesh = buildMesh(smoothRange(averaged, sigma_m, {}), sigma_m, {});
  f.planar = segmentPlanes(f.mesh, {});
  const std::size_t np = f.planar.regions.size();
  std::vector<std::size_t> pipe(np, 0), post(np, 0);
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    const int l = f.planar.labels[i];
    if (l < 0) continue;
    pipe[static_cast<std::size_t>(l)] += onPipe(f.mesh.p_FP[i]);
    post[static_cast<std::size_t>(l)] += onPost(f.mesh.p_FP[i]);
  }
  for (std::size_t k = 0; k < np; ++k) {
    const std::size_t n = f.planar.regions[k].count;
    if (2 * pipe[k] > n) f.pipe_patches.push_back(static_cast<int>(k));
    if (2 * post[k] > n) f.post_patches.push_back(static_cast<int>(k));
  }
  if (f.pipe_patches.size() < 3 || f.post_patches.empty()) return f;
  // The last pipe patch joins at the end.
  const int late = f.pipe_patches.back();
  auto& q = f.quadrics;
  q.region_of_planar.assign(np, -1);
  q.regions.emplace_back();
  const auto chain = [&](const std::vector<int>& patches, std::size_t end, double cost) {
    for (std::size_t j = 1; j < end; ++j) q.history.push_back({patches[0], patches[j], cost});
  };
  chain(f.pipe_patches, f.pipe_patches.size() - 1, 1e-4);
  chain(f.post_patches, f.post_patches.size(), 2e-4);
  q.history.push_back({f.pipe_patches[0], f.post_patches[0], 5e-3});
  q.history.push_back({f.pipe_patches[0], late, 1e-4});
  for (const auto* set : {&f.pipe_patches, &f.post_patches}) {
    for (const int k : *set) {
      q.regions[0].planar_regions.push_back(k);
      q.regions[0].count += f.planar.regions[static_cast<std::size_t>(k)].count;
      q.region_of_planar[static_cast<std::size_t>(k)] = 0;
    }
  }
  for (std::size_t k = 0; k < np; ++k) {
    if (q.region_of_planar[k] >= 0) continue;
    q.region_of_planar[k] = static_cast<int>(q.regions.size());
    QuadricRegion single;
    single.planar_regions = {static_cast<int>(k)};
    single.count = f.planar.regions[k].count;
    q.regions.push_back(single);
  }
  q.labels.assign(f.mesh.size(), -1);
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    if (f.planar.labels[i] >= 0)
      q.labels[i] = q.region_of_planar[static_cast<std::size_t>(f.planar.labels[i])];
  }
  return f;
}

TEST(MergeBackoff, TheMergeThatJoinedTwoObjectsIsUndoneNotTheLast) {
  MergedFixture f = pipeAndPostMergedByHand();
  ASSERT_GE(f.pipe_patches.size(), 3u);
  ASSERT_FALSE(f.post_patches.empty());
  std::size_t pipe_points = 0, post_points = 0;
  for (const int k : f.pipe_patches)
    pipe_points += f.planar.regions[static_cast<std::size_t>(k)].count;
  for (const int k : f.post_patches)
    post_points += f.planar.regions[static_cast<std::size_t>(k)].count;
  std::printf("%zu pipe patches (%zu points), %zu post patches (%zu points)\n",
              f.pipe_patches.size(), pipe_points, f.post_patches.size(), post_points);
  const std::size_t n_regions = f.quadrics.regions.size();
  const auto step = undoWorstQuadricMerge(f.mesh, f.planar, f.quadrics, 0, 30, {});
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(step->region, 0);
  EXPECT_EQ(step->new_region, static_cast<int>(n_regions));
  EXPECT_GT(step->error_reduction_m2, 0.0);
  // The post's patches (the merge's drop side) left; the pipe's, the late one too, stayed.
  EXPECT_EQ(step->split_points, post_points);
  EXPECT_EQ(step->kept_points, pipe_points);
  ASSERT_EQ(f.quadrics.regions.size(), n_regions + 1);
  EXPECT_EQ(f.quadrics.regions[0].planar_regions.size(), f.pipe_patches.size());
  EXPECT_EQ(f.quadrics.regions.back().planar_regions.size(), f.post_patches.size());
  EXPECT_FALSE(f.quadrics.regions[0].flat) << "the pipe is curved";
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    const int l = f.planar.labels[i];
    if (l < 0) continue;
    const bool post =
        std::find(f.post_patches.begin(), f.post_patches.end(), l) != f.post_patches.end();
    const bool pipe =
        std::find(f.pipe_patches.begin(), f.pipe_patches.end(), l) != f.pipe_patches.end();
    if (post) {
      EXPECT_EQ(f.quadrics.labels[i], step->new_region) << "pixel " << i;
    }
    if (pipe) {
      EXPECT_EQ(f.quadrics.labels[i], 0) << "pixel " << i;
    }
  }
  // A region of one patch has no merge to undo.
  const auto alone =
      undoWorstQuadricMerge(f.mesh, f.planar, f.quadrics, static_cast<int>(n_regions) - 1, 30, {});
  EXPECT_FALSE(alone.has_value());
}

TEST(MergeBackoff, NoCutLeavingTwoLargeEnoughPartsChangesNothing) {
  MergedFixture f = pipeAndPostMergedByHand();
  ASSERT_FALSE(f.post_patches.empty());
  const std::vector<int> before = f.quadrics.labels;
  const std::size_t n_regions = f.quadrics.regions.size();
  EXPECT_FALSE(undoWorstQuadricMerge(f.mesh, f.planar, f.quadrics, 0, 1000000, {}).has_value());
  EXPECT_EQ(f.quadrics.labels, before);
  EXPECT_EQ(f.quadrics.regions.size(), n_regions);
  EXPECT_THROW(undoWorstQuadricMerge(f.mesh, f.planar, f.quadrics, -1, 30, {}), Error);
  EXPECT_THROW(
      undoWorstQuadricMerge(f.mesh, f.planar, f.quadrics, static_cast<int>(n_regions), 30, {}),
      Error);
}

}  // namespace
}  // namespace artisan::modeling
