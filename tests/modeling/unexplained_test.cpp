#include "artisan/modeling/unexplained.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "artisan/common/error.h"

namespace artisan::modeling {
namespace {

/// A 1-row result: pixel i looks along +x at range `ranges[i]`, in region `labels[i]`.
ModelResult oneRow(const std::vector<float>& ranges, const std::vector<int>& labels) {
  ModelResult result;
  RangeImage& image = result.smoothed;
  image.width = static_cast<int>(ranges.size());
  image.height = 1;
  image.range_m = ranges;
  image.ray_F.assign(ranges.size(), Eigen::Vector3f::UnitX());
  result.quadric_labels = labels;
  return result;
}

/// Whether `p` stands for the return at range x on +x: the centre of the voxel_m cube that
/// holds it (within half an edge on each axis; y = z = 0 is the cube's corner).
void expectCubeOf(const Eigen::Vector3d& p, double x, double voxel_m) {
  constexpr double kTol = 1e-6;  // float ranges
  EXPECT_LE(std::abs(p.x() - x), 0.5 * voxel_m + kTol) << p.transpose();
  EXPECT_NEAR(p.y(), 0.5 * voxel_m, kTol);
  EXPECT_NEAR(p.z(), 0.5 * voxel_m, kTol);
}

TEST(UnexplainedPoints, KeepsReturnsNoPrimitiveExplains) {
  const float nan = std::nanf("");
  ModelResult result = oneRow({3.0f, 4.0f, 5.0f, 6.0f, nan}, {0, 1, 2, -1, 2});
  Primitive plane;
  plane.region = 0;  // region 0 is explained by a primitive
  result.primitives.push_back(plane);
  UnexplainedPointsParams params;
  params.min_region_points = 1;
  const auto points = unexplainedPoints(result, params);
  // Regions 1 and 2 produced no primitive, pixel 3 is in no region; pixel 4 has no return.
  ASSERT_EQ(points.size(), 3u);
  expectCubeOf(points[0], 4.0, params.voxel_m);
  expectCubeOf(points[1], 5.0, params.voxel_m);
  expectCubeOf(points[2], 6.0, params.voxel_m);
}

TEST(UnexplainedPoints, AnUnclassifiedQuadricExplainsNothing) {
  // A quadric primitive is an equation without extent, which the collision world skips: its
  // region's returns must stay obstacles.
  ModelResult result = oneRow({3.0f, 4.0f}, {0, 1});
  Primitive plane;
  plane.region = 0;
  Primitive quadric;
  quadric.region = 1;
  quadric.shape = QuadricPrimitive{};
  result.primitives = {plane, quadric};
  UnexplainedPointsParams params;
  params.min_region_points = 1;
  const auto points = unexplainedPoints(result, params);
  ASSERT_EQ(points.size(), 1u);
  expectCubeOf(points[0], 4.0, params.voxel_m);
}

TEST(UnexplainedPoints, ThinsToOneCubeCentrePerVoxelAndDropsSpecks) {
  // Three returns 1 cm apart fall in one 5 cm voxel; a lone pixel (label -1) at a range none
  // of its neighbours continues is a speck.
  ModelResult result = oneRow({3.00f, 3.01f, 3.02f, 7.0f}, {4, 4, 4, -1});
  result.sigma_smoothed_m = 0.01;
  UnexplainedPointsParams params;  // defaults: 5 cm voxels, regions of >= 4 points
  params.min_region_points = 3;
  const auto points = unexplainedPoints(result, params);
  ASSERT_EQ(points.size(), 1u);
  expectCubeOf(points[0], 3.0, params.voxel_m);
  EXPECT_LE(std::abs(points[0].x() - 3.02), 0.5 * params.voxel_m + 1e-6);  // covers all three
  // Region 4 has 3 points, under 4: no longer a surface by its size, but each of its returns
  // continues into the next (1 cm apart, under 4 sigma): kept, as a thin pipe's chain is.
  params.min_region_points = 4;
  EXPECT_EQ(unexplainedPoints(result, params).size(), 1u);
  // Far apart (10 cm steps, over 4 sigma plus the rays' lateral separation, here 0): specks.
  result.smoothed.range_m = {3.0f, 3.1f, 3.2f, 7.0f};
  EXPECT_TRUE(unexplainedPoints(result, params).empty());
}

TEST(UnexplainedPoints, KeepsAThinPipesUnlinkedReturns) {
  // A 3 x 5 image of a wall at 8 m, its rays 4 mrad apart (a Perceptron's 0.23 degrees), with
  // a thin pipe 1 m in front crossing it diagonally: the pipe's pixels are in no region (the
  // mesh did not link them at this noise), and neighbour each other along the diagonal.
  ModelResult result;
  RangeImage& image = result.smoothed;
  image.width = 5;
  image.height = 3;
  constexpr float kStep_rad = 0.004f;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) {
      image.ray_F.push_back(
          Eigen::Vector3f(1.0f, kStep_rad * (c - 2), kStep_rad * (r - 1)).normalized());
      image.range_m.push_back(8.0f);
    }
  }
  result.quadric_labels.assign(15, 0);  // the wall: region 0, a plane
  Primitive wall;
  wall.region = 0;
  result.primitives.push_back(wall);
  result.sigma_smoothed_m = 0.015;
  for (const auto& [r, c, range] : std::vector<std::tuple<int, int, float>>{
           {0, 0, 7.00f}, {0, 1, 7.01f}, {1, 2, 6.99f}, {2, 3, 7.02f}, {2, 4, 7.00f}}) {
    image.range_m[image.index(r, c)] = range;
    result.quadric_labels[image.index(r, c)] = -1;
  }
  // And an outlier in no region, 30 cm behind the wall, with no return near its range.
  image.range_m[image.index(0, 4)] = 8.3f;
  result.quadric_labels[image.index(0, 4)] = -1;
  UnexplainedPointsParams params;
  params.voxel_m = 0.01;  // one cube per return here
  const auto points = unexplainedPoints(result, params);
  ASSERT_EQ(points.size(), 5u);
  for (const Eigen::Vector3d& p : points) EXPECT_LT(p.norm(), 7.1) << p.transpose();
}

TEST(UnexplainedPoints, RejectsABadVoxel) {
  UnexplainedPointsParams params;
  params.voxel_m = 0.0;
  EXPECT_THROW(unexplainedPoints(oneRow({3.0f}, {0}), params), Error);
}

}  // namespace
}  // namespace artisan::modeling
