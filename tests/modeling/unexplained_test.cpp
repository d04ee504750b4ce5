#include "artisan/modeling/unexplained.h"

#include <gtest/gtest.h>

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
  constexpr double kTol = 1e-6;  // float ranges
  EXPECT_NEAR(points[0].x(), 4.0, kTol);
  EXPECT_NEAR(points[1].x(), 5.0, kTol);
  EXPECT_NEAR(points[2].x(), 6.0, kTol);
}

TEST(UnexplainedPoints, ThinsToOnePointPerVoxelAndDropsSpecks) {
  // Three returns 1 cm apart fall in one 5 cm voxel; a lone pixel (label -1) is a speck.
  ModelResult result = oneRow({3.00f, 3.01f, 3.02f, 7.0f}, {4, 4, 4, -1});
  UnexplainedPointsParams params;  // defaults: 5 cm voxels, regions of >= 4 points
  params.min_region_points = 3;
  const auto points = unexplainedPoints(result, params);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x(), 3.0, 1e-6);
  params.min_region_points = 4;  // region 4 has 3 points: a speck now
  EXPECT_TRUE(unexplainedPoints(result, params).empty());
}

TEST(UnexplainedPoints, RejectsABadVoxel) {
  UnexplainedPointsParams params;
  params.voxel_m = 0.0;
  EXPECT_THROW(unexplainedPoints(oneRow({3.0f}, {0}), params), Error);
}

}  // namespace
}  // namespace artisan::modeling
