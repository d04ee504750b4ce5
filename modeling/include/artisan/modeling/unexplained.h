#pragma once
/// @file
/// Scan returns that no reported primitive explains: pixels of quadric regions that produced no
/// primitive (rejected, too small, unclassified) and valid pixels outside every region. A robot
/// planning against the model must not take a surface the sensor saw but the model missed for
/// free space, so these points join the collision world (twin/collision_world.h).

#include <Eigen/Core>
#include <vector>

#include "artisan/modeling/reconstruct.h"

namespace artisan::modeling {

struct UnexplainedPointsParams {
  /// Points are thinned to one per cube of this edge, metres (> 0): the first point seen in a
  /// cube stands for it, so a sphere of radius voxel_m * sqrt(3) about it covers the cube.
  double voxel_m = 0.05;
  /// Regions with fewer points than this are noise specks and left out (>= 0): isolated
  /// outliers would otherwise fill free space with obstacles.
  std::size_t min_region_points = 4;
};

/// The unexplained points of `result`, in the scan frame F, in pixel order.
std::vector<Eigen::Vector3d> unexplainedPoints(const ModelResult& result,
                                               const UnexplainedPointsParams& params = {});

}  // namespace artisan::modeling
