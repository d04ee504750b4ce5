// Noise estimation (stage 2): window quadric fits in range space, per range band.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "artisan/common/organized_scan.h"
#include "artisan/modeling/range_image.h"

namespace artisan::modeling {
namespace {

/// A pinhole-like range image of the plane x = depth_m + slope * y seen from the origin, with
/// range noise sigma(range) and optional quantisation of the range (disparity sensors).
template <typename Sigma>
RangeImage planeImage(int size, double depth_m, double slope, Sigma sigma_at, double step_m,
                      unsigned seed) {
  RangeImage im;
  im.width = im.height = size;
  im.ray_F.resize(im.size());
  im.range_m.resize(im.size());
  im.intensity.assign(im.size(), 0.0f);
  im.frame_count.assign(im.size(), 1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double f = size / 1.0;  // about 53 deg field of view
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      const Eigen::Vector3d ray =
          Eigen::Vector3d(1.0, (c - 0.5 * size) / f, (r - 0.5 * size) / f).normalized();
      // Plane x = depth + slope * y: t (ray.x - slope ray.y) = depth.
      const double t = depth_m / (ray.x() - slope * ray.y());
      double range = t + sigma_at(t) * unit(rng);
      if (step_m > 0) range = step_m * std::round(range / step_m);
      const std::size_t i = im.index(r, c);
      im.ray_F[i] = ray.cast<float>();
      im.range_m[i] = static_cast<float>(range);
    }
  }
  return im;
}

// A robust estimate from ~16k windows of 19 degrees of freedom: the median's spread is ~1%.
constexpr double kGaussianRelTol = 0.08;

TEST(NoiseEstimation, GaussianNoiseOnATiltedPlane) {
  for (const double sigma : {0.002, 0.015, 0.06}) {
    const RangeImage im = planeImage(
        256, 5.0, 0.6, [&](double) { return sigma; }, 0.0, 3);
    const NoiseEstimate e = estimateRangeNoise(im, {});
    EXPECT_NEAR(e.sigma_m, sigma, kGaussianRelTol * sigma) << "sigma " << sigma;
    EXPECT_GT(e.samples, 10000u);
  }
}

TEST(NoiseEstimation, QuantisedRangesAreNotNoiseFree) {
  // A disparity-like sensor: 1 mm noise then 6 mm range steps. The quantisation error is
  // uniform, sigma q / sqrt(12) (1.7 mm) combined with the 1 mm: ~2.0 mm. Second differences
  // of three pixels were mostly exactly zero here (the old estimate fell to its 0.5 mm floor).
  const double q = 0.006;
  const RangeImage im = planeImage(
      256, 1.2, 0.8, [](double) { return 0.001; }, q, 5);
  const NoiseEstimate e = estimateRangeNoise(im, {});
  const double expected = std::sqrt(0.001 * 0.001 + q * q / 12.0);
  // Quantisation residuals are not Gaussian: the median-based estimate is within 30%.
  EXPECT_NEAR(e.sigma_m, expected, 0.3 * expected);
}

TEST(NoiseEstimation, RangeDependentNoiseIsResolvedPerBand) {
  // Kinect-like: sigma = 2.5 mm x (range / 1 m)^2 on a floor from ~1 to ~4 m.
  const auto sigma_at = [](double range) { return 0.0025 * range * range; };
  const RangeImage im = planeImage(256, 1.0, 0.7, sigma_at, 0.0, 9);
  const NoiseEstimate e = estimateRangeNoise(im, {});
  ASSERT_GE(e.band_range_m.size(), 4u);
  for (std::size_t b = 0; b < e.band_range_m.size(); ++b) {
    const double truth = sigma_at(e.band_range_m[b]);
    // Each band is a range interval, not a point: its median sigma deviates from the value
    // at its median range by the spread of range^2 over the band (up to ~15%).
    EXPECT_NEAR(e.band_sigma_m[b], truth, 0.2 * truth) << "band at " << e.band_range_m[b] << " m";
  }
  EXPECT_NEAR(e.sigmaAt(e.band_range_m.front()), e.band_sigma_m.front(), 1e-12);
}

// Noise that is smooth in space but changes from frame to frame (here a whole-frame offset
// along the rays, the extreme of a Kinect's or a stereo rig's correlated error): window fits
// cannot see it, the frames' spread can. The averaged image's sigma is that spread over
// sqrt(frames). Deterministic, evenly spread offsets, so the expected value is exact: sample
// standard deviation 1 cm over 8 frames. (0.11 degrees per pixel, about the Perceptron's
// 0.23, so the range image of the plane is flat over a 9x9 window.)
TEST(NoiseEstimation, FrameToFrameSpreadFloorsTheEstimate) {
  const int size = 128, n_frames = 8;
  const double spread_m = 0.01, white_m = 0.0005;
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<OrganizedScan> frames;
  for (int k = 0; k < n_frames; ++k) {
    OrganizedScan scan = OrganizedScan::empty(size, size);
    // (k - 3.5) over k = 0..7 has sample variance 6.
    const double shift = spread_m * (k - 3.5) / std::sqrt(6.0);
    for (int r = 0; r < size; ++r) {
      for (int c = 0; c < size; ++c) {
        const Eigen::Vector3d ray =
            Eigen::Vector3d(1.0, (c - 0.5 * size) / 512.0, (r - 0.5 * size) / 512.0).normalized();
        const double t = 3.0 / ray.x() + shift + white_m * unit(rng);
        scan.p_FP[scan.index(r, c)] = (t * ray).cast<float>();
      }
    }
    frames.push_back(std::move(scan));
  }
  const RangeImage averaged = averageFrames(frames, {0, 0, size, size}, {});
  ASSERT_EQ(averaged.temporal_var_m2.size(), averaged.size());
  const NoiseEstimate e = estimateRangeNoise(averaged, {});
  const double expected = std::sqrt((spread_m * spread_m + white_m * white_m) / n_frames);
  EXPECT_NEAR(e.sigma_m, expected, 0.1 * expected);
  // Without the frames' spread (one averaged image handed in alone) only the white part shows.
  RangeImage spatial_only = averaged;
  spatial_only.temporal_var_m2.clear();
  EXPECT_LT(estimateRangeNoise(spatial_only, {}).sigma_m, 0.3 * expected);
}

TEST(NoiseEstimation, BadParametersThrow) {
  const RangeImage im = planeImage(
      32, 5.0, 0.0, [](double) { return 0.01; }, 0.0, 1);
  NoiseEstimationParams p;
  p.window_radius_px = 1;
  EXPECT_ANY_THROW(estimateRangeNoise(im, p));
  p = {};
  p.min_sigma_m = 0.0;
  EXPECT_ANY_THROW(estimateRangeNoise(im, p));
}

}  // namespace
}  // namespace artisan::modeling
