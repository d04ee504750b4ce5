#include "artisan/modeling/support.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "artisan/common/error.h"

namespace artisan::modeling {

std::vector<SupportRefinement> refineCylinderSupport(std::vector<Primitive>& primitives,
                                                     const RangeImage& image, double sigma_m,
                                                     const SupportRefinementParams& params) {
  ARTISAN_THROW_UNLESS(params.gate_sigma > 0, "support refinement: gate_sigma must be > 0, got ",
                       params.gate_sigma);
  ARTISAN_THROW_UNLESS(params.rounds >= 1, "support refinement: rounds must be >= 1, got ",
                       params.rounds);
  ARTISAN_THROW_UNLESS(params.min_support_fraction > 0 && params.min_support_fraction <= 1,
                       "support refinement: min_support_fraction must be in (0, 1], got ",
                       params.min_support_fraction);
  ARTISAN_THROW_UNLESS(params.extent_growth_radii >= 0,
                       "support refinement: extent_growth_radii must be >= 0, got ",
                       params.extent_growth_radii);
  ARTISAN_THROW_UNLESS(params.max_radius_ratio > 1,
                       "support refinement: max_radius_ratio must be > 1, got ",
                       params.max_radius_ratio);
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "support refinement: sigma_m must be > 0, got ", sigma_m);
  std::vector<SupportRefinement> out;
  if (!params.enabled) return out;
  const bool per_pixel = image.sigma_px.size() == image.size();
  const auto sigmaAt = [&](std::size_t i) {
    const double s = per_pixel ? static_cast<double>(image.sigma_px[i]) : sigma_m;
    return std::isfinite(s) && s > 0 ? s : sigma_m;
  };
  // The angular pitch of the image: the median angle between horizontal neighbours' rays.
  std::vector<double> pitches;
  for (int r = 0; r < image.height; r += std::max(1, image.height / 16)) {
    for (int c = 0; c + 1 < image.width; c += std::max(1, image.width / 16)) {
      const std::size_t i = image.index(r, c);
      const Eigen::Vector3f& u0 = image.ray_F[i];
      const Eigen::Vector3f& u1 = image.ray_F[i + 1];
      if (u0.allFinite() && u1.allFinite()) {
        pitches.push_back(std::acos(std::clamp(static_cast<double>(u0.dot(u1)), -1.0, 1.0)));
      }
    }
  }
  double pitch_rad = 0.0;
  if (!pitches.empty()) {
    std::nth_element(pitches.begin(), pitches.begin() + pitches.size() / 2, pitches.end());
    pitch_rad = pitches[pitches.size() / 2];
  }
  // A pixel next to something clearly nearer (a depth jump beyond the smoothing's
  // same-surface test: 4 footprints plus the gate) has a footprint partly on that occluder: its
  // return is mixed towards it.
  const auto occluderNext = [&](std::size_t i) {
    const int r0 = static_cast<int>(i) / image.width;
    const int c0 = static_cast<int>(i) % image.width;
    const double rho = image.range_m[i];
    const double jump = 4.0 * rho * pitch_rad + params.gate_sigma * sigmaAt(i);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int r = r0 + dr;
        const int c = c0 + dc;
        if ((dr == 0 && dc == 0) || r < 0 || r >= image.height || c < 0 || c >= image.width) {
          continue;
        }
        const std::size_t j = image.index(r, c);
        if (image.valid(j) && image.range_m[j] < rho - jump) return true;
      }
    }
    return false;
  };
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    auto* cyl = std::get_if<CylinderPrimitive>(&primitives[k].shape);
    if (cyl == nullptr) continue;
    SupportRefinement report;
    report.primitive = k;
    report.region_points = primitives[k].point_count;
    report.radius_before_m = cyl->radius_m;
    CylinderPrimitive model = *cyl;
    AlongRayCylinderFit best;
    std::size_t best_support = 0;
    for (int round = 0; round < params.rounds; ++round) {
      const Eigen::Vector3d a = model.axis_direction_F.normalized();
      const double margin = params.extent_growth_radii * model.radius_m;
      std::vector<RayPoint> support;
      std::vector<std::size_t> pixels;
      for (std::size_t i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        const Eigen::Vector3d u = image.ray_F[i].cast<double>();
        const double hit = alongRayHitRange(image.p_FS, u, model.axis_point_F, a, model.radius_m);
        if (!std::isfinite(hit) || hit <= 0) continue;
        const Eigen::Vector3d p_hit = image.p_FS + hit * u;
        const Eigen::Vector3d d = p_hit - model.axis_point_F;
        const double t = d.dot(a);
        if (t < model.extent_min_m - margin || t > model.extent_max_m + margin) continue;
        // Only rays that pass inside the silhouette band: whatever lies next to the pipe (the
        // branch of a tee, a support, mixed returns) is seen by rays that graze or miss it,
        // and such a ray, fitted, widens the pipe to meet it.
        const Eigen::Vector3d uxa = u.cross(a);
        if (uxa.norm() < 1e-9) continue;
        const double ray_to_axis_m =
            std::abs((image.p_FS - model.axis_point_F).dot(uxa)) / uxa.norm();
        // The last round, from the (by then uncontaminated) model, takes every ray that meets it
        // or misses it by less than a footprint: the silhouette is where the radius is best
        // seen, and a model too thin must feel the rays it misses (the fit's silhouette
        // extension) as much as a model too wide feels those it meets.
        // A pipe only a few footprints wide keeps its silhouette throughout: without it, what
        // is left cannot tell its radius.
        const double band_m = params.silhouette_band_px * hit * pitch_rad;
        const bool last =
            round + 1 == params.rounds || model.radius_m < params.min_banded_radius_px * band_m;
        if (ray_to_axis_m > model.radius_m + (last ? band_m : -band_m)) continue;
        const double s = sigmaAt(i);
        if (std::abs(image.range_m[i] - hit) > params.gate_sigma * s) continue;
        if (occluderNext(i)) continue;
        support.push_back({image.point_F(i), image.p_FS, s});
        pixels.push_back(i);
      }
      if (static_cast<double>(support.size()) <
          params.min_support_fraction * static_cast<double>(report.region_points)) {
        break;
      }
      AlongRayCylinderFit fit = fitCylinderAlongRays(support, model, params.fit);
      if (!fit.ok) break;
      const double ratio = fit.cylinder.radius_m / report.radius_before_m;
      if (!(ratio <= params.max_radius_ratio && ratio * params.max_radius_ratio >= 1.0)) break;
      model = fit.cylinder;
      best = std::move(fit);
      best_support = support.size();
      report.pixels = std::move(pixels);
    }
    if (best.ok) {
      report.refit = true;
      report.support_points = best_support;
      report.radius_after_m = best.cylinder.radius_m;
      *cyl = best.cylinder;
      primitives[k].fit_rms_m = best.rms_m;
      primitives[k].sigma_radius_m = best.sigma_radius_m;
      primitives[k].sigma_axis_rad = best.sigma_axis_rad;
      primitives[k].sigma_position_m = best.sigma_position_m;
    } else {
      report.radius_after_m = cyl->radius_m;
      report.pixels.clear();
    }
    out.push_back(report);
  }
  return out;
}

}  // namespace artisan::modeling
