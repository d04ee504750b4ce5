#include "artisan/twin/observed_space.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "artisan/common/error.h"
#include "artisan/twin/collision_world.h"

namespace artisan::twin {

namespace {

/// Largest depth map, bins: coarser bins beyond it (a 1024 x 1024 camera at half a pixel).
constexpr std::size_t kMaxBins = std::size_t{1} << 22;
/// Views must look into one hemisphere: every ray within this angle's cosine of the mean.
constexpr double kMinForwardCos = 0.05;
/// Elevation beyond which azimuth bins degenerate (the local pole): not observed there.
constexpr double kMaxElevation_rad = 1.45;

double angleBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return 2.0 * std::asin(std::min(1.0, 0.5 * static_cast<double>((a - b).norm())));
}

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void ObservedSpace::addView(const modeling::RangeImage& image, double sigma_m,
                            const ObservedSpaceParams& params) {
  ARTISAN_THROW_UNLESS(std::isfinite(params.bin_px) && params.bin_px > 0,
                       "observed space: bin_px must be > 0, got ", params.bin_px);
  ARTISAN_THROW_UNLESS(std::isfinite(params.range_margin_sigmas) && params.range_margin_sigmas >= 0,
                       "observed space: range_margin_sigmas must be >= 0, got ",
                       params.range_margin_sigmas);
  ARTISAN_THROW_UNLESS(std::isfinite(sigma_m) && sigma_m >= 0,
                       "observed space: sigma_m must be >= 0, got ", sigma_m);
  ARTISAN_THROW_UNLESS(image.width > 0 && image.height > 0 && image.ray_F.size() == image.size() &&
                           image.range_m.size() == image.size() && image.p_FS.allFinite(),
                       "observed space: a view needs rays and ranges for its ", image.width, " x ",
                       image.height, " pixels and a finite sensor origin");
  const auto ray_ok = [&](std::size_t i) { return image.ray_F[i].allFinite(); };
  View view;
  view.p_WS = image.p_FS;
  view.margin_m = params.range_margin_sigmas * sigma_m;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t returns = 0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!ray_ok(i)) continue;
    sum += image.ray_F[i].cast<double>();
    returns += image.valid(i) ? 1 : 0;
  }
  ARTISAN_THROW_UNLESS(returns > 0, "observed space: the view has no return");
  view.forward = sum.normalized();
  // Left and up about the mean ray: up as near F's z as the forward direction allows.
  const Eigen::Vector3d up_hint =
      std::abs(view.forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  view.left = up_hint.cross(view.forward).normalized();
  view.up = view.forward.cross(view.left);
  // Angular pixel spacing: the median angle between neighbouring rays along rows and columns.
  std::vector<double> along_row;
  std::vector<double> along_col;
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const std::size_t i = image.index(r, c);
      if (!ray_ok(i)) continue;
      ARTISAN_THROW_UNLESS(image.ray_F[i].cast<double>().dot(view.forward) > kMinForwardCos,
                           "observed space: the view's rays span a hemisphere or more (pixel ", r,
                           ", ", c, ")");
      if (c + 1 < image.width && ray_ok(i + 1))
        along_row.push_back(angleBetween(image.ray_F[i], image.ray_F[i + 1]));
      if (r + 1 < image.height && ray_ok(image.index(r + 1, c)))
        along_col.push_back(angleBetween(image.ray_F[i], image.ray_F[image.index(r + 1, c)]));
    }
  }
  double spacing_rad = 0.0;
  if (!along_row.empty()) spacing_rad = std::max(spacing_rad, median(along_row));
  if (!along_col.empty()) spacing_rad = std::max(spacing_rad, median(along_col));
  ARTISAN_THROW_UNLESS(spacing_rad > 0.0 && std::isfinite(spacing_rad),
                       "observed space: the view's rays have no spacing (fewer than two "
                       "neighbouring pixels seen)");
  // Each pixel's direction in (azimuth, elevation) about the mean ray.
  std::vector<Eigen::Vector2d> dir(image.size(), Eigen::Vector2d::Constant(NAN));
  double az_lo = std::numeric_limits<double>::infinity();
  double az_hi = -az_lo;
  double el_lo = az_lo;
  double el_hi = -az_lo;
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!ray_ok(i)) continue;
    const Eigen::Vector3d d = image.ray_F[i].cast<double>();
    const double x = d.dot(view.forward);
    const double y = d.dot(view.left);
    const double z = d.dot(view.up);
    dir[i] = {std::atan2(y, x), std::atan2(z, std::hypot(x, y))};
    az_lo = std::min(az_lo, dir[i].x());
    az_hi = std::max(az_hi, dir[i].x());
    el_lo = std::min(el_lo, dir[i].y());
    el_hi = std::max(el_hi, dir[i].y());
  }
  // A pixel's footprint: 0.75 spacings each way (in azimuth divided by cos(elevation), the
  // azimuth per radian across it). Neighbouring footprints overlap, so a grid not aligned with
  // azimuth and elevation (a tilted or distorted sensor) leaves no holes between its pixels;
  // each bin keeps the nearest range, so the overlap only shortens the free space.
  const double half = 0.75 * spacing_rad;
  const double cos_max_el = std::cos(std::min(kMaxElevation_rad, std::max(-el_lo, el_hi) + half));
  view.bin_rad = params.bin_px * spacing_rad;
  view.az0 = az_lo - half / cos_max_el;
  view.el0 = el_lo - half;
  const double az_span = az_hi + half / cos_max_el - view.az0;
  const double el_span = el_hi + half - view.el0;
  while (std::ceil(az_span / view.bin_rad) * std::ceil(el_span / view.bin_rad) >
         static_cast<double>(kMaxBins)) {
    view.bin_rad *= 2.0;
  }
  view.cols = static_cast<int>(std::ceil(az_span / view.bin_rad)) + 1;
  view.rows = static_cast<int>(std::ceil(el_span / view.bin_rad)) + 1;
  view.depth_m.assign(static_cast<std::size_t>(view.cols) * view.rows, -1.0F);
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!ray_ok(i)) continue;
    // A ray without a range (no return in enough frames: a dropout, a dark or sub-pixel
    // object, a mixed pixel flickering at a silhouette) tells nothing of what lies along it.
    const float depth = image.valid(i) ? std::max(0.0F, image.range_m[i]) : 0.0F;
    const double half_az = half / std::max(0.05, std::cos(dir[i].y()));
    const int c0 = std::max(0, static_cast<int>((dir[i].x() - half_az - view.az0) / view.bin_rad));
    const int c1 =
        std::min(view.cols - 1, static_cast<int>((dir[i].x() + half_az - view.az0) / view.bin_rad));
    const int r0 = std::max(0, static_cast<int>((dir[i].y() - half - view.el0) / view.bin_rad));
    const int r1 =
        std::min(view.rows - 1, static_cast<int>((dir[i].y() + half - view.el0) / view.bin_rad));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        float& bin = view.depth_m[static_cast<std::size_t>(r) * view.cols + c];
        bin = bin < 0.0F ? depth : std::min(bin, depth);
      }
    }
  }
  for (float& bin : view.depth_m) bin = std::max(bin, 0.0F);  // no pixel: unknown
  // The minimum pyramid, up to a single cell.
  int rows = view.rows;
  int cols = view.cols;
  const std::vector<float>* below = &view.depth_m;
  while (rows > 1 || cols > 1) {
    const int up_rows = (rows + 1) / 2;
    const int up_cols = (cols + 1) / 2;
    std::vector<float> level(static_cast<std::size_t>(up_rows) * up_cols,
                             std::numeric_limits<float>::infinity());
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        float& cell = level[static_cast<std::size_t>(r / 2) * up_cols + c / 2];
        cell = std::min(cell, (*below)[static_cast<std::size_t>(r) * cols + c]);
      }
    }
    view.min_levels.push_back(std::move(level));
    view.level_cols.push_back(up_cols);
    below = &view.min_levels.back();
    rows = up_rows;
    cols = up_cols;
  }
  for (int c = 0; c < view.cols; ++c) {
    const double az = view.az0 + (c + 0.5) * view.bin_rad;
    view.cos_az.push_back(std::cos(az));
    view.sin_az.push_back(std::sin(az));
  }
  for (int r = 0; r < view.rows; ++r) {
    const double el = view.el0 + (r + 0.5) * view.bin_rad;
    view.cos_el.push_back(std::cos(el));
    view.sin_el.push_back(std::sin(el));
  }
  views_.push_back(std::move(view));
}

bool ObservedSpace::ballObservedIn(const View& view, const Eigen::Vector3d& c_W, double radius_m) {
  const Eigen::Vector3d v = c_W - view.p_WS;
  const double range = v.norm();
  if (!(range > radius_m)) return false;  // the ball holds the sensor: behind it is unseen
  // The ball's cone of directions, widened by a bin (the footprint a bin stands for).
  const double alpha = std::asin(radius_m / range) + view.bin_rad;
  const double x = v.dot(view.forward);
  const double y = v.dot(view.left);
  const double z = v.dot(view.up);
  const double az = std::atan2(y, x);
  const double el = std::atan2(z, std::hypot(x, y));
  const double el_extreme = std::max(std::abs(el - alpha), std::abs(el + alpha));
  if (el_extreme > kMaxElevation_rad || x <= 0.0) return false;
  const double half_az = alpha / std::cos(el_extreme);
  const auto col = [&](double a) { return std::floor((a - view.az0) / view.bin_rad); };
  const auto row = [&](double e) { return std::floor((e - view.el0) / view.bin_rad); };
  const double c0 = col(az - half_az);
  const double c1 = col(az + half_az);
  const double r0 = row(el - alpha);
  const double r1 = row(el + alpha);
  if (c0 < 0 || r0 < 0 || c1 >= view.cols || r1 >= view.rows) return false;
  const auto r_lo = static_cast<int>(r0);
  const auto r_hi = static_cast<int>(r1);
  const auto c_lo = static_cast<int>(c0);
  const auto c_hi = static_cast<int>(c1);
  // Far from every surface: the nearest depth over the cells of a coarse level that cover the
  // bins is beyond the ball's far side by the margin.
  const auto far_side = static_cast<float>(range + radius_m + view.margin_m);
  {
    int k = 0;
    while ((r_hi >> k) - (r_lo >> k) > 1 || (c_hi >> k) - (c_lo >> k) > 1) ++k;
    const std::vector<float>& level = k == 0 ? view.depth_m : view.min_levels[k - 1];
    const int cols = k == 0 ? view.cols : view.level_cols[k - 1];
    float nearest = std::numeric_limits<float>::infinity();
    for (int r = r_lo >> k; r <= r_hi >> k; ++r) {
      for (int c = c_lo >> k; c <= c_hi >> k; ++c) {
        nearest = std::min(nearest, level[static_cast<std::size_t>(r) * cols + c]);
      }
    }
    if (nearest >= far_side) return true;
  }
  // Otherwise every ray through the ball must have measured beyond where it leaves the ball,
  // by the margin. A bin stands for the rays of its footprint: its centre ray is tested
  // against the ball grown by the footprint's half diagonal at the ball's range.
  const double grown = radius_m + 0.71 * view.bin_rad * (range + radius_m);
  const double grown2 = grown * grown;
  const double vf = v.dot(view.forward);
  const double vl = v.dot(view.left);
  const double vu = v.dot(view.up);
  const double v2 = v.squaredNorm();
  for (int r = r_lo; r <= r_hi; ++r) {
    const double ce = view.cos_el[static_cast<std::size_t>(r)];
    const double up = view.sin_el[static_cast<std::size_t>(r)] * vu;
    const float* bins = view.depth_m.data() + static_cast<std::size_t>(r) * view.cols;
    for (int c = c_lo; c <= c_hi; ++c) {
      if (bins[c] >= far_side) continue;  // beyond the whole ball
      const double along = ce * (view.cos_az[static_cast<std::size_t>(c)] * vf +
                                 view.sin_az[static_cast<std::size_t>(c)] * vl) +
                           up;
      const double miss2 = v2 - along * along;
      if (miss2 >= grown2) continue;  // this bin's rays pass beside the ball
      const double leaves = along + std::sqrt(grown2 - miss2);
      if (bins[c] < static_cast<float>(leaves + view.margin_m)) return false;
    }
  }
  return true;
}

bool ObservedSpace::ballObserved(const Eigen::Vector3d& c_W, double radius_m) const {
  ARTISAN_THROW_UNLESS(c_W.allFinite() && std::isfinite(radius_m) && radius_m >= 0,
                       "observed space: bad ball (centre ", c_W.transpose(), ", radius ", radius_m,
                       ")");
  for (const View& view : views_) {
    if (ballObservedIn(view, c_W, radius_m)) return true;
  }
  return false;
}

bool ObservedSpace::capsuleObserved(const Capsule& capsule) const {
  const Eigen::Vector3d ab = capsule.p_B_W - capsule.p_A_W;
  const double length = ab.norm();
  // Balls one radius apart (at least a millimetre) along the segment, each enclosing its
  // stretch of the capsule: radius sqrt(rho^2 + (h / 2)^2) for spacing h <= rho.
  const double rho = std::max(capsule.radius_m, 1e-3);
  ARTISAN_THROW_UNLESS(std::isfinite(length) && std::isfinite(capsule.radius_m) &&
                           capsule.radius_m >= 0 && length <= 1e5 * rho,
                       "observed space: bad capsule (length ", length, " m, radius ",
                       capsule.radius_m, " m)");
  const auto steps = static_cast<int>(std::ceil(length / rho));
  const double h = steps > 0 ? length / steps : 0.0;
  const double ball = std::sqrt(capsule.radius_m * capsule.radius_m + 0.25 * h * h);
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector3d c =
        steps > 0 ? Eigen::Vector3d(capsule.p_A_W + (k * h / length) * ab) : capsule.p_A_W;
    if (!ballObserved(c, ball)) return false;
  }
  return true;
}

std::optional<std::size_t> ObservedSpace::firstUnobserved(std::span<const Capsule> capsules) const {
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    if (!capsuleObserved(capsules[i])) return i;
  }
  return std::nullopt;
}

}  // namespace artisan::twin
