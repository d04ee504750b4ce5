#include "artisan/modeling/torus.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "artisan/common/error.h"
#include "artisan/modeling/connectivity.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/moments.h"
#include "artisan/modeling/uncertainty.h"
#include "small_util.h"

namespace artisan::modeling {
namespace {

using detail::format;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Samples of the ray over the torus' bounding sphere: the step is (2 (R + r)) / 32, a fifth of
/// the tube's radius for an elbow of R = 2.5 r, so no crossing of the tube falls between two.
/// (A closed-form quartic with the end balls, tried instead, cost 1.8 us per hit against 0.5:
/// the samples are cheap since arcDistance needs no trigonometry.)
constexpr int kRaySamples = 32;
/// Illinois iterations stop when the bracket is below this, metres.
constexpr double kRootTol_m = 1e-10;

/// The arc angle of p_T clamped to [0, sweep] (the nearer end outside it).
double clampedAngle(const Eigen::Vector3d& p_T, double sweep) {
  double theta = std::atan2(p_T.y(), p_T.x());
  if (theta < 0) theta += kTwoPi;
  if (theta <= sweep) return theta;
  // Outside the sweep: the nearer of the two ends, by angle.
  return (theta - sweep) < (kTwoPi - theta) ? sweep : 0.0;
}

/// Local-frame view of a torus for the ray queries.
struct LocalTorus {
  Eigen::Matrix3d R_TF;
  Eigen::Vector3d p_TF;  // F's origin in T
  double major, minor, sweep;
  double end_x, end_y;  // the direction of the arc's far end, (cos sweep, sin sweep)
  explicit LocalTorus(const TorusSegmentPrimitive& t)
      : R_TF(t.X_FT.linear().transpose()),
        p_TF(-(t.X_FT.linear().transpose() * t.X_FT.translation())),
        major(t.major_radius_m),
        minor(t.minor_radius_m),
        sweep(std::min(t.sweep_rad, kTwoPi)),
        end_x(std::cos(sweep)),
        end_y(std::sin(sweep)) {}
  /// Distance from p_T to the arc (the circle of radius `major` in z = 0 from angle 0 to
  /// sweep): to the circle where p_T's azimuth is within the sweep, else to the nearer end
  /// point. Without trigonometry: it runs some 50 times per ray of a missing fit hypothesis.
  [[nodiscard]] double arcDistance(const Eigen::Vector3d& p_T) const {
    // The azimuth is in [0, sweep] when p is left of the x axis and right of the far end (for
    // sweeps up to pi), or not right of the x axis and left of the far end (wider ones).
    const double left_of_start = p_T.y();
    const double left_of_end = end_x * p_T.y() - end_y * p_T.x();
    const bool within =
        sweep >= kTwoPi || (sweep <= std::numbers::pi ? left_of_start >= 0 && left_of_end <= 0
                                                      : left_of_start >= 0 || left_of_end <= 0);
    if (within) {
      const double radial = std::sqrt(p_T.x() * p_T.x() + p_T.y() * p_T.y()) - major;
      return std::sqrt(radial * radial + p_T.z() * p_T.z());
    }
    // The nearer end by angle is the one whose direction has the larger dot product.
    const bool far_end = end_x * p_T.x() + end_y * p_T.y() > p_T.x();
    const Eigen::Vector3d end = far_end ? Eigen::Vector3d(major * end_x, major * end_y, 0.0)
                                        : Eigen::Vector3d(major, 0.0, 0.0);
    return (p_T - end).norm();
  }
};

}  // namespace

double torusSignedDistance(const TorusSegmentPrimitive& torus, const Eigen::Vector3d& p_F) {
  const LocalTorus t(torus);
  return t.arcDistance(t.R_TF * p_F + t.p_TF) - t.minor;
}

TorusHit torusHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                       const TorusSegmentPrimitive& torus) {
  const LocalTorus T(torus);
  const Eigen::Vector3d o = T.R_TF * origin + T.p_TF;
  const Eigen::Vector3d d = T.R_TF * u;
  const auto phi = [&](double t) { return T.arcDistance(o + t * d) - T.minor; };
  const double bound = T.major + T.minor;
  const double t_mid = -o.dot(d);
  const double t0 = std::max(0.0, t_mid - 1.02 * bound);
  const double t1 = std::max(t0, t_mid + 1.02 * bound);
  const double step = (t1 - t0) / kRaySamples;
  double f[kRaySamples + 1];
  int first_inside = -1;
  int k_min = 0;
  for (int k = 0; k <= kRaySamples; ++k) {
    f[k] = phi(t0 + k * step);
    if (f[k] <= 0.0) {
      first_inside = k;
      break;
    }
    if (f[k] < f[k_min]) k_min = k;
  }
  // Illinois regula falsi on phi between a (phi > 0) and b (phi <= 0).
  const auto entry = [&](double a, double fa, double b, double fb) {
    int side = 0;
    for (int it = 0; it < 100 && b - a > kRootTol_m; ++it) {
      const double c = (fa * b - fb * a) / (fa - fb);
      const double fc = phi(c);
      if (fc > 0.0) {
        a = c;
        fa = fc;
        if (side == 1) fb *= 0.5;
        side = 1;
      } else {
        b = c;
        fb = fc;
        if (side == -1) fa *= 0.5;
        side = -1;
      }
    }
    return fa == fb ? b : (fa * b - fb * a) / (fa - fb);
  };
  TorusHit out;
  const auto finishHit = [&](double t) {
    out.range_m = t;
    out.hit = true;
    const Eigen::Vector3d p = o + t * d;
    double theta = std::atan2(p.y(), p.x());
    if (theta < 0) theta += kTwoPi;
    out.in_sweep = theta <= T.sweep + 1e-9;
    return out;
  };
  if (first_inside == 0) return finishHit(t0);
  if (first_inside > 0) {
    const double a = t0 + (first_inside - 1) * step;
    return finishHit(entry(a, f[first_inside - 1], t0 + first_inside * step, f[first_inside]));
  }
  // No sample inside: the closest approach, by golden section around the lowest sample.
  double lo = t0 + std::max(0, k_min - 1) * step;
  double hi = t0 + std::min(kRaySamples, k_min + 1) * step;
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = phi(x1), f2 = phi(x2);
  for (int it = 0; it < 40 && hi - lo > 1e-9; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = phi(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = phi(x2);
    }
  }
  const double t_c = f1 < f2 ? x1 : x2;
  const double f_c = std::min(f1, f2);
  if (f_c <= 0.0) {
    // A grazing hit between two samples.
    const double a = t0 + std::max(0, k_min - 1) * step;
    return finishHit(entry(a, phi(a), t_c, f_c));
  }
  // A miss: the local tube's tangent-ray extension through the closest approach.
  const Eigen::Vector3d p = o + t_c * d;
  const double th = clampedAngle(p, T.sweep);
  const Eigen::Vector3d tangent(-std::sin(th), std::cos(th), 0.0);
  const double s = std::max(0.2, d.cross(tangent).norm());
  const double dist = f_c + T.minor;
  out.range_m = t_c + std::sqrt(std::max(0.0, dist * dist - T.minor * T.minor)) / s;
  return out;
}

namespace {

/// The fit's parametrisation: x = [c (3), a, b, R, r]. Bend normal n = normalize(n0 + a e1 +
/// b e2); x_T = x0 projected off n; the sweep window of `base` is kept.
struct TorusModel {
  TorusSegmentPrimitive base;
  Eigen::Vector3d n0, e1, e2, x0;
  explicit TorusModel(const TorusSegmentPrimitive& initial) : base(initial) {
    const Eigen::Matrix3d R = initial.X_FT.linear();
    x0 = R.col(0);
    e1 = R.col(0);
    e2 = R.col(1);
    n0 = R.col(2);
  }
  [[nodiscard]] Eigen::VectorXd start() const {
    Eigen::VectorXd x(7);
    x << base.X_FT.translation(), 0.0, 0.0, base.major_radius_m, base.minor_radius_m;
    return x;
  }
  [[nodiscard]] TorusSegmentPrimitive at(const Eigen::VectorXd& x) const {
    TorusSegmentPrimitive t = base;
    const Eigen::Vector3d n = (n0 + x(3) * e1 + x(4) * e2).normalized();
    const Eigen::Vector3d xt = (x0 - x0.dot(n) * n).normalized();
    t.X_FT.linear().col(0) = xt;
    t.X_FT.linear().col(1) = n.cross(xt);
    t.X_FT.linear().col(2) = n;
    t.X_FT.translation() = x.head<3>();
    t.major_radius_m = x(5);
    t.minor_radius_m = std::abs(x(6));
    return t;
  }
};

/// Residuals sqrt(w_i) (rho_i - rho_hit_i) / sigma_i, each along its own ray (points of
/// several views), whitened by its own noise.
struct TorusFunctor : detail::LmFunctor {
  const TorusModel* model = nullptr;
  const std::vector<RayPoint>* points = nullptr;
  const std::vector<double>* sqrt_w = nullptr;

  [[nodiscard]] int inputs() const { return 7; }
  [[nodiscard]] int values() const { return static_cast<int>(points->size()); }

  /// The along-ray residual in metres.
  static double residual_m(const TorusSegmentPrimitive& t, const RayPoint& p) {
    const Eigen::Vector3d ray = p.p_FP - p.p_FS;
    const double rho = ray.norm();
    return rho - torusHitRange(p.p_FS, ray / rho, t).range_m;
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const TorusSegmentPrimitive t = model->at(x);
    for (std::size_t i = 0; i < points->size(); ++i) {
      const RayPoint& p = (*points)[i];
      f(static_cast<Eigen::Index>(i)) = (*sqrt_w)[i] * residual_m(t, p) / p.sigma_m;
    }
    return 0;
  }
};

/// TorusFunctor with the major radius held at `major_m`: x = [c (3), a, b, r].
struct FixedMajorFunctor : detail::LmFunctor {
  const TorusFunctor* full = nullptr;
  double major_m = 0.0;

  [[nodiscard]] static Eigen::VectorXd expand(const Eigen::VectorXd& x6, double major_m) {
    Eigen::VectorXd x(7);
    x << x6.head<5>(), major_m, x6(5);
    return x;
  }
  [[nodiscard]] int inputs() const { return 6; }
  [[nodiscard]] int values() const { return full->values(); }
  int operator()(const Eigen::VectorXd& x6, Eigen::VectorXd& f) const {
    return (*full)(expand(x6, major_m), f);
  }
};

TorusFitResult failFit(std::string reason) {
  TorusFitResult r;
  r.reason = std::move(reason);
  return r;
}

void validate(const TorusParams& p) {
  ARTISAN_THROW_UNLESS(p.min_points >= 8, "torus: min_points must be >= 8, got ", p.min_points);
  ARTISAN_THROW_UNLESS(p.max_radius_ratio >= 1, "torus: max_radius_ratio must be >= 1, got ",
                       p.max_radius_ratio);
  ARTISAN_THROW_UNLESS(
      p.min_major_over_minor > 1 && p.max_major_over_minor > p.min_major_over_minor,
      "torus: need 1 < min_major_over_minor < max_major_over_minor, got ", p.min_major_over_minor,
      ", ", p.max_major_over_minor);
  ARTISAN_THROW_UNLESS(p.gate_sigma > 0 && p.seed_gate_minor_fraction >= 0 &&
                           p.sweep_margin_rad >= 0 && p.rounds >= 1,
                       "torus: gate_sigma must be > 0, seed_gate_minor_fraction and "
                       "sweep_margin_rad >= 0, rounds >= 1; got ",
                       p.gate_sigma, ", ", p.seed_gate_minor_fraction, ", ", p.sweep_margin_rad,
                       ", ", p.rounds);
  ARTISAN_THROW_UNLESS(p.search_bend_directions >= 1 && p.search_major_steps >= 2 &&
                           p.search_sweep_rad > 0 && p.search_sweep_rad <= kTwoPi &&
                           p.max_end_offset_minor > 0 && p.max_end_angle_rad > 0,
                       "torus: need search_bend_directions >= 1, search_major_steps >= 2, "
                       "search_sweep_rad in (0, 2 pi], max_end_offset_minor and "
                       "max_end_angle_rad > 0; got ",
                       p.search_bend_directions, ", ", p.search_major_steps, ", ",
                       p.search_sweep_rad, ", ", p.max_end_offset_minor, ", ", p.max_end_angle_rad);
  ARTISAN_THROW_UNLESS(p.min_bent_cylinder_points >= 8,
                       "torus: min_bent_cylinder_points must be >= 8, got ",
                       p.min_bent_cylinder_points);
  ARTISAN_THROW_UNLESS(
      p.min_bent_halves_angle_rad > 0 && p.min_bent_halves_angle_rad < std::numbers::pi,
      "torus: min_bent_halves_angle_rad must be in (0, pi), got ", p.min_bent_halves_angle_rad);
  ARTISAN_THROW_UNLESS(
      p.max_rms_sigma > 0 && p.min_gain > 0 && p.huber_sigma > 0 && p.max_iterations >= 1,
      "torus: max_rms_sigma, min_gain and huber_sigma must be > 0 and "
      "max_iterations >= 1; got ",
      p.max_rms_sigma, ", ", p.min_gain, ", ", p.huber_sigma, ", ", p.max_iterations);
  ARTISAN_THROW_UNLESS(p.max_duplicate_error_sigma2 > 0,
                       "torus: max_duplicate_error_sigma2 must be > 0, got ",
                       p.max_duplicate_error_sigma2);
}

/// The checks every search over a labelled image shares: a noise, labels for every pixel
/// (or none, where `labels_optional`), valid params.
void validateImageSearch(const char* who, const RangeImage& image, double sigma_m,
                         const std::vector<int>& labels, const TorusParams& params,
                         bool labels_optional) {
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m), who, ": sigma_m must be > 0, got ",
                       sigma_m);
  ARTISAN_THROW_UNLESS((labels_optional && labels.empty()) || labels.size() == image.size(), who,
                       ": ", labels.size(), " labels for an image of ", image.size(), " pixels");
  validate(params);
}

/// Angle of p_F about the torus' z_T from x_T, unwrapped about `mid`.
double angleAbout(const TorusSegmentPrimitive& t, const Eigen::Vector3d& p_F, double mid) {
  const Eigen::Vector3d p_T = t.X_FT.inverse() * p_F;
  double theta = std::atan2(p_T.y(), p_T.x());
  while (theta - mid > std::numbers::pi) theta -= kTwoPi;
  while (theta - mid < -std::numbers::pi) theta += kTwoPi;
  return theta;
}

/// One more than the largest number of the primitives' ids "<prefix>N" (1 when there is none).
int nextNumber(const std::vector<Primitive>& primitives, const std::string& prefix) {
  int next = 1;
  for (const Primitive& p : primitives) {
    if (p.id.rfind(prefix, 0) == 0)
      next = std::max(next, std::stoi(p.id.substr(prefix.size())) + 1);
  }
  return next;
}

/// The noise of pixel i: the image's own (RangeImage::sigma_px) where it has one, else sigma_m.
double pixelSigma(const RangeImage& image, std::size_t i, double sigma_m) {
  const bool own =
      !image.sigma_px.empty() && std::isfinite(image.sigma_px[i]) && image.sigma_px[i] > 0;
  return own ? static_cast<double>(image.sigma_px[i]) : sigma_m;
}

/// The likelihood-ratio statistic of a model of RMS rms_m over a rival of RMS rival_rms_m on n
/// points: n (rival_rms^2 - s^2) / s^2, s = max(rms_m, sigma_m) (TorusParams::min_gain).
double gainOverRival(std::size_t n, double rival_rms_m, double rms_m, double sigma_m) {
  const double ref2 = std::max(rms_m * rms_m, sigma_m * sigma_m);
  return static_cast<double>(n) * (rival_rms_m * rival_rms_m - ref2) / std::max(ref2, 1e-18);
}

/// Rotates the torus' frame about z_T so its arc runs over [theta0, theta1] (radians).
void setArc(TorusSegmentPrimitive& t, double theta0, double theta1) {
  t.X_FT.linear() = t.X_FT.linear() * Eigen::AngleAxisd(theta0, Eigen::Vector3d::UnitZ()).matrix();
  t.sweep_rad = std::clamp(theta1 - theta0, 1e-6, kTwoPi);
}

}  // namespace

TorusFitResult fitTorusAlongRays(const std::vector<RayPoint>& points,
                                 const TorusSegmentPrimitive& initial, const TorusParams& params) {
  validate(params);
  for (const RayPoint& p : points) {
    ARTISAN_THROW_UNLESS(p.sigma_m > 0 && std::isfinite(p.sigma_m),
                         "fitTorus: sigma_m must be > 0, got ", p.sigma_m);
  }
  const std::size_t n = points.size();
  if (n < params.min_points) {
    return failFit("too few points: " + std::to_string(n) + " < " +
                   std::to_string(params.min_points));
  }
  for (const RayPoint& p : points) {
    if (!p.p_FS.allFinite()) return failFit("non-finite sensor origin");
    if (!p.p_FP.allFinite() || (p.p_FP - p.p_FS).norm() <= 0) return failFit("non-finite point");
  }
  if (!initial.X_FT.matrix().allFinite() || !(initial.major_radius_m > 0) ||
      !(initial.minor_radius_m > 0) || !(initial.sweep_rad > 0) ||
      !std::isfinite(initial.major_radius_m + initial.minor_radius_m + initial.sweep_rad)) {
    return failFit("invalid initial torus");
  }
  std::vector<RayPoint> subsample;
  const std::vector<RayPoint>* fit_points = &points;
  if (params.max_refinement_points > 0 && n > params.max_refinement_points) {
    const std::size_t stride =
        (n + params.max_refinement_points - 1) / params.max_refinement_points;
    for (std::size_t i = 0; i < n; i += stride) subsample.push_back(points[i]);
    fit_points = &subsample;
  }
  const TorusModel model(initial);
  const double huber = params.huber_sigma;  // on the whitened residuals
  std::vector<double> sqrt_w(fit_points->size(), 1.0);
  TorusFunctor functor;
  functor.model = &model;
  functor.points = fit_points;
  functor.sqrt_w = &sqrt_w;
  const auto reweight = [&](const Eigen::VectorXd& x7) {
    const TorusSegmentPrimitive t = model.at(x7);
    for (std::size_t i = 0; i < fit_points->size(); ++i) {
      const RayPoint& p = (*fit_points)[i];
      const double res = std::abs(TorusFunctor::residual_m(t, p)) / p.sigma_m;
      sqrt_w[i] = res <= huber ? 1.0 : std::sqrt(huber / res);
    }
  };
  // Three Huber rounds of LM from x (7 parameters); false when it diverged.
  const auto solve = [&](Eigen::VectorXd& x) {
    Eigen::NumericalDiff<TorusFunctor> numeric(functor);
    for (int round = 0; round < 3; ++round) {
      Eigen::LevenbergMarquardt<Eigen::NumericalDiff<TorusFunctor>> lm(numeric);
      lm.parameters.maxfev = params.max_iterations * 8;
      lm.minimize(x);
      if (!x.allFinite()) return false;
      reweight(x);
    }
    x(6) = std::abs(x(6));
    return true;
  };
  // RMS of the whitened residuals (in sigmas) of the fit points.
  const auto rmsSigmas = [&](const Eigen::VectorXd& x) {
    const TorusSegmentPrimitive t = model.at(x);
    double ss = 0.0;
    for (const RayPoint& p : *fit_points) {
      ss += std::pow(TorusFunctor::residual_m(t, p) / p.sigma_m, 2);
    }
    return std::sqrt(ss / static_cast<double>(fit_points->size()));
  };
  const auto plausible = [&](const Eigen::VectorXd& x) {
    return x(5) >= params.min_major_over_minor * x(6) &&
           x(5) <= params.max_major_over_minor * x(6) && rmsSigmas(x) <= params.max_rms_sigma;
  };
  Eigen::VectorXd x = model.start();
  const bool free_ok = solve(x);
  // A wrong minimum (about 1 fit in 150 on random elbows: the major radius drifts out of its
  // range, or the tube settles across the bend): restart from the seed with the major radius
  // held, then free it from there, and keep whichever explains the points better.
  if (!free_ok || !plausible(x)) {
    std::fill(sqrt_w.begin(), sqrt_w.end(), 1.0);
    FixedMajorFunctor fixed;
    fixed.full = &functor;
    fixed.major_m = initial.major_radius_m;
    const Eigen::VectorXd x7 = model.start();
    Eigen::VectorXd x6(6);
    x6 << x7.head<5>(), x7(6);
    Eigen::NumericalDiff<FixedMajorFunctor> numeric(fixed);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<FixedMajorFunctor>> lm(numeric);
    lm.parameters.maxfev = params.max_iterations * 8;
    lm.minimize(x6);
    Eigen::VectorXd restart = FixedMajorFunctor::expand(x6, initial.major_radius_m);
    if (restart.allFinite()) {
      reweight(restart);
      if (solve(restart) && (!free_ok || rmsSigmas(restart) < rmsSigmas(x))) x = restart;
    }
  }
  if (!x.allFinite()) return failFit("refinement diverged");
  TorusFitResult out;
  out.torus = model.at(x);
  functor.points = &points;
  sqrt_w.assign(n, 1.0);
  double sum_sq = 0.0;
  double sum_sq_whitened = 0.0;
  double wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double res = TorusFunctor::residual_m(out.torus, points[i]);
    sum_sq += res * res;
    const double a = std::abs(res) / points[i].sigma_m;
    sum_sq_whitened += a * a;
    sqrt_w[i] = a <= huber ? 1.0 : std::sqrt(huber / a);
    wsum += sqrt_w[i] * sqrt_w[i];
  }
  out.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  const double rms_sigmas = std::sqrt(sum_sq_whitened / static_cast<double>(n));
  if (!std::isfinite(out.rms_m)) return failFit("refinement produced non-finite residuals");
  {
    Eigen::VectorXd f(static_cast<Eigen::Index>(n));
    functor(x, f);
    const auto fc = detail::fitCovariance<7>(functor, x, f, wsum);
    if (!fc) return failFit("degenerate geometry: singular information matrix");
    const Eigen::Matrix<double, 7, 7>& cov = fc->covariance;
    out.sigma_position_m = std::sqrt(std::max(0.0, cov.topLeftCorner<3, 3>().trace()));
    out.sigma_axis_rad = std::sqrt(std::max(0.0, cov(3, 3) + cov(4, 4)));
    out.sigma_major_radius_m = std::sqrt(std::max(0.0, cov(5, 5)));
    out.sigma_minor_radius_m = std::sqrt(std::max(0.0, cov(6, 6)));
  }
  // The sweep: the angles the points cover, about the middle of the initial window.
  {
    const double mid = 0.5 * out.torus.sweep_rad;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const RayPoint& p : points) {
      const double a = angleAbout(out.torus, p.p_FP, mid);
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    setArc(out.torus, lo, hi);
  }
  const double big_r = out.torus.major_radius_m, r = out.torus.minor_radius_m;
  if (!(big_r > 0) || !(r > 0)) return failFit("refinement gave a non-positive radius");
  if (big_r < params.min_major_over_minor * r || big_r > params.max_major_over_minor * r) {
    out.reason = "major / minor radius " + format(big_r / r) + " outside [" +
                 format(params.min_major_over_minor) + ", " + format(params.max_major_over_minor) +
                 "]";
    return out;
  }
  // The sensors must see the outside of the tube (a concave channel is not a pipe): the points
  // nearer to their own sensor than the centre line is, on average.
  double behind = 0.0;
  for (const RayPoint& p : points) {
    const Eigen::Vector3d p_T = out.torus.X_FT.inverse() * p.p_FP;
    const double th = std::atan2(p_T.y(), p_T.x());
    const Eigen::Vector3d q_F =
        out.torus.X_FT * Eigen::Vector3d(big_r * std::cos(th), big_r * std::sin(th), 0.0);
    behind += (p.p_FP - p.p_FS).norm() - (q_F - p.p_FS).norm();
  }
  if (behind > 0) {
    out.reason = "points lie behind the tube's centre line (concave)";
    return out;
  }
  if (rms_sigmas > params.max_rms_sigma) {
    out.reason = "torus does not explain the points: rms " + format(out.rms_m) + " m (" +
                 format(rms_sigmas) + " sigma) > " + format(params.max_rms_sigma) + " sigma";
    return out;
  }
  out.ok = true;
  return out;
}

TorusFitResult fitTorus(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p_FS,
                        double sigma_m, const TorusSegmentPrimitive& initial,
                        const TorusParams& params) {
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m), "fitTorus: sigma_m must be > 0, got ",
                       sigma_m);
  std::vector<RayPoint> rays;
  rays.reserve(points.size());
  for (const Eigen::Vector3d& p : points) rays.push_back({p, p_FS, sigma_m});
  return fitTorusAlongRays(rays, initial, params);
}

TorusSeed seedTorusFromElbow(const CylinderPrimitive& a, const CylinderPrimitive& b,
                             const TorusParams& params) {
  validate(params);
  TorusSeed out;
  const double ra = a.radius_m, rb = b.radius_m;
  if (!(ra > 0) || !(rb > 0) || std::max(ra, rb) > params.max_radius_ratio * std::min(ra, rb)) {
    out.reason = "radii " + format(ra) + " and " + format(rb) + " m differ too much (a reducer)";
    return out;
  }
  // Closest points of the axes: the meeting point P.
  const Eigen::Vector3d da = a.axis_direction_F.normalized(), db = b.axis_direction_F.normalized();
  const Eigen::Vector3d w = a.axis_point_F - b.axis_point_F;
  const double c = da.dot(db);
  const double denom = 1.0 - c * c;
  if (denom < 1e-6) {
    out.reason = "parallel axes";
    return out;
  }
  const double ta = (c * db.dot(w) - da.dot(w)) / denom;
  const double tb = (db.dot(w) - c * da.dot(w)) / denom;
  const Eigen::Vector3d p = 0.5 * ((a.axis_point_F + ta * da) + (b.axis_point_F + tb * db));
  // Each pipe's near end, and the unit directions from it towards P (ua) and from P out along
  // b (ub).
  const auto nearEnd = [](const CylinderPrimitive& cyl, const Eigen::Vector3d& d, double t) {
    return std::abs(t - cyl.extent_min_m) < std::abs(t - cyl.extent_max_m)
               ? cyl.axis_point_F + cyl.extent_min_m * d
               : cyl.axis_point_F + cyl.extent_max_m * d;
  };
  const Eigen::Vector3d end_a = nearEnd(a, da, ta), end_b = nearEnd(b, db, tb);
  const Eigen::Vector3d to_p = p - end_a, from_p = end_b - p;
  const double la = to_p.norm(), lb = from_p.norm();
  if (la < 1e-6 || lb < 1e-6) {
    out.reason = "a pipe ends at the axes' meeting point: no room for a bend";
    return out;
  }
  const Eigen::Vector3d ua = to_p / la, ub = from_p / lb;
  const double deflection = std::acos(std::clamp(ua.dot(ub), -1.0, 1.0));
  if (deflection < 1e-3 || deflection > std::numbers::pi - 1e-3) {
    out.reason = "no bend between the pipes: deflection " + format(deflection) + " rad";
    return out;
  }
  const double minor = 0.5 * (ra + rb);
  const double l = 0.5 * (la + lb);
  const double major = l / std::tan(0.5 * deflection);
  if (major < params.min_major_over_minor * minor || major > params.max_major_over_minor * minor) {
    out.reason = "the ends' bend radius " + format(major) + " m is not " +
                 format(params.min_major_over_minor) + "-" + format(params.max_major_over_minor) +
                 " tube radii (" + format(minor) + " m)";
    return out;
  }
  const Eigen::Vector3d z = ua.cross(ub).normalized();
  const Eigen::Vector3d centre = p + (ub - ua).normalized() * (major / std::cos(0.5 * deflection));
  const Eigen::Vector3d tangent_a = p - l * ua;
  const Eigen::Vector3d x = (tangent_a - centre).normalized();
  out.torus.X_FT.linear().col(0) = x;
  out.torus.X_FT.linear().col(1) = z.cross(x);
  out.torus.X_FT.linear().col(2) = z;
  out.torus.X_FT.translation() = centre;
  out.torus.major_radius_m = major;
  out.torus.minor_radius_m = minor;
  out.torus.sweep_rad = deflection;
  out.ok = true;
  return out;
}

namespace {

/// A pixel no plane, cylinder, sphere or box claims (its region is none of theirs).
struct Candidate {
  Eigen::Vector3d p_F;
  Eigen::Vector3d u_F;  ///< unit ray
  double range_m;
  double sigma_m;
};

/// Range at which `u` meets the cylinder within its extent, or NaN.
double cylinderRangeWithin(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                           const CylinderPrimitive& c) {
  const Eigen::Vector3d axis = c.axis_direction_F.normalized();
  const double t = alongRayHitRange(origin, u, c.axis_point_F, axis, c.radius_m);
  const double s = (origin + t * u - c.axis_point_F).dot(axis);
  if (s < c.extent_min_m || s > c.extent_max_m) return std::numeric_limits<double>::quiet_NaN();
  return t;
}

struct Selection {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> sigmas;
};

/// The candidates whose rays meet `torus` within its sweep and within the gate of its hit
/// range, and that none of `cylinders` (within their extents) explains as well.
Selection selectPixels(const std::vector<Candidate>& candidates, const Eigen::Vector3d& p_FS,
                       const TorusSegmentPrimitive& torus,
                       const std::vector<const CylinderPrimitive*>& cylinders, double min_gate_m,
                       const TorusParams& params) {
  Selection s;
  const Eigen::Vector3d centre = torus.X_FT.translation();
  const double reach = torus.major_radius_m + 2.0 * torus.minor_radius_m + min_gate_m;
  for (const Candidate& c : candidates) {
    if ((c.p_F - centre).norm() > reach) continue;
    const TorusHit hit = torusHitRange(p_FS, c.u_F, torus);
    if (!hit.hit || !hit.in_sweep) continue;
    const double res = std::abs(c.range_m - hit.range_m);
    if (res > std::max(params.gate_sigma * c.sigma_m, min_gate_m)) continue;
    bool cylinder_better = false;
    for (const CylinderPrimitive* cyl : cylinders) {
      const double tc = cylinderRangeWithin(p_FS, c.u_F, *cyl);
      if (std::isfinite(tc) && std::abs(c.range_m - tc) <= res) cylinder_better = true;
    }
    if (cylinder_better) continue;
    s.points.push_back(c.p_F);
    s.sigmas.push_back(c.sigma_m);
  }
  return s;
}

/// How many candidates lie on the tube within its sweep (orthogonal distance e <= gate_m), and
/// the seed search's score: the sum of 1 - (e / gate)^2 over them (an Epanechnikov kernel: a
/// hypothesis that gathers points loosely, e.g. a larger torus through the bend and the
/// straight pipe after it, scores below one that they lie on).
struct TubeScore {
  std::size_t count = 0;
  double score = 0.0;
};
TubeScore countOnTube(const std::vector<const Candidate*>& near, const TorusSegmentPrimitive& torus,
                      double gate_m) {
  const Eigen::Isometry3d X_TF = torus.X_FT.inverse();
  const double big_r = torus.major_radius_m, r = torus.minor_radius_m;
  std::size_t n = 0;
  double score = 0.0;
  for (const Candidate* c : near) {
    const Eigen::Vector3d p = X_TF * c->p_F;
    // The distance to the tube first: most candidates are far from any one hypothesis, and
    // the angle (an atan2) is needed only for those on it.
    // (sqrt, not std::hypot: metre-scale values cannot overflow, and glibc's hypot cost a
    // tenth of a whole IODOX reconstruction here.)
    const double radial = std::sqrt(p.x() * p.x() + p.y() * p.y()) - big_r;
    const double e = std::abs(std::sqrt(radial * radial + p.z() * p.z()) - r) / gate_m;
    if (e > 1.0) continue;
    double theta = std::atan2(p.y(), p.x());
    if (theta < 0) theta += kTwoPi;
    if (theta > torus.sweep_rad) continue;
    ++n;
    score += 1.0 - e * e;
  }
  return {n, score};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double planeRms(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0);
  return std::sqrt(std::max(0.0, smallest) / static_cast<double>(points.size()));
}

/// The torus leaving cylinder end `end_F` along unit `d_F` (outwards), bending towards unit
/// `b_F` (perpendicular to d_F) with major radius `major` and sweep `sweep`: the arc starts at
/// the end, tangent to the axis.
TorusSegmentPrimitive torusFromEnd(const Eigen::Vector3d& end_F, const Eigen::Vector3d& d_F,
                                   const Eigen::Vector3d& b_F, double major, double minor,
                                   double sweep) {
  TorusSegmentPrimitive t;
  t.X_FT.linear().col(0) = -b_F;
  t.X_FT.linear().col(1) = d_F;
  t.X_FT.linear().col(2) = d_F.cross(b_F);
  t.X_FT.translation() = end_F + major * b_F;
  t.major_radius_m = major;
  t.minor_radius_m = minor;
  t.sweep_rad = sweep;
  return t;
}

/// Where a pipe's axis touches a torus' centre circle: the circle point (angle theta in T)
/// whose tangent is parallel to the axis, the nearer of the two to `end_F`; its distance from
/// the axis line, the axis' tilt out of the bend plane, and the axis parameter of its foot.
struct TangentPoint {
  double theta = 0.0;
  double offset_m = 0.0;
  double tilt_rad = 0.0;
  double axis_parameter = 0.0;
};
TangentPoint tangentPoint(const TorusSegmentPrimitive& t, const CylinderPrimitive& c,
                          const Eigen::Vector3d& end_F) {
  TangentPoint out;
  const Eigen::Vector3d axis_F = c.axis_direction_F.normalized();
  const Eigen::Vector3d d_T = t.X_FT.linear().transpose() * axis_F;
  out.tilt_rad = std::asin(std::clamp(std::abs(d_T.z()), 0.0, 1.0));
  // tangent(theta) = (-sin, cos, 0) parallel to (dx, dy): theta = atan2(-dx, dy) (or + pi).
  const double base = std::atan2(-d_T.x(), d_T.y());
  double best = std::numeric_limits<double>::infinity();
  for (const double theta : {base, base + std::numbers::pi}) {
    const Eigen::Vector3d q_F = t.X_FT * Eigen::Vector3d(t.major_radius_m * std::cos(theta),
                                                         t.major_radius_m * std::sin(theta), 0.0);
    const double dist = (q_F - end_F).norm();
    if (dist < best) {
      best = dist;
      out.theta = theta;
      const double s = (q_F - c.axis_point_F).dot(axis_F);
      out.axis_parameter = s;
      out.offset_m = (q_F - (c.axis_point_F + s * axis_F)).norm();
    }
  }
  return out;
}

/// Where a free bend ends: its pixels beyond the true end lie on the straight pipe that leaves
/// it tangentially, which the torus still explains for a while (the pipe departs from the arc
/// only as R (1 / cos(delta) - 1)). The end angle in [t0 + (t1 - t0) / 4, t1] (0.5 degree steps)
/// that minimises the squared orthogonal residuals of "torus up to it, straight tangent pipe
/// after it" over the points; angles about `mid` as angleAbout.
double bendEndAngle(const TorusSegmentPrimitive& t, const std::vector<Eigen::Vector3d>& points,
                    double t0, double t1, double mid) {
  const Eigen::Isometry3d X_TF = t.X_FT.inverse();
  const double big_r = t.major_radius_m, r = t.minor_radius_m;
  std::vector<Eigen::Vector3d> p_T;
  std::vector<double> angle;
  for (const auto& p : points) {
    p_T.push_back(X_TF * p);
    angle.push_back(angleAbout(t, p, mid));
  }
  constexpr double kStep = std::numbers::pi / 360.0;
  double best = t1, best_cost = std::numeric_limits<double>::infinity();
  for (double te = t0 + 0.25 * (t1 - t0); te <= t1 + 1e-12; te += kStep) {
    const Eigen::Vector3d q(big_r * std::cos(te), big_r * std::sin(te), 0.0);
    const Eigen::Vector3d tau(-std::sin(te), std::cos(te), 0.0);
    double cost = 0.0;
    for (std::size_t i = 0; i < p_T.size(); ++i) {
      double e;
      if (angle[i] <= te) {
        const double radial = std::sqrt(p_T[i].x() * p_T[i].x() + p_T[i].y() * p_T[i].y()) - big_r;
        e = std::sqrt(radial * radial + p_T[i].z() * p_T[i].z()) - r;
      } else {
        const Eigen::Vector3d w = p_T[i] - q;
        e = (w - w.dot(tau) * tau).norm() - r;
      }
      cost += e * e;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = te;
    }
  }
  return best;
}

/// One seed hypothesis family: a cylinder end and the bend directions to try.
struct EndSeed {
  const Primitive* cylinder = nullptr;
  const Primitive* other = nullptr;  ///< the elbow joint's second cylinder, if any
  bool max_end = true;               ///< the end at extent_max (else extent_min)
};

}  // namespace

std::vector<TorusDecision> findTorusSegments(std::vector<Primitive>& primitives,
                                             const RangeImage& image, double sigma_m,
                                             const std::vector<int>& labels,
                                             const TorusParams& params) {
  validateImageSearch("findTorusSegments", image, sigma_m, labels, params, true);
  std::vector<TorusDecision> decisions;
  if (!params.enabled) return decisions;
  int next_id = nextNumber(primitives, "tor-");
  // The candidates: pixels no plane, cylinder, sphere or box explains. A plane's or a
  // cylinder's region claims only the pixels its model explains (within the gate): a pipe's
  // region often takes in part of its bend. Spheres' and boxes' regions claim all theirs.
  std::map<int, const Primitive*> claimed;
  for (const Primitive& p : primitives) {
    if (std::holds_alternative<QuadricPrimitive>(p.shape)) continue;
    if (p.region >= 0) claimed[p.region] = &p;
    if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
      for (const int r : box->face_regions) claimed[r] = &p;
    }
  }
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const float range = image.range_m[i];
    if (!std::isfinite(range)) continue;
    const Eigen::Vector3d u = image.ray_F[i].cast<double>();
    if (!u.allFinite()) continue;
    const double sigma = pixelSigma(image, i, sigma_m);
    const Eigen::Vector3d p_F = image.p_FS + static_cast<double>(range) * u;
    if (!labels.empty() && labels[i] >= 0) {
      const auto it = claimed.find(labels[i]);
      if (it != claimed.end()) {
        const double gate = params.gate_sigma * sigma;
        bool explained = true;
        if (const auto* pl = std::get_if<PlanePrimitive>(&it->second->shape)) {
          explained = std::abs(pl->normal_F.dot(p_F) - pl->offset_m) <= gate;
        } else if (const auto* c = std::get_if<CylinderPrimitive>(&it->second->shape)) {
          const double tc = cylinderRangeWithin(image.p_FS, u, *c);
          explained = std::isfinite(tc) && std::abs(range - tc) <= gate;
        }
        if (explained) continue;
      }
    }
    candidates.push_back({p_F, u, range, sigma});
  }
  const std::vector<PipeJoint> joints = findPipeJoints(primitives);
  const auto byId = [&](const std::string& id) -> const Primitive* {
    for (const Primitive& q : primitives) {
      if (q.id == id && std::holds_alternative<CylinderPrimitive>(q.shape)) return &q;
    }
    return nullptr;
  };
  // Seeds: each elbow joint, then each cylinder end that no joint uses.
  std::vector<EndSeed> seeds;
  std::vector<std::pair<const Primitive*, bool>> joined_ends;
  const auto nearMaxEnd = [](const CylinderPrimitive& c, const Eigen::Vector3d& p_F) {
    const double t = (p_F - c.axis_point_F).dot(c.axis_direction_F.normalized());
    return std::abs(t - c.extent_max_m) < std::abs(t - c.extent_min_m);
  };
  for (const PipeJoint& joint : joints) {
    const Primitive* a = byId(joint.a);
    const Primitive* b = byId(joint.b);
    if (a == nullptr || b == nullptr) continue;
    const bool a_max = nearMaxEnd(std::get<CylinderPrimitive>(a->shape), joint.p_F);
    const bool b_max = nearMaxEnd(std::get<CylinderPrimitive>(b->shape), joint.p_F);
    joined_ends.emplace_back(a, a_max);
    if (joint.kind != PipeJointKind::kTee) joined_ends.emplace_back(b, b_max);
    if (joint.kind == PipeJointKind::kElbow) seeds.push_back({a, b, a_max});
  }
  if (params.search_free_ends) {
    for (const Primitive& p : primitives) {
      if (!std::holds_alternative<CylinderPrimitive>(p.shape)) continue;
      for (const bool max_end : {false, true}) {
        const bool used =
            std::find(joined_ends.begin(), joined_ends.end(),
                      std::pair<const Primitive*, bool>{&p, max_end}) != joined_ends.end();
        if (!used) seeds.push_back({&p, nullptr, max_end});
      }
    }
  }
  std::vector<Primitive> found;
  struct Trim {
    std::string id;
    bool max_end;
    double t;
  };
  std::vector<Trim> trims;  // pipe extents that grew into an accepted bend
  for (const EndSeed& seed : seeds) {
    const auto& ca = std::get<CylinderPrimitive>(seed.cylinder->shape);
    TorusDecision decision;
    decision.a = seed.cylinder->id;
    if (seed.other != nullptr) decision.b = seed.other->id;
    const double minor = ca.radius_m;
    if (!(minor <= params.max_minor_radius_m)) continue;  // a tank, not a pipe
    const Eigen::Vector3d axis = ca.axis_direction_F.normalized();
    const Eigen::Vector3d d = seed.max_end ? axis : Eigen::Vector3d(-axis);
    const Eigen::Vector3d end =
        ca.axis_point_F + (seed.max_end ? ca.extent_max_m : ca.extent_min_m) * axis;
    // Bend directions and sweep to try: the joint's plane, or all around the axis.
    std::vector<Eigen::Vector3d> bends;
    double sweep = params.search_sweep_rad;
    std::vector<const CylinderPrimitive*> rivals{&ca};
    const CylinderPrimitive* cb = nullptr;
    if (seed.other != nullptr) {
      cb = &std::get<CylinderPrimitive>(seed.other->shape);
      rivals.push_back(cb);
      const TorusSeed ts = seedTorusFromElbow(ca, *cb, params);
      if (!ts.ok) {
        decision.reason = "seed: " + ts.reason;
        decisions.push_back(decision);
        continue;
      }
      // The bend towards the other pipe, perpendicular to this one's axis.
      const Eigen::Vector3d db = cb->axis_direction_F.normalized();
      Eigen::Vector3d toward = db - db.dot(d) * d;
      // b's far side: the direction b runs away from the joint.
      const Eigen::Vector3d b_mid =
          cb->axis_point_F + 0.5 * (cb->extent_min_m + cb->extent_max_m) * db;
      if (toward.dot(b_mid - end) < 0) toward = -toward;
      bends.push_back(toward.normalized());
      sweep = ts.torus.sweep_rad + params.sweep_margin_rad;
    } else {
      const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
      for (int k = 0; k < params.search_bend_directions; ++k) {
        const double psi = kTwoPi * k / params.search_bend_directions;
        bends.push_back(std::cos(psi) * e1 + std::sin(psi) * e2);
      }
    }
    // Candidates near the end (within the largest hypothesis' reach), minus what the pipe
    // itself explains.
    const double reach = (params.max_major_over_minor + 2.0) * minor * 1.5;
    std::vector<const Candidate*> near;
    for (const Candidate& c : candidates) {
      if ((c.p_F - end).norm() > reach) continue;
      bool explained = false;
      for (const CylinderPrimitive* cyl : rivals) {
        const double tc = cylinderRangeWithin(image.p_FS, c.u_F, *cyl);
        if (std::isfinite(tc) && std::abs(c.range_m - tc) <= params.gate_sigma * c.sigma_m) {
          explained = true;
        }
      }
      if (!explained) near.push_back(&c);
    }
    if (near.size() < params.min_points) {
      decision.reason = "too few unexplained pixels near the end: " + std::to_string(near.size());
      decisions.push_back(decision);
      continue;
    }
    // The seed search: per start offset, the hypothesis with the best score on its tube; each
    // is fitted and the accepted fit with the lowest RMS is kept.
    const double gate_m = std::max(params.gate_sigma * sigma_m, 0.25 * minor);
    std::vector<TubeScore> best_per_back(params.search_start_back_radii + 1);
    std::vector<TorusSegmentPrimitive> hyp_per_back(best_per_back.size());
    for (int back = 0; back <= params.search_start_back_radii; ++back) {
      const Eigen::Vector3d start = end - back * minor * d;
      for (const Eigen::Vector3d& b : bends) {
        for (int k = 0; k < params.search_major_steps; ++k) {
          const double f = params.min_major_over_minor +
                           (params.max_major_over_minor - params.min_major_over_minor) * k /
                               std::max(1, params.search_major_steps - 1);
          const TorusSegmentPrimitive t = torusFromEnd(start, d, b, f * minor, minor, sweep);
          const TubeScore sc = countOnTube(near, t, gate_m);
          if (sc.score > best_per_back[back].score) {
            best_per_back[back] = sc;
            hyp_per_back[back] = t;
          }
        }
      }
    }
    std::vector<TorusSegmentPrimitive> hyps;
    std::size_t best_count = 0;
    for (std::size_t k = 0; k < hyp_per_back.size(); ++k) {
      best_count = std::max(best_count, best_per_back[k].count);
      if (best_per_back[k].count >= params.min_points) hyps.push_back(hyp_per_back[k]);
    }
    if (hyps.empty()) {
      decision.reason = "no bend: best seed has " + std::to_string(best_count) + " pixels < " +
                        std::to_string(params.min_points) + " (of " + std::to_string(near.size()) +
                        " unexplained near the end)";
      decisions.push_back(decision);
      continue;
    }
    bool any_ok = false;
    TorusDecision kept;
    TorusFitResult fit;
    Selection sel;
    double theta_start = 0.0;
    double t_tangent = 0.0;
    for (const TorusSegmentPrimitive& best : hyps) {
      // The window: the seed, started a margin before the end (the pipe may have grown into
      // the bend) and a margin beyond.
      TorusSegmentPrimitive window = best;
      setArc(window, -params.sweep_margin_rad, sweep + params.sweep_margin_rad);
      std::vector<Candidate> local;
      local.reserve(near.size());
      for (const Candidate* c : near) local.push_back(*c);
      Selection h_sel;
      TorusFitResult h_fit;
      h_fit.reason = "no h_fit";
      double fit_sigma = sigma_m;
      for (int round = 0; round < params.rounds; ++round) {
        const double min_gate = round == 0 ? params.seed_gate_minor_fraction * minor : 0.0;
        h_sel = selectPixels(local, image.p_FS, window, rivals, min_gate, params);
        if (h_sel.points.size() < params.min_points) {
          h_fit = TorusFitResult{};
          h_fit.reason = "too few bend pixels: " + std::to_string(h_sel.points.size()) + " < " +
                         std::to_string(params.min_points);
          break;
        }
        fit_sigma = median(h_sel.sigmas);
        h_fit = fitTorus(h_sel.points, image.p_FS, fit_sigma, window, params);
        if (!h_fit.ok && h_fit.reason.rfind("torus does not explain", 0) != 0) break;
        const double mid = 0.5 * h_fit.torus.sweep_rad;
        const Eigen::Vector3d start_F = window.X_FT * Eigen::Vector3d(window.major_radius_m, 0, 0);
        const double theta0 = angleAbout(h_fit.torus, start_F, mid);
        double theta1 = theta0 + sweep + 2.0 * params.sweep_margin_rad;
        if (cb == nullptr && round + 1 < params.rounds) {
          // A free bend: the next round stops where the pixels leave the arc for the straight
          // pipe beyond it (no cylinder claims those, and a larger torus would take them in).
          theta1 = std::min(theta1, bendEndAngle(h_fit.torus, h_sel.points, theta0, theta1, mid) +
                                        params.end_margin_rad);
        }
        window = h_fit.torus;
        setArc(window, theta0, theta1);
      }
      decision.points = h_sel.points.size();
      decision.rms_m = h_fit.rms_m;
      if (!h_fit.ok) {
        decision.reason = "h_fit rejected: " + h_fit.reason;
        continue;
      }
      TorusSegmentPrimitive torus = h_fit.torus;
      // It must continue the pipe: the same tube radius, the pipe's axis in the bend plane and
      // tangent to the centre line at a point near the pipe's end (the pipe's extent may have
      // grown into the bend: the tangent point, not the end, is where the bend starts).
      double h_theta_start = 0.0;
      double h_t_tangent = 0.0;
      {
        const double ratio =
            std::max(torus.minor_radius_m, minor) / std::min(torus.minor_radius_m, minor);
        const TangentPoint tp = tangentPoint(torus, ca, end);
        h_theta_start = tp.theta;
        h_t_tangent = tp.axis_parameter;
        const double along = (seed.max_end ? 1.0 : -1.0) *
                             (h_t_tangent - (seed.max_end ? ca.extent_max_m : ca.extent_min_m));
        const bool near_end =
            along <= params.max_end_offset_minor * minor &&
            along >= -(torus.major_radius_m + params.max_end_offset_minor * minor);
        if (ratio > params.max_continuation_ratio ||
            tp.offset_m > params.max_end_offset_minor * minor ||
            tp.tilt_rad > params.max_end_angle_rad || !near_end) {
          decision.reason = "does not continue " + seed.cylinder->id + ": radius ratio " +
                            format(ratio) + ", axis offset " + format(tp.offset_m) +
                            " m, axis tilt " + format(tp.tilt_rad) + " rad, tangent point " +
                            format(along) + " m beyond the end";
          continue;
        }
      }
      // The rivals on the same pixels.
      const std::size_t n = h_sel.points.size();
      const auto gainOver = [&](double rival_rms_m) {
        return gainOverRival(n, rival_rms_m, h_fit.rms_m, fit_sigma);
      };
      double cyl_sq = 0.0;
      for (const Eigen::Vector3d& q : h_sel.points) {
        const Eigen::Vector3d ray = q - image.p_FS;
        const double rho = ray.norm();
        const Eigen::Vector3d u = ray / rho;
        double best_res = std::numeric_limits<double>::infinity();
        for (const CylinderPrimitive* c : rivals) {
          best_res = std::min(
              best_res,
              std::abs(rho - alongRayHitRange(image.p_FS, u, c->axis_point_F,
                                              c->axis_direction_F.normalized(), c->radius_m)));
        }
        cyl_sq += best_res * best_res;
      }
      decision.gain_over_cylinders = gainOver(std::sqrt(cyl_sq / static_cast<double>(n)));
      decision.gain_over_plane = gainOver(planeRms(h_sel.points));
      ExtractionParams relaxed = withCylinderAcceptanceOff(ExtractionParams{}, n);
      relaxed.sphere.enabled = false;
      const CylinderFitResult cyl = fitCylinder(h_sel.points, image.p_FS, fit_sigma, relaxed);
      decision.gain_over_cylinder =
          cyl.ok ? gainOver(cyl.rms_m) : std::numeric_limits<double>::infinity();
      const double worst = std::min(
          {decision.gain_over_cylinders, decision.gain_over_plane, decision.gain_over_cylinder});
      if (worst < params.min_gain) {
        decision.reason = "a rival explains the bend as well: gains over the pipes " +
                          format(decision.gain_over_cylinders) + ", a plane " +
                          format(decision.gain_over_plane) + ", a cylinder " +
                          format(decision.gain_over_cylinder) + " (need " +
                          format(params.min_gain) + ")";
        continue;
      }
      if (!any_ok || h_fit.rms_m < fit.rms_m) {
        any_ok = true;
        kept = decision;
        fit = h_fit;
        sel = h_sel;
        theta_start = h_theta_start;
        t_tangent = h_t_tangent;
      }
    }
    if (!any_ok) {
      decisions.push_back(decision);
      continue;
    }
    decision = kept;
    const std::size_t n = sel.points.size();
    TorusSegmentPrimitive torus = fit.torus;
    // The arc starts where the pipe stops; it ends where the other pipe starts (an elbow
    // joint) or where its pixels do.
    {
      const double mid = 0.5 * torus.sweep_rad;
      const auto angleOf = [&](const Eigen::Vector3d& p_F) { return angleAbout(torus, p_F, mid); };
      double t0 =
          angleOf(torus.X_FT * Eigen::Vector3d(torus.major_radius_m * std::cos(theta_start),
                                               torus.major_radius_m * std::sin(theta_start), 0.0));
      double t1 = torus.sweep_rad;
      if (cb != nullptr) {
        const Eigen::Vector3d db = cb->axis_direction_F.normalized();
        const Eigen::Vector3d e0 = cb->axis_point_F + cb->extent_min_m * db;
        const Eigen::Vector3d e1 = cb->axis_point_F + cb->extent_max_m * db;
        const Eigen::Vector3d c = torus.X_FT.translation();
        const TangentPoint tb =
            tangentPoint(torus, *cb,
                         std::abs((e0 - c).norm() - torus.major_radius_m) <
                                 std::abs((e1 - c).norm() - torus.major_radius_m)
                             ? e0
                             : e1);
        if (tb.offset_m <= params.max_end_offset_minor * minor &&
            tb.tilt_rad <= params.max_end_angle_rad) {
          t1 =
              angleOf(torus.X_FT * Eigen::Vector3d(torus.major_radius_m * std::cos(tb.theta),
                                                   torus.major_radius_m * std::sin(tb.theta), 0.0));
        }
        if (t1 < t0 || t1 > torus.sweep_rad + 2.0 * params.sweep_margin_rad) t1 = torus.sweep_rad;
      }
      if (t0 < -2.0 * params.sweep_margin_rad || t0 > 0.5 * torus.sweep_rad) t0 = 0.0;
      if (cb == nullptr) t1 = bendEndAngle(torus, sel.points, t0, t1, mid);
      if (t1 - t0 > 1e-3) setArc(torus, t0, t1);
      torus.joins = {seed.cylinder->id};
      if (seed.other != nullptr) torus.joins.push_back(seed.other->id);
    }
    // Two seeds may find the same bend (a free end near a joint's): keep the better-supported.
    bool duplicate = false;
    for (Primitive& other : found) {
      const auto& t = std::get<TorusSegmentPrimitive>(other.shape);
      if ((t.X_FT.translation() - torus.X_FT.translation()).norm() <
          0.5 * std::min(t.major_radius_m, torus.major_radius_m)) {
        duplicate = true;
        decision.reason = "the same bend as " + other.id;
        break;
      }
    }
    if (duplicate) {
      decisions.push_back(decision);
      continue;
    }
    Primitive prim;
    prim.id = "tor-" + std::to_string(next_id++);
    prim.shape = torus;
    prim.fit_rms_m = fit.rms_m;
    prim.point_count = n;
    prim.sigma_radius_m = fit.sigma_minor_radius_m;
    prim.sigma_axis_rad = fit.sigma_axis_rad;
    prim.sigma_position_m = fit.sigma_position_m;
    decision.ok = true;
    decision.reason = "accepted";
    trims.push_back({seed.cylinder->id, seed.max_end, t_tangent});
    decisions.push_back(decision);
    found.push_back(std::move(prim));
  }
  // A pipe whose extent grew into its bend stops where the bend starts.
  for (const Trim& trim : trims) {
    for (Primitive& p : primitives) {
      auto* c = std::get_if<CylinderPrimitive>(&p.shape);
      if (c == nullptr || p.id != trim.id) continue;
      if (trim.max_end && trim.t < c->extent_max_m && trim.t > c->extent_min_m) {
        c->extent_max_m = trim.t;
      } else if (!trim.max_end && trim.t > c->extent_min_m && trim.t < c->extent_max_m) {
        c->extent_min_m = trim.t;
      }
    }
  }
  for (Primitive& p : found) primitives.push_back(std::move(p));
  return decisions;
}

std::vector<BentCylinderDecision> replaceBentCylinders(std::vector<Primitive>& primitives,
                                                       const RangeImage& image, double sigma_m,
                                                       const std::vector<int>& labels,
                                                       const TorusParams& params) {
  validateImageSearch("replaceBentCylinders", image, sigma_m, labels, params, false);
  std::vector<BentCylinderDecision> decisions;
  if (!params.enabled || !params.replace_bent_cylinders) return decisions;
  int next_id = nextNumber(primitives, "tor-");
  std::map<int, std::size_t> cylinder_of_region;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    const auto* c = std::get_if<CylinderPrimitive>(&primitives[j].shape);
    if (c != nullptr && primitives[j].region >= 0) cylinder_of_region[primitives[j].region] = j;
  }
  std::map<std::size_t, std::vector<std::size_t>> pixels_of;  // primitive index -> pixels
  for (std::size_t i = 0; i < image.size(); ++i) {
    const auto it = cylinder_of_region.find(labels[i]);
    if (it == cylinder_of_region.end() || !std::isfinite(image.range_m[i]) ||
        !image.ray_F[i].allFinite())
      continue;
    pixels_of[it->second].push_back(i);
  }
  for (const auto& [j, pixels] : pixels_of) {
    Primitive& prim = primitives[j];
    const CylinderPrimitive cyl = std::get<CylinderPrimitive>(prim.shape);  // prim may change
    BentCylinderDecision decision;
    decision.cylinder_id = prim.id;
    const std::size_t n = pixels.size();
    if (n < params.min_bent_cylinder_points) continue;
    // A region longer than a bend can be is not all bend: the centre line's arc at most
    // max_major_over_minor tube radii about the bend's centre over search_sweep_rad, plus a
    // tube radius at either end (the cylinder's radius as the tube's: a chord's fit inflates
    // it, which only lets more regions through).
    const double longest_bend_m =
        (params.max_major_over_minor * params.search_sweep_rad + 2.0) * cyl.radius_m;
    if (cyl.extent_max_m - cyl.extent_min_m > longest_bend_m) continue;
    std::vector<Eigen::Vector3d> points;
    std::vector<double> sigmas;
    points.reserve(n);
    for (const std::size_t i : pixels) {
      points.push_back(image.point_F(i));
      sigmas.push_back(pixelSigma(image, i, sigma_m));
    }
    const double fit_sigma = median(sigmas);
    // The halves along the cylinder's axis.
    const Eigen::Vector3d axis = cyl.axis_direction_F.normalized();
    std::vector<std::pair<double, std::size_t>> along(n);
    for (std::size_t k = 0; k < n; ++k) along[k] = {(points[k] - cyl.axis_point_F).dot(axis), k};
    std::sort(along.begin(), along.end());
    std::array<std::vector<Eigen::Vector3d>, 2> half;
    for (std::size_t k = 0; k < n; ++k) half[k < n / 2 ? 0 : 1].push_back(points[along[k].second]);
    // A radius under the extraction's minimum or no sigma: the fit degenerated (a few columns
    // of points that any thin cylinder grazes) ...
    const auto sane = [](const CylinderFitResult& f) {
      return f.ok && f.cylinder.radius_m >= ExtractionParams{}.min_radius_m &&
             std::isfinite(f.sigma_radius_m);
    };
    std::array<CylinderFitResult, 2> fits;
    bool halves_ok = true;
    for (int h = 0; h < 2; ++h) {
      ExtractionParams relaxed = withCylinderAcceptanceOff(ExtractionParams{}, half[h].size());
      relaxed.sphere.enabled = false;
      relaxed.cone.enabled = false;
      fits[h] = fitCylinder(half[h], image.p_FS, fit_sigma, relaxed);
      if (!sane(fits[h])) {
        // ... then it starts again from the whole region's cylinder.
        std::vector<RayPoint> rays;
        rays.reserve(half[h].size());
        for (const Eigen::Vector3d& q : half[h]) rays.push_back({q, image.p_FS, fit_sigma});
        const AlongRayCylinderFit again = fitCylinderAlongRays(rays, cyl);
        if (again.ok) {
          fits[h].ok = true;
          fits[h].cylinder = again.cylinder;
          fits[h].rms_m = again.rms_m;
          fits[h].sigma_radius_m = again.sigma_radius_m;
          fits[h].sigma_axis_rad = again.sigma_axis_rad;
          fits[h].sigma_position_m = again.sigma_position_m;
        }
      }
      halves_ok = halves_ok && sane(fits[h]);
    }
    if (!halves_ok) {
      decision.reason = "a half's cylinder fit failed or degenerated (radii " +
                        format(fits[0].cylinder.radius_m) + " and " +
                        format(fits[1].cylinder.radius_m) + " m)";
      decisions.push_back(decision);
      continue;
    }
    // A bend's halves are one tube: the same radius within max_radius_ratio or within 3 sigma
    // of their difference (a cylinder fitted to half a bend is loose: 0.13 against 0.10 m at
    // 2 sigma on tests/e2e/elbow.yaml's bend alone); else a reducer, or two objects in one
    // region (a pump's motor and casing: 0.16 against 0.05 m, 16 sigma).
    const double r0 = fits[0].cylinder.radius_m, r1 = fits[1].cylinder.radius_m;
    const double sigma_dr = std::hypot(fits[0].sigma_radius_m, fits[1].sigma_radius_m);
    if (!(std::max(r0, r1) <= params.max_radius_ratio * std::min(r0, r1)) &&
        !(std::abs(r0 - r1) <= 3.0 * sigma_dr)) {
      decision.reason = "the halves' radii " + format(r0) + " and " + format(r1) +
                        " m differ (by " + format(std::abs(r0 - r1) / sigma_dr) + " sigma)";
      decisions.push_back(decision);
      continue;
    }
    // Each half's axis, oriented along the cylinder's, and its midpoint over the half's points.
    std::array<Eigen::Vector3d, 2> d, m;
    for (int h = 0; h < 2; ++h) {
      const CylinderPrimitive& c = fits[h].cylinder;
      d[h] = c.axis_direction_F.normalized();
      if (d[h].dot(axis) < 0) d[h] = -d[h];
      double t_sum = 0.0;
      for (const Eigen::Vector3d& q : half[h]) t_sum += (q - c.axis_point_F).dot(d[h]);
      m[h] = c.axis_point_F + (t_sum / static_cast<double>(half[h].size())) * d[h];
    }
    decision.halves_angle_rad = std::acos(std::clamp(d[0].dot(d[1]), -1.0, 1.0));
    decision.halves_sigma_rad = std::hypot(fits[0].sigma_axis_rad, fits[1].sigma_axis_rad);
    // A region whose halves bend apart by min_bent_halves_angle_rad and 3 sigma, but which no
    // torus explains, is not one straight pipe either: an unclassified quadric.
    const auto notStraight = [&] {
      if (!(decision.halves_angle_rad > params.min_bent_halves_angle_rad) ||
          !(decision.halves_sigma_rad > 0) ||
          !(decision.halves_angle_rad > 3.0 * decision.halves_sigma_rad))
        return;
      const QuadricFit qf = fitQuadric(points, QuadricNormalization::kTaubin);
      if (!qf.ok) return;
      QuadricPrimitive shape;
      shape.coefficients = qf.coefficients_F;
      prim.shape = shape;
      prim.id = "quad-" + std::to_string(nextNumber(primitives, "quad-"));
      prim.fit_rms_m = std::sqrt(qf.error / static_cast<double>(points.size()));
      prim.sigma_radius_m = prim.sigma_axis_rad = prim.sigma_position_m =
          std::numeric_limits<double>::quiet_NaN();
      decision.quadric_id = prim.id;
      decision.reason += "; not one straight pipe: its halves' axes " +
                         format(decision.halves_angle_rad * 180.0 / std::numbers::pi) +
                         " deg apart (" +
                         format(decision.halves_angle_rad / decision.halves_sigma_rad) + " sigma)";
    };
    const Eigen::Vector3d z = d[0].cross(d[1]);
    if (z.norm() < 1e-3) {
      decision.reason = "the halves' axes are parallel";
      decisions.push_back(decision);
      continue;
    }
    // The circle through m0 and m1, tangent to d0 at m0 (its centre on m0's in-plane normal,
    // equidistant from both).
    const Eigen::Vector3d zn = z.normalized();
    Eigen::Vector3d n0 = zn.cross(d[0]);
    const Eigen::Vector3d chord = m[1] - m[0];
    if (n0.dot(chord) < 0) n0 = -n0;
    const double denom = 2.0 * n0.dot(chord);
    if (!(denom > 1e-9)) {
      decision.reason = "no circle through the halves";
      decisions.push_back(decision);
      continue;
    }
    const double major = chord.squaredNorm() / denom;
    const double minor = 0.5 * (fits[0].cylinder.radius_m + fits[1].cylinder.radius_m);
    TorusSegmentPrimitive seed;
    const Eigen::Vector3d centre = m[0] + major * n0;
    const Eigen::Vector3d x = (m[0] - centre).normalized();
    seed.X_FT.linear().col(0) = x;
    seed.X_FT.linear().col(2) = x.cross(d[0]).normalized();
    seed.X_FT.linear().col(1) = seed.X_FT.linear().col(2).cross(x);
    seed.X_FT.translation() = centre;
    seed.major_radius_m = major;
    seed.minor_radius_m = minor;
    const Eigen::Vector3d m1_T = seed.X_FT.inverse() * m[1];
    const double theta1 = std::atan2(m1_T.y(), m1_T.x());
    if (!(major > 0) || !(minor > 0) || !(theta1 > 0)) {
      decision.reason = "no bend through the halves";
      decisions.push_back(decision);
      continue;
    }
    // Each half's midpoint is about a quarter of the bend from its end: the window runs a half
    // of theta1 beyond both.
    setArc(seed, -0.5 * theta1 - params.sweep_margin_rad, 1.5 * theta1 + params.sweep_margin_rad);
    const TorusFitResult fit = fitTorus(points, image.p_FS, fit_sigma, seed, params);
    if (!fit.ok) {
      decision.reason = "torus rejected: " + fit.reason;
      notStraight();
      decisions.push_back(decision);
      continue;
    }
    if (!(fit.torus.minor_radius_m <= params.max_minor_radius_m)) {
      decision.reason = "the torus' tube radius " + format(fit.torus.minor_radius_m) +
                        " m is a vessel's, not a pipe's";
      notStraight();
      decisions.push_back(decision);
      continue;
    }
    // The tube is the halves': within max_continuation_ratio of their mean radius, or within
    // 3 sigma of it.
    const double tube_ratio =
        std::max(fit.torus.minor_radius_m, minor) / std::min(fit.torus.minor_radius_m, minor);
    if (!(tube_ratio <= params.max_continuation_ratio) &&
        !(std::abs(fit.torus.minor_radius_m - minor) <= 1.5 * sigma_dr)) {
      decision.reason = "the torus' tube radius " + format(fit.torus.minor_radius_m) +
                        " m is not the halves' " + format(minor) + " m";
      notStraight();
      decisions.push_back(decision);
      continue;
    }
    double cyl_sq = 0.0;
    for (const Eigen::Vector3d& q : points) {
      const Eigen::Vector3d ray = q - image.p_FS;
      const double rho = ray.norm();
      const double res =
          rho - alongRayHitRange(image.p_FS, ray / rho, cyl.axis_point_F, axis, cyl.radius_m);
      cyl_sq += res * res;
    }
    decision.gain =
        gainOverRival(n, std::sqrt(cyl_sq / static_cast<double>(n)), fit.rms_m, fit_sigma);
    if (!(decision.gain >= params.min_gain)) {
      decision.reason = "the cylinder explains it as well: gain " + format(decision.gain) + " < " +
                        format(params.min_gain);
      decisions.push_back(decision);
      continue;
    }
    prim.id = "tor-" + std::to_string(next_id++);
    prim.shape = fit.torus;
    prim.fit_rms_m = fit.rms_m;
    prim.point_count = n;
    prim.sigma_radius_m = fit.sigma_minor_radius_m;
    prim.sigma_axis_rad = fit.sigma_axis_rad;
    prim.sigma_position_m = fit.sigma_position_m;
    decision.torus_id = prim.id;
    decision.replaced = true;
    decision.reason = "a bend";
    decisions.push_back(decision);
  }
  return decisions;
}

std::vector<TorusMerge> mergeDuplicateTori(std::vector<Primitive>& primitives,
                                           const RangeImage& image, double sigma_m,
                                           const std::vector<int>& labels,
                                           const TorusParams& params) {
  validateImageSearch("mergeDuplicateTori", image, sigma_m, labels, params, false);
  std::vector<TorusMerge> merges;
  if (!params.enabled) return merges;
  std::map<int, std::size_t> torus_of_region;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (std::holds_alternative<TorusSegmentPrimitive>(primitives[j].shape) &&
        primitives[j].region >= 0)
      torus_of_region[primitives[j].region] = j;
  }
  if (torus_of_region.size() < 2) return merges;
  std::map<int, std::vector<std::size_t>> pixels_of;  // region -> valid pixels
  std::set<std::pair<int, int>> touching;
  const int w = image.width;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const int l = labels[i];
    if (torus_of_region.count(l) == 0) continue;
    if (std::isfinite(image.range_m[i]) && image.ray_F[i].allFinite()) pixels_of[l].push_back(i);
    const int col = static_cast<int>(i % static_cast<std::size_t>(w));
    for (const std::size_t j : {i + 1, i + static_cast<std::size_t>(w)}) {
      if (j >= image.size() || (j == i + 1 && col + 1 >= w)) continue;
      const int m = labels[j];
      if (m != l && torus_of_region.count(m) != 0)
        touching.insert({std::min(l, m), std::max(l, m)});
    }
  }
  std::vector<char> removed(primitives.size(), 0);
  for (const auto& [ra, rb] : touching) {
    const std::size_t ja = torus_of_region[ra], jb = torus_of_region[rb];
    if (removed[ja] != 0 || removed[jb] != 0) continue;
    const auto& pa = pixels_of[ra];
    const auto& pb = pixels_of[rb];
    // The torus of more pixels is the seed and the survivor.
    const bool a_first = pa.size() >= pb.size();
    const std::size_t keep = a_first ? ja : jb, drop = a_first ? jb : ja;
    const int drop_region = a_first ? rb : ra;
    const auto& tk = std::get<TorusSegmentPrimitive>(primitives[keep].shape);
    const auto& td = std::get<TorusSegmentPrimitive>(primitives[drop].shape);
    const auto tubesAgree = [&](double x, double y) {
      return std::max(x, y) <= params.max_continuation_ratio * std::min(x, y);
    };
    if (!tubesAgree(tk.minor_radius_m, td.minor_radius_m)) continue;
    std::vector<Eigen::Vector3d> points;
    std::vector<double> sigmas;
    for (const auto* px : {&pa, &pb}) {
      for (const std::size_t i : *px) {
        points.push_back(image.point_F(i));
        sigmas.push_back(pixelSigma(image, i, sigma_m));
      }
    }
    const double fit_sigma = median(sigmas);
    // The seed's sweep covers both regions' points (angles about the bend's axis).
    TorusSegmentPrimitive seed = tk;
    double theta0 = 0.0, theta1 = tk.sweep_rad;
    const Eigen::Isometry3d X_TF = tk.X_FT.inverse();
    for (const Eigen::Vector3d& q : points) {
      const Eigen::Vector3d q_T = X_TF * q;
      const double theta = std::atan2(q_T.y(), q_T.x());
      theta0 = std::min(theta0, theta);
      theta1 = std::max(theta1, theta);
    }
    setArc(seed, theta0 - params.sweep_margin_rad, theta1 + params.sweep_margin_rad);
    const TorusFitResult fit = fitTorus(points, image.p_FS, fit_sigma, seed, params);
    if (!fit.ok || !tubesAgree(fit.torus.minor_radius_m, tk.minor_radius_m) ||
        !tubesAgree(fit.torus.minor_radius_m, td.minor_radius_m))
      continue;
    const double n = static_cast<double>(points.size());
    const double rise = (n * fit.rms_m * fit.rms_m -
                         static_cast<double>(primitives[keep].point_count) *
                             primitives[keep].fit_rms_m * primitives[keep].fit_rms_m -
                         static_cast<double>(primitives[drop].point_count) *
                             primitives[drop].fit_rms_m * primitives[drop].fit_rms_m) /
                        (fit_sigma * fit_sigma);
    if (!(rise <= params.max_duplicate_error_sigma2)) continue;
    Primitive& kept = primitives[keep];
    kept.shape = fit.torus;
    kept.fit_rms_m = fit.rms_m;
    kept.point_count = points.size();
    kept.sigma_radius_m = fit.sigma_minor_radius_m;
    kept.sigma_axis_rad = fit.sigma_axis_rad;
    kept.sigma_position_m = fit.sigma_position_m;
    removed[drop] = 1;
    merges.push_back({kept.id, primitives[drop].id, drop_region, rise});
    pixels_of[primitives[keep].region].insert(pixels_of[primitives[keep].region].end(),
                                              pixels_of[drop_region].begin(),
                                              pixels_of[drop_region].end());
  }
  std::vector<Primitive> out;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (removed[j] == 0) out.push_back(std::move(primitives[j]));
  }
  primitives = std::move(out);
  return merges;
}

}  // namespace artisan::modeling
