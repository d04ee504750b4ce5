#pragma once
/// @file
/// Stages 1 and 2 of the paper (section IV.B-C): the operator's region of interest, temporal
/// averaging of a frame sequence from one pose, and discontinuity-preserving spatial smoothing.
/// All filtering happens in range space: range = |p_FP - p_FS| with p_FS the sensor origin from
/// the scan's VIEWPOINT, then points go back to cartesian along each pixel's own ray
/// u = (p_FP - p_FS)/|p_FP - p_FS|. Nothing assumes the Perceptron's spherical grid, so pinhole
/// cameras (the real scans) work the same way.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "artisan/common/organized_scan.h"

namespace artisan::modeling {

/// A rectangle of the image: rows [row_begin, row_end), columns [col_begin, col_end).
/// A negative end means "to the last row/column": the default is the whole image.
struct RoiParams {
  int row_begin = 0;  ///< >= 0
  int col_begin = 0;  ///< >= 0
  int row_end = -1;   ///< row_begin < row_end <= height, or < 0 for height
  int col_end = -1;   ///< col_begin < col_end <= width, or < 0 for width
};

/// A resolved, validated rectangle.
struct PixelRect {
  int row0 = 0;
  int col0 = 0;
  int rows = 0;
  int cols = 0;
};

/// Resolves `roi` against an image of width x height. Throws artisan::Error naming the bad
/// value when the rectangle is empty or outside the image.
PixelRect resolveRoi(const RoiParams& roi, int width, int height);

/// A filtered range image in frame F: per pixel a unit ray from the sensor origin and a range.
struct RangeImage {
  int width = 0;
  int height = 0;
  /// Where pixel (0, 0) of this image is in the source scans (the ROI's corner).
  int row_offset = 0;
  int col_offset = 0;
  Eigen::Vector3d p_FS = Eigen::Vector3d::Zero();  ///< sensor origin in F, metres
  std::vector<Eigen::Vector3f> ray_F;              ///< unit ray per pixel; NaN = never seen
  std::vector<float> range_m;                      ///< filtered range; NaN = no return
  std::vector<float> intensity;                    ///< mean intensity; NaN where unknown
  std::vector<std::uint8_t> frame_count;           ///< frames that returned, per pixel
  /// Noise of these ranges relative to the averaged image's (smoothRange sets it to the median
  /// over pixels of the filter's standard-deviation gain; 1 before smoothing).
  double noise_scale = 1.0;

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(width) * height; }
  [[nodiscard]] std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * width + col;
  }
  [[nodiscard]] bool valid(std::size_t i) const { return std::isfinite(range_m[i]); }
  [[nodiscard]] Eigen::Vector3d point_F(std::size_t i) const {
    return p_FS + static_cast<double>(range_m[i]) * ray_F[i].cast<double>();
  }
};

/// Per-pixel temporal averaging of N frames from one pose.
struct TemporalAveragingParams {
  /// A pixel is kept when at least this fraction of the frames returned (and at least one).
  /// Range (0, 1]. Default 0.5: a pixel that drops out in most frames is unreliable.
  double min_valid_fraction = 0.5;
  /// Returns further than this many robust sigmas (pooled temporal spread of the sequence)
  /// from the pixel's median are dropped before the mean. Range > 0. Default 4. Needs >= 3
  /// frames; with fewer the plain mean of the returns is used.
  double outlier_gate_sigma = 4.0;
  /// Largest allowed difference between the frames' sensor positions, metres (>= 0): frames
  /// must come from one pose.
  double max_pose_difference_m = 1e-4;
};

/// Averages frames (all width x height, one pose) inside `roi` into a range image. Throws
/// artisan::Error on an empty sequence, mismatched sizes or poses.
RangeImage averageFrames(const std::vector<OrganizedScan>& frames_same_pose, const PixelRect& roi,
                         const TemporalAveragingParams& params);

/// Robust noise estimate of a range image.
struct NoiseEstimate {
  /// Range noise sigma per pixel of the averaged image, metres: 68.3% quantile of
  /// |r[i-1] - 2 r[i] + r[i+1]| / sqrt(6) along rows and columns (edges and curvature are a
  /// minority and fall in the tail). Never below `min_sigma_m` of the params.
  double sigma_m = 0.0;
  /// Number of second differences used.
  std::size_t samples = 0;
};

struct NoiseEstimationParams {
  /// Floor on the estimate, metres (> 0): quantised sensors (Kinect disparity) can make most
  /// second differences exactly zero. Default 0.5 mm.
  double min_sigma_m = 0.5e-3;
};

NoiseEstimate estimateRangeNoise(const RangeImage& image, const NoiseEstimationParams& params);

/// Discontinuity-preserving spatial smoothing in range space.
struct SpatialSmoothingParams {
  /// Two neighbours are "on the same surface" when their ranges differ by less than
  /// jump_spacing_factor * range * (angle between their rays) + jump_sigma_factor * sigma.
  /// The first term admits surfaces up to atan(factor) incidence (4 -> 76 deg). Range > 0.
  double jump_spacing_factor = 4.0;
  double jump_sigma_factor = 3.0;  ///< range > 0
  /// A pixel with fewer same-surface 8-neighbours is an outlier and removed. A convex corner
  /// of a region has 3. Range 0..8. Default 3.
  int min_support = 3;
  /// Remove "bridge" pixels: in some direction (row, column, diagonal) both opposite
  /// neighbours differ by more than the jump threshold, one nearer and one farther. These are
  /// mixed pixels at depth edges. Default on.
  bool remove_bridges = true;
  /// Half-width of the smoothing window, pixels (0 disables smoothing). Range 0..3.
  int window_radius_px = 1;
};

/// Removes outliers and mixed pixels, then replaces each range by a local linear fit in the
/// pixel grid to its same-surface neighbours (unbiased on planar slopes, no smoothing across
/// depth edges). `sigma_m` is the noise of `image` (estimateRangeNoise).
RangeImage smoothRange(const RangeImage& image, double sigma_m,
                       const SpatialSmoothingParams& params);

/// The jump threshold of SpatialSmoothingParams for two pixels, metres.
double jumpThreshold_m(double range_m, double ray_angle_rad, double sigma_m, double spacing_factor,
                       double sigma_factor);

}  // namespace artisan::modeling
