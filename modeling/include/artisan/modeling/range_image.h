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
  /// Optional per-pixel noise of the averaged ranges, metres (range-dependent sensors); empty
  /// = uniform, the sigma_m passed to each stage. Set by reconstruct from the NoiseEstimate.
  std::vector<float> sigma_px;
  /// Per pixel, the variance of the averaged range implied by the frames themselves: the
  /// sample variance of the pixel's kept returns over their count, m^2; NaN with fewer than two
  /// returns, empty for an image not made by averageFrames. estimateRangeNoise takes it as a
  /// floor: noise that is correlated in space (a Kinect's disparity steps, stereo matching
  /// windows) hides from spatial window fits but not from the frame-to-frame spread.
  std::vector<float> temporal_var_m2;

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

/// Robust, range-dependent noise estimate of a range image.
///
/// Each sample is a local quadratic fit r = a + b dr + c dc + d dr^2 + e dr dc + f dc^2 in range
/// space over a (2k+1)^2 pixel window (same-surface pixels only, at least 80% of the window):
/// its residual variance RSS / (n - 6) estimates sigma^2 (the quadratic terms absorb the
/// curvature of pipes a few pixels wide, which a plane fit would take for noise). Edges,
/// mixed pixels and strong curvature are a minority and fall in the upper tail, so each range
/// band takes the median of its samples (divided by the median of chi^2_dof / dof). Unlike
/// second differences of three pixels, a window of 25 pixels almost always straddles a
/// quantisation step of a stereo/Kinect disparity, so quantised sensors get their real,
/// non-zero noise. Noise that grows with range (disparity sensors: sigma ~ range^2) is
/// captured by the bands (equal-count quantiles of the range); sigmaAt interpolates.
struct NoiseEstimate {
  /// The typical sigma of the image: the median over valid pixels of sigmaAt(range), metres,
  /// of the averaged image. Never below `min_sigma_m` of the params.
  double sigma_m = 0.0;
  /// Number of window fits used.
  std::size_t samples = 0;
  /// The pixel-to-pixel (white) part alone: the median of the small quadratic windows, metres.
  double white_sigma_m = 0.0;
  /// Per range band (ascending range): the band's median range and its sigma, metres.
  std::vector<double> band_range_m;
  std::vector<double> band_sigma_m;
  /// Sigma at a range: linear interpolation between band centres, constant beyond the ends;
  /// sigma_m when there are no bands.
  [[nodiscard]] double sigmaAt(double range_m) const;
};

struct NoiseEstimationParams {
  /// Floor on the estimate, metres (> 0). Default 0.2 mm (well below any real sensor here).
  double min_sigma_m = 0.2e-3;
  /// Half-width of the fit window, pixels, 2..3. Default 2 (5x5: 19 degrees of freedom).
  int window_radius_px = 2;
  /// Fit a window at every `stride_px`-th pixel in rows and columns (windows overlap anyway).
  /// Range 1..4. Default 2.
  int stride_px = 2;
  /// Half-width of the plane-fit windows that measure spatially correlated noise (stereo and
  /// Kinect waviness over several pixels), pixels; each band's sigma is the larger of the two
  /// estimates. 0 disables. Range 0 or window_radius_px..8. Default 4 (9x9): white noise gives
  /// the same sigma at both scales, and pipes narrower than the window fail its 80% coverage.
  int correlation_window_px = 4;
  /// At most this many range bands, range 1..32. Default 8.
  int max_bands = 8;
  /// ... each with at least this many window fits (fewer bands otherwise). Range >= 10.
  std::size_t min_samples_per_band = 400;
};

NoiseEstimate estimateRangeNoise(const RangeImage& image, const NoiseEstimationParams& params);

/// Fills image.sigma_px from `noise` (sigmaAt of each valid pixel's range).
void setPixelSigma(RangeImage& image, const NoiseEstimate& noise);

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
