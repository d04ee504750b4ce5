#include "artisan/modeling/sphere.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/moments.h"
#include "artisan/modeling/uncertainty.h"
#include "small_util.h"

namespace artisan::modeling {
namespace {

using detail::format;

/// x = [cx cy cz radius]; residuals = sqrt(w_i) (rho_i - rho_hit_i) / sigma_i, each along its
/// own ray (views of several sensor poses), whitened by its own noise.
struct SphereFunctor : detail::LmFunctor {
  const std::vector<RayPoint>* points = nullptr;
  const std::vector<double>* sqrt_w = nullptr;

  [[nodiscard]] int inputs() const { return 4; }
  [[nodiscard]] int values() const { return static_cast<int>(points->size()); }

  /// The along-ray residual in metres.
  [[nodiscard]] static double residual_m(const Eigen::VectorXd& x, const RayPoint& p) {
    const Eigen::Vector3d ray = p.p_FP - p.p_FS;
    const double rho = ray.norm();
    return rho - sphereHitRange(p.p_FS, ray / rho, x.head<3>(), x(3));
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    for (std::size_t i = 0; i < points->size(); ++i) {
      const RayPoint& p = (*points)[i];
      f(static_cast<Eigen::Index>(i)) = (*sqrt_w)[i] * residual_m(x, p) / p.sigma_m;
    }
    return 0;
  }
};

/// Algebraic sphere through the points (|p|^2 = 2 c.p + k), relative to their centroid.
std::optional<SpherePrimitive> algebraicSphere(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - centroid;
    const Eigen::Vector4d row(2 * d.x(), 2 * d.y(), 2 * d.z(), 1.0);
    ata.noalias() += row * row.transpose();
    atb += row * d.squaredNorm();
  }
  const Eigen::Vector4d x = ata.ldlt().solve(atb);
  const double r2 = x(3) + x.head<3>().squaredNorm();
  if (!x.allFinite() || !(r2 > 0)) return std::nullopt;
  return SpherePrimitive{centroid + x.head<3>(), std::sqrt(r2)};
}

SphereFitResult failFit(std::string reason) {
  SphereFitResult r;
  r.reason = std::move(reason);
  return r;
}

}  // namespace

double sphereHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& center, double radius) {
  const Eigen::Vector3d w = origin - center;
  const double b = u.dot(w);
  const double disc = b * b - (w.squaredNorm() - radius * radius);
  const double root = std::sqrt(std::abs(disc));
  // A miss continues the hit range through the tangent ray with the same square-root
  // sensitivity, so a sphere too small for its silhouette rays is penalised (uncertainty.h).
  return disc >= 0.0 ? -b - root : -b + root;
}

QuadricSphere quadricSphere(const std::vector<Eigen::Vector3d>& points,
                            const SphereParams& params) {
  QuadricSphere out;
  const std::size_t n = points.size();
  if (n < 9) {
    out.reason = "too few points for a quadric";
    return out;
  }
  const QuadricFit fit = fitQuadric(points, QuadricNormalization::kTaubin);
  if (!fit.ok) {
    out.reason = "quadric fit failed";
    return out;
  }
  const auto& q = fit.coefficients_F;
  const Eigen::Matrix3d a = quadricMatrix(q);
  const Eigen::Vector3d b = quadricLinear(q);
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues();
  const double lmax = lambda.cwiseAbs().maxCoeff();
  if (!(lmax > 0) || !std::isfinite(lmax)) {
    out.reason = "quadric has no quadratic part (a plane)";
    return out;
  }
  if (!(lambda.minCoeff() > 0 || lambda.maxCoeff() < 0)) {
    out.reason = "quadric not an ellipsoid: eigenvalues of both signs";
    return out;
  }
  out.eigen_ratio = lambda.cwiseAbs().minCoeff() / lmax;
  if (out.eigen_ratio < params.min_eigen_ratio) {
    out.reason = "quadric not spherical: eigenvalue ratio " + format(out.eigen_ratio) + " < " +
                 format(params.min_eigen_ratio);
    return out;
  }
  const Eigen::Vector3d center = -0.5 * a.ldlt().solve(b);
  const double r2 = -evaluateQuadric(q, center) / (lambda.sum() / 3.0);
  if (!center.allFinite() || !(r2 > 0) || !std::isfinite(r2)) {
    out.reason = "quadric is an imaginary sphere";
    return out;
  }
  out.sphere.center_F = center;
  out.sphere.radius_m = std::sqrt(r2);
  out.ok = true;
  return out;
}

SphereFitResult fitSphereAlongRays(const std::vector<RayPoint>& points,
                                   const SpherePrimitive& initial, const SphereParams& params) {
  ARTISAN_THROW_UNLESS(params.min_points >= 5, "fitSphere: min_points must be >= 5, got ",
                       params.min_points);
  ARTISAN_THROW_UNLESS(params.min_radius_m > 0 && params.max_radius_m > params.min_radius_m,
                       "fitSphere: need 0 < min_radius_m < max_radius_m, got ", params.min_radius_m,
                       ", ", params.max_radius_m);
  ARTISAN_THROW_UNLESS(
      params.huber_sigma > 0 && params.max_rms_sigma > 0 && params.max_iterations >= 1,
      "fitSphere: huber_sigma and max_rms_sigma must be > 0 and "
      "max_iterations >= 1");
  const std::size_t n = points.size();
  if (n < params.min_points) {
    return failFit("too few points: " + std::to_string(n) + " < " +
                   std::to_string(params.min_points));
  }
  for (const RayPoint& p : points) {
    ARTISAN_THROW_UNLESS(p.sigma_m > 0 && std::isfinite(p.sigma_m),
                         "fitSphere: sigma_m must be > 0, got ", p.sigma_m);
    if (!p.p_FS.allFinite()) return failFit("non-finite sensor origin");
    if (!p.p_FP.allFinite() || (p.p_FP - p.p_FS).norm() <= 0) {
      return failFit("non-finite point");
    }
  }
  if (!initial.center_F.allFinite() || !(initial.radius_m > 0) ||
      !std::isfinite(initial.radius_m)) {
    return failFit("invalid initial sphere");
  }
  std::vector<RayPoint> subsample;
  const std::vector<RayPoint>* fit_points = &points;
  if (params.max_refinement_points > 0 && n > params.max_refinement_points) {
    const std::size_t stride =
        (n + params.max_refinement_points - 1) / params.max_refinement_points;
    for (std::size_t i = 0; i < n; i += stride) subsample.push_back(points[i]);
    fit_points = &subsample;
  }
  // Huber threshold on the whitened residual.
  const double huber = params.huber_sigma;
  std::vector<double> sqrt_w(fit_points->size(), 1.0);
  SphereFunctor functor;
  functor.points = fit_points;
  functor.sqrt_w = &sqrt_w;
  Eigen::VectorXd x(4);
  x << initial.center_F, initial.radius_m;
  {
    Eigen::NumericalDiff<SphereFunctor> numeric(functor);
    for (int round = 0; round < 3; ++round) {
      Eigen::LevenbergMarquardt<Eigen::NumericalDiff<SphereFunctor>> lm(numeric);
      lm.parameters.maxfev = params.max_iterations * 5;
      lm.minimize(x);
      if (!x.allFinite()) return failFit("refinement diverged");
      for (std::size_t i = 0; i < fit_points->size(); ++i) {
        const RayPoint& p = (*fit_points)[i];
        const double res = std::abs(SphereFunctor::residual_m(x, p)) / p.sigma_m;
        sqrt_w[i] = res <= huber ? 1.0 : std::sqrt(huber / res);
      }
    }
  }
  x(3) = std::abs(x(3));
  // Final RMS, weights and covariance on all points.
  functor.points = &points;
  sqrt_w.assign(n, 1.0);
  double sum_sq = 0.0;
  double sum_sq_whitened = 0.0;
  double wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double res = SphereFunctor::residual_m(x, points[i]);
    sum_sq += res * res;
    const double a = std::abs(res) / points[i].sigma_m;
    sum_sq_whitened += a * a;
    sqrt_w[i] = a <= huber ? 1.0 : std::sqrt(huber / a);
    wsum += sqrt_w[i] * sqrt_w[i];
  }
  SphereFitResult out;
  out.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  const double rms_sigmas = std::sqrt(sum_sq_whitened / static_cast<double>(n));
  out.sphere.center_F = x.head<3>();
  out.sphere.radius_m = x(3);
  if (!std::isfinite(out.rms_m)) return failFit("refinement produced non-finite residuals");
  {
    Eigen::VectorXd f(static_cast<Eigen::Index>(n));
    functor(x, f);
    const auto fc = detail::fitCovariance<4>(functor, x, f, wsum);
    if (!fc) return failFit("degenerate geometry: singular information matrix");
    const Eigen::Matrix4d& cov = fc->covariance;
    out.sigma_position_m = std::sqrt(std::max(0.0, cov.topLeftCorner<3, 3>().trace()));
    out.sigma_radius_m = std::sqrt(std::max(0.0, cov(3, 3)));
  }
  const double r = out.sphere.radius_m;
  if (r < params.min_radius_m) {
    out.reason = "radius too small: " + format(r) + " m < " + format(params.min_radius_m) + " m";
    return out;
  }
  if (r > params.max_radius_m) {
    out.reason = "radius absurd: " + format(r) + " m > " + format(params.max_radius_m) + " m";
    return out;
  }
  // The points must lie on their sensors' side of the sphere (a concave bowl is not a ball):
  // on average nearer to their own sensor than the centre is.
  double behind_m = 0.0;
  for (const RayPoint& p : points) {
    behind_m += (p.p_FP - p.p_FS).norm() - (out.sphere.center_F - p.p_FS).norm();
  }
  if (behind_m > 0) {
    out.reason = "points lie behind the sphere's centre (concave)";
    return out;
  }
  if (rms_sigmas > params.max_rms_sigma) {
    out.reason = "sphere does not explain the points: rms " + format(out.rms_m) + " m (" +
                 format(rms_sigmas) + " sigma) > " + format(params.max_rms_sigma) + " sigma";
    return out;
  }
  out.ok = true;
  return out;
}

SphereFitResult fitSphere(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p_FS,
                          double sigma_m, const SpherePrimitive& initial,
                          const SphereParams& params) {
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "fitSphere: sigma_m must be > 0, got ", sigma_m);
  std::vector<RayPoint> rays;
  rays.reserve(points.size());
  for (const Eigen::Vector3d& p : points) rays.push_back({p, p_FS, sigma_m});
  return fitSphereAlongRays(rays, initial, params);
}

SphereDecision classifySphere(const std::vector<Eigen::Vector3d>& points,
                              const Eigen::Vector3d& p_FS, double sigma_m, double plane_rms_m,
                              double cmp_sigma_m, const ExtractionParams& params,
                              const std::vector<Eigen::Vector3d>* normals_F) {
  const SphereParams& sp = params.sphere;
  SphereDecision out;
  if (!sp.enabled || points.size() < sp.min_points) return out;
  // No sphere can beat a plane that already explains the points within the noise.
  const double cmp2 = std::max(cmp_sigma_m * cmp_sigma_m, 1e-18);
  if (static_cast<double>(points.size()) * (plane_rms_m * plane_rms_m - cmp2) / cmp2 < sp.min_gain)
    return out;
  const QuadricSphere qs = quadricSphere(points, sp);
  if (!qs.ok) return out;  // not an ellipsoid: not even a candidate
  out.candidate = true;
  SphereFitResult best;
  best.reason = "no sphere initial guess";
  best.rms_m = std::numeric_limits<double>::infinity();
  std::vector<SpherePrimitive> starts{qs.sphere};
  if (auto alg = algebraicSphere(points)) starts.push_back(*alg);
  for (const SpherePrimitive& start : starts) {
    if (!(start.radius_m < 5.0 * sp.max_radius_m)) continue;
    SphereFitResult r = fitSphere(points, p_FS, sigma_m, start, sp);
    if (r.reason.rfind("refinement", 0) == 0 || r.reason.rfind("degenerate", 0) == 0) continue;
    if (r.rms_m < best.rms_m) best = std::move(r);
  }
  if (!best.ok) {
    out.reason = best.reason;
    return out;
  }
  const auto gainOver = [&](double rival_rms_m) {
    const double ref2 = std::max(best.rms_m * best.rms_m, cmp_sigma_m * cmp_sigma_m);
    return static_cast<double>(points.size()) * (rival_rms_m * rival_rms_m - ref2) /
           std::max(ref2, 1e-18);
  };
  const double plane_gain = gainOver(plane_rms_m);
  if (plane_gain < sp.min_gain) {
    out.reason = "a plane explains the points as well: sphere rms " + format(best.rms_m) +
                 " m vs plane rms " + format(plane_rms_m) + " m (gain " + format(plane_gain) + ")";
    return out;
  }
  // The rival cylinder: fitCylinder with its acceptance tests relaxed (any arc, length, radius
  // and RMS), so that only how well it explains the points counts.
  const ExtractionParams relaxed = withCylinderAcceptanceOff(params, points.size());
  const CylinderFitResult cyl = fitCylinder(points, p_FS, sigma_m, relaxed, normals_F);
  if (cyl.ok) {
    const double cyl_gain = gainOver(cyl.rms_m);
    if (cyl_gain < sp.min_gain) {
      out.reason = "a cylinder explains the points as well: sphere rms " + format(best.rms_m) +
                   " m vs cylinder rms " + format(cyl.rms_m) + " m (gain " + format(cyl_gain) + ")";
      return out;
    }
  }
  out.ok = true;
  out.primitive.shape = best.sphere;
  out.primitive.fit_rms_m = best.rms_m;
  out.primitive.sigma_radius_m = best.sigma_radius_m;
  out.primitive.sigma_position_m = best.sigma_position_m;
  return out;
}

bool mergeSameSphere(std::vector<Primitive>& primitives, const Primitive& candidate,
                     const std::vector<std::vector<Eigen::Vector3d>>& region_points,
                     const Eigen::Vector3d& p_FS, double sigma_m, const SphereParams& params) {
  const auto* c = std::get_if<SpherePrimitive>(&candidate.shape);
  if (c == nullptr) return false;
  for (Primitive& p : primitives) {
    const auto* s = std::get_if<SpherePrimitive>(&p.shape);
    if (s == nullptr) continue;
    const double r = std::min(s->radius_m, c->radius_m);
    if ((s->center_F - c->center_F).norm() >= params.merge_fraction * r ||
        std::abs(s->radius_m - c->radius_m) >= params.merge_fraction * r) {
      continue;
    }
    std::vector<Eigen::Vector3d> both;
    for (const int region : {p.region, candidate.region}) {
      if (region >= 0 && static_cast<std::size_t>(region) < region_points.size()) {
        both.insert(both.end(), region_points[region].begin(), region_points[region].end());
      }
    }
    const SpherePrimitive start = p.point_count >= candidate.point_count ? *s : *c;
    const SphereFitResult fit = fitSphere(both, p_FS, sigma_m, start, params);
    if (fit.ok) {
      p.shape = fit.sphere;
      p.fit_rms_m = fit.rms_m;
      p.sigma_radius_m = fit.sigma_radius_m;
      p.sigma_position_m = fit.sigma_position_m;
      p.point_count += candidate.point_count;
    } else if (candidate.point_count > p.point_count) {
      const std::string id = p.id;
      p = candidate;
      p.id = id;
    }
    return true;
  }
  return false;
}

}  // namespace artisan::modeling
