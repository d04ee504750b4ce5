#include "artisan/modeling/range_image.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include "artisan/common/error.h"
#include "small_util.h"

namespace artisan::modeling {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double quantile(std::vector<float>& values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

double rayAngle(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return 2.0 * std::asin(std::min(1.0f, 0.5f * (a - b).norm()));
}

/// Order-preserving map of a float (not NaN) to an unsigned integer, and back.
std::uint32_t floatKey(float x) {
  const auto u = std::bit_cast<std::uint32_t>(x);
  return (u >> 31) != 0 ? ~u : u | 0x80000000U;
}
float keyFloat(std::uint32_t key) {
  return std::bit_cast<float>((key >> 31) != 0 ? key & 0x7FFFFFFFU : ~key);
}

/// Sorts ascending by the low `bits` bits (LSD radix sort, 11 bits a pass): the order
/// std::sort gives, in a few sequential passes.
void radixSort(std::vector<std::uint64_t>& keys, int bits) {
  std::vector<std::uint64_t> sorted(keys.size());
  for (int shift = 0; shift < bits; shift += 11) {
    std::array<std::size_t, 2048> start{};
    for (const std::uint64_t k : keys) ++start[(k >> shift) & 2047U];
    std::size_t sum = 0;
    for (std::size_t& s : start) sum += std::exchange(s, sum);
    for (const std::uint64_t k : keys) sorted[start[(k >> shift) & 2047U]++] = k;
    keys.swap(sorted);
  }
}

// 8-neighbourhood offsets; opposite pairs are k and k + 4.
constexpr int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};

}  // namespace

PixelRect resolveRoi(const RoiParams& roi, int width, int height) {
  ARTISAN_THROW_UNLESS(width > 0 && height > 0, "region of interest: image is empty (", width, "x",
                       height, ")");
  const int row_end = roi.row_end < 0 ? height : roi.row_end;
  const int col_end = roi.col_end < 0 ? width : roi.col_end;
  ARTISAN_THROW_UNLESS(roi.row_begin >= 0 && roi.row_begin < height,
                       "region of interest: row_begin ", roi.row_begin, " outside [0, ", height,
                       ")");
  ARTISAN_THROW_UNLESS(roi.col_begin >= 0 && roi.col_begin < width,
                       "region of interest: col_begin ", roi.col_begin, " outside [0, ", width,
                       ")");
  ARTISAN_THROW_UNLESS(row_end > roi.row_begin && row_end <= height, "region of interest: row_end ",
                       row_end, " must be in (", roi.row_begin, ", ", height, "]");
  ARTISAN_THROW_UNLESS(col_end > roi.col_begin && col_end <= width, "region of interest: col_end ",
                       col_end, " must be in (", roi.col_begin, ", ", width, "]");
  return PixelRect{roi.row_begin, roi.col_begin, row_end - roi.row_begin, col_end - roi.col_begin};
}

RangeImage averageFrames(const std::vector<OrganizedScan>& frames, const PixelRect& roi,
                         const TemporalAveragingParams& params) {
  ARTISAN_THROW_UNLESS(!frames.empty(), "temporal averaging: no frames");
  ARTISAN_THROW_UNLESS(params.min_valid_fraction > 0.0 && params.min_valid_fraction <= 1.0,
                       "temporal averaging: min_valid_fraction must be in (0, 1], got ",
                       params.min_valid_fraction);
  ARTISAN_THROW_UNLESS(params.outlier_gate_sigma > 0.0,
                       "temporal averaging: outlier_gate_sigma must be > 0, got ",
                       params.outlier_gate_sigma);
  const OrganizedScan& first = frames.front();
  const Eigen::Vector3d origin = first.X_FS.translation();
  for (const OrganizedScan& f : frames) {
    ARTISAN_THROW_UNLESS(f.width == first.width && f.height == first.height,
                         "temporal averaging: ", f.source, " is ", f.width, "x", f.height,
                         ", expected ", first.width, "x", first.height);
    ARTISAN_THROW_UNLESS(f.p_FP.size() == f.size(), "temporal averaging: ", f.source, " has ",
                         f.p_FP.size(), " points for ", f.width, "x", f.height);
    const double dp = (f.X_FS.translation() - origin).norm();
    ARTISAN_THROW_UNLESS(dp <= params.max_pose_difference_m, "temporal averaging: ", f.source,
                         " sensor origin differs from the first frame by ", dp,
                         " m; frames must come from one pose");
  }
  ARTISAN_THROW_UNLESS(roi.row0 >= 0 && roi.col0 >= 0 && roi.rows > 0 && roi.cols > 0 &&
                           roi.row0 + roi.rows <= first.height &&
                           roi.col0 + roi.cols <= first.width,
                       "temporal averaging: region of interest outside the ", first.width, "x",
                       first.height, " image");

  RangeImage out;
  out.width = roi.cols;
  out.height = roi.rows;
  out.row_offset = roi.row0;
  out.col_offset = roi.col0;
  out.p_FS = origin;
  out.ray_F.assign(out.size(), Eigen::Vector3f(kNaN, kNaN, kNaN));
  out.range_m.assign(out.size(), kNaN);
  out.intensity.assign(out.size(), kNaN);
  out.frame_count.assign(out.size(), 0);
  if (frames.size() >= 2) out.temporal_var_m2.assign(out.size(), kNaN);

  const std::size_t n_frames = frames.size();
  const auto min_count = static_cast<std::size_t>(
      std::max(1.0, std::ceil(params.min_valid_fraction * static_cast<double>(n_frames) - 1e-9)));

  // Pass 1: pooled temporal spread (robust), for the outlier gate.
  std::vector<float> ranges;
  std::vector<float> deviations;
  double sigma_t = 0.0;
  if (n_frames >= 3) {
    deviations.reserve(out.size() * n_frames / 4);
    for (int r = 0; r < roi.rows; r += 2) {  // every other pixel suffices for a global spread
      for (int c = 0; c < roi.cols; c += 2) {
        const std::size_t src = first.index(roi.row0 + r, roi.col0 + c);
        ranges.clear();
        for (const OrganizedScan& f : frames) {
          if (f.valid(src))
            ranges.push_back(static_cast<float>((f.p_FP[src].cast<double>() - origin).norm()));
        }
        if (ranges.size() < 3) continue;
        const auto mid = static_cast<std::ptrdiff_t>(ranges.size() / 2);
        std::nth_element(ranges.begin(), ranges.begin() + mid, ranges.end());
        const float med = ranges[static_cast<std::size_t>(mid)];
        for (float v : ranges) deviations.push_back(std::abs(v - med));
      }
    }
    const double nf = static_cast<double>(n_frames);
    sigma_t = 1.4826 * quantile(deviations, 0.5) * std::sqrt(nf / (nf - 1.0));
  }

  std::vector<Eigen::Vector3d> dirs;
  std::vector<float> inten;
  for (int r = 0; r < roi.rows; ++r) {
    for (int c = 0; c < roi.cols; ++c) {
      const std::size_t src = first.index(roi.row0 + r, roi.col0 + c);
      const std::size_t dst = out.index(r, c);
      ranges.clear();
      dirs.clear();
      inten.clear();
      for (const OrganizedScan& f : frames) {
        if (!f.valid(src)) continue;
        const Eigen::Vector3d d = f.p_FP[src].cast<double>() - origin;
        const double rho = d.norm();
        if (!(rho > 0.0)) continue;
        ranges.push_back(static_cast<float>(rho));
        dirs.push_back(d / rho);
        const float i = f.intensity.size() == f.size() ? f.intensity[src] : kNaN;
        inten.push_back(i);
      }
      if (ranges.size() < min_count) continue;
      double med = ranges[0];
      double gate = std::numeric_limits<double>::infinity();
      if (n_frames >= 3 && ranges.size() >= 3) {
        std::vector<float> sorted = ranges;
        const auto mid = static_cast<std::ptrdiff_t>(sorted.size() / 2);
        std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
        med = sorted[static_cast<std::size_t>(mid)];
        // Floor on the gate: 0.5% of the range, for quantised sensors whose spread is 0.
        gate = std::max(params.outlier_gate_sigma * sigma_t, 0.005 * med);
      }
      double sum = 0.0;
      double isum = 0.0;
      std::size_t icount = 0;
      Eigen::Vector3d dsum = Eigen::Vector3d::Zero();
      std::size_t kept = 0;
      for (std::size_t k = 0; k < ranges.size(); ++k) {
        if (std::abs(ranges[k] - med) > gate) continue;
        sum += ranges[k];
        dsum += dirs[k];
        if (std::isfinite(inten[k])) {
          isum += inten[k];
          ++icount;
        }
        ++kept;
      }
      if (kept < min_count || dsum.norm() <= 0.0) continue;
      const double mean = sum / static_cast<double>(kept);
      out.range_m[dst] = static_cast<float>(mean);
      if (kept >= 2 && !out.temporal_var_m2.empty()) {
        double ss = 0.0;
        for (const float v : ranges)
          if (std::abs(v - med) <= gate) ss += (v - mean) * (v - mean);
        const auto nk = static_cast<double>(kept);
        out.temporal_var_m2[dst] = static_cast<float>(ss / (nk - 1.0) / nk);
      }
      out.ray_F[dst] = dsum.normalized().cast<float>();
      out.intensity[dst] =
          icount > 0 ? static_cast<float>(isum / static_cast<double>(icount)) : kNaN;
      out.frame_count[dst] = static_cast<std::uint8_t>(std::min<std::size_t>(kept, 255));
    }
  }
  return out;
}

double NoiseEstimate::sigmaAt(double range_m) const {
  return detail::interpolateBands(band_range_m, band_sigma_m, sigma_m, range_m);
}

namespace {

struct WindowSample {
  float range_m;
  float s2;   ///< RSS / dof of the window's plane fit, m^2
  float dof;  ///< degrees of freedom
};

/// Window plane fits in range space; `noise` (may be empty) widens the same-surface gate.
std::vector<WindowSample> windowFits(const RangeImage& image, int rad, int stride, bool quadratic,
                                     const NoiseEstimate* noise) {
  const int w = image.width;
  const int h = image.height;
  const int full = (2 * rad + 1) * (2 * rad + 1);
  // 80% of the window, and enough for the 6 parameters plus 4 degrees of freedom.
  const int min_n = std::max(10, (4 * full + 4) / 5);
  std::vector<WindowSample> out;
  const int n_par = quadratic ? 6 : 3;
  out.reserve(image.size() / static_cast<std::size_t>(stride * stride) + 1);
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const auto regressors = [quadratic](int dr, int dc) {
    Vector6d a;
    a << 1.0, dr, dc, dr * dr, dr * dc, dc * dc;
    if (!quadratic) a.tail<3>().setZero();
    return a;
  };
  const auto close = [quadratic](Matrix6d& ata) {
    if (!quadratic) ata.bottomRightCorner<3, 3>().setIdentity();  // unused parameters: 0
  };
  // A window whose every pixel is on the surface (most of them) has the same normal matrix:
  // factorise it once (the same sums in the same order, so the same bits).
  Matrix6d full_ata = Matrix6d::Zero();
  for (int dr = -rad; dr <= rad; ++dr) {
    for (int dc = -rad; dc <= rad; ++dc) {
      const Vector6d a = regressors(dr, dc);
      full_ata.noalias() += a * a.transpose();
    }
  }
  close(full_ata);
  const Eigen::LDLT<Matrix6d> full_ldlt(full_ata);
  const bool full_ok = full_ldlt.info() == Eigen::Success && full_ldlt.rcond() >= 1e-8;
  std::vector<unsigned char> included(static_cast<std::size_t>(full));  // per window offset
  struct Factorised {
    Eigen::LDLT<Matrix6d> ldlt;
    bool ok = false;
  };
  struct MaskHash {
    std::size_t operator()(const std::pair<std::uint64_t, std::uint64_t>& m) const {
      return static_cast<std::size_t>(
          (m.first ^ (m.second * 0x9E3779B97F4A7C15ULL)) * 0xC2B2AE3D27D4EB4FULL >> 17);
    }
  };
  const bool cacheable = full <= 128;
  std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, Factorised, MaskHash> factorised;
  std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>> offset_regressors;
  for (int dr = -rad; dr <= rad; ++dr) {
    for (int dc = -rad; dc <= rad; ++dc) offset_regressors.push_back(regressors(dr, dc));
  }
  for (int r = rad; r + rad < h; r += stride) {
    for (int c = rad; c + rad < w; c += stride) {
      const std::size_t i = image.index(r, c);
      if (!image.valid(i)) continue;
      const double ri = image.range_m[i];
      // Angular pixel spacing from the data (any organized scan): the neighbour to the right
      // or below.
      double spacing = 0.0;
      for (const std::size_t j : {image.index(r, c + 1), image.index(r + 1, c)}) {
        if (image.valid(j)) spacing = std::max(spacing, rayAngle(image.ray_F[i], image.ray_F[j]));
      }
      if (!(spacing > 0.0)) continue;
      const double sigma = noise != nullptr ? noise->sigmaAt(ri) : 0.0;
      std::fill(included.begin(), included.end(), 0);
      Vector6d atb = Vector6d::Zero();
      double btb = 0.0;
      int n = 0;
      int k = 0;
      for (int dr = -rad; dr <= rad; ++dr) {
        for (int dc = -rad; dc <= rad; ++dc, ++k) {
          const std::size_t j = image.index(r + dr, c + dc);
          if (!image.valid(j)) continue;
          const double d = image.range_m[j] - ri;
          const int steps = std::max(std::abs(dr), std::abs(dc));
          // Same surface up to 76 deg incidence (4 x spacing per pixel step) plus 3 sigma.
          if (std::abs(d) >= 4.0 * ri * spacing * steps + 3.0 * sigma + 1e-9) continue;
          atb += offset_regressors[static_cast<std::size_t>(k)] * d;
          btb += d * d;
          ++n;
          included[static_cast<std::size_t>(k)] = 1;
        }
      }
      if (n < min_n) continue;
      Vector6d x;
      if (n == full) {
        if (!full_ok) continue;
        x = full_ldlt.solve(atb);
      } else {
        // Windows with the same pixels missing share a factorisation too (edges, noisy scans).
        std::pair<std::uint64_t, std::uint64_t> mask{0, 0};
        for (std::size_t o = 0; o < included.size() && cacheable; ++o) {
          if (included[o] != 0) (o < 64 ? mask.first : mask.second) |= std::uint64_t{1} << (o & 63);
        }
        const auto cached = cacheable ? factorised.find(mask) : factorised.end();
        if (cached != factorised.end()) {
          if (!cached->second.ok) continue;
          x = cached->second.ldlt.solve(atb);
        } else {
          Matrix6d ata = Matrix6d::Zero();
          k = 0;
          for (int dr = -rad; dr <= rad; ++dr) {
            for (int dc = -rad; dc <= rad; ++dc, ++k) {
              if (included[static_cast<std::size_t>(k)] == 0) continue;
              const Vector6d& a = offset_regressors[static_cast<std::size_t>(k)];
              ata.noalias() += a * a.transpose();
            }
          }
          close(ata);
          Factorised f{Eigen::LDLT<Matrix6d>(ata), false};
          f.ok = f.ldlt.info() == Eigen::Success && f.ldlt.rcond() >= 1e-8;
          if (f.ok) x = f.ldlt.solve(atb);
          const bool ok = f.ok;
          if (cacheable) factorised.emplace(mask, std::move(f));
          if (!ok) continue;
        }
      }
      const double rss = std::max(0.0, btb - x.dot(atb));
      out.push_back({static_cast<float>(ri), static_cast<float>(rss / (n - n_par)),
                     static_cast<float>(n - n_par)});
    }
  }
  return out;
}

/// Sorts the samples by range into `bands` equal bands as std::sort by range would: a stable
/// radix sort (three passes instead of 16k log 16k mispredicted comparisons, about a tenth of
/// the noise estimate). Which of the samples of equal range comes first can differ, and
/// matters to bandEstimate only when such samples straddle a band boundary (within a band,
/// the quantile of s2 and the sum of the integral dof do not depend on the order): then it
/// sorts with std::sort instead.
void sortByRange(std::vector<WindowSample>& samples, std::size_t bands) {
  const auto byRange = [](const WindowSample& a, const WindowSample& b) {
    return a.range_m < b.range_m;
  };
  // (index, range key), the index above bit 32 (radixSort's third pass reads bits 22..32).
  constexpr int kIndexShift = 33;
  std::vector<std::uint64_t> keys(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    keys[i] = (static_cast<std::uint64_t>(i) << kIndexShift) | floatKey(samples[i].range_m);
  radixSort(keys, 32);
  const auto at = [&](std::size_t k) { return samples[keys[k] >> kIndexShift].range_m; };
  for (std::size_t b = 1; b < bands; ++b) {
    const std::size_t lo = samples.size() * b / bands;
    if (lo > 0 && lo < samples.size() && at(lo - 1) == at(lo)) {
      std::sort(samples.begin(), samples.end(), byRange);
      return;
    }
  }
  std::vector<WindowSample> sorted(samples.size());
  for (std::size_t k = 0; k < keys.size(); ++k) sorted[k] = samples[keys[k] >> kIndexShift];
  samples.swap(sorted);
}

/// Per band, the `q` quantile of the window variances divided by the same quantile of
/// chi^2_dof / dof (Wilson-Hilferty), so that white Gaussian noise gives sigma at any q.
/// `typical_sigma`: also the median over the image's pixels (NoiseEstimate::sigma_m); without
/// it sigma_m is the first band's (sigmaAt does not need more).
NoiseEstimate bandEstimate(std::vector<WindowSample> samples, const RangeImage& image,
                           const NoiseEstimationParams& params, double q, double z_q,
                           bool typical_sigma) {
  NoiseEstimate out;
  out.samples = samples.size();
  if (samples.empty()) {
    out.sigma_m = params.min_sigma_m;
    return out;
  }
  const std::size_t bands = std::clamp<std::size_t>(samples.size() / params.min_samples_per_band, 1,
                                                    static_cast<std::size_t>(params.max_bands));
  sortByRange(samples, bands);
  std::vector<float> s2;
  for (std::size_t b = 0; b < bands; ++b) {
    const std::size_t lo = samples.size() * b / bands;
    const std::size_t hi = samples.size() * (b + 1) / bands;
    s2.clear();
    double dof = 0.0;
    for (std::size_t k = lo; k < hi; ++k) {
      s2.push_back(samples[k].s2);
      dof += samples[k].dof;
    }
    dof /= static_cast<double>(hi - lo);
    // Quantile q of chi^2_k / k (Wilson-Hilferty): (1 - 2 / (9k) + z_q sqrt(2 / (9k)))^3.
    const double chi2_q =
        std::pow(1.0 - 2.0 / (9.0 * dof) + z_q * std::sqrt(2.0 / (9.0 * dof)), 3.0);
    const double sigma = std::sqrt(quantile(s2, q) / chi2_q);
    out.band_range_m.push_back(samples[(lo + hi) / 2].range_m);
    out.band_sigma_m.push_back(std::max(params.min_sigma_m, sigma));
  }
  // Bands of (nearly) equal range would make the interpolation ill-defined: merge them.
  for (std::size_t k = 1; k < out.band_range_m.size();) {
    if (out.band_range_m[k] - out.band_range_m[k - 1] < 1e-6) {
      out.band_sigma_m[k - 1] = 0.5 * (out.band_sigma_m[k - 1] + out.band_sigma_m[k]);
      out.band_range_m.erase(out.band_range_m.begin() + static_cast<std::ptrdiff_t>(k));
      out.band_sigma_m.erase(out.band_sigma_m.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
  out.sigma_m = out.band_sigma_m.front();  // sigmaAt needs sigma_m only without bands
  if (!typical_sigma) return out;
  std::vector<float> per_pixel;
  per_pixel.reserve(image.size());
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image.valid(i)) per_pixel.push_back(static_cast<float>(out.sigmaAt(image.range_m[i])));
  }
  out.sigma_m = std::max(params.min_sigma_m, quantile(per_pixel, 0.5));
  return out;
}

/// The noise of the averaged ranges from the frames' own spread (RangeImage::temporal_var_m2),
/// per range band: the mean variance of the band's pixels, the top 2% left out (mixed pixels
/// and flicker at edges). A mean, not a median: a quantised sensor repeats most pixels exactly
/// and moves a few by a whole step, and only the mean sees that. samples = 0 when the image
/// has no temporal spread (one frame).
NoiseEstimate temporalEstimate(const RangeImage& image, const NoiseEstimationParams& params) {
  NoiseEstimate out;
  if (image.temporal_var_m2.size() != image.size()) return out;
  std::vector<std::uint64_t> samples;  // (range, variance) as one sort key
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image.valid(i) && std::isfinite(image.temporal_var_m2[i])) {
      samples.push_back((std::uint64_t{floatKey(image.range_m[i])} << 32) |
                        floatKey(image.temporal_var_m2[i]));
    }
  }
  out.samples = samples.size();
  if (samples.size() < params.min_samples_per_band) return out;
  radixSort(samples, 64);  // by range, then variance
  const std::size_t bands = std::clamp<std::size_t>(samples.size() / params.min_samples_per_band, 1,
                                                    static_cast<std::size_t>(params.max_bands));
  std::vector<std::uint64_t> var;
  for (std::size_t b = 0; b < bands; ++b) {
    const std::size_t lo = samples.size() * b / bands;
    const std::size_t hi = samples.size() * (b + 1) / bands;
    var.clear();
    for (std::size_t k = lo; k < hi; ++k) var.push_back(samples[k] & 0xFFFFFFFFU);
    radixSort(var, 32);
    const std::size_t keep = std::max<std::size_t>(1, var.size() * 98 / 100);
    double sum = 0.0;
    for (std::size_t k = 0; k < keep; ++k) sum += keyFloat(static_cast<std::uint32_t>(var[k]));
    const double range_m = keyFloat(static_cast<std::uint32_t>(samples[(lo + hi) / 2] >> 32));
    if (!out.band_range_m.empty() && range_m - out.band_range_m.back() < 1e-6) continue;
    out.band_range_m.push_back(range_m);
    out.band_sigma_m.push_back(
        std::max(params.min_sigma_m, std::sqrt(sum / static_cast<double>(keep))));
  }
  out.sigma_m = out.band_sigma_m.front();
  return out;
}

}  // namespace

NoiseEstimate estimateRangeNoise(const RangeImage& image, const NoiseEstimationParams& params) {
  ARTISAN_THROW_UNLESS(params.min_sigma_m > 0.0, "noise estimation: min_sigma_m must be > 0, got ",
                       params.min_sigma_m);
  ARTISAN_THROW_UNLESS(params.window_radius_px >= 2 && params.window_radius_px <= 3,
                       "noise estimation: window_radius_px must be in [2, 3], got ",
                       params.window_radius_px);
  ARTISAN_THROW_UNLESS(params.stride_px >= 1 && params.stride_px <= 4,
                       "noise estimation: stride_px must be in [1, 4], got ", params.stride_px);
  ARTISAN_THROW_UNLESS(params.correlation_window_px == 0 ||
                           (params.correlation_window_px >= params.window_radius_px &&
                            params.correlation_window_px <= 8),
                       "noise estimation: correlation_window_px must be 0 or in [",
                       params.window_radius_px, ", 8], got ", params.correlation_window_px);
  ARTISAN_THROW_UNLESS(params.max_bands >= 1 && params.max_bands <= 32,
                       "noise estimation: max_bands must be in [1, 32], got ", params.max_bands);
  ARTISAN_THROW_UNLESS(params.min_samples_per_band >= 10,
                       "noise estimation: min_samples_per_band must be >= 10, got ",
                       params.min_samples_per_band);
  // Pass 1 gates neighbours on geometry alone; pass 2 adds 3 sigma of the first estimate, so
  // noisy pixels of one surface are not mistaken for edges (which would bias sigma low).
  const int rad = params.window_radius_px;
  const NoiseEstimate first = bandEstimate(windowFits(image, rad, params.stride_px, true, nullptr),
                                           image, params, 0.5, 0.0, false);
  NoiseEstimate white = bandEstimate(windowFits(image, rad, params.stride_px, true, &first), image,
                                     params, 0.5, 0.0, true);
  white.white_sigma_m = white.sigma_m;
  // Spatially correlated noise (stereo matching windows, Kinect disparity smoothing): the
  // waviness a region's plane sees is larger than the pixel-to-pixel noise. Plane fits over a
  // wider window measure it; each band takes the larger of the two.
  const int wide = std::max(params.correlation_window_px, 0);
  // The wide windows meet more structure (small steps within the same-surface gate, pipes,
  // gratings) than the small ones: their lower quartile, not their median, so that a cluttered
  // scene's structure does not pass for noise while a stereo surface's waviness (present in
  // every window) still does.
  const NoiseEstimate correlated =
      wide > 0 ? bandEstimate(windowFits(image, wide, std::max(params.stride_px, wide / 2 + 1),
                                         false, &white),
                              image, params, 0.25, -0.6745, false)
               : NoiseEstimate{};
  const NoiseEstimate temporal = temporalEstimate(image, params);
  const bool use_correlated = correlated.samples >= params.min_samples_per_band;
  const bool use_temporal = temporal.samples >= params.min_samples_per_band;
  if (!use_correlated && !use_temporal) return white;
  for (std::size_t b = 0; b < white.band_range_m.size(); ++b) {
    const double range_m = white.band_range_m[b];
    if (use_correlated)
      white.band_sigma_m[b] = std::max(white.band_sigma_m[b], correlated.sigmaAt(range_m));
    if (use_temporal)
      white.band_sigma_m[b] = std::max(white.band_sigma_m[b], temporal.sigmaAt(range_m));
  }
  std::vector<float> per_pixel;
  per_pixel.reserve(image.size());
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image.valid(i)) per_pixel.push_back(static_cast<float>(white.sigmaAt(image.range_m[i])));
  }
  white.sigma_m = std::max(params.min_sigma_m, quantile(per_pixel, 0.5));
  return white;
}

void setPixelSigma(RangeImage& image, const NoiseEstimate& noise) {
  image.sigma_px.assign(image.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image.valid(i)) image.sigma_px[i] = static_cast<float>(noise.sigmaAt(image.range_m[i]));
  }
}

double jumpThreshold_m(double range_m, double ray_angle_rad, double sigma_m, double spacing_factor,
                       double sigma_factor) {
  return spacing_factor * range_m * ray_angle_rad + sigma_factor * sigma_m;
}

RangeImage smoothRange(const RangeImage& image, double sigma_m,
                       const SpatialSmoothingParams& params) {
  ARTISAN_THROW_UNLESS(sigma_m >= 0.0 && std::isfinite(sigma_m),
                       "spatial smoothing: sigma_m must be finite and >= 0, got ", sigma_m);
  ARTISAN_THROW_UNLESS(params.jump_spacing_factor > 0.0,
                       "spatial smoothing: jump_spacing_factor must be > 0, got ",
                       params.jump_spacing_factor);
  ARTISAN_THROW_UNLESS(params.jump_sigma_factor > 0.0,
                       "spatial smoothing: jump_sigma_factor must be > 0, got ",
                       params.jump_sigma_factor);
  ARTISAN_THROW_UNLESS(params.min_support >= 0 && params.min_support <= 8,
                       "spatial smoothing: min_support must be in [0, 8], got ",
                       params.min_support);
  ARTISAN_THROW_UNLESS(params.window_radius_px >= 0 && params.window_radius_px <= 3,
                       "spatial smoothing: window_radius_px must be in [0, 3], got ",
                       params.window_radius_px);
  const int w = image.width;
  const int h = image.height;
  const bool per_pixel = image.sigma_px.size() == image.size();
  // Noise of a pair of pixels: the larger of the two (range-dependent sensors).
  const auto pairSigma = [&](std::size_t i, std::size_t j) {
    return per_pixel ? std::max(image.sigma_px[i], image.sigma_px[j]) : sigma_m;
  };
  // Half the chord between the unit rays of each pixel and its neighbours k = 0..3 (k + 4 is
  // the neighbour's k), once: both passes use it for every pair, from both sides. The angle
  // itself (rayAngle: 2 asin of it) is needed only when its lower bound does not decide.
  std::vector<float> neighbour_half_chord(4 * image.size(), 0.0f);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = image.index(r, c);
      if (!image.valid(i)) continue;
      for (int k = 0; k < 4; ++k) {
        const int rr = r + kDr[k];
        const int cc = c + kDc[k];
        if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
        const std::size_t j = image.index(rr, cc);
        if (image.valid(j)) {
          neighbour_half_chord[4 * i + k] =
              std::min(1.0f, 0.5f * (image.ray_F[i] - image.ray_F[j]).norm());
        }
      }
    }
  }
  // Neighbour k of pixel i is pixel j.
  const auto halfChordTo = [&](std::size_t i, int k, std::size_t j) {
    return k < 4 ? neighbour_half_chord[4 * i + k] : neighbour_half_chord[4 * j + k - 4];
  };
  // |rj - ri| below the jump threshold at the angle 2 asin(half_chord) between the rays. That
  // angle is >= 2 half_chord, and asinf is within an ulp (6e-8): at 2 half_chord (1 - 1e-6)
  // the threshold is below the exact one (rounding is monotone), so a step below it is below
  // the exact threshold too, without the arcsine (nearly every pair of one surface).
  const auto belowJump = [&](double ri, double rj, float half_chord, double sigma) {
    const double step_m = std::abs(rj - ri);
    const double range_m = 0.5 * (ri + rj);
    const auto threshold_m = [&](double angle_rad) {
      return jumpThreshold_m(range_m, angle_rad, sigma, params.jump_spacing_factor,
                             params.jump_sigma_factor);
    };
    return step_m < threshold_m(2.0 * half_chord * (1.0 - 1e-6)) ||
           step_m < threshold_m(2.0 * std::asin(half_chord));
  };
  const auto same = [&](std::size_t i, int k, std::size_t j) {
    if (!image.valid(j)) return 0;  // 0 = no return
    const double ri = image.range_m[i];
    const double rj = image.range_m[j];
    if (belowJump(ri, rj, halfChordTo(i, k, j), pairSigma(i, j))) return 1;  // same surface
    return rj > ri ? 2 : 3;  // 2 = neighbour farther, 3 = neighbour nearer
  };

  // Outliers and mixed pixels. Bit k of same_neighbour[i]: neighbour k is on i's surface
  // (relation 1), which the window fit below asks again of every pair one step apart that
  // survives the cleaning: the same ranges and noise, so the same answer.
  std::vector<float> cleaned = image.range_m;
  std::vector<std::uint8_t> same_neighbour(image.size(), 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = image.index(r, c);
      if (!image.valid(i)) continue;
      int relation[8];
      int support = 0;
      for (int k = 0; k < 8; ++k) {
        const int rr = r + kDr[k];
        const int cc = c + kDc[k];
        relation[k] =
            (rr < 0 || rr >= h || cc < 0 || cc >= w) ? 0 : same(i, k, image.index(rr, cc));
        support += relation[k] == 1 ? 1 : 0;
        if (relation[k] == 1) same_neighbour[i] |= static_cast<std::uint8_t>(1U << k);
      }
      bool bridge = false;
      if (params.remove_bridges) {
        for (int k = 0; k < 4 && !bridge; ++k) {
          const int a = relation[k];
          const int b = relation[k + 4];
          bridge = (a == 2 && b == 3) || (a == 3 && b == 2);
        }
      }
      if (support < params.min_support || bridge) cleaned[i] = kNaN;
    }
  }
  RangeImage out = image;
  out.range_m = cleaned;
  if (params.window_radius_px == 0) return out;

  // Local linear fit r = a + b dr + c dc over same-surface neighbours; the estimate is a.
  const int rad = params.window_radius_px;
  const int full = (2 * rad + 1) * (2 * rad + 1);
  // Neighbour k of each window offset one step away (row-major; -1 for the others).
  std::vector<int> offset_neighbour(static_cast<std::size_t>(full), -1);
  for (int k = 0; k < 8; ++k) {
    offset_neighbour[static_cast<std::size_t>((kDr[k] + rad) * (2 * rad + 1) + kDc[k] + rad)] = k;
  }
  // A window whose every pixel is on the surface (most of them) has the same normal matrix,
  // factorisation and noise gain: once (the same sums in the same order, so the same bits).
  Eigen::Matrix3d full_ata = Eigen::Matrix3d::Zero();
  for (int dr = -rad; dr <= rad; ++dr) {
    for (int dc = -rad; dc <= rad; ++dc) {
      const Eigen::Vector3d a(1.0, dr, dc);
      full_ata.noalias() += a * a.transpose();
    }
  }
  const Eigen::LDLT<Eigen::Matrix3d> full_ldlt(full_ata);
  const bool full_ok = full_ldlt.info() == Eigen::Success && full_ldlt.rcond() >= 1e-6;
  const auto full_gain =
      static_cast<float>(std::sqrt(full_ldlt.solve(Eigen::Vector3d::UnitX())(0)));
  std::vector<Eigen::Vector3d> offset_regressors;
  for (int dr = -rad; dr <= rad; ++dr) {
    for (int dc = -rad; dc <= rad; ++dc) offset_regressors.emplace_back(1.0, dr, dc);
  }
  std::vector<unsigned char> included(static_cast<std::size_t>(full));  // per window offset
  std::vector<float> gains;
  gains.reserve(image.size());
  const auto valid = [&](std::size_t j) { return std::isfinite(cleaned[j]); };
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = image.index(r, c);
      if (!valid(i)) continue;
      const double ri = cleaned[i];
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      int n = 0;
      int offset = -1;
      std::fill(included.begin(), included.end(), 0);
      for (int dr = -rad; dr <= rad; ++dr) {
        for (int dc = -rad; dc <= rad; ++dc) {
          ++offset;
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
          const std::size_t j = image.index(rr, cc);
          if (!valid(j)) continue;
          const double rj = cleaned[j];
          const int steps = std::max(std::abs(dr), std::abs(dc));
          // The centre always takes part; one step away the second term of the gate is 0.
          if (steps == 1) {
            const int k = offset_neighbour[static_cast<std::size_t>(offset)];
            if ((same_neighbour[i] & (1U << k)) == 0) continue;  // belowJump, from the cleaning
          } else if (steps > 1) {
            const double angle = rayAngle(image.ray_F[i], image.ray_F[j]);
            const double g = jumpThreshold_m(0.5 * (ri + rj), angle, pairSigma(i, j),
                                             params.jump_spacing_factor, params.jump_sigma_factor) +
                             (steps - 1) * params.jump_spacing_factor * ri * angle / steps;
            if (std::abs(rj - ri) >= g) continue;
          }
          atb += offset_regressors[static_cast<std::size_t>(offset)] * (rj - ri);
          included[static_cast<std::size_t>(offset)] = 1;
          ++n;
        }
      }
      if (n < 4) continue;
      if (n == full) {
        if (!full_ok) continue;
        const Eigen::Vector3d x = full_ldlt.solve(atb);
        if (std::isfinite(x(0))) out.range_m[i] = static_cast<float>(ri + x(0));
        gains.push_back(full_gain);
        continue;
      }
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      for (std::size_t k = 0; k < included.size(); ++k) {
        if (included[k] != 0)
          ata.noalias() += offset_regressors[k] * offset_regressors[k].transpose();
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
      if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-6) continue;
      const Eigen::Vector3d x = ldlt.solve(atb);
      if (std::isfinite(x(0))) out.range_m[i] = static_cast<float>(ri + x(0));
      // Var(a) = sigma^2 e1'(A'A)^-1 e1 for independent range noise.
      gains.push_back(static_cast<float>(std::sqrt(ldlt.solve(Eigen::Vector3d::UnitX())(0))));
    }
  }
  out.noise_scale = gains.empty() ? 1.0 : quantile(gains, 0.5);
  return out;
}

}  // namespace artisan::modeling
