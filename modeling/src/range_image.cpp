#include "artisan/modeling/range_image.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "artisan/common/error.h"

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
      out.range_m[dst] = static_cast<float>(sum / static_cast<double>(kept));
      out.ray_F[dst] = dsum.normalized().cast<float>();
      out.intensity[dst] =
          icount > 0 ? static_cast<float>(isum / static_cast<double>(icount)) : kNaN;
      out.frame_count[dst] = static_cast<std::uint8_t>(std::min<std::size_t>(kept, 255));
    }
  }
  return out;
}

NoiseEstimate estimateRangeNoise(const RangeImage& image, const NoiseEstimationParams& params) {
  ARTISAN_THROW_UNLESS(params.min_sigma_m > 0.0, "noise estimation: min_sigma_m must be > 0, got ",
                       params.min_sigma_m);
  std::vector<float> d2;
  d2.reserve(image.size());
  const auto at = [&](int r, int c) { return image.range_m[image.index(r, c)]; };
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const float v = at(r, c);
      if (!std::isfinite(v)) continue;
      if (c > 0 && c + 1 < image.width) {
        const float a = at(r, c - 1);
        const float b = at(r, c + 1);
        if (std::isfinite(a) && std::isfinite(b)) d2.push_back(std::abs(a - 2 * v + b));
      }
      if (r > 0 && r + 1 < image.height) {
        const float a = at(r - 1, c);
        const float b = at(r + 1, c);
        if (std::isfinite(a) && std::isfinite(b)) d2.push_back(std::abs(a - 2 * v + b));
      }
    }
  }
  NoiseEstimate out;
  out.samples = d2.size();
  // |N(0, 6 sigma^2)|: its 68.3% quantile is sqrt(6) sigma.
  out.sigma_m = std::max(params.min_sigma_m, quantile(d2, 0.683) / std::sqrt(6.0));
  return out;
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
  const auto same = [&](std::size_t i, std::size_t j) {
    if (!image.valid(j)) return 0;  // 0 = no return
    const double ri = image.range_m[i];
    const double rj = image.range_m[j];
    const double g = jumpThreshold_m(0.5 * (ri + rj), rayAngle(image.ray_F[i], image.ray_F[j]),
                                     sigma_m, params.jump_spacing_factor, params.jump_sigma_factor);
    if (std::abs(rj - ri) < g) return 1;  // same surface
    return rj > ri ? 2 : 3;               // 2 = neighbour farther, 3 = neighbour nearer
  };

  // Outliers and mixed pixels.
  RangeImage cleaned = image;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = image.index(r, c);
      if (!image.valid(i)) continue;
      int relation[8];
      int support = 0;
      for (int k = 0; k < 8; ++k) {
        const int rr = r + kDr[k];
        const int cc = c + kDc[k];
        relation[k] = (rr < 0 || rr >= h || cc < 0 || cc >= w) ? 0 : same(i, image.index(rr, cc));
        support += relation[k] == 1 ? 1 : 0;
      }
      bool bridge = false;
      if (params.remove_bridges) {
        for (int k = 0; k < 4 && !bridge; ++k) {
          const int a = relation[k];
          const int b = relation[k + 4];
          bridge = (a == 2 && b == 3) || (a == 3 && b == 2);
        }
      }
      if (support < params.min_support || bridge) cleaned.range_m[i] = kNaN;
    }
  }
  if (params.window_radius_px == 0) return cleaned;

  // Local linear fit r = a + b dr + c dc over same-surface neighbours; the estimate is a.
  RangeImage out = cleaned;
  const int rad = params.window_radius_px;
  std::vector<float> gains;
  gains.reserve(cleaned.size());
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = cleaned.index(r, c);
      if (!cleaned.valid(i)) continue;
      const double ri = cleaned.range_m[i];
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      int n = 0;
      for (int dr = -rad; dr <= rad; ++dr) {
        for (int dc = -rad; dc <= rad; ++dc) {
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
          const std::size_t j = cleaned.index(rr, cc);
          if (!cleaned.valid(j)) continue;
          const double rj = cleaned.range_m[j];
          const int steps = std::max(std::abs(dr), std::abs(dc));
          const double g =
              jumpThreshold_m(0.5 * (ri + rj), rayAngle(cleaned.ray_F[i], cleaned.ray_F[j]),
                              sigma_m, params.jump_spacing_factor, params.jump_sigma_factor) +
              (steps - 1) * params.jump_spacing_factor * ri *
                  rayAngle(cleaned.ray_F[i], cleaned.ray_F[j]) / steps;
          if (std::abs(rj - ri) >= g) continue;
          const Eigen::Vector3d a(1.0, dr, dc);
          ata.noalias() += a * a.transpose();
          atb += a * (rj - ri);
          ++n;
        }
      }
      if (n < 4) continue;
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
