#pragma once
/// @file
/// Scan returns that no reported primitive models as geometry: pixels of quadric regions that
/// produced no primitive (rejected, too small) or only an unclassified quadric (which has no
/// extent and is not in the collision world), and valid pixels outside every region. A robot
/// planning against the model must not take a surface the sensor saw but the model missed for
/// free space, so these points join the collision world (twin/collision_world.h).

#include <Eigen/Core>
#include <vector>

#include "artisan/modeling/reconstruct.h"

namespace artisan::modeling {

struct UnexplainedPointsParams {
  /// Points are thinned to one per cube of this edge, metres (> 0): the cube's centre stands
  /// for every return in it, so a sphere of radius voxel_m * sqrt(3) / 2 (0.87 voxel_m) about
  /// it covers them all.
  double voxel_m = 0.05;
  /// A region with at least this many points is a surface and all its returns are kept (>= 0).
  /// The returns of smaller regions and outside every region are kept only where the surface
  /// continues (below); 0 or 1 keeps every return.
  std::size_t min_region_points = 4;
  /// A return is not a speck when another return within this many pixels (Chebyshev, >= 1)
  /// lies at a continuous range: a thin pipe a pixel or two across is a chain of such returns
  /// that the mesh leaves unlinked at high noise, while an outlier stands alone.
  int support_window_px = 2;
  /// Continuous range: |r_i - r_j| <= support_sigmas * sigma + 2 * (the two rays' lateral
  /// separation at r_i), sigma the result's noise after smoothing (> 0).
  double support_sigmas = 4.0;
};

/// The unexplained points of `result`, in the scan frame F, in pixel order of their cubes.
std::vector<Eigen::Vector3d> unexplainedPoints(const ModelResult& result,
                                               const UnexplainedPointsParams& params = {});

}  // namespace artisan::modeling
