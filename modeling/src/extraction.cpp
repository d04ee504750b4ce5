#include "artisan/modeling/extraction.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <unordered_map>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "artisan/common/convex_hull.h"
#include "artisan/common/error.h"
#include "artisan/modeling/mesh.h"
#include "small_util.h"
#include "trimmed_plane.h"

namespace artisan::modeling {

namespace {

using detail::format;

/// Any unit vector perpendicular to `a`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& a) { return detail::anyPerpendicular(a); }

struct CylinderModel {
  Eigen::Vector3d point;
  Eigen::Vector3d axis;
  double radius;
};

/// Parameters x = [alpha beta s t radius] about an initial axis a0 with basis e1, e2:
/// axis = normalize(a0 + alpha e1 + beta e2), point = c0 + s e1 + t e2.
struct CylinderParametrization {
  Eigen::Vector3d a0, e1, e2, c0;
  [[nodiscard]] CylinderModel model(const Eigen::VectorXd& x) const {
    return {c0 + x(2) * e1 + x(3) * e2, (a0 + x(0) * e1 + x(1) * e2).normalized(), x(4)};
  }
};

struct CylinderFunctor : detail::LmFunctor {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<double>* sqrt_weights = nullptr;
  Eigen::Vector3d origin;
  CylinderParametrization param;
  CylinderRefinement mode = CylinderRefinement::kAlongRay;

  [[nodiscard]] int inputs() const { return 5; }
  [[nodiscard]] int values() const { return static_cast<int>(points->size()); }

  [[nodiscard]] double residual(const CylinderModel& m, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - m.point;
    const Eigen::Vector3d d_perp = d - d.dot(m.axis) * m.axis;
    if (mode == CylinderRefinement::kOrthogonal) return d_perp.norm() - m.radius;
    const Eigen::Vector3d ray = p - origin;
    const double rho = ray.norm();
    const Eigen::Vector3d u = ray / rho;
    const Eigen::Vector3d u_perp = u - u.dot(m.axis) * m.axis;
    const Eigen::Vector3d w = origin - m.point;
    const Eigen::Vector3d w_perp = w - w.dot(m.axis) * m.axis;
    const double a = u_perp.squaredNorm();
    if (a < 1e-10) return d_perp.norm() - m.radius;  // ray along the axis
    const double b = 2.0 * w_perp.dot(u_perp);
    const double c = w_perp.squaredNorm() - m.radius * m.radius;
    const double disc = b * b - 4.0 * a * c;
    const double t_closest = -b / (2.0 * a);
    // Hit: rho - (t_closest - sqrt(disc) / 2a). A miss extends it symmetrically through the
    // tangent ray (same square-root sensitivity on both sides), so a model too thin to cover
    // the silhouette rays is penalised as much as one too wide; a softer miss penalty biases
    // the radius low.
    const double root = std::sqrt(std::abs(disc)) / (2.0 * a);
    return disc >= 0.0 ? rho - t_closest + root : rho - t_closest - root;
  }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const CylinderModel m = param.model(x);
    for (std::size_t i = 0; i < points->size(); ++i) {
      f(static_cast<Eigen::Index>(i)) = (*sqrt_weights)[i] * residual(m, (*points)[i]);
    }
    return 0;
  }
};

double visibleArc(const std::vector<Eigen::Vector3d>& points, const CylinderModel& m) {
  const Eigen::Vector3d e1 = perpendicular(m.axis);
  const Eigen::Vector3d e2 = m.axis.cross(e1);
  std::vector<double> angles;
  angles.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - m.point;
    angles.push_back(std::atan2(d.dot(e2), d.dot(e1)));
  }
  std::sort(angles.begin(), angles.end());
  double max_gap = angles.front() + 2 * std::numbers::pi - angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i) {
    max_gap = std::max(max_gap, angles[i] - angles[i - 1]);
  }
  return 2 * std::numbers::pi - max_gap;
}

struct CrossSectionSample {
  double angle;         ///< about the axis
  Eigen::Vector2d uv;   ///< in the cross-section, from the axis
  Eigen::Vector2d ray;  ///< the unit ray from the origin, across the axis (zero without one)
};

/// The points in the cross-section of `cyl`, ordered by angle about its axis from the largest
/// angular gap, so that the arc does not wrap; with `p_FS`, each with its ray's direction.
std::vector<CrossSectionSample> crossSectionByAngle(const std::vector<Eigen::Vector3d>& pts,
                                                    const CylinderPrimitive& cyl,
                                                    const Eigen::Vector3d* p_FS) {
  const Eigen::Vector3d d = cyl.axis_direction_F;
  const Eigen::Vector3d e1 = perpendicular(d);
  const Eigen::Vector3d e2 = d.cross(e1);
  std::vector<CrossSectionSample> samples;
  samples.reserve(pts.size());
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d q = p - cyl.axis_point_F;
    const Eigen::Vector2d uv(q.dot(e1), q.dot(e2));
    Eigen::Vector2d ray = Eigen::Vector2d::Zero();
    if (p_FS != nullptr) {
      const Eigen::Vector3d u = (p - *p_FS).normalized();
      ray = Eigen::Vector2d(u.dot(e1), u.dot(e2));
    }
    samples.push_back({std::atan2(uv.y(), uv.x()), uv, ray});
  }
  if (samples.empty()) return samples;
  std::sort(
      samples.begin(), samples.end(),
      [](const CrossSectionSample& a, const CrossSectionSample& b) { return a.angle < b.angle; });
  std::size_t start = 0;
  double widest = 2 * std::numbers::pi - (samples.back().angle - samples.front().angle);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double gap = samples[i].angle - samples[i - 1].angle;
    if (gap > widest) {
      widest = gap;
      start = i;
    }
  }
  std::rotate(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(start), samples.end());
  return samples;
}

/// RMS distance of the points, in the cross-section of `cyl` (the plane perpendicular to its
/// axis), from the best pair of lines meeting along the ordering by angle about the axis: the
/// cross-section of two planes meeting at a corner (a box's or an I-beam's edge), the rival of
/// the cylinder's arc. NaN with fewer than 10 points.
double cornerCrossSectionRms(const std::vector<Eigen::Vector3d>& pts,
                             const CylinderPrimitive& cyl) {
  constexpr std::size_t kMinSide = 5;
  if (pts.size() < 2 * kMinSide) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<CrossSectionSample> samples = crossSectionByAngle(pts, cyl, nullptr);
  // Prefix moments of the 2-D points: the line fit's residual of any run is the smaller
  // eigenvalue of its scatter matrix.
  const std::size_t n = samples.size();
  const Eigen::Vector2d centre = samples[n / 2].uv;  // conditioning
  std::vector<Eigen::Matrix<double, 6, 1>> prefix(n + 1, Eigen::Matrix<double, 6, 1>::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = samples[i].uv - centre;
    Eigen::Matrix<double, 6, 1> m;
    m << 1.0, p.x(), p.y(), p.x() * p.x(), p.x() * p.y(), p.y() * p.y();
    prefix[i + 1] = prefix[i] + m;
  }
  const auto lineSse = [&](std::size_t lo, std::size_t hi) {
    const Eigen::Matrix<double, 6, 1> m = prefix[hi] - prefix[lo];
    const double w = m[0];
    const double mx = m[1] / w, my = m[2] / w;
    const double sxx = m[3] - w * mx * mx, sxy = m[4] - w * mx * my, syy = m[5] - w * my * my;
    const double half_trace = 0.5 * (sxx + syy);
    const double det = sxx * syy - sxy * sxy;
    return std::max(0.0, half_trace - std::sqrt(std::max(0.0, half_trace * half_trace - det)));
  };
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = kMinSide; k + kMinSide <= n; ++k)
    best = std::min(best, lineSse(0, k) + lineSse(k, n));
  return std::sqrt(best / static_cast<double>(n));
}

/// The corner rival of cornerCrossSectionRms measured along the rays from p_FS: the two
/// planes parallel to the cylinder's axis, split where the points ordered by angle about the
/// axis change face, each fitted along the rays (reweighted by 1 / cos^2 of the incidence, as
/// planeRmsAlongRays). Returns the RMS of the residuals along the rays; NaN with fewer than 10
/// points.
double cornerRmsAlongRays(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& p_FS,
                          const CylinderPrimitive& cyl) {
  constexpr std::size_t kMinSide = 5;
  constexpr double kMinCos = 0.1;  // as planeRmsAlongRays: a grazing ray's range says little
  const std::size_t n = pts.size();
  if (n < 2 * kMinSide) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<CrossSectionSample> s = crossSectionByAngle(pts, cyl, &p_FS);
  // A plane parallel to the axis is a line in the cross-section; a point's residual along its
  // ray is its distance to the line over the cosine between the line's normal and the ray.
  std::vector<double> w(n);
  const auto lineSse = [&](std::size_t lo, std::size_t hi) {
    std::fill(w.begin() + static_cast<std::ptrdiff_t>(lo),
              w.begin() + static_cast<std::ptrdiff_t>(hi), 1.0);
    double sse = 0.0;
    for (int round = 0; round < 4; ++round) {
      double sw = 0.0;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t i = lo; i < hi; ++i) {
        sw += w[i];
        mean += w[i] * s[i].uv;
      }
      mean /= sw;
      Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
      for (std::size_t i = lo; i < hi; ++i) {
        const Eigen::Vector2d x = s[i].uv - mean;
        scatter.noalias() += w[i] * x * x.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig;
      eig.computeDirect(scatter);
      const Eigen::Vector2d normal = eig.eigenvectors().col(0);
      sse = 0.0;
      for (std::size_t i = lo; i < hi; ++i) {
        const double c = std::max(kMinCos, std::abs(normal.dot(s[i].ray)));
        const double r = normal.dot(s[i].uv - mean) / c;
        sse += r * r;
        w[i] = 1.0 / (c * c);
      }
    }
    return sse;
  };
  // The split: a coarse search over about 40 positions, then every position about the best.
  const std::size_t step = std::max<std::size_t>(1, n / 40);
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_k = kMinSide;
  for (std::size_t k = kMinSide; k + kMinSide <= n; k += step) {
    const double e = lineSse(0, k) + lineSse(k, n);
    if (e < best) {
      best = e;
      best_k = k;
    }
  }
  const std::size_t lo_k = best_k > kMinSide + step ? best_k - step : kMinSide;
  for (std::size_t k = lo_k; k <= best_k + step && k + kMinSide <= n; ++k) {
    best = std::min(best, lineSse(0, k) + lineSse(k, n));
  }
  return std::sqrt(best / static_cast<double>(n));
}

/// RMS of |distance to the axis| - radius: the cylinder's residual in the same (orthogonal,
/// cross-section) terms as cornerCrossSectionRms.
double cylinderCrossSectionRms(const std::vector<Eigen::Vector3d>& pts,
                               const CylinderPrimitive& cyl) {
  double ss = 0.0;
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d q = p - cyl.axis_point_F;
    const double rho = (q - q.dot(cyl.axis_direction_F) * cyl.axis_direction_F).norm();
    ss += (rho - cyl.radius_m) * (rho - cyl.radius_m);
  }
  return std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, pts.size())));
}

/// The RMS along the rays from p_FS of the plane fitted along them (the maximum-likelihood
/// plane for range noise): orthogonal least squares, then reweighted by 1 / cos^2 of each
/// ray's incidence (a point's residual along its ray is its distance / cos), three times.
double planeRmsAlongRays(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& p_FS) {
  if (pts.size() < 3) return 0.0;
  const Eigen::Vector3d first = pts.front();
  std::vector<Eigen::Vector3d> ray(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ray[i] = (pts[i] - p_FS).normalized();
  std::vector<double> w(pts.size(), 1.0);
  // cos of the incidence floored at 0.1 (84 deg): a grazing ray's range says little.
  constexpr double kMinCos = 0.1;
  double rms = 0.0;
  for (int round = 0; round < 4; ++round) {
    PlaneMoments pm;
    for (std::size_t i = 0; i < pts.size(); ++i) pm.add(pts[i] - first, w[i]);
    const PlaneFit fit = pm.fit();
    const Eigen::Vector3d mean = pm.s / pm.w + first;
    double sum = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double c = std::max(kMinCos, std::abs(fit.normal_F.dot(ray[i])));
      const double d = fit.normal_F.dot(pts[i] - mean) / c;
      sum += d * d;
      w[i] = 1.0 / (c * c);
    }
    rms = std::sqrt(sum / static_cast<double>(pts.size()));
  }
  return std::isfinite(rms) ? rms : 0.0;
}

CylinderFitResult reject(std::string reason) {
  CylinderFitResult r;
  r.reason = std::move(reason);
  return r;
}

}  // namespace

namespace {

/// Circle through the points projected on the plane perpendicular to `axis` (Kasa's algebraic
/// fit), as the initial guess of the refinement.
std::optional<CylinderModel> circleInit(const std::vector<Eigen::Vector3d>& points,
                                        const Eigen::Vector3d& centroid,
                                        const Eigen::Vector3d& axis) {
  const Eigen::Vector3d e1 = perpendicular(axis);
  const Eigen::Vector3d e2 = axis.cross(e1);
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - centroid;
    const double u = d.dot(e1);
    const double v = d.dot(e2);
    const Eigen::Vector3d row(2 * u, 2 * v, 1.0);
    ata.noalias() += row * row.transpose();
    atb += row * (u * u + v * v);
  }
  const Eigen::Vector3d x = ata.ldlt().solve(atb);
  const double r2 = x(2) + x(0) * x(0) + x(1) * x(1);
  if (!x.allFinite() || !(r2 > 0)) return std::nullopt;
  return CylinderModel{centroid + x(0) * e1 + x(1) * e2, axis, std::sqrt(r2)};
}

struct Refined {
  Eigen::VectorXd x;
  CylinderFunctor functor;
  std::vector<double> sqrt_w;
  double rms = std::numeric_limits<double>::infinity();
};

Refined refine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p_FS,
               const CylinderModel& init, const ExtractionParams& params) {
  Refined out;
  const std::size_t n = points.size();
  out.sqrt_w.assign(n, 1.0);
  out.functor.points = &points;
  out.functor.origin = p_FS;
  out.functor.mode = params.refinement == CylinderRefinement::kNone ? CylinderRefinement::kAlongRay
                                                                    : params.refinement;
  out.functor.param.a0 = init.axis;
  out.functor.param.e1 = perpendicular(init.axis);
  out.functor.param.e2 = init.axis.cross(out.functor.param.e1);
  out.functor.param.c0 = init.point;
  out.x = Eigen::VectorXd::Zero(5);
  out.x(4) = init.radius;
  return out;
}

void runRefinement(Refined& r, double sigma_m, const ExtractionParams& params) {
  const std::size_t n = r.functor.points->size();
  r.functor.sqrt_weights = &r.sqrt_w;
  const double huber = params.huber_sigma * std::max(sigma_m, 1e-6);
  if (params.refinement != CylinderRefinement::kNone) {
    Eigen::NumericalDiff<CylinderFunctor> numeric(r.functor);
    for (int round = 0; round < 3; ++round) {
      Eigen::LevenbergMarquardt<Eigen::NumericalDiff<CylinderFunctor>> lm(numeric);
      lm.parameters.maxfev = params.max_iterations * 6;
      lm.minimize(r.x);
      if (!r.x.allFinite()) return;
      const CylinderModel m = r.functor.param.model(r.x);
      for (std::size_t i = 0; i < n; ++i) {
        const double res = std::abs(r.functor.residual(m, (*r.functor.points)[i]));
        r.sqrt_w[i] = res <= huber ? 1.0 : std::sqrt(huber / res);
      }
    }
  }
  const CylinderModel m = r.functor.param.model(r.x);
  double sum_sq = 0;
  for (const auto& p : *r.functor.points) {
    const double res = r.functor.residual(m, p);
    sum_sq += res * res;
  }
  r.rms = std::sqrt(sum_sq / static_cast<double>(n));
  if (!std::isfinite(r.rms)) r.rms = std::numeric_limits<double>::infinity();
}

/// Huber weights and RMS of the current model on the functor's points (all of them).
void evaluateAll(Refined& r, double sigma_m, const ExtractionParams& params) {
  const std::size_t n = r.functor.points->size();
  const double huber = params.huber_sigma * std::max(sigma_m, 1e-6);
  const CylinderModel m = r.functor.param.model(r.x);
  r.sqrt_w.assign(n, 1.0);
  double sum_sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double res = r.functor.residual(m, (*r.functor.points)[i]);
    sum_sq += res * res;
    const double a = std::abs(res);
    r.sqrt_w[i] = a <= huber ? 1.0 : std::sqrt(huber / a);
  }
  r.functor.sqrt_weights = &r.sqrt_w;
  r.rms = std::sqrt(sum_sq / static_cast<double>(n));
  if (!std::isfinite(r.rms)) r.rms = std::numeric_limits<double>::infinity();
}

}  // namespace

QuadricCylinder quadricCylinder(const std::vector<Eigen::Vector3d>& points_F,
                                const ExtractionParams& params) {
  QuadricCylinder out;
  const auto& points = points_F;
  const std::size_t n = points.size();
  if (n < 9) {
    out.reason = "too few points for a quadric";
    return out;
  }
  const QuadricFit quadric = fitQuadric(points, params.normalization);
  if (!quadric.ok) {
    out.reason = "quadric fit failed";
    return out;
  }
  const auto& q = quadric.coefficients_F;
  const Eigen::Matrix3d a = quadricMatrix(q);
  const Eigen::Vector3d b = quadricLinear(q);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) {
    return std::abs(eig.eigenvalues()(i)) < std::abs(eig.eigenvalues()(j));
  });
  const double l_axis = eig.eigenvalues()(order[0]);
  double l1 = eig.eigenvalues()(order[1]);
  double l2 = eig.eigenvalues()(order[2]);
  const Eigen::Vector3d quadric_axis = eig.eigenvectors().col(order[0]).normalized();

  // The paper's estimate: the quadric's own cylinder, when its eigen-structure is one.
  if (!(std::abs(l2) > 0.0)) {
    out.reason = "quadric has no quadratic part (a plane)";
  } else if (l1 * l2 <= 0.0) {
    out.reason = "quadric not cylindrical: cross-section eigenvalues of opposite sign (" +
                 format(l1) + ", " + format(l2) + ")";
  } else if (std::abs(l_axis) / std::abs(l2) > params.max_axis_eigen_ratio) {
    out.reason = "quadric not cylindrical: axis eigenvalue ratio " +
                 format(std::abs(l_axis) / std::abs(l2)) + " > " +
                 format(params.max_axis_eigen_ratio);
  } else if (std::abs(l1) / std::abs(l2) < params.min_cross_section_ratio) {
    out.reason = "quadric not cylindrical: cross-section eigenvalue ratio " +
                 format(std::abs(l1) / std::abs(l2)) + " < " +
                 format(params.min_cross_section_ratio);
  } else {
    const double sign = l2 > 0 ? 1.0 : -1.0;
    l1 *= sign;
    l2 *= sign;
    const Eigen::Vector3d v1 = eig.eigenvectors().col(order[1]);
    const Eigen::Vector3d v2 = eig.eigenvectors().col(order[2]);
    const Eigen::Vector3d bs = sign * b;
    const Eigen::Vector3d x0 = -0.5 * (v1.dot(bs) / l1 * v1 + v2.dot(bs) / l2 * v2);
    const double r2 = -sign * evaluateQuadric(q, x0) / (0.5 * (l1 + l2));
    if (r2 > 0.0 && std::isfinite(r2)) {
      out.radius_m = std::sqrt(r2);
    } else {
      out.reason = "quadric is an imaginary cylinder";
    }
  }

  out.axis_F = quadric_axis;
  out.quadric = quadric;
  return out;
}

namespace {

/// The refinement's axis candidates: the quadric's (smallest |eigenvalue|) and, when normals
/// are given, the direction most perpendicular to all surface normals (smallest eigenvector of
/// sum n n').
std::vector<Eigen::Vector3d> axisCandidates(const QuadricCylinder& qc,
                                            const std::vector<Eigen::Vector3d>* normals_F) {
  std::vector<Eigen::Vector3d> axes{qc.axis_F};
  if (normals_F != nullptr) {
    Eigen::Matrix3d nn = Eigen::Matrix3d::Zero();
    for (const auto& nv : *normals_F) {
      if (nv.allFinite()) nn.noalias() += nv * nv.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ne;
    ne.computeDirect(nn);
    axes.push_back(ne.eigenvectors().col(0).normalized());
  }
  return axes;
}

/// An even subsample of at most params.max_refinement_points of `points` (0: all), in
/// `storage`; returns the points the iterations run on.
const std::vector<Eigen::Vector3d>* refinementPoints(const std::vector<Eigen::Vector3d>& points,
                                                     const ExtractionParams& params,
                                                     std::vector<Eigen::Vector3d>& storage) {
  const std::size_t n = points.size();
  if (params.max_refinement_points == 0 || n <= params.max_refinement_points) return &points;
  const std::size_t stride = (n + params.max_refinement_points - 1) / params.max_refinement_points;
  for (std::size_t i = 0; i < n; i += stride) storage.push_back(points[i]);
  return &storage;
}

/// The covariance, extent and acceptance tests of the refined cylinder `best` on `points`
/// (its functor's points). With `trimmed`, the points of weight 0 in best.sqrt_w are left out
/// of the extent and the arc (their rows of the Jacobian are zero; best.rms is the inliers').
CylinderFitResult judgeFit(Refined& best, const std::vector<Eigen::Vector3d>& points,
                           double sigma_m, const ExtractionParams& params, CylinderFitResult out,
                           bool trimmed) {
  const std::size_t n = points.size();
  const Eigen::VectorXd& x = best.x;
  CylinderModel model = best.functor.param.model(x);
  if (model.radius < 0) model.radius = -model.radius;
  out.rms_m = best.rms;
  const auto counts = [&](std::size_t i) { return !trimmed || best.sqrt_w[i] > 0.0; };

  // Covariance of the (weighted) fit: s^2 (J'J)^-1 at the optimum.
  {
    Eigen::VectorXd f(static_cast<Eigen::Index>(n));
    best.functor(x, f);
    double wsum = 0;
    for (double s : best.sqrt_w) wsum += s * s;
    Eigen::NumericalDiff<CylinderFunctor> numeric(best.functor);
    Eigen::MatrixXd jac(static_cast<Eigen::Index>(n), 5);
    numeric.df(x, jac);
    const double dof = std::max(1.0, wsum - 5.0);
    const double s2 = f.squaredNorm() / dof;
    const Eigen::Matrix<double, 5, 5> jtj = jac.transpose() * jac;
    Eigen::FullPivLU<Eigen::Matrix<double, 5, 5>> lu(jtj);
    if (lu.isInvertible()) {
      const Eigen::Matrix<double, 5, 5> cov = s2 * lu.inverse();
      out.sigma_axis_rad = std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1)));
      out.sigma_position_m = std::sqrt(std::max(0.0, cov(2, 2) + cov(3, 3)));
      out.sigma_radius_m = std::sqrt(std::max(0.0, cov(4, 4)));
    } else {
      out.sigma_axis_rad = out.sigma_position_m = out.sigma_radius_m =
          std::numeric_limits<double>::quiet_NaN();
    }
  }
  std::vector<Eigen::Vector3d> kept;
  if (trimmed) {
    for (std::size_t i = 0; i < n; ++i) {
      if (counts(i)) kept.push_back(points[i]);
    }
  }
  const std::vector<Eigen::Vector3d>& on = trimmed ? kept : points;
  if (on.empty()) return reject("no point within the trimming gate");
  out.arc_rad = visibleArc(on, model);
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const auto& p : on) {
    const double t = (p - model.point).dot(model.axis);
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  // Report the axis point at the middle of the extent.
  model.point += 0.5 * (t0 + t1) * model.axis;
  const double half = 0.5 * (t1 - t0);
  out.cylinder.axis_point_F = model.point;
  out.cylinder.axis_direction_F = model.axis;
  out.cylinder.radius_m = model.radius;
  out.cylinder.extent_min_m = -half;
  out.cylinder.extent_max_m = half;

  if (!std::isfinite(model.radius) || !model.point.allFinite() || !model.axis.allFinite()) {
    return reject("refinement produced non-finite parameters");
  }
  if (model.radius < params.min_radius_m) {
    return reject("radius too small: " + format(model.radius) + " m < " +
                  format(params.min_radius_m) + " m");
  }
  if (model.radius > params.max_radius_m) {
    return reject("radius absurd: " + format(model.radius) + " m > " + format(params.max_radius_m) +
                  " m");
  }
  if (out.arc_rad < params.min_arc_rad) {
    return reject("arc too short: " + format(out.arc_rad) + " rad < " + format(params.min_arc_rad) +
                  " rad");
  }
  if (2 * half < params.min_length_over_radius * model.radius) {
    return reject("too short along the axis: " + format(2 * half) + " m for radius " +
                  format(model.radius) + " m");
  }
  if (out.rms_m > params.max_cylinder_rms_sigma * sigma_m) {
    return reject("cylinder does not explain the points: rms " + format(out.rms_m) + " m > " +
                  format(params.max_cylinder_rms_sigma) + " sigma (" + format(sigma_m) + " m)");
  }
  if (std::isfinite(out.sigma_radius_m) &&
      out.sigma_radius_m > params.max_radius_sigma_ratio * model.radius) {
    return reject("radius not determined by the points: sigma " + format(out.sigma_radius_m) +
                  " m for radius " + format(model.radius) + " m (over " +
                  format(params.max_radius_sigma_ratio) + " of it)");
  }
  if (trimmed) {
    out.inlier.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.inlier[i] = counts(i) ? 1 : 0;
    // ExtractionParams::trimmed_end_zone_fraction: strays mostly past an end mean the region
    // runs on into what the pipe turns into, not that something crosses it.
    if (params.trimmed_end_zone_fraction > 0.0) {
      std::vector<double> along;
      along.reserve(on.size());
      for (const auto& p : on) along.push_back((p - model.point).dot(model.axis));
      std::sort(along.begin(), along.end());
      const auto at = [&](double q) {
        return along[static_cast<std::size_t>(q * static_cast<double>(along.size() - 1))];
      };
      const double t_lo = at(params.trimmed_end_zone_fraction);
      const double t_hi = at(1.0 - params.trimmed_end_zone_fraction);
      std::size_t strays = 0;
      std::size_t at_ends = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (counts(i)) continue;
        ++strays;
        const double t = (points[i] - model.point).dot(model.axis);
        at_ends += t < t_lo || t > t_hi ? 1 : 0;
      }
      if (2 * at_ends > strays && at_ends >= params.trimmed_end_min_strays) {
        return reject("the stray points continue past an end of the pipe (" +
                      std::to_string(at_ends) + " of " + std::to_string(strays) +
                      " beyond the outer " + format(params.trimmed_end_zone_fraction) +
                      " of its inliers): it turns or ends there");
      }
    }
  }
  out.ok = true;
  return out;
}

/// The circle in the cross-section perpendicular to `axis` of least trimmed loss (sum of
/// min(d^2, (2 sigma)^2), d the distance to the circle) among circles through three of the
/// points (fixed-seed samples) that are convex towards the sensor at p_FS, with radii within
/// the extraction's bounds: a start that a minority of stray points does not move, unlike
/// circleInit's least squares. Scored on an even subsample of at most 400 points.
std::optional<CylinderModel> consensusCircle(const std::vector<Eigen::Vector3d>& points,
                                             const Eigen::Vector3d& centroid,
                                             const Eigen::Vector3d& axis,
                                             const Eigen::Vector3d& p_FS, double sigma_m,
                                             const ExtractionParams& params) {
  const Eigen::Vector3d e1 = perpendicular(axis);
  const Eigen::Vector3d e2 = axis.cross(e1);
  std::vector<Eigen::Vector2d> uv;
  const std::size_t stride = (points.size() + 399) / 400;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const Eigen::Vector3d d = points[i] - centroid;
    uv.emplace_back(d.dot(e1), d.dot(e2));
  }
  if (uv.size() < 3) return std::nullopt;
  // Away from the sensor, across the axis: a pipe's centre lies behind its visible arc.
  const Eigen::Vector3d away = centroid - p_FS;
  const Eigen::Vector2d away_uv(away.dot(e1), away.dot(e2));
  std::mt19937 rng(20261225U);
  std::uniform_int_distribution<std::size_t> pick(0, uv.size() - 1);
  const double band2 = 4.0 * sigma_m * sigma_m;
  double best_loss = std::numeric_limits<double>::infinity();
  std::optional<CylinderModel> best;
  for (int sample = 0; sample < params.trimmed_samples; ++sample) {
    const std::size_t i = pick(rng);
    const std::size_t j = pick(rng);
    const std::size_t k = pick(rng);
    if (i == j || j == k || i == k) continue;
    // Circumcentre of the three points, relative to the first.
    const Eigen::Vector2d a = uv[j] - uv[i];
    const Eigen::Vector2d b = uv[k] - uv[i];
    const double d = 2.0 * (a.x() * b.y() - a.y() * b.x());
    if (!(std::abs(d) > 1e-12)) continue;
    const Eigen::Vector2d c(b.y() * a.squaredNorm() - a.y() * b.squaredNorm(),
                            a.x() * b.squaredNorm() - b.x() * a.squaredNorm());
    const Eigen::Vector2d centre = uv[i] + c / d;
    const double r = (c / d).norm();
    if (!(r >= params.min_radius_m && r <= params.max_radius_m)) continue;
    if (centre.dot(away_uv) <= 0.0) continue;
    double loss = 0.0;
    for (const Eigen::Vector2d& q : uv) {
      const double e = (q - centre).norm() - r;
      loss += std::min(e * e, band2);
      if (loss >= best_loss) break;
    }
    if (loss < best_loss) {
      best_loss = loss;
      best = CylinderModel{centroid + centre.x() * e1 + centre.y() * e2, axis, r};
    }
  }
  return best;
}

/// circleInit refitted three times on the points nearest its circle (the `keep` fraction).
std::optional<CylinderModel> trimmedCircleInit(const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& centroid,
                                               const Eigen::Vector3d& axis, double keep) {
  auto model = circleInit(points, centroid, axis);
  std::vector<Eigen::Vector3d> kept;
  std::vector<double> d(points.size());
  for (int round = 0; round < 3 && model; ++round) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d v = points[i] - model->point;
      d[i] = std::abs((v - v.dot(axis) * axis).norm() - model->radius);
    }
    std::vector<double> sorted = d;
    const auto h = static_cast<std::size_t>(std::ceil(keep * static_cast<double>(d.size())));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(h - 1),
                     sorted.end());
    const double cut = sorted[h - 1];
    kept.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (d[i] <= cut) kept.push_back(points[i]);
    }
    if (kept.size() < 3) return std::nullopt;
    model = circleInit(kept, centroid, axis);
  }
  return model;
}

/// |residual| of the current model at each of the functor's points (infinity where not
/// finite).
std::vector<double> absResiduals(const Refined& r) {
  const CylinderModel m = r.functor.param.model(r.x);
  std::vector<double> res(r.functor.points->size());
  for (std::size_t i = 0; i < res.size(); ++i) {
    res[i] = std::abs(r.functor.residual(m, (*r.functor.points)[i]));
    if (!std::isfinite(res[i])) res[i] = std::numeric_limits<double>::infinity();
  }
  return res;
}

/// Huber weights (threshold params.huber_sigma sigma) for the points whose |residual| `res` is
/// within `cut`, the first `max_kept` of them in point order, and 0 for the others; r.rms is
/// the kept points' RMS (infinity with none).
void weightWithin(Refined& r, const std::vector<double>& res, double cut, std::size_t max_kept,
                  double sigma_m, const ExtractionParams& params) {
  const std::size_t n = res.size();
  r.sqrt_w.resize(n);
  r.functor.sqrt_weights = &r.sqrt_w;
  const double huber = params.huber_sigma * std::max(sigma_m, 1e-6);
  double sum_sq = 0.0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(res[i] <= cut) || kept == max_kept) {
      r.sqrt_w[i] = 0.0;
      continue;
    }
    r.sqrt_w[i] = res[i] <= huber ? 1.0 : std::sqrt(huber / res[i]);
    sum_sq += res[i] * res[i];
    ++kept;
  }
  r.rms = kept > 0 ? std::sqrt(sum_sq / static_cast<double>(kept))
                   : std::numeric_limits<double>::infinity();
}

/// Least trimmed squares (Rousseeuw 1984) weights for the current model: the h points of
/// smallest |residual| (h = params.min_trimmed_inlier_fraction of them) Huber-weighted, the
/// others at 0. Returns the LTS objective, the mean of those h squared residuals.
double ltsWeights(Refined& r, double sigma_m, const ExtractionParams& params) {
  const std::vector<double> res = absResiduals(r);
  const std::size_t n = res.size();
  const auto h = std::clamp<std::size_t>(
      static_cast<std::size_t>(
          std::ceil(params.min_trimmed_inlier_fraction * static_cast<double>(n))),
      1, n);
  std::vector<double> sorted = res;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(h - 1),
                   sorted.end());
  weightWithin(r, res, sorted[h - 1], h, sigma_m, params);
  return r.rms * r.rms;
}

/// The gate's weights for the current model: the points within params.trim_sigma sigma
/// Huber-weighted, the others at 0; r.rms the inliers' RMS.
void gateWeights(Refined& r, double sigma_m, const ExtractionParams& params) {
  const std::vector<double> res = absResiduals(r);
  weightWithin(r, res, params.trim_sigma * std::max(sigma_m, 1e-6), res.size(), sigma_m, params);
}

/// Rounds of Levenberg-Marquardt, each on the weights `reweight` sets for the model it starts
/// from (set before the first round, so stray points never pull the fit).
template <typename Reweight>
bool reweightedRounds(Refined& r, int rounds, const ExtractionParams& params,
                      const Reweight& reweight) {
  reweight();
  Eigen::NumericalDiff<CylinderFunctor> numeric(r.functor);
  for (int round = 0; round < rounds; ++round) {
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<CylinderFunctor>> lm(numeric);
    lm.parameters.maxfev = params.max_iterations * 6;
    lm.minimize(r.x);
    if (!r.x.allFinite()) return false;
    reweight();
  }
  return true;
}

/// What both cylinder fits start from: the points' centroid and the general quadric (its
/// cylinder is the paper's estimate, its axis a candidate). `reason` says why there is no fit
/// (too few points, the quadric failed); empty otherwise.
struct FitStart {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  QuadricCylinder qc;
  std::string reason;
};
FitStart startFit(const std::vector<Eigen::Vector3d>& points, const ExtractionParams& params) {
  FitStart out;
  const std::size_t n = points.size();
  if (n < std::max<std::size_t>(params.min_cylinder_points, 9)) {
    out.reason =
        "too few points: " + std::to_string(n) + " < " + std::to_string(params.min_cylinder_points);
    return out;
  }
  for (const auto& p : points) out.centroid += p;
  out.centroid /= static_cast<double>(n);
  out.qc = quadricCylinder(points, params);
  if (!out.qc.quadric.ok) out.reason = out.qc.reason;
  return out;
}

}  // namespace

CylinderFitResult fitCylinder(const std::vector<Eigen::Vector3d>& points,
                              const Eigen::Vector3d& p_FS, double sigma_m,
                              const ExtractionParams& params,
                              const std::vector<Eigen::Vector3d>* normals_F) {
  const FitStart start = startFit(points, params);
  if (!start.reason.empty()) return reject(start.reason);
  const Eigen::Vector3d& centroid = start.centroid;
  const QuadricCylinder& qc = start.qc;
  CylinderFitResult out;
  out.cylinder.radius_quadric_m = qc.radius_m;
  const std::string& quadric_reason = qc.reason;
  // Large regions (a 640 x 480 camera's mug has thousands of points): the iterations run on
  // an even subsample, the final weights, RMS and covariance on all points.
  std::vector<Eigen::Vector3d> subsample;
  const std::vector<Eigen::Vector3d>* fit_points = refinementPoints(points, params, subsample);
  Refined best;
  for (const Eigen::Vector3d& axis : axisCandidates(qc, normals_F)) {
    const auto init = circleInit(*fit_points, centroid, axis);
    if (!init || init->radius > 5.0 * params.max_radius_m) continue;
    Refined r = refine(*fit_points, p_FS, *init, params);
    runRefinement(r, sigma_m, params);
    if (r.rms < best.rms) best = std::move(r);
  }
  if (!std::isfinite(best.rms)) {
    return reject(quadric_reason.empty() ? std::string("no cylinder initial guess")
                                         : quadric_reason);
  }
  best.functor.points = &points;
  if (fit_points != &points) {
    evaluateAll(best, sigma_m, params);
  } else {
    best.functor.sqrt_weights = &best.sqrt_w;
  }
  return judgeFit(best, points, sigma_m, params, std::move(out), false);
}

CylinderFitResult fitCylinderTrimmed(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Vector3d& p_FS, double sigma_m,
                                     const ExtractionParams& params,
                                     const std::vector<Eigen::Vector3d>* normals_F) {
  ARTISAN_THROW_UNLESS(
      params.trim_sigma > params.huber_sigma && params.trimmed_samples >= 1 &&
          params.min_trimmed_inlier_fraction > 0 && params.min_trimmed_inlier_fraction <= 1 &&
          params.max_trimmed_rms_sigma > 0 && params.trimmed_end_zone_fraction >= 0 &&
          params.trimmed_end_zone_fraction < 0.5 && params.trimmed_end_min_strays >= 1,
      "trimmed cylinder fit: need trim_sigma > huber_sigma, trimmed_samples >= 1, "
      "0 < min_trimmed_inlier_fraction <= 1, max_trimmed_rms_sigma > 0, "
      "0 <= trimmed_end_zone_fraction < 0.5 and trimmed_end_min_strays >= 1, got ",
      params.trim_sigma, " (huber ", params.huber_sigma, "), ", params.trimmed_samples, ", ",
      params.min_trimmed_inlier_fraction, ", ", params.max_trimmed_rms_sigma, ", ",
      params.trimmed_end_zone_fraction, ", ", params.trimmed_end_min_strays);
  const std::size_t n = points.size();
  const FitStart start = startFit(points, params);
  if (!start.reason.empty()) return reject(start.reason);
  const Eigen::Vector3d& centroid = start.centroid;
  const QuadricCylinder& qc = start.qc;
  CylinderFitResult out;
  out.cylinder.radius_quadric_m = qc.radius_m;
  std::vector<Eigen::Vector3d> subsample;
  const std::vector<Eigen::Vector3d>* fit_points = refinementPoints(points, params, subsample);
  Refined best;
  double best_loss = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& axis : axisCandidates(qc, normals_F)) {
    for (const auto& init :
         {circleInit(*fit_points, centroid, axis),
          trimmedCircleInit(*fit_points, centroid, axis, params.min_trimmed_inlier_fraction),
          consensusCircle(*fit_points, centroid, axis, p_FS, sigma_m, params)}) {
      if (!init || init->radius > 5.0 * params.max_radius_m) continue;
      Refined r = refine(*fit_points, p_FS, *init, params);
      double loss = std::numeric_limits<double>::infinity();
      if (!reweightedRounds(r, 4, params, [&] { loss = ltsWeights(r, sigma_m, params); })) continue;
      if (loss < best_loss) {
        best_loss = loss;
        best = std::move(r);
      }
    }
  }
  if (!std::isfinite(best_loss)) return reject("no trimmed cylinder initial guess");
  // The gate's inliers of the least-trimmed-squares model, refitted on all points.
  best.functor.points = &points;
  if (!reweightedRounds(best, 1, params, [&] { gateWeights(best, sigma_m, params); })) {
    return reject("trimmed refinement produced non-finite parameters");
  }
  std::size_t kept = 0;
  for (double s : best.sqrt_w) kept += s > 0.0;
  const double fraction = static_cast<double>(kept) / static_cast<double>(n);
  if (fraction < params.min_trimmed_inlier_fraction || kept < params.min_cylinder_points) {
    return reject("trimmed cylinder explains too few points: " + std::to_string(kept) + " of " +
                  std::to_string(n) + " (fraction " + format(fraction) + ", need " +
                  format(params.min_trimmed_inlier_fraction) + " and " +
                  std::to_string(params.min_cylinder_points) + ")");
  }
  if (best.rms > params.max_trimmed_rms_sigma * sigma_m) {
    return reject("trimmed cylinder does not explain its inliers: rms " + format(best.rms) +
                  " m > " + format(params.max_trimmed_rms_sigma) + " sigma (" + format(sigma_m) +
                  " m)");
  }
  return judgeFit(best, points, sigma_m, params, std::move(out), true);
}

namespace {

/// Whether `reason` is one of fitCylinder's own rejections (of the fit's radius, RMS, radius
/// sigma, arc or length), which stray points in a region can cause; the rivals' rejections
/// and those before any fit are not.
bool isOwnFitRejection(const std::string& reason) {
  for (const char* prefix :
       {"radius absurd", "radius too small", "cylinder does not explain", "radius not determined",
        "arc too short", "too short along the axis"}) {
    if (reason.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

}  // namespace

ExtractionParams withCylinderAcceptanceOff(ExtractionParams params, std::size_t n_points) {
  params.min_cylinder_points = std::min(params.min_cylinder_points, n_points);
  params.min_arc_rad = 0.0;
  params.min_length_over_radius = 0.0;
  params.max_cylinder_rms_sigma = std::numeric_limits<double>::max();
  params.max_radius_sigma_ratio = std::numeric_limits<double>::infinity();
  params.min_radius_m = 1e-6;
  params.max_radius_m = 1e3;
  return params;
}

namespace {

/// The plane `pl` (its points `plane_pts`) is a flat face that the cylinder `c` rounds into:
/// parallel to the axis, tangent with the axis behind it, extending beyond the cylinder.
/// `tol_m` is the tangency tolerance, `on_m` the distance within which a point lies on the
/// cylinder's surface.
bool isFilletFace(const CylinderPrimitive& c, const PlanePrimitive& pl,
                  const std::vector<Eigen::Vector3d>& plane_pts, double tol_m, double on_m,
                  double max_angle_rad) {
  if (std::abs(pl.normal_F.dot(c.axis_direction_F)) > std::sin(max_angle_rad)) return false;
  const double axis_distance_m = pl.normal_F.dot(c.axis_point_F) - pl.offset_m;
  if (std::abs(axis_distance_m + c.radius_m) > tol_m) return false;
  std::size_t on = 0;
  for (const Eigen::Vector3d& p : plane_pts) {
    const Eigen::Vector3d q = p - c.axis_point_F;
    const double rho = (q - q.dot(c.axis_direction_F) * c.axis_direction_F).norm();
    on += std::abs(rho - c.radius_m) <= on_m;
  }
  return 2 * on < plane_pts.size();
}

/// The fraction of [t_min, t_max] that the sorted, distinct axial positions `t` cover, gaps up
/// to three times their median spacing bridged (a boundary line of pixels covers its length).
double axialCoverage(std::vector<double> t, double t_min, double t_max) {
  if (!(t_max > t_min)) return 0.0;
  for (double& v : t) v = std::clamp(v, t_min, t_max);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (t.size() < 2) return 0.0;
  std::vector<double> gaps(t.size() - 1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) gaps[k] = t[k + 1] - t[k];
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double bridge = 3.0 * sorted[sorted.size() / 2];
  double covered = 0.0;
  for (double g : gaps) covered += g <= bridge ? g : 0.0;
  return covered / (t_max - t_min);
}

/// Moves the cylinders that are rounded edges of flat faces (ExtractionParams::reject_fillets)
/// from `out.primitives` to `out.rejected`.
void rejectFillets(const GridMesh& mesh, const std::vector<int>& labels,
                   const std::vector<std::vector<Eigen::Vector3d>>& points,
                   const std::vector<double>& region_noise_m, const ExtractionParams& params,
                   Extraction& out) {
  std::unordered_map<int, std::size_t> plane_of;  // region -> index in out.primitives
  std::unordered_map<int, std::size_t> cylinder_of;
  for (std::size_t j = 0; j < out.primitives.size(); ++j) {
    const Primitive& p = out.primitives[j];
    if (std::holds_alternative<PlanePrimitive>(p.shape)) plane_of[p.region] = j;
    if (std::holds_alternative<CylinderPrimitive>(p.shape)) cylinder_of[p.region] = j;
  }
  if (cylinder_of.empty() || plane_of.empty()) return;
  // Mesh links from each cylinder's region to each neighbouring region, and the sum of the
  // radial directions (about the cylinder's axis) of the cylinder's pixels on those links:
  // where around the arc the two regions meet.
  struct Boundary {
    std::size_t links = 0;
    Eigen::Vector3d radial_sum_F = Eigen::Vector3d::Zero();
    std::vector<double> axial_m;  ///< the cylinder pixels' positions along its axis
  };
  std::unordered_map<int, std::unordered_map<int, Boundary>> boundaries;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int a = labels[i];
    const auto cyl = a < 0 ? cylinder_of.end() : cylinder_of.find(a);
    if (cyl == cylinder_of.end()) continue;
    const auto& c = std::get<CylinderPrimitive>(out.primitives[cyl->second].shape);
    const Eigen::Vector3d q = mesh.p_FP[i] - c.axis_point_F;
    const double axial_m = q.dot(c.axis_direction_F);
    const Eigen::Vector3d radial = (q - axial_m * c.axis_direction_F).normalized();
    const int row = static_cast<int>(i / static_cast<std::size_t>(mesh.width));
    const int col = static_cast<int>(i % static_cast<std::size_t>(mesh.width));
    for (int k = 0; k < 8; ++k) {
      if (!mesh.linked(i, k)) continue;
      const int b = labels[mesh.index(row + kMeshDr[k], col + kMeshDc[k])];
      if (b < 0 || b == a) continue;
      Boundary& boundary = boundaries[a][b];
      ++boundary.links;
      boundary.axial_m.push_back(axial_m);
      if (radial.allFinite()) boundary.radial_sum_F += radial;
    }
  }
  std::vector<bool> drop(out.primitives.size(), false);
  for (const auto& [region, j] : cylinder_of) {
    const Primitive& cp = out.primitives[j];
    const auto& c = std::get<CylinderPrimitive>(cp.shape);
    const double noise_m = region_noise_m[static_cast<std::size_t>(region)];
    const double tol_m = std::max(params.fillet_tolerance_radii * c.radius_m, 3.0 * noise_m);
    for (const auto& [neighbour, boundary] : boundaries[region]) {
      const auto it = plane_of.find(neighbour);
      if (boundary.links < params.min_fillet_links || it == plane_of.end()) continue;
      const Primitive& pp = out.primitives[it->second];
      // A face rounds into the arc where it touches it: the regions meet at the tangent line
      // (the plane's normal direction about the axis), not elsewhere around the arc (a branch
      // pipe whose flat-looking front meets the top of the pipe it rises from).
      const Eigen::Vector3d& n_F = std::get<PlanePrimitive>(pp.shape).normal_F;
      if (boundary.radial_sum_F.normalized().dot(n_F) <
          std::cos(params.fillet_max_boundary_angle_rad))
        continue;
      if (axialCoverage(boundary.axial_m, c.extent_min_m, c.extent_max_m) <
          params.fillet_min_axial_coverage)
        continue;
      if (!isFilletFace(c, std::get<PlanePrimitive>(pp.shape),
                        points[static_cast<std::size_t>(neighbour)], tol_m, 3.0 * noise_m,
                        params.fillet_max_angle_rad)) {
        continue;
      }
      drop[j] = true;
      out.rejected.push_back({region, "cylinder",
                              "the rounded edge of a flat face, not a pipe: " + pp.id +
                                  " is tangent to it (r " + format(c.radius_m) +
                                  " m) with the axis behind the plane, and extends beyond it",
                              cp.point_count});
      break;
    }
  }
  std::size_t w = 0;
  int n_cylinders = 0;
  for (std::size_t j = 0; j < out.primitives.size(); ++j) {
    if (drop[j]) continue;
    if (std::holds_alternative<CylinderPrimitive>(out.primitives[j].shape))
      out.primitives[j].id = "cyl-" + std::to_string(++n_cylinders);  // ids stay 1..n
    if (w != j) out.primitives[w] = std::move(out.primitives[j]);
    ++w;
  }
  out.primitives.resize(w);
}

}  // namespace

Extraction extractPrimitives(const GridMesh& mesh, const QuadricSegmentation& quadrics,
                             const ExtractionParams& params, const RangeImage* unsmoothed,
                             double unsmoothed_sigma_m) {
  const double sigma_m = mesh.sigma_m;
  const bool use_raw = unsmoothed != nullptr && unsmoothed->size() == mesh.size();
  ARTISAN_THROW_UNLESS(!use_raw || unsmoothed_sigma_m > 0,
                       "extraction: unsmoothed_sigma_m must be > 0, got ", unsmoothed_sigma_m);
  ARTISAN_THROW_UNLESS(params.min_plane_points >= 3, "extraction: min_plane_points must be >= 3");
  ARTISAN_THROW_UNLESS(params.min_plane_inlier_fraction > 0,
                       "extraction: min_plane_inlier_fraction must be > 0, got ",
                       params.min_plane_inlier_fraction);
  ARTISAN_THROW_UNLESS(params.min_radius_m > 0 && params.max_radius_m > params.min_radius_m,
                       "extraction: need 0 < min_radius_m < max_radius_m, got ",
                       params.min_radius_m, ", ", params.max_radius_m);
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m),
                       "extraction: sigma_m must be > 0, got ", sigma_m);
  ARTISAN_THROW_UNLESS(params.max_radius_sigma_ratio > 0,
                       "extraction: max_radius_sigma_ratio must be > 0, got ",
                       params.max_radius_sigma_ratio);
  ARTISAN_THROW_UNLESS(params.min_cylinder_gain > 0 && params.max_corner_gain > 0,
                       "extraction: min_cylinder_gain and max_corner_gain must be > 0, got ",
                       params.min_cylinder_gain, ", ", params.max_corner_gain);
  ARTISAN_THROW_UNLESS(params.max_corner_gain_along_rays > 0,
                       "extraction: max_corner_gain_along_rays must be > 0, got ",
                       params.max_corner_gain_along_rays);
  ARTISAN_THROW_UNLESS(
      params.fillet_max_angle_rad > 0 && params.fillet_max_angle_rad < std::numbers::pi / 2 &&
          params.fillet_tolerance_radii > 0 && params.min_fillet_links >= 1 &&
          params.fillet_max_boundary_angle_rad > 0 &&
          params.fillet_max_boundary_angle_rad < std::numbers::pi &&
          params.fillet_min_axial_coverage > 0 && params.fillet_min_axial_coverage <= 1,
      "extraction: need 0 < fillet_max_angle_rad < pi/2, fillet_tolerance_radii "
      "> 0, min_fillet_links >= 1, 0 < fillet_max_boundary_angle_rad < pi and "
      "0 < fillet_min_axial_coverage <= 1, got ",
      params.fillet_max_angle_rad, ", ", params.fillet_tolerance_radii, ", ",
      params.min_fillet_links, ", ", params.fillet_max_boundary_angle_rad, ", ",
      params.fillet_min_axial_coverage);
  Extraction out;
  std::vector<std::vector<Eigen::Vector3d>> points(quadrics.regions.size());
  std::vector<std::vector<Eigen::Vector3d>> raw_points(quadrics.regions.size());
  // Vertex normals of a region, made when a fit first needs them (curved candidates only):
  // from GridMesh::normal_F, or computed when the mesh was built without them.
  std::vector<std::vector<Eigen::Vector3d>> normals(quadrics.regions.size());
  std::vector<std::vector<std::size_t>> vertices(quadrics.regions.size());
  std::vector<bool> has_normals(quadrics.regions.size(), false);
  const bool mesh_normals = mesh.normal_F.size() == mesh.size();
  const auto regionNormals = [&](std::size_t k) {
    if (!has_normals[k]) {
      normals[k].reserve(vertices[k].size());
      for (const std::size_t i : vertices[k]) {
        normals[k].push_back(mesh_normals ? mesh.normal_F[i] : meshVertexNormal(mesh, i));
      }
      has_normals[k] = true;
    }
    return &normals[k];
  };
  // Range-dependent noise: each region's tests use its own noise, the median over its pixels.
  std::vector<std::vector<float>> region_sigma(quadrics.regions.size());
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int label = quadrics.labels[i];
    if (label < 0) continue;
    region_sigma[label].push_back(static_cast<float>(mesh.sigmaAt(i) / sigma_m));
    points[label].push_back(mesh.p_FP[i]);
    vertices[label].push_back(i);
    if (use_raw && unsmoothed->valid(i)) raw_points[label].push_back(unsmoothed->point_F(i));
  }
  std::vector<double> region_noise_m(quadrics.regions.size(), sigma_m);
  // ExtractionParams::temporal_noise_reference: the region's own frame-to-frame noise.
  // The median frame-to-frame sigma of a set of pixels (NaN with fewer than 10 that have it, or
  // when under half of them have it): the median sample variance over the median of
  // chi^2_d / d (Wilson-Hilferty), d = returns - 1.
  const auto temporalSigma = [&](const std::vector<std::size_t>& pixels) {
    std::vector<float> var;
    std::vector<std::uint8_t> count;
    for (const std::size_t i : pixels) {
      const float v = unsmoothed->temporal_var_m2[i];
      if (!std::isfinite(v) || unsmoothed->frame_count[i] < 3) continue;
      var.push_back(v);
      count.push_back(unsmoothed->frame_count[i]);
    }
    if (var.size() < 10 || 2 * var.size() < pixels.size())
      return std::numeric_limits<double>::quiet_NaN();
    const auto mid = static_cast<std::ptrdiff_t>(var.size() / 2);
    std::nth_element(var.begin(), var.begin() + mid, var.end());
    std::nth_element(count.begin(), count.begin() + mid, count.end());
    const double d = static_cast<double>(count[static_cast<std::size_t>(mid)]) - 1.0;
    const double median_ratio = std::pow(1.0 - 2.0 / (9.0 * d), 3.0);
    return std::sqrt(static_cast<double>(var[static_cast<std::size_t>(mid)]) / median_ratio);
  };
  const bool temporal = params.temporal_noise_reference && use_raw &&
                        unsmoothed->temporal_var_m2.size() == mesh.size() &&
                        unsmoothed->frame_count.size() == mesh.size() &&
                        !(mesh.waviness_rms_m2 > 0.0);
  // The frames' spread only lowers the reference: where it is above the band's estimate the
  // region's pixels flicker (mixed pixels along an edge, a far sensor's range steps), which
  // is no reason to judge its models against more noise.
  const auto comparisonSigma = [&](std::size_t k, double band_m) {
    if (!temporal) return band_m;
    const double s = temporalSigma(vertices[k]);
    return s < band_m ? s : band_m;
  };
  int n_planes = 0;
  int n_cylinders = 0;
  int n_quadrics = 0;
  int n_spheres = 0;
  int n_cones = 0;
  for (std::size_t k = 0; k < quadrics.regions.size(); ++k) {
    const QuadricRegion& region = quadrics.regions[k];
    const std::vector<Eigen::Vector3d>& pts = points[k];
    if (pts.size() < params.min_reported_points) continue;
    const int label = static_cast<int>(k);
    std::vector<float>& scales = region_sigma[k];
    std::nth_element(scales.begin(),
                     scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2), scales.end());
    const double scale = scales[scales.size() / 2];
    // Correlated error (GridMesh::waviness_rms_m2) adds to every model's residuals: each
    // test's noise includes it.
    const auto withWaviness = [&](double sigma) {
      return mesh.waviness_rms_m2 > 0.0 ? std::sqrt(sigma * sigma + mesh.waviness_rms_m2) : sigma;
    };
    const double region_sigma_m = scale * withWaviness(sigma_m);
    const double region_vertex_sigma_m = scale * withWaviness(mesh.vertex_sigma_m);
    const double region_raw_sigma_m = scale * withWaviness(unsmoothed_sigma_m);
    region_noise_m[k] = use_raw ? region_raw_sigma_m : region_vertex_sigma_m;
    PlaneMoments pm;
    const Eigen::Vector3d first = pts.front();
    for (const auto& p : pts) pm.add(p - first);
    PlaneFit plane = pm.fit();
    const Eigen::Vector3d mean = pm.s / pm.w + first;
    if (plane.normal_F.dot(mesh.p_FS - mean) < 0) plane.normal_F *= -1.0;
    plane.offset_m = plane.normal_F.dot(mean);
    const double plane_rms = std::sqrt(plane.sum_sq_m2 / static_cast<double>(pts.size()));

    const auto addPlane = [&](PlanePrimitive shape, double rms_m, std::size_t points) {
      Primitive prim;
      prim.id = "pl-" + std::to_string(++n_planes);
      prim.shape = std::move(shape);
      prim.fit_rms_m = rms_m;
      prim.point_count = points;
      prim.region = label;
      out.primitives.push_back(std::move(prim));
    };
    const auto emitPlane = [&]() {
      if (pts.size() < params.min_plane_points) {
        out.rejected.push_back({label, "plane",
                                "too few points: " + std::to_string(pts.size()) + " < " +
                                    std::to_string(params.min_plane_points),
                                pts.size()});
        return;
      }
      PlanePrimitive shape;
      shape.normal_F = plane.normal_F;
      shape.offset_m = plane.offset_m;
      const Eigen::Vector3d e1 = perpendicular(plane.normal_F);
      const Eigen::Vector3d e2 = plane.normal_F.cross(e1);
      std::vector<Eigen::Vector2d> uv;
      uv.reserve(pts.size());
      for (const auto& p : pts) uv.emplace_back((p - mean).dot(e1), (p - mean).dot(e2));
      const Eigen::Vector3d on_plane =
          mean - (plane.normal_F.dot(mean) - plane.offset_m) * plane.normal_F;
      for (const auto& h : convexHull2d(std::move(uv))) {
        shape.boundary_F.push_back(on_plane + h.x() * e1 + h.y() * e2);
      }
      addPlane(std::move(shape), plane_rms, pts.size());
    };

    if (region.flat) {
      emitPlane();
      continue;
    }
    // Compare with the plane through the same points, in the same units.
    // The cylinder's residuals are along the rays (kAlongRay): so are the plane's, or a
    // surface seen obliquely (whose orthogonal residuals are its range noise times the
    // incidence cosine) would pass for flatter than its noise.
    const bool along_rays =
        params.plane_residuals_along_rays && params.refinement == CylinderRefinement::kAlongRay;
    // The rival plane's RMS on a set of points: along the rays or orthogonal, as above.
    const auto rivalPlaneRms = [&](const std::vector<Eigen::Vector3d>& set) {
      if (along_rays) return planeRmsAlongRays(set, mesh.p_FS);
      PlaneMoments moments;
      for (const auto& p : set) moments.add(p - first);
      return std::sqrt(moments.fitError() / std::max(1.0, moments.w));
    };
    double plane_rms_cmp = plane_rms;
    if (along_rays || use_raw) plane_rms_cmp = rivalPlaneRms(use_raw ? raw_points[k] : pts);
    // The cylinder's improvement over the plane is measured against the larger of its own RMS
    // and the noise: no model explains points better than their noise, and a cylinder that
    // does (a few-mm bump of a stereo surface fitted to its correlated noise) has found noise,
    // not a pipe. The noise bound also decides before any fit when no cylinder could pass.
    const double cmp_sigma_m =
        use_raw ? comparisonSigma(k, region_raw_sigma_m) : region_vertex_sigma_m;
    // The points the comparisons are made on (all of the region's but for a trimmed fit's
    // strays) and their count.
    std::size_t n_cmp = pts.size();
    // The gain of a model of RMS rms_m over the plane of RMS plane_rms_m on n points.
    const auto gainOn = [&](std::size_t n, double plane_rms_m, double rms_m) {
      const double ref2 = std::max(rms_m * rms_m, cmp_sigma_m * cmp_sigma_m);
      return static_cast<double>(n) * (plane_rms_m * plane_rms_m - ref2) / std::max(ref2, 1e-18);
    };
    const auto gainOver = [&](double rms_m) { return gainOn(n_cmp, plane_rms_cmp, rms_m); };
    // The points the cylinder is fitted on.
    const std::vector<Eigen::Vector3d>* fit_set = use_raw ? &raw_points[k] : &pts;
    const double fit_sigma_m = use_raw ? region_raw_sigma_m : region_sigma_m;
    CylinderFitResult cyl;
    if (gainOver(0.0) < params.min_cylinder_gain) {
      cyl.reason = "a plane explains the points within the noise: plane rms " +
                   format(plane_rms_cmp) + " m, noise " + format(cmp_sigma_m) + " m (gain " +
                   format(gainOver(0.0)) + ")";
    } else {
      cyl = fitCylinder(*fit_set, mesh.p_FS, fit_sigma_m, params, regionNormals(k));
    }
    // ExtractionParams::trimmed_refit: a fit its own tests rejected, tried again without the
    // region's stray points; the rivals below are then judged on the points it explains.
    std::vector<Eigen::Vector3d> inlier_pts;
    const auto inliersOf = [&](const CylinderFitResult& trimmed) {
      std::vector<Eigen::Vector3d> in;
      for (std::size_t i = 0; i < fit_set->size(); ++i) {
        if (trimmed.inlier[i] != 0) in.push_back((*fit_set)[i]);
      }
      return in;
    };
    const auto adoptTrimmed = [&](CylinderFitResult trimmed, std::vector<Eigen::Vector3d> in,
                                  double in_plane_rms_m) {
      inlier_pts = std::move(in);
      fit_set = &inlier_pts;
      n_cmp = inlier_pts.size();
      plane_rms_cmp = in_plane_rms_m;
      cyl = std::move(trimmed);
    };
    if (!cyl.ok && params.trimmed_refit && isOwnFitRejection(cyl.reason)) {
      CylinderFitResult trimmed =
          fitCylinderTrimmed(*fit_set, mesh.p_FS, fit_sigma_m, params, regionNormals(k));
      if (trimmed.ok) {
        std::vector<Eigen::Vector3d> in = inliersOf(trimmed);
        const double in_plane_rms_m = rivalPlaneRms(in);
        adoptTrimmed(std::move(trimmed), std::move(in), in_plane_rms_m);
      } else {
        cyl.reason += "; without stray points: " + trimmed.reason;
      }
    }
    double gain = gainOver(cyl.rms_m);
    std::string trimmed_note;
    // A cylinder that a plane matches while it leaves more than its noise
    // (max_trimmed_rms_sigma): a neighbour's stray points can lift its RMS to the plane's (a
    // pipe's region with a strip of the wall behind it). Fitted again without them, it is kept
    // when it beats the plane on the points it explains, 2 min_cylinder_points or more of them
    // (ExtractionParams::trimmed_refit has the figures).
    if (cyl.ok && gain < params.min_cylinder_gain && params.trimmed_refit && inlier_pts.empty() &&
        cyl.rms_m > params.max_trimmed_rms_sigma * cmp_sigma_m) {
      CylinderFitResult trimmed =
          fitCylinderTrimmed(*fit_set, mesh.p_FS, fit_sigma_m, params, regionNormals(k));
      if (trimmed.ok) {
        std::vector<Eigen::Vector3d> in = inliersOf(trimmed);
        const double in_plane_rms_m = rivalPlaneRms(in);
        const double trimmed_gain = gainOn(in.size(), in_plane_rms_m, trimmed.rms_m);
        if (trimmed_gain >= params.min_cylinder_gain &&
            in.size() >= 2 * params.min_cylinder_points) {
          adoptTrimmed(std::move(trimmed), std::move(in), in_plane_rms_m);
          gain = trimmed_gain;
        } else {
          trimmed_note = "; without stray points: gain " + format(trimmed_gain) + " on " +
                         std::to_string(in.size()) + " points";
        }
      } else {
        trimmed_note = "; without stray points: " + trimmed.reason;
      }
    }
    if (cyl.ok && gain < params.min_cylinder_gain) {
      cyl.ok = false;
      cyl.reason = "a plane explains the points as well: cylinder rms " + format(cyl.rms_m) +
                   " m vs plane rms " + format(plane_rms_cmp) + " m, noise " + format(cmp_sigma_m) +
                   " m (gain " + format(gain) + ")" + trimmed_note;
    }
    // How much better the corner rival explains the fitted points than the cylinder does (RMS
    // of each), against the larger of the corner's RMS and the noise.
    const std::vector<Eigen::Vector3d>& fit_pts = *fit_set;
    const auto cornerGain = [&](double cylinder_rms, double corner_rms) {
      const double ref2 = std::max(corner_rms * corner_rms, cmp_sigma_m * cmp_sigma_m);
      return static_cast<double>(fit_pts.size()) *
             (cylinder_rms * cylinder_rms - corner_rms * corner_rms) / std::max(ref2, 1e-18);
    };
    if (cyl.ok) {
      // A box's or an I-beam's edge seen obliquely (two planes at a corner, smoothed) passes
      // for an arc. The cylinder is rejected when the corner explains its points
      // significantly better, in the same cross-section terms and against the same noise.
      const double corner_rms = cornerCrossSectionRms(fit_pts, cyl.cylinder);
      const double arc_rms = cylinderCrossSectionRms(fit_pts, cyl.cylinder);
      const double corner_gain = cornerGain(arc_rms, corner_rms);
      // Only an arc that leaves structure (residuals above the noise) can lose to the corner:
      // where both fit within the noise, the corner's extra freedom has only fitted noise.
      if (std::isfinite(corner_rms) && arc_rms > cmp_sigma_m &&
          corner_gain > params.max_corner_gain) {
        cyl.ok = false;
        cyl.reason = "two planes meeting at a corner explain the points better: corner rms " +
                     format(corner_rms) + " m vs cylinder rms " + format(arc_rms) +
                     " m across the axis, noise " + format(cmp_sigma_m) + " m (gain " +
                     format(corner_gain) + ")";
      }
    }
    if (cyl.ok && params.corner_residuals_along_rays &&
        params.refinement == CylinderRefinement::kAlongRay) {
      // ... and the same rival along the rays, as the cylinder is judged.
      const double corner_rms = cornerRmsAlongRays(fit_pts, mesh.p_FS, cyl.cylinder);
      const double corner_gain = cornerGain(cyl.rms_m, corner_rms);
      if (std::isfinite(corner_rms) && corner_gain > params.max_corner_gain_along_rays) {
        cyl.ok = false;
        cyl.reason =
            "two planes meeting at a corner explain the points better along the rays: "
            "corner rms " +
            format(corner_rms) + " m vs cylinder rms " + format(cyl.rms_m) + " m, noise " +
            format(cmp_sigma_m) + " m (gain " + format(corner_gain) + ")";
      }
    }
    if (cyl.ok && use_raw) {
      // The paper's estimate comes from the segmented (smoothed) points it merged.
      cyl.cylinder.radius_quadric_m = quadricCylinder(pts, params).radius_m;
    }
    const double cone_sigma_m = use_raw ? region_raw_sigma_m : region_sigma_m;
    // A cone where the cylinder is accepted (a slight taper it still explains) or rejected
    // because it does not explain the points (a reducer's taper); kept only when the taper is
    // significant and physically meaningful (cone.h) and it beats the plane as a cylinder must.
    const auto tryCone = [&](const CylinderPrimitive& start) {
      ConeDecision cone =
          classifyCone(fit_pts, mesh.p_FS, cone_sigma_m, cmp_sigma_m, start, params.cone);
      if (cone.ok && gainOver(cone.fit.rms_m) < params.min_cylinder_gain) {
        cone.ok = false;
        cone.reason = "a plane explains the points as well: cone rms " + format(cone.fit.rms_m) +
                      " m vs plane rms " + format(plane_rms_cmp) + " m";
      }
      return cone;
    };
    if (cyl.ok && params.cone.enabled) {
      if (ConeDecision cone = tryCone(cyl.cylinder); cone.ok) {
        out.rejected.push_back({label, "cylinder",
                                "tapered: a cone explains the points significantly better (rms " +
                                    format(cone.fit.rms_m) + " m vs " +
                                    format(cone.fit.cylinder_rms_m) + " m)",
                                pts.size()});
        cone.primitive.id = "cone-" + std::to_string(++n_cones);
        cone.primitive.point_count = pts.size();
        cone.primitive.region = label;
        out.primitives.push_back(std::move(cone.primitive));
        continue;
      }
    }
    if (cyl.ok) {
      Primitive prim;
      prim.id = "cyl-" + std::to_string(++n_cylinders);
      prim.shape = cyl.cylinder;
      prim.fit_rms_m = cyl.rms_m;
      prim.point_count = pts.size();
      prim.region = label;
      prim.sigma_radius_m = cyl.sigma_radius_m;
      prim.sigma_axis_rad = cyl.sigma_axis_rad;
      prim.sigma_position_m = cyl.sigma_position_m;
      out.primitives.push_back(std::move(prim));
      continue;
    }
    out.rejected.push_back({label, "cylinder", cyl.reason, pts.size()});
    if (params.cone.enabled && cyl.reason.rfind("cylinder does not explain", 0) == 0) {
      const CylinderFitResult start =
          relaxedCylinder(fit_pts, mesh.p_FS, cone_sigma_m, params, regionNormals(k));
      if (start.ok) {
        if (ConeDecision cone = tryCone(start.cylinder); cone.ok) {
          cone.primitive.id = "cone-" + std::to_string(++n_cones);
          cone.primitive.point_count = pts.size();
          cone.primitive.region = label;
          out.primitives.push_back(std::move(cone.primitive));
          continue;
        } else if (cone.candidate) {
          out.rejected.push_back({label, "cone", cone.reason, pts.size()});
        }
      }
    }
    if (SphereDecision sphere = classifySphere(
            use_raw ? raw_points[k] : pts, mesh.p_FS, use_raw ? region_raw_sigma_m : region_sigma_m,
            plane_rms_cmp, cmp_sigma_m, params, regionNormals(k));
        sphere.ok) {
      sphere.primitive.point_count = pts.size();
      sphere.primitive.region = label;
      if (!mergeSameSphere(out.primitives, sphere.primitive, use_raw ? raw_points : points,
                           mesh.p_FS, use_raw ? region_raw_sigma_m : region_sigma_m,
                           params.sphere)) {
        sphere.primitive.id = "sph-" + std::to_string(++n_spheres);
        out.primitives.push_back(std::move(sphere.primitive));
      }
      continue;
    } else if (sphere.candidate) {
      out.rejected.push_back({label, "sphere", sphere.reason, pts.size()});
    }
    if (plane_rms <= params.max_plane_rms_sigma * region_vertex_sigma_m) {
      emitPlane();
      continue;
    }
    if (params.min_plane_inlier_fraction <= 1.0) {
      if (auto trimmed =
              detail::trimmedPlane(pts, mesh.p_FS, region_vertex_sigma_m, params.min_plane_points,
                                   params.min_plane_inlier_fraction, params.max_plane_rms_sigma)) {
        addPlane(std::move(trimmed->plane), trimmed->inlier_rms_m, trimmed->inliers);
        continue;
      }
    }
    if (pts.size() < params.min_plane_points) continue;
    const QuadricFit qf = fitQuadric(pts, params.normalization);
    if (!qf.ok) continue;
    QuadricPrimitive shape;
    shape.coefficients = qf.coefficients_F;
    Primitive prim;
    prim.id = "quad-" + std::to_string(++n_quadrics);
    prim.shape = shape;
    prim.fit_rms_m = std::sqrt(qf.error / static_cast<double>(pts.size()));
    prim.point_count = pts.size();
    prim.region = label;
    out.primitives.push_back(std::move(prim));
  }
  if (params.reject_fillets)
    rejectFillets(mesh, quadrics.labels, points, region_noise_m, params, out);
  return out;
}

}  // namespace artisan::modeling
