#include "artisan/modeling/support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <variant>

#include "artisan/common/error.h"

namespace artisan::modeling {

namespace {

void validate(const SupportRefinementParams& params) {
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
  ARTISAN_THROW_UNLESS(params.max_occluded_extension_m >= 0,
                       "support refinement: max_occluded_extension_m must be >= 0, got ",
                       params.max_occluded_extension_m);
  ARTISAN_THROW_UNLESS(params.max_radius_ratio > 1,
                       "support refinement: max_radius_ratio must be > 1, got ",
                       params.max_radius_ratio);
}

/// |measured - hit| along the point's ray for cylinder c; with `clip`, infinite where the ray
/// misses c or meets it outside its extent.
double alongRayResidual(const RayPoint& rp, const CylinderPrimitive& c, bool clip) {
  const Eigen::Vector3d ray = rp.p_FP - rp.p_FS;
  const double rho = ray.norm();
  const Eigen::Vector3d u = ray / rho;
  const Eigen::Vector3d a = c.axis_direction_F.normalized();
  const double hit = alongRayHitRange(rp.p_FS, u, c.axis_point_F, a, c.radius_m);
  if (clip) {
    const Eigen::Vector3d uxa = u.cross(a);
    const double ray_to_axis_m =
        uxa.norm() < 1e-9 ? 0.0 : std::abs((rp.p_FS - c.axis_point_F).dot(uxa)) / uxa.norm();
    const double t = (rp.p_FS + hit * u - c.axis_point_F).dot(a);
    if (!std::isfinite(hit) || ray_to_axis_m > c.radius_m || t < c.extent_min_m ||
        t > c.extent_max_m) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return std::abs(rho - hit);
}

/// Whether a and b lie along one line and overlap along it: axes within 10 degrees, each
/// middle within the larger radius of the other's axis, the extents overlapping. Such
/// cylinders (pieces or duplicates of one pipe) claim the same pixels and are no rivals.
bool coaxialOverlap(const CylinderPrimitive& a, const CylinderPrimitive& b) {
  const Eigen::Vector3d da = a.axis_direction_F.normalized();
  const Eigen::Vector3d db = b.axis_direction_F.normalized();
  if (std::abs(da.dot(db)) < std::cos(10.0 * std::numbers::pi / 180.0)) return false;
  const double r = std::max(a.radius_m, b.radius_m);
  const auto offAxis = [](const Eigen::Vector3d& p, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& d) {
    const Eigen::Vector3d q = p - c;
    return (q - q.dot(d) * d).norm();
  };
  const Eigen::Vector3d ma = a.axis_point_F + 0.5 * (a.extent_min_m + a.extent_max_m) * da;
  const Eigen::Vector3d mb = b.axis_point_F + 0.5 * (b.extent_min_m + b.extent_max_m) * db;
  if (offAxis(ma, b.axis_point_F, db) > r || offAxis(mb, a.axis_point_F, da) > r) return false;
  const double tb0 = (b.axis_point_F + b.extent_min_m * db - a.axis_point_F).dot(da);
  const double tb1 = (b.axis_point_F + b.extent_max_m * db - a.axis_point_F).dot(da);
  return std::max(tb0, tb1) >= a.extent_min_m && std::min(tb0, tb1) <= a.extent_max_m;
}

std::vector<CylinderPrimitive> rivalsOf(const CylinderPrimitive& model,
                                        const std::vector<CylinderPrimitive>& others) {
  std::vector<CylinderPrimitive> out;
  for (const CylinderPrimitive& o : others) {
    if (!coaxialOverlap(model, o)) out.push_back(o);
  }
  return out;
}

/// A pixel a rival explains better (its ray meets the rival within its extent, nearer to the
/// measured range) is the rival's: the branch of a tee, the run it joins.
void dropClaimedByOthers(CylinderSupport& support, const CylinderPrimitive& model,
                         const std::vector<CylinderPrimitive>& rivals) {
  if (rivals.empty()) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < support.points.size(); ++i) {
    const double own = alongRayResidual(support.points[i], model, false);
    bool theirs = false;
    for (const CylinderPrimitive& o : rivals) {
      if (alongRayResidual(support.points[i], o, true) < own) {
        theirs = true;
        break;
      }
    }
    if (theirs) continue;
    support.points[kept] = support.points[i];
    support.pixels[kept] = support.pixels[i];
    ++kept;
  }
  support.points.resize(kept);
  support.pixels.resize(kept);
}

double imagePitchRad(const RangeImage& image) {
  // The median angle between horizontal neighbours' rays, on a 16 x 16 sample.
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
  if (pitches.empty()) return 0.0;
  std::nth_element(pitches.begin(), pitches.begin() + pitches.size() / 2, pitches.end());
  return pitches[pitches.size() / 2];
}

}  // namespace

std::pair<double, double> extentThroughOcclusions(const RangeImage& image, double sigma_m,
                                                  const CylinderPrimitive& model,
                                                  const std::vector<CompactBody>& bodies,
                                                  const SupportRefinementParams& params) {
  validate(params);
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "support refinement: sigma_m must be > 0, got ", sigma_m);
  const std::pair<double, double> own{model.extent_min_m, model.extent_max_m};
  const double reach = params.max_occluded_extension_m;
  if (!(reach > 0) || !(model.radius_m > 0)) return own;
  const Eigen::Vector3d a = model.axis_direction_F.normalized();
  const Eigen::Vector3d w = image.p_FS - model.axis_point_F;
  const Eigen::Vector3d w_perp = w - w.dot(a) * a;
  const double c = w_perp.squaredNorm() - model.radius_m * model.radius_m;
  if (c <= 0) return own;  // the sensor inside the cylinder
  // Step length: a radius, or two footprints at the pipe's range if more.
  const double step_m =
      std::max(model.radius_m, 2.0 * imagePitchRad(image) * std::sqrt(w_perp.squaredNorm()));
  const int steps = static_cast<int>(std::ceil(reach / step_m));
  // Per step beyond each end: rays measuring the cylinder, something in front, beyond it; and
  // the farthest axial position of a measured one.
  struct Step {
    int on = 0, front = 0, beyond = 0;
    double farthest = 0.0;
  };
  std::vector<Step> below(static_cast<std::size_t>(steps)), above(below);
  const bool per_pixel = image.sigma_px.size() == image.size();
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!image.valid(i)) continue;
    const Eigen::Vector3d u = image.ray_F[i].cast<double>();
    const auto on = rayCylinderHit(image.p_FS, u, model.axis_point_F, a, model.radius_m);
    if (!on) continue;
    const double hit = on->range_m;
    const double t = on->axial_m;
    const bool is_above = t > model.extent_max_m;
    if (!is_above && t >= model.extent_min_m) continue;
    const double out_m = is_above ? t - model.extent_max_m : model.extent_min_m - t;
    const auto k = static_cast<std::size_t>(out_m / step_m);
    if (k >= below.size()) continue;
    if (-u.dot(on->normal_F) < 0.5) continue;
    const double s = per_pixel && std::isfinite(image.sigma_px[i]) && image.sigma_px[i] > 0
                         ? static_cast<double>(image.sigma_px[i])
                         : sigma_m;
    const double gate = params.gate_sigma * s;
    const double range = image.range_m[i];
    Step& st = is_above ? above[k] : below[k];
    if (range > hit + gate) {
      ++st.beyond;
    } else if (range < hit - gate) {
      ++st.front;
    } else {
      ++st.on;
      st.farthest = std::max(st.farthest, out_m);
    }
  }
  // A body on the axis: the steps from its near side on are closed.
  std::vector<bool> body_below(below.size(), false), body_above(below.size(), false);
  for (const CompactBody& b : bodies) {
    const Eigen::Vector3d q = b.centre_F - model.axis_point_F;
    const double t = q.dot(a);
    if ((q - t * a).norm() > std::max(b.half_size_m, model.radius_m)) continue;
    const bool is_above = t > model.extent_max_m;
    if (!is_above && t >= model.extent_min_m) continue;
    const double near_m =
        std::max(0.0, (is_above ? t - model.extent_max_m : model.extent_min_m - t) - b.half_size_m);
    const auto k = static_cast<std::size_t>(near_m / step_m);
    if (k < below.size()) (is_above ? body_above : body_below)[k] = true;
  }
  const auto walk = [&](const std::vector<Step>& side, const std::vector<bool>& body) {
    double reach_m = 0.0;
    for (std::size_t k = 0; k < side.size(); ++k) {
      const Step& st = side[k];
      const int rays = st.on + st.front + st.beyond;
      if (body[k] || rays == 0) break;
      if (st.beyond >= 3 && 5 * st.beyond > rays) break;
      if (st.on >= 3) reach_m = std::max(reach_m, st.farthest);
    }
    return reach_m;
  };
  return {model.extent_min_m - walk(below, body_below),
          model.extent_max_m + walk(above, body_above)};
}

CylinderSupport collectCylinderSupport(const RangeImage& image, double sigma_m,
                                       const CylinderPrimitive& model, bool last_round,
                                       const SupportRefinementParams& params) {
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "support refinement: sigma_m must be > 0, got ", sigma_m);
  CylinderSupport out;
  const bool per_pixel = image.sigma_px.size() == image.size();
  const auto sigmaAt = [&](std::size_t i) {
    const double s = per_pixel ? static_cast<double>(image.sigma_px[i]) : sigma_m;
    return std::isfinite(s) && s > 0 ? s : sigma_m;
  };
  const double pitch_rad = imagePitchRad(image);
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
  const Eigen::Vector3d a = model.axis_direction_F.normalized();
  const double margin = params.extent_growth_radii * model.radius_m;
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
    const double ray_to_axis_m = std::abs((image.p_FS - model.axis_point_F).dot(uxa)) / uxa.norm();
    // The last round, from the (by then uncontaminated) model, takes every ray that meets it
    // or misses it by less than a footprint: the silhouette is where the radius is best
    // seen, and a model too thin must feel the rays it misses (the fit's silhouette
    // extension) as much as a model too wide feels those it meets.
    // A pipe only a few footprints wide keeps its silhouette throughout: without it, what
    // is left cannot tell its radius.
    const double band_m = params.silhouette_band_px * hit * pitch_rad;
    const bool last = last_round || model.radius_m < params.min_banded_radius_px * band_m;
    if (ray_to_axis_m > model.radius_m + (last ? band_m : -band_m)) continue;
    const double s = sigmaAt(i);
    if (std::abs(image.range_m[i] - hit) > params.gate_sigma * s) continue;
    if (occluderNext(i)) continue;
    out.points.push_back({image.point_F(i), image.p_FS, s});
    out.pixels.push_back(i);
  }
  return out;
}

namespace {

/// SupportRefinementParams::silhouette_sensitivity: `model` refitted on the rays more than a
/// band inside its silhouette, starting from itself. Empty when the core has fewer than 6 points,
/// the fit fails, or its radius is off by more than max_radius_ratio.
std::optional<AlongRayCylinderFit> coreRefit(const RangeImage& image, double sigma_m,
                                             const CylinderPrimitive& model,
                                             const std::vector<CylinderPrimitive>& others,
                                             const SupportRefinementParams& params) {
  SupportRefinementParams core = params;
  core.min_banded_radius_px = 0.0;  // every pipe banded, also in this last round
  core.extent_growth_radii = 0.0;
  CylinderSupport s = collectCylinderSupport(image, sigma_m, model, false, core);
  if (params.leave_pixels_to_rivals) dropClaimedByOthers(s, model, rivalsOf(model, others));
  if (s.points.size() < 6) return std::nullopt;
  const AlongRayCylinderFit fit = fitCylinderAlongRays(s.points, model, params.fit);
  if (!fit.ok || !std::isfinite(fit.cylinder.radius_m)) return std::nullopt;
  // A core too narrow to hold the radius drifts off it (a 5.7 cm pipe's went to 0.9 m): by the
  // rule that keeps a refit (max_radius_ratio), it has lost the pipe and measures nothing.
  const double ratio = fit.cylinder.radius_m / model.radius_m;
  if (!(ratio <= params.max_radius_ratio && ratio * params.max_radius_ratio >= 1.0))
    return std::nullopt;
  return fit;
}

/// Distance between the axes of `a` and `b` at the middle of `a`'s extent.
double axisShift(const CylinderPrimitive& a, const CylinderPrimitive& b) {
  const Eigen::Vector3d mid =
      a.axis_point_F + 0.5 * (a.extent_min_m + a.extent_max_m) * a.axis_direction_F;
  const Eigen::Vector3d d = mid - b.axis_point_F;
  const Eigen::Vector3d u = b.axis_direction_F.normalized();
  return (d - d.dot(u) * u).norm();
}

}  // namespace

std::vector<SupportRefinement> refineCylinderSupport(std::vector<Primitive>& primitives,
                                                     const RangeImage& image, double sigma_m,
                                                     const SupportRefinementParams& params) {
  validate(params);
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "support refinement: sigma_m must be > 0, got ", sigma_m);
  std::vector<SupportRefinement> out;
  if (!params.enabled) return out;
  // The cylinders as extracted, each one's rivals for pixels (dropClaimedByOthers).
  std::vector<std::size_t> cylinder_index;
  std::vector<CylinderPrimitive> extracted;
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    if (const auto* c = std::get_if<CylinderPrimitive>(&primitives[k].shape)) {
      cylinder_index.push_back(k);
      extracted.push_back(*c);
    }
  }
  // What stops an extension: spheres, boxes and cones (inline bodies).
  std::vector<CompactBody> bodies;
  for (const Primitive& p : primitives) {
    if (const auto body = compactBody(p.shape)) {
      bodies.push_back(*body);
    } else if (const auto* k = std::get_if<ConePrimitive>(&p.shape)) {
      bodies.push_back(
          {k->axis_point_F + 0.5 * (k->extent_min_m + k->extent_max_m) * k->axis_direction_F,
           0.5 * std::min(k->radius_min_end_m, k->radius_max_end_m)});
    }
  }
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    auto* cyl = std::get_if<CylinderPrimitive>(&primitives[k].shape);
    if (cyl == nullptr) continue;
    std::vector<CylinderPrimitive> others;
    for (std::size_t m = 0; m < extracted.size(); ++m) {
      if (cylinder_index[m] != k) others.push_back(extracted[m]);
    }
    SupportRefinement report;
    report.primitive = k;
    report.region_points = primitives[k].point_count;
    report.radius_before_m = cyl->radius_m;
    // The support must hold min_support_fraction of the region's points (an integer count is
    // below a fraction exactly when it is below its ceiling).
    const auto min_points = static_cast<std::size_t>(
        std::ceil(params.min_support_fraction * static_cast<double>(report.region_points)));
    MultiViewSupportFit refit =
        refineCylinderOnViews(*cyl, {{&image, sigma_m}}, others, min_points, params);
    std::vector<std::size_t> pixels;
    if (refit.ok) pixels = std::move(refit.pixels.front());
    if (refit.ok && params.max_occluded_extension_m > 0) {
      // On through what hides it: the extent only (the fit is the one above), and the pixels
      // the longer model explains. Only for a pipe whose depth relief (its radius) exceeds the
      // gate: a thinner one's gate takes in the wall or floor beside it as its own surface.
      std::vector<double> sigmas;
      for (const RayPoint& q : refit.points) sigmas.push_back(q.sigma_m);
      std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
      CylinderPrimitive& fitted = refit.fit.cylinder;
      if (fitted.radius_m >= params.gate_sigma * sigmas[sigmas.size() / 2]) {
        const auto [lo, hi] = extentThroughOcclusions(image, sigma_m, fitted, bodies, params);
        if (lo < fitted.extent_min_m || hi > fitted.extent_max_m) {
          fitted.extent_min_m = lo;
          fitted.extent_max_m = hi;
          SupportRefinementParams exact = params;
          exact.extent_growth_radii = 0.0;
          CylinderSupport longer = collectCylinderSupport(image, sigma_m, fitted, true, exact);
          if (params.leave_pixels_to_rivals)
            dropClaimedByOthers(longer, fitted, rivalsOf(fitted, others));
          pixels = std::move(longer.pixels);
        }
      }
    }
    if (refit.ok) {
      report.refit = true;
      report.support_points = refit.points.size();
      report.radius_after_m = refit.fit.cylinder.radius_m;
      report.pixels = std::move(pixels);
      *cyl = refit.fit.cylinder;
      primitives[k].fit_rms_m = refit.fit.rms_m;
      primitives[k].sigma_radius_m = refit.fit.sigma_radius_m;
      primitives[k].sigma_axis_rad = refit.fit.sigma_axis_rad;
      primitives[k].sigma_position_m = refit.fit.sigma_position_m;
      if (params.silhouette_sensitivity) {
        if (const auto core = coreRefit(image, sigma_m, *cyl, others, params)) {
          // The core is a subset of the support: without a silhouette effect the two fits
          // still differ by noise of variance sigma_core^2 - sigma_all^2 (nested estimators);
          // only the part of the shift beyond it counts.
          const auto beyondNoise = [](double shift, double sigma_core, double sigma_all) {
            const double noise2 = std::max(0.0, sigma_core * sigma_core - sigma_all * sigma_all);
            return std::sqrt(std::max(0.0, shift * shift - noise2));
          };
          report.radius_core_m = core->cylinder.radius_m;
          report.silhouette_radius_shift_m =
              beyondNoise(std::abs(core->cylinder.radius_m - cyl->radius_m), core->sigma_radius_m,
                          refit.fit.sigma_radius_m);
          report.silhouette_position_shift_m = beyondNoise(
              axisShift(*cyl, core->cylinder), core->sigma_position_m, refit.fit.sigma_position_m);
          primitives[k].sigma_radius_m =
              std::hypot(primitives[k].sigma_radius_m, report.silhouette_radius_shift_m);
          primitives[k].sigma_position_m =
              std::hypot(primitives[k].sigma_position_m, report.silhouette_position_shift_m);
        }
      }
    } else {
      report.radius_after_m = cyl->radius_m;
    }
    out.push_back(report);
  }
  return out;
}

MultiViewSupportFit refineCylinderOnViews(const CylinderPrimitive& start,
                                          const std::vector<ViewImage>& views,
                                          const std::vector<CylinderPrimitive>& others,
                                          std::size_t min_points,
                                          const SupportRefinementParams& params) {
  validate(params);
  MultiViewSupportFit out;
  CylinderPrimitive model = start;
  const std::vector<CylinderPrimitive> rivals = rivalsOf(start, others);
  for (int round = 0; round < params.rounds; ++round) {
    std::vector<RayPoint> points;
    std::vector<std::vector<std::size_t>> pixels;
    for (const ViewImage& v : views) {
      ARTISAN_THROW_UNLESS(v.image != nullptr, "refineCylinderOnViews: a view without an image");
      CylinderSupport s =
          collectCylinderSupport(*v.image, v.sigma_m, model, round + 1 == params.rounds, params);
      if (params.leave_pixels_to_rivals) dropClaimedByOthers(s, model, rivals);
      points.insert(points.end(), s.points.begin(), s.points.end());
      pixels.push_back(std::move(s.pixels));
    }
    if (points.size() < std::max<std::size_t>(min_points, 6)) {
      out.reason =
          "support of " + std::to_string(points.size()) + " points < " + std::to_string(min_points);
      break;
    }
    AlongRayCylinderFit fit = fitCylinderAlongRays(points, model, params.fit);
    if (!fit.ok) {
      out.reason = fit.reason;
      break;
    }
    const double ratio = fit.cylinder.radius_m / start.radius_m;
    if (!(ratio <= params.max_radius_ratio && ratio * params.max_radius_ratio >= 1.0)) {
      out.reason = "radius moved by more than " + std::to_string(params.max_radius_ratio) + "x";
      break;
    }
    model = fit.cylinder;
    out.fit = std::move(fit);
    out.points = std::move(points);
    out.pixels = std::move(pixels);
    out.ok = true;
  }
  return out;
}

}  // namespace artisan::modeling
