#include "artisan/modeling/cone.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "small_util.h"

namespace artisan::modeling {
namespace {

using detail::anyPerpendicular;
using detail::format;

/// x = [alpha beta s t radius slope] about axis a0 through c0 with perpendicular basis e1, e2:
/// axis = normalize(a0 + alpha e1 + beta e2), point = c0 + s e1 + t e2, radius at the point's
/// axial plane. With `fix_slope` the slope is held at 0 and x has 5 entries (the cylinder).
struct ConeFunctor : detail::LmFunctor {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<double>* sqrt_w = nullptr;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  /// Several views (fitConeAlongRays): each point's own sensor origin and 1 / sigma, which
  /// whitens its residual; null: `origin` for all, unwhitened.
  const std::vector<Eigen::Vector3d>* origins = nullptr;
  const std::vector<double>* inv_sigma = nullptr;
  Eigen::Vector3d a0, e1, e2, c0;
  bool fix_slope = false;

  void rebase(const Eigen::Vector3d& axis, const Eigen::Vector3d& point) {
    a0 = axis.normalized();
    e1 = anyPerpendicular(a0);
    e2 = a0.cross(e1);
    c0 = point;
  }
  [[nodiscard]] Eigen::Vector3d axis(const Eigen::VectorXd& x) const {
    return (a0 + x(0) * e1 + x(1) * e2).normalized();
  }
  [[nodiscard]] Eigen::Vector3d point(const Eigen::VectorXd& x) const {
    return c0 + x(2) * e1 + x(3) * e2;
  }
  [[nodiscard]] double slope(const Eigen::VectorXd& x) const { return fix_slope ? 0.0 : x(5); }

  [[nodiscard]] int inputs() const { return fix_slope ? 5 : 6; }
  [[nodiscard]] int values() const { return static_cast<int>(points->size()); }

  /// Unweighted along-ray residual of p seen from `from`, metres.
  [[nodiscard]] static double residualFrom(const Eigen::Vector3d& from,
                                           const Eigen::Vector3d& axis_F,
                                           const Eigen::Vector3d& point_F, double radius_m,
                                           double k, const Eigen::Vector3d& p) {
    const Eigen::Vector3d ray = p - from;
    const double rho = ray.norm();
    const double hit = coneHitRange(from, ray / rho, point_F, axis_F, radius_m, k);
    if (std::isfinite(hit)) return rho - hit;
    // A ray along the cone's surface lines: the orthogonal (radial) distance instead.
    const Eigen::Vector3d d = p - point_F;
    const double t = d.dot(axis_F);
    return (d - t * axis_F).norm() - (radius_m + k * t);
  }
  /// Unweighted along-ray residual of p from the one sensor origin, metres.
  [[nodiscard]] double residual(const Eigen::Vector3d& axis_F, const Eigen::Vector3d& point_F,
                                double radius_m, double k, const Eigen::Vector3d& p) const {
    return residualFrom(origin, axis_F, point_F, radius_m, k, p);
  }
  /// The residual of point i the fit minimises: from its own origin and whitened with several
  /// views, else residual().
  [[nodiscard]] double residualAt(const Eigen::Vector3d& axis_F, const Eigen::Vector3d& point_F,
                                  double radius_m, double k, std::size_t i) const {
    if (origins == nullptr) return residual(axis_F, point_F, radius_m, k, (*points)[i]);
    return (*inv_sigma)[i] *
           residualFrom((*origins)[i], axis_F, point_F, radius_m, k, (*points)[i]);
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const Eigen::Vector3d ax = axis(x);
    const Eigen::Vector3d pt = point(x);
    const double k = slope(x);
    for (std::size_t i = 0; i < points->size(); ++i) {
      f(static_cast<Eigen::Index>(i)) = (*sqrt_w)[i] * residualAt(ax, pt, x(4), k, i);
    }
    return 0;
  }
};

/// A cone model in absolute terms: axis point (on the points' centroid plane), unit axis, the
/// radius there and the slope dr/dt.
struct ConeModel {
  Eigen::Vector3d point;
  Eigen::Vector3d axis;
  double radius_m;
  double slope;
};

/// Levenberg-Marquardt with Huber reweighting from `start` (one unweighted round, then
/// `rounds` reweighted ones), rebased at each round. Returns false if it diverged.
bool refineCone(ConeFunctor& functor, std::vector<double>& sqrt_w, ConeModel& m,
                const Eigen::Vector3d& centroid, double huber_m, int max_iterations,
                int rounds = 3) {
  const int nx = functor.inputs();
  for (int round = 0; round <= rounds; ++round) {
    functor.rebase(m.axis, m.point);
    Eigen::VectorXd x(nx);
    x.head<5>() << 0, 0, 0, 0, m.radius_m;
    if (nx == 6) x(5) = m.slope;
    Eigen::NumericalDiff<ConeFunctor> numeric(functor);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<ConeFunctor>> lm(numeric);
    lm.parameters.maxfev = max_iterations * (nx + 1);
    lm.minimize(x);
    if (!x.allFinite()) return false;
    m.axis = functor.axis(x);
    m.point = functor.point(x);
    m.slope = functor.slope(x);
    // Keep the point on the centroid's axial plane, the radius moving with it.
    const double shift = (centroid - m.point).dot(m.axis);
    m.point += shift * m.axis;
    m.radius_m = x(4) + m.slope * shift;
    for (std::size_t i = 0; i < functor.points->size(); ++i) {
      const double a = std::abs(functor.residualAt(m.axis, m.point, m.radius_m, m.slope, i));
      sqrt_w[i] = a <= huber_m ? 1.0 : std::sqrt(huber_m / a);
    }
  }
  return m.point.allFinite() && m.axis.allFinite() && std::isfinite(m.radius_m) &&
         std::isfinite(m.slope);
}

double rmsOf(const ConeFunctor& functor, const ConeModel& m,
             const std::vector<Eigen::Vector3d>& points) {
  double sum_sq = 0.0;
  for (const auto& p : points) {
    const double r = functor.residual(m.axis, m.point, m.radius_m, m.slope, p);
    sum_sq += r * r;
  }
  return std::sqrt(sum_sq / static_cast<double>(points.size()));
}

ConeFitResult failFit(std::string reason) {
  ConeFitResult r;
  r.reason = std::move(reason);
  return r;
}

/// The lack-of-fit statistic of ConeParams::max_lack_of_fit for one binning (column `col` of
/// residual_t_angle: 1 axial, 2 angular) into `bins` equal bins over its range.
double lackOfFit(const std::vector<Eigen::Vector3d>& r, int col, int bins, double s_m) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : r) {
    lo = std::min(lo, v(col));
    hi = std::max(hi, v(col));
  }
  if (!(hi > lo)) return 0.0;
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  for (const auto& v : r) {
    const int b = std::min(bins - 1, static_cast<int>((v(col) - lo) / (hi - lo) * bins));
    sum[b] += v(0);
    count[b] += 1.0;
  }
  double chi2 = 0.0;
  int used = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] < 3) continue;
    chi2 += sum[b] * sum[b] / count[b] / (s_m * s_m);
    ++used;
  }
  return used > 0 ? chi2 / used : 0.0;
}

/// The fitted cone `cone` on all of functor.points: RMS (metres, and whitened into
/// `whitened_rms`), Huber weights at `huber` (the functor's residual units), covariance, extent,
/// end radii, arc and per-point residuals, then the geometric tests (apex, radius bounds, arc,
/// length) as the result's reason. `fitted` false (with a reason) when the covariance is
/// singular or the residuals are not finite. The callers add the concavity and RMS tests and
/// set `ok`.
ConeFitResult finishConeFit(ConeFunctor& functor, std::vector<double>& sqrt_w,
                            const ConeModel& cone, double huber, const ConeParams& params,
                            double& whitened_rms) {
  const std::vector<Eigen::Vector3d>& points = *functor.points;
  const std::size_t n = points.size();
  ConeFitResult out;
  sqrt_w.assign(n, 1.0);
  functor.sqrt_w = &sqrt_w;
  double sum_sq = 0.0;
  double wsum = 0.0;
  double sum_sq_white = 0.0;
  std::vector<double> residual_m(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double res = functor.residualAt(cone.axis, cone.point, cone.radius_m, cone.slope, i);
    residual_m[i] = functor.inv_sigma != nullptr ? res / (*functor.inv_sigma)[i] : res;
    sum_sq += residual_m[i] * residual_m[i];
    sum_sq_white += res * res;
    const double a = std::abs(res);
    sqrt_w[i] = a <= huber ? 1.0 : std::sqrt(huber / a);
    wsum += sqrt_w[i] * sqrt_w[i];
  }
  out.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  whitened_rms = std::sqrt(sum_sq_white / static_cast<double>(n));
  if (!std::isfinite(out.rms_m)) return failFit("refinement produced non-finite residuals");
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const auto& p : points) {
    const double t = (p - cone.point).dot(cone.axis);
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  const double t_mid = 0.5 * (t0 + t1);
  const double length_m = t1 - t0;
  {
    functor.rebase(cone.axis, cone.point);
    Eigen::VectorXd x(6);
    x << 0, 0, 0, 0, cone.radius_m, cone.slope;
    Eigen::VectorXd f(static_cast<Eigen::Index>(n));
    functor(x, f);
    const auto fc = detail::fitCovariance<6>(functor, x, f, wsum);
    if (!fc) return failFit("degenerate geometry: singular information matrix");
    const Eigen::Matrix<double, 6, 6>& cov = fc->covariance;
    out.sigma_axis_rad = std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1)));
    out.sigma_position_m = std::sqrt(std::max(0.0, cov(2, 2) + cov(3, 3)));
    // The radius at the middle of the extent: r + k t_mid.
    out.sigma_radius_m =
        std::sqrt(std::max(0.0, cov(4, 4) + 2.0 * t_mid * cov(4, 5) + t_mid * t_mid * cov(5, 5)));
    out.sigma_radius_change_m = std::sqrt(std::max(0.0, cov(5, 5))) * length_m;
  }
  out.fitted = true;
  out.cone.axis_direction_F = cone.axis;
  out.cone.axis_point_F = cone.point + t_mid * cone.axis;
  out.cone.extent_min_m = -0.5 * length_m;
  out.cone.extent_max_m = 0.5 * length_m;
  out.cone.radius_min_end_m = cone.radius_m + cone.slope * t0;
  out.cone.radius_max_end_m = cone.radius_m + cone.slope * t1;
  out.half_angle_rad = std::atan(std::abs(cone.slope));
  {
    const Eigen::Vector3d e1 = anyPerpendicular(cone.axis);
    const Eigen::Vector3d e2 = cone.axis.cross(e1);
    std::vector<double> angles;
    angles.reserve(n);
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - cone.point;
      angles.push_back(std::atan2(d.dot(e2), d.dot(e1)));
    }
    const std::vector<double> point_angles = angles;
    std::sort(angles.begin(), angles.end());
    double max_gap = angles.front() + 2 * std::numbers::pi - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) {
      max_gap = std::max(max_gap, angles[i] - angles[i - 1]);
    }
    out.arc_rad = 2 * std::numbers::pi - max_gap;
    out.residual_t_angle.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      out.residual_t_angle.emplace_back(
          residual_m[i], (points[i] - cone.point).dot(cone.axis) - t_mid, point_angles[i]);
    }
  }

  const double r_small = std::min(out.cone.radius_min_end_m, out.cone.radius_max_end_m);
  const double r_large = std::max(out.cone.radius_min_end_m, out.cone.radius_max_end_m);
  const double r_mean = 0.5 * (r_small + r_large);
  if (r_small < 0) {
    out.reason = "the cone's apex lies within the points' extent (radius " + format(r_small) +
                 " m at one end)";
    return out;
  }
  if (r_large < params.min_radius_m) {
    out.reason =
        "radius too small: " + format(r_large) + " m < " + format(params.min_radius_m) + " m";
    return out;
  }
  if (r_large > params.max_radius_m) {
    out.reason = "radius absurd: " + format(r_large) + " m > " + format(params.max_radius_m) + " m";
    return out;
  }
  if (out.arc_rad < params.min_arc_rad) {
    out.reason =
        "arc too short: " + format(out.arc_rad) + " rad < " + format(params.min_arc_rad) + " rad";
    return out;
  }
  if (length_m < params.min_length_over_radius * r_mean) {
    out.reason = "too short along the axis: " + format(length_m) + " m for mean radius " +
                 format(r_mean) + " m";
    return out;
  }
  return out;
}

}  // namespace

double coneHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis, double radius_m,
                    double slope) {
  // Points origin + s u with |w_perp + s u_perp| = r0 + k (w.a + s u.a), squared: A s^2 + B s +
  // C = 0 (r0 + k t >= 0 selects the nappe).
  const Eigen::Vector3d w = origin - axis_point;
  const double wt = w.dot(axis);
  const double ut = u.dot(axis);
  const Eigen::Vector3d w_perp = w - wt * axis;
  const Eigen::Vector3d u_perp = u - ut * axis;
  const double r_origin = radius_m + slope * wt;  // the radius on the origin's axial plane
  const double a = u_perp.squaredNorm() - slope * slope * ut * ut;
  if (a < 1e-10) return std::numeric_limits<double>::quiet_NaN();
  const double b = 2.0 * (w_perp.dot(u_perp) - slope * ut * r_origin);
  const double c = w_perp.squaredNorm() - r_origin * r_origin;
  const double disc = b * b - 4.0 * a * c;
  const double s_closest = -b / (2.0 * a);
  const double root = std::sqrt(std::abs(disc)) / (2.0 * a);
  if (disc >= 0.0) {
    const double s_near = s_closest - root;
    if (r_origin + slope * ut * s_near >= 0.0) return s_near;
    const double s_far = s_closest + root;
    if (r_origin + slope * ut * s_far >= 0.0) return s_far;
  }
  // A miss continues the hit range through the tangent ray with the same square-root
  // sensitivity (uncertainty.h), so a cone too thin for its silhouette rays is penalised.
  return s_closest + root;
}

ConeFitResult fitCone(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p_FS,
                      double sigma_m, const CylinderPrimitive& initial, const ConeParams& params) {
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m), "fitCone: sigma_m must be > 0, got ",
                       sigma_m);
  ARTISAN_THROW_UNLESS(params.min_points >= 7, "fitCone: min_points must be >= 7, got ",
                       params.min_points);
  ARTISAN_THROW_UNLESS(params.min_radius_m > 0 && params.max_radius_m > params.min_radius_m,
                       "fitCone: need 0 < min_radius_m < max_radius_m, got ", params.min_radius_m,
                       ", ", params.max_radius_m);
  ARTISAN_THROW_UNLESS(params.huber_sigma > 0 && params.max_rms_sigma > 0 &&
                           params.max_iterations >= 1 && params.min_length_over_radius >= 0 &&
                           params.min_arc_rad >= 0,
                       "fitCone: huber_sigma and max_rms_sigma must be > 0, max_iterations >= 1, "
                       "min_length_over_radius and min_arc_rad >= 0; got ",
                       params.huber_sigma, ", ", params.max_rms_sigma, ", ", params.max_iterations,
                       ", ", params.min_length_over_radius, ", ", params.min_arc_rad);
  const std::size_t n = points.size();
  if (n < params.min_points) {
    return failFit("too few points: " + std::to_string(n) + " < " +
                   std::to_string(params.min_points));
  }
  if (!p_FS.allFinite()) return failFit("non-finite sensor origin");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    if (!p.allFinite() || (p - p_FS).norm() <= 0) return failFit("non-finite point");
    centroid += p;
  }
  centroid /= static_cast<double>(n);
  if (!initial.axis_point_F.allFinite() || !initial.axis_direction_F.allFinite() ||
      !(initial.axis_direction_F.norm() > 0) || !(initial.radius_m > 0) ||
      !std::isfinite(initial.radius_m)) {
    return failFit("invalid initial cylinder");
  }
  std::vector<Eigen::Vector3d> subsample;
  const std::vector<Eigen::Vector3d>* fit_points = &points;
  if (params.max_refinement_points > 0 && n > params.max_refinement_points) {
    const std::size_t stride =
        (n + params.max_refinement_points - 1) / params.max_refinement_points;
    for (std::size_t i = 0; i < n; i += stride) subsample.push_back(points[i]);
    fit_points = &subsample;
  }
  const double huber_m = params.huber_sigma * sigma_m;

  // The start: the cylinder's axis on the centroid plane, the slope of the points' distance
  // to that axis against the axis parameter (least squares).
  ConeModel cyl;
  cyl.axis = initial.axis_direction_F.normalized();
  cyl.point = initial.axis_point_F + (centroid - initial.axis_point_F).dot(cyl.axis) * cyl.axis;
  cyl.radius_m = initial.radius_m;
  cyl.slope = 0.0;
  double stt = 0, str = 0, st = 0, sr = 0;
  for (const auto& p : *fit_points) {
    const Eigen::Vector3d d = p - cyl.point;
    const double t = d.dot(cyl.axis);
    const double r = (d - t * cyl.axis).norm();
    st += t;
    sr += r;
    stt += t * t;
    str += t * r;
  }
  const double m_pts = static_cast<double>(fit_points->size());
  const double var_t = stt / m_pts - (st / m_pts) * (st / m_pts);
  ConeModel cone = cyl;
  if (var_t > 0) {
    cone.slope = (str / m_pts - (st / m_pts) * (sr / m_pts)) / var_t;
    cone.radius_m = sr / m_pts - cone.slope * st / m_pts;
  }
  if (!(cone.radius_m > 0)) cone.radius_m = initial.radius_m;

  ConeFunctor functor;
  functor.points = fit_points;
  functor.origin = p_FS;
  std::vector<double> sqrt_w(fit_points->size(), 1.0);
  functor.sqrt_w = &sqrt_w;
  // The rival cylinder refined by the same machinery (slope held at 0), so that the likelihood
  // ratio compares two converged fits of one measurement model.
  functor.fix_slope = true;
  if (!refineCone(functor, sqrt_w, cyl, centroid, huber_m, params.max_iterations)) {
    return failFit("cylinder refinement diverged");
  }
  functor.fix_slope = false;
  sqrt_w.assign(fit_points->size(), 1.0);
  if (!refineCone(functor, sqrt_w, cone, centroid, huber_m, params.max_iterations)) {
    return failFit("refinement diverged");
  }

  // Final RMS, weights and covariance on all points.
  functor.points = &points;
  double whitened_rms = 0.0;
  ConeFitResult out = finishConeFit(functor, sqrt_w, cone, huber_m, params, whitened_rms);
  out.cylinder_rms_m = rmsOf(functor, cyl, points);
  if (!out.fitted || !out.reason.empty()) return out;
  // The points must lie on the sensor's side of the axis (the inside of a funnel is no cone
  // of this kind: its rays would meet the far wall).
  const double axis_range = (cone.point - p_FS).norm();
  double mean_range = 0.0;
  for (const auto& p : points) mean_range += (p - p_FS).norm();
  mean_range /= static_cast<double>(n);
  if (mean_range > axis_range) {
    out.reason = "points lie behind the cone's axis (concave)";
    return out;
  }
  if (out.rms_m > params.max_rms_sigma * sigma_m) {
    out.reason = "cone does not explain the points: rms " + format(out.rms_m) + " m > " +
                 format(params.max_rms_sigma) + " sigma (" + format(sigma_m) + " m)";
    return out;
  }
  out.ok = true;
  return out;
}

ConeFitResult fitConeAlongRays(const std::vector<RayPoint>& ray_points,
                               const ConePrimitive& initial, const ConeParams& params) {
  ARTISAN_THROW_UNLESS(params.min_points >= 7 && params.huber_sigma > 0 &&
                           params.max_rms_sigma > 0 && params.max_iterations >= 1,
                       "fitConeAlongRays: need min_points >= 7, huber_sigma and max_rms_sigma > 0 "
                       "and max_iterations >= 1; got ",
                       params.min_points, ", ", params.huber_sigma, ", ", params.max_rms_sigma,
                       ", ", params.max_iterations);
  const std::size_t n = ray_points.size();
  if (n < params.min_points) {
    return failFit("too few points: " + std::to_string(n) + " < " +
                   std::to_string(params.min_points));
  }
  std::vector<Eigen::Vector3d> points(n), origins(n);
  std::vector<double> inv_sigma(n);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const RayPoint& q = ray_points[i];
    ARTISAN_THROW_UNLESS(q.sigma_m > 0 && std::isfinite(q.sigma_m),
                         "fitConeAlongRays: sigma_m must be > 0, got ", q.sigma_m, " at point ", i);
    if (!q.p_FP.allFinite() || !q.p_FS.allFinite() || !((q.p_FP - q.p_FS).norm() > 0)) {
      return failFit("non-finite point or sensor origin");
    }
    points[i] = q.p_FP;
    origins[i] = q.p_FS;
    inv_sigma[i] = 1.0 / q.sigma_m;
    centroid += q.p_FP;
  }
  centroid /= static_cast<double>(n);
  const double length = initial.extent_max_m - initial.extent_min_m;
  if (!initial.axis_point_F.allFinite() || !initial.axis_direction_F.allFinite() ||
      !(initial.axis_direction_F.norm() > 0) || !(length > 0) ||
      !std::isfinite(initial.radius_min_end_m) || !std::isfinite(initial.radius_max_end_m)) {
    return failFit("invalid initial cone");
  }
  // The start on the centroid's axial plane, with the initial cone's radius there.
  ConeModel cone;
  cone.axis = initial.axis_direction_F.normalized();
  const double t_c = (centroid - initial.axis_point_F).dot(cone.axis);
  cone.point = initial.axis_point_F + t_c * cone.axis;
  cone.slope = (initial.radius_max_end_m - initial.radius_min_end_m) / length;
  cone.radius_m = initial.radius_min_end_m + cone.slope * (t_c - initial.extent_min_m);
  if (!(cone.radius_m > 0)) return failFit("invalid initial cone");

  ConeFunctor functor;
  functor.points = &points;
  functor.origins = &origins;
  functor.inv_sigma = &inv_sigma;
  std::vector<double> sqrt_w(n, 1.0);
  functor.sqrt_w = &sqrt_w;
  // Residuals are whitened: the Huber threshold is in sigmas.
  if (!refineCone(functor, sqrt_w, cone, centroid, params.huber_sigma, params.max_iterations)) {
    return failFit("refinement diverged");
  }
  double whitened_rms = 0.0;
  ConeFitResult out =
      finishConeFit(functor, sqrt_w, cone, params.huber_sigma, params, whitened_rms);
  if (!out.fitted || !out.reason.empty()) return out;
  // Every sensor must see the outside: the points on their sensors' side of the axis.
  double behind = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[i] - cone.point;
    const Eigen::Vector3d on_axis = cone.point + d.dot(cone.axis) * cone.axis;
    behind += (points[i] - origins[i]).norm() - (on_axis - origins[i]).norm();
  }
  if (behind > 0) {
    out.reason = "points lie behind the cone's axis (concave)";
    return out;
  }
  if (whitened_rms > params.max_rms_sigma) {
    out.reason = "cone does not explain the points: whitened rms " + format(whitened_rms) + " > " +
                 format(params.max_rms_sigma);
    return out;
  }
  out.ok = true;
  return out;
}

ConeDecision classifyCone(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p_FS,
                          double sigma_m, double cmp_sigma_m, const CylinderPrimitive& cylinder,
                          const ConeParams& params) {
  ARTISAN_THROW_UNLESS(params.min_gain > 0 && params.min_taper_sigma > 0 &&
                           params.min_radius_change_m > 0 && params.min_half_angle_rad > 0,
                       "classifyCone: min_gain, min_taper_sigma, min_radius_change_m and "
                       "min_half_angle_rad must be > 0, got ",
                       params.min_gain, ", ", params.min_taper_sigma, ", ",
                       params.min_radius_change_m, ", ", params.min_half_angle_rad);
  ConeDecision out;
  if (!params.enabled || points.size() < params.min_points) return out;
  out.fit = fitCone(points, p_FS, sigma_m, cylinder, params);
  const ConeFitResult& fit = out.fit;
  out.candidate = fit.fitted;
  if (!fit.ok) {
    out.reason = fit.reason;
    return out;
  }
  const double n = static_cast<double>(points.size());
  const double ref2 = std::max({fit.rms_m * fit.rms_m, cmp_sigma_m * cmp_sigma_m, 1e-18});
  const double gain = n * (fit.cylinder_rms_m * fit.cylinder_rms_m - fit.rms_m * fit.rms_m) / ref2;
  out.gain = gain;
  const double change_m = std::abs(fit.cone.radius_max_end_m - fit.cone.radius_min_end_m);
  if (gain < params.min_gain) {
    out.reason = "taper not significant: cone rms " + format(fit.rms_m) + " m vs cylinder rms " +
                 format(fit.cylinder_rms_m) + " m (gain " + format(gain) + " < " +
                 format(params.min_gain) + ")";
    return out;
  }
  if (!(change_m >= params.min_taper_sigma * fit.sigma_radius_change_m)) {
    out.reason = "taper not significant: radius change " + format(change_m) + " m < " +
                 format(params.min_taper_sigma) + " sigma (" + format(fit.sigma_radius_change_m) +
                 " m)";
    return out;
  }
  if (change_m < params.min_radius_change_m) {
    out.reason = "taper too small to be a reducer: radius change " + format(change_m) + " m < " +
                 format(params.min_radius_change_m) + " m";
    return out;
  }
  {
    // Against the region's noise, not the cone's own RMS: a misfit must not excuse itself.
    const double s_m = std::max(cmp_sigma_m, 1e-9);
    const double lof = std::max(lackOfFit(fit.residual_t_angle, 1, 8, s_m),
                                lackOfFit(fit.residual_t_angle, 2, 8, s_m));
    if (!(lof <= params.max_lack_of_fit)) {
      out.reason = "cone leaves structure in its residuals: lack of fit " + format(lof) + " > " +
                   format(params.max_lack_of_fit) + " per bin";
      return out;
    }
  }
  if (fit.half_angle_rad < params.min_half_angle_rad) {
    out.reason = "taper too small to be a reducer: half-angle " + format(fit.half_angle_rad) +
                 " rad < " + format(params.min_half_angle_rad) + " rad";
    return out;
  }
  out.ok = true;
  out.primitive.shape = fit.cone;
  out.primitive.fit_rms_m = fit.rms_m;
  out.primitive.sigma_radius_m = fit.sigma_radius_m;
  out.primitive.sigma_axis_rad = fit.sigma_axis_rad;
  out.primitive.sigma_position_m = fit.sigma_position_m;
  return out;
}

CylinderFitResult relaxedCylinder(const std::vector<Eigen::Vector3d>& points,
                                  const Eigen::Vector3d& p_FS, double sigma_m,
                                  const ExtractionParams& params,
                                  const std::vector<Eigen::Vector3d>* normals_F) {
  const ExtractionParams relaxed = withCylinderAcceptanceOff(params, points.size());
  return fitCylinder(points, p_FS, sigma_m, relaxed, normals_F);
}

}  // namespace artisan::modeling
