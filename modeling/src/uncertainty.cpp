#include "artisan/modeling/uncertainty.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "artisan/common/error.h"
#include "small_util.h"

namespace artisan::modeling {
namespace {

using detail::anyPerpendicular;

/// x = [alpha beta s t radius] about axis a0 through c0 with perpendicular basis e1, e2.
struct Basis {
  Eigen::Vector3d a0, e1, e2, c0;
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
};

struct Functor : detail::LmFunctor {
  const std::vector<RayPoint>* points = nullptr;
  const std::vector<double>* sqrt_w = nullptr;
  Basis basis;

  [[nodiscard]] int inputs() const { return 5; }
  [[nodiscard]] int values() const { return static_cast<int>(points->size()); }

  /// Unweighted along-ray residual of point i, metres.
  [[nodiscard]] double residual(const Eigen::VectorXd& x, const Eigen::Vector3d& axis,
                                const Eigen::Vector3d& point, const RayPoint& rp) const {
    const Eigen::Vector3d ray = rp.p_FP - rp.p_FS;
    const double rho = ray.norm();
    return rho - alongRayHitRange(rp.p_FS, ray / rho, point, axis, x(4));
  }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const Eigen::Vector3d axis = basis.axis(x);
    const Eigen::Vector3d point = basis.point(x);
    for (std::size_t i = 0; i < points->size(); ++i) {
      const RayPoint& rp = (*points)[i];
      f(static_cast<Eigen::Index>(i)) = (*sqrt_w)[i] * residual(x, axis, point, rp) / rp.sigma_m;
    }
    return 0;
  }
};

AlongRayCylinderFit fail(std::string reason) {
  AlongRayCylinderFit r;
  r.reason = std::move(reason);
  return r;
}

}  // namespace

double alongRayHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                        const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis,
                        double radius) {
  const Eigen::Vector3d u_perp = u - u.dot(axis) * axis;
  const Eigen::Vector3d w = origin - axis_point;
  const Eigen::Vector3d w_perp = w - w.dot(axis) * axis;
  const double a = u_perp.squaredNorm();
  if (a < 1e-12) return std::numeric_limits<double>::infinity();  // ray along the axis
  const double b = 2.0 * w_perp.dot(u_perp);
  const double c = w_perp.squaredNorm() - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  const double t_closest = -b / (2.0 * a);
  const double root = std::sqrt(std::abs(disc)) / (2.0 * a);
  return disc >= 0.0 ? t_closest - root : t_closest + root;
}

std::optional<RayCylinderHit> rayCylinderHit(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& u,
                                             const Eigen::Vector3d& axis_point,
                                             const Eigen::Vector3d& axis, double radius) {
  const Eigen::Vector3d w = origin - axis_point;
  const Eigen::Vector3d w_perp = w - w.dot(axis) * axis;
  const double c = w_perp.squaredNorm() - radius * radius;
  if (c <= 0) return std::nullopt;  // the origin inside the cylinder
  const Eigen::Vector3d u_perp = u - u.dot(axis) * axis;
  const double qa = u_perp.squaredNorm();
  const double qb = 2.0 * u_perp.dot(w_perp);
  const double disc = qb * qb - 4.0 * qa * c;
  if (qa < 1e-12 || disc < 0) return std::nullopt;
  RayCylinderHit hit;
  hit.range_m = (-qb - std::sqrt(disc)) / (2.0 * qa);
  if (hit.range_m <= 0) return std::nullopt;
  const Eigen::Vector3d p = w + hit.range_m * u;  // from the axis point
  hit.axial_m = p.dot(axis);
  hit.normal_F = (p - hit.axial_m * axis) / radius;
  return hit;
}

AlongRayCylinderFit fitCylinderAlongRays(const std::vector<RayPoint>& points,
                                         const CylinderPrimitive& initial,
                                         const AlongRayFitParams& params) {
  ARTISAN_THROW_UNLESS(params.huber_sigma > 0, "huber_sigma must be > 0, got ", params.huber_sigma);
  ARTISAN_THROW_UNLESS(params.reweight_rounds >= 1, "reweight_rounds must be >= 1, got ",
                       params.reweight_rounds);
  ARTISAN_THROW_UNLESS(params.max_function_evaluations >= 10,
                       "max_function_evaluations must be >= 10, got ",
                       params.max_function_evaluations);
  const std::size_t n = points.size();
  if (n < 6) return fail("too few points: " + std::to_string(n) + " < 6");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const RayPoint& p : points) {
    ARTISAN_THROW_UNLESS(p.sigma_m > 0 && std::isfinite(p.sigma_m),
                         "RayPoint sigma_m must be > 0, got ", p.sigma_m);
    if (!p.p_FP.allFinite() || !p.p_FS.allFinite() || (p.p_FP - p.p_FS).norm() <= 0) {
      return fail("non-finite point or point at its sensor origin");
    }
    centroid += p.p_FP;
  }
  centroid /= static_cast<double>(n);
  if (!initial.axis_point_F.allFinite() || !initial.axis_direction_F.allFinite() ||
      !(initial.axis_direction_F.norm() > 0) || !(initial.radius_m > 0) ||
      !std::isfinite(initial.radius_m)) {
    return fail("invalid initial cylinder");
  }

  std::vector<double> sqrt_w(n, 1.0);
  Functor functor;
  functor.points = &points;
  functor.sqrt_w = &sqrt_w;
  Eigen::Vector3d axis = initial.axis_direction_F.normalized();
  Eigen::Vector3d point = initial.axis_point_F + (centroid - initial.axis_point_F).dot(axis) * axis;
  double radius = initial.radius_m;
  Eigen::VectorXd x(5);
  // One extra unweighted round first: the reweighting starts from a converged estimate.
  for (int round = 0; round <= params.reweight_rounds; ++round) {
    functor.basis.rebase(axis, point);
    x << 0, 0, 0, 0, radius;
    Eigen::NumericalDiff<Functor> numeric(functor);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Functor>> lm(numeric);
    lm.parameters.maxfev = params.max_function_evaluations;
    lm.minimize(x);
    if (!x.allFinite()) return fail("fit diverged");
    axis = functor.basis.axis(x);
    point = functor.basis.point(x);
    point += (centroid - point).dot(axis) * axis;
    radius = std::abs(x(4));
    if (round == params.reweight_rounds) break;
    x << 0, 0, 0, 0, radius;
    functor.basis.rebase(axis, point);
    for (std::size_t i = 0; i < n; ++i) {
      const double z = std::abs(functor.residual(x, axis, point, points[i]) / points[i].sigma_m);
      sqrt_w[i] = z <= params.huber_sigma ? 1.0 : std::sqrt(params.huber_sigma / z);
    }
  }

  AlongRayCylinderFit out;
  out.point_count = n;
  // Covariance at the optimum, in a basis rebased there (tilts about the final axis).
  functor.basis.rebase(axis, point);
  x << 0, 0, 0, 0, radius;
  Eigen::VectorXd f(static_cast<Eigen::Index>(n));
  functor(x, f);
  double sum_sq = 0;
  double wsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = functor.residual(x, axis, point, points[i]);
    sum_sq += r * r;
    wsum += sqrt_w[i] * sqrt_w[i];
  }
  out.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  if (!std::isfinite(out.rms_m)) return fail("fit diverged (non-finite residuals)");
  const auto fc = detail::fitCovariance<5>(functor, x, f, wsum);
  if (!fc) return fail("degenerate geometry: singular information matrix");
  out.chi2_per_dof = fc->s2;
  out.covariance = fc->covariance;
  out.sigma_axis_rad = std::sqrt(std::max(0.0, out.covariance(0, 0) + out.covariance(1, 1)));
  out.sigma_position_m = std::sqrt(std::max(0.0, out.covariance(2, 2) + out.covariance(3, 3)));
  out.sigma_radius_m = std::sqrt(std::max(0.0, out.covariance(4, 4)));

  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const RayPoint& p : points) {
    const double t = (p.p_FP - point).dot(axis);
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  out.cylinder.axis_direction_F = axis;
  out.cylinder.axis_point_F = point + 0.5 * (t0 + t1) * axis;
  out.cylinder.radius_m = radius;
  out.cylinder.radius_quadric_m = initial.radius_quadric_m;
  out.cylinder.extent_min_m = -0.5 * (t1 - t0);
  out.cylinder.extent_max_m = 0.5 * (t1 - t0);
  out.ok = true;
  return out;
}

}  // namespace artisan::modeling
