// The waviness estimate (modeling/waviness.h): zero for white noise, the correlated part of a
// rippled plane otherwise, and the planar segmentation it lets merge a rippled plane.
#include "artisan/modeling/waviness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "artisan/common/error.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/segmentation.h"

namespace artisan::modeling {
namespace {

/// A pinhole camera (1.5 mrad pixels) 1 m in front of a plane tilted 40 deg, range noise
/// sigma plus ripples of `ripple_m` amplitude and a 24-pixel wavelength along the rows.
/// The far half (rows from h / 2, the plane tilts away downwards) has `far_ripple_m` instead.
GridMesh planeMesh(double sigma_m, double ripple_m, unsigned seed, double far_ripple_m = -1.0) {
  const int w = 160;
  const int h = 120;
  RangeImage image;
  image.width = w;
  image.height = h;
  image.ray_F.resize(image.size());
  image.range_m.resize(image.size());
  const Eigen::Vector3d n = Eigen::Vector3d(0, std::sin(0.7), -std::cos(0.7));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const Eigen::Vector3d ray =
          Eigen::Vector3d(1.5e-3 * (c - w / 2), 1.5e-3 * (r - h / 2), 1.0).normalized();
      const double range = -1.0 / ray.dot(n);  // plane n.p = -1
      const double amplitude = far_ripple_m >= 0.0 && r >= h / 2 ? far_ripple_m : ripple_m;
      const double ripple = amplitude * std::sin(2 * std::numbers::pi * r / 24.0) *
                            std::cos(2 * std::numbers::pi * c / 30.0);
      image.ray_F[image.index(r, c)] = ray.cast<float>();
      image.range_m[image.index(r, c)] = static_cast<float>(range + ripple + noise(rng));
    }
  }
  const RangeImage smoothed = smoothRange(image, sigma_m, SpatialSmoothingParams{});
  return buildMesh(smoothed, sigma_m, MeshParams{});
}

TEST(Waviness, WhiteNoiseHasNone) {
  for (const double sigma : {0.0005, 0.015}) {
    const Waviness w = estimateWaviness(planeMesh(sigma, 0.0, 1), WavinessParams{});
    EXPECT_GT(w.pairs, 20u);
    EXPECT_EQ(w.excess_m2, 0.0) << "sigma " << sigma;
    EXPECT_EQ(w.rms_m2, 0.0);
    EXPECT_LT(w.median_et_sigma2, 2.366) << "E_T of one plane at most sigma^2 chi^2_3";
  }
}

TEST(Waviness, RipplesAreMeasuredAndMerged) {
  const double sigma = 0.0005;
  GridMesh mesh = planeMesh(sigma, 3 * sigma, 2);
  const Waviness w = estimateWaviness(mesh, WavinessParams{});
  std::printf("ripples of 3 sigma: median E_T %.1f sigma^2, v %.3f sigma^2, rms %.2f sigma\n",
              w.median_et_sigma2, w.excess_m2 / (sigma * sigma), std::sqrt(w.rms_m2) / sigma);
  EXPECT_GT(w.median_et_sigma2, 10.0);
  EXPECT_GT(w.excess_m2, 0.0);
  EXPECT_GT(w.rms_m2, sigma * sigma);
  // The white-noise test cuts the plane into pieces; allowing for the ripples it stays whole
  // (the largest region holds most of the points).
  const auto largest = [](const PlanarSegmentation& s) {
    std::size_t m = 0;
    for (const PlanarRegion& r : s.regions) m = std::max(m, r.count);
    return m;
  };
  const std::size_t white = largest(segmentPlanes(mesh, PlanarSegmentationParams{}));
  mesh.waviness_m2 = w.excess_m2;
  const std::size_t wavy = largest(segmentPlanes(mesh, PlanarSegmentationParams{}));
  std::printf("largest planar region: %zu points (white-noise test), %zu (with waviness)\n", white,
              wavy);
  EXPECT_LT(white, mesh.size() / 4);
  EXPECT_GT(wavy, 9 * mesh.size() / 10);
}

TEST(Waviness, WhiteNoiseHasNoBands) {
  const Waviness w = estimateWaviness(planeMesh(0.0005, 0.0, 1), WavinessParams{});
  EXPECT_TRUE(w.band_range_m.empty());
  EXPECT_EQ(w.excessAt(1.0), 0.0);
}

TEST(Waviness, FarRipplesGetTheirOwnBand) {
  // Ripples of 1 sigma on the near half, 4 sigma on the far half: the image's median lies
  // between the two; the far band measures the far half's own, the near band is floored at
  // the image's.
  const double sigma = 0.0005;
  const GridMesh mesh = planeMesh(sigma, 1 * sigma, 4, 4 * sigma);
  const Waviness w = estimateWaviness(mesh, WavinessParams{});
  const Waviness far = estimateWaviness(planeMesh(sigma, 4 * sigma, 4), WavinessParams{});
  std::printf("v image %.3f, far band %.3f, a 4-sigma plane %.3f sigma^2 (%zu bands)\n",
              w.excess_m2 / (sigma * sigma),
              w.band_excess_m2.empty() ? 0.0 : w.band_excess_m2.back() / (sigma * sigma),
              far.excess_m2 / (sigma * sigma), w.band_range_m.size());
  ASSERT_GE(w.band_range_m.size(), 2u);
  EXPECT_GT(w.excess_m2, 0.0);
  EXPECT_TRUE(std::is_sorted(w.band_range_m.begin(), w.band_range_m.end()));
  for (const double v : w.band_excess_m2) EXPECT_GE(v, w.excess_m2);
  EXPECT_GT(w.band_excess_m2.back(), 1.5 * w.excess_m2);
  EXPECT_EQ(w.excessAt(0.0), w.band_excess_m2.front());
  EXPECT_EQ(w.excessAt(100.0), w.band_excess_m2.back());
  WavinessParams one;
  one.max_bands = 1;
  EXPECT_TRUE(estimateWaviness(mesh, one).band_range_m.empty());
}

TEST(Waviness, RejectsBadParameters) {
  const GridMesh mesh = planeMesh(0.001, 0.0, 3);
  WavinessParams p;
  p.block_px = 2;
  EXPECT_THROW(estimateWaviness(mesh, p), Error);
  p.block_px = 0;
  EXPECT_EQ(estimateWaviness(mesh, p).excess_m2, 0.0);
  p = WavinessParams{};
  p.max_bands = 0;
  EXPECT_THROW(estimateWaviness(mesh, p), Error);
  p = WavinessParams{};
  p.min_pairs_per_band = p.min_pairs - 1;
  EXPECT_THROW(estimateWaviness(mesh, p), Error);
}

}  // namespace
}  // namespace artisan::modeling
