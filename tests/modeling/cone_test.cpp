#include "artisan/modeling/cone.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPitch = (60.0 * kDeg) / 256.0;  // the Perceptron's pixel pitch

/// A finite frustum: radius r0 at `base`, r1 at base + length axis.
struct Frustum {
  Eigen::Vector3d base;
  Eigen::Vector3d axis;  ///< unit
  double r0;
  double r1;
  double length;
  [[nodiscard]] double slope() const { return (r1 - r0) / length; }
  [[nodiscard]] double radiusAt(const Eigen::Vector3d& p) const {
    return r0 + slope() * (p - base).dot(axis);
  }
};

/// Textbook ray-cone intersection in apex form (independent of coneHitRange): apex V, unit
/// axis c pointing into the opening, cos^2 of the half-angle; ((x-V).c)^2 = cos^2 |x-V|^2 on
/// the nappe (x-V).c > 0. The nearest hit on that nappe if it lies within the frustum's length
/// (r0 != r1); a ray entering an open end is dropped (pipes on both ends hide the inside).
std::optional<double> castFrustum(const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                                  const Frustum& f) {
  const bool widening = f.r1 > f.r0;
  const double tan_half = std::abs(f.r1 - f.r0) / f.length;
  const double cos2 = 1.0 / (1.0 + tan_half * tan_half);
  const Eigen::Vector3d c = widening ? f.axis : Eigen::Vector3d(-f.axis);
  const Eigen::Vector3d v = widening
                                ? Eigen::Vector3d(f.base - f.axis * f.r0 / tan_half)
                                : Eigen::Vector3d(f.base + f.axis * (f.length + f.r1 / tan_half));
  const Eigen::Vector3d co = o - v;
  const double a = u.dot(c) * u.dot(c) - cos2;
  const double b = 2.0 * (u.dot(c) * co.dot(c) - cos2 * u.dot(co));
  const double cc = co.dot(c) * co.dot(c) - cos2 * co.squaredNorm();
  const double disc = b * b - 4 * a * cc;
  if (disc < 0 || std::abs(a) < 1e-14) return std::nullopt;
  double s[2] = {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)};
  if (s[0] > s[1]) std::swap(s[0], s[1]);
  for (const double t : s) {
    if (t <= 0) continue;
    const Eigen::Vector3d x = o + t * u;
    if ((x - v).dot(c) <= 0) continue;  // the other nappe
    const double along = (x - f.base).dot(f.axis);
    if (along >= 0 && along <= f.length) return t;
    return std::nullopt;
  }
  return std::nullopt;
}

/// Pixels of the Perceptron's grid around `center` (sensor at the origin) whose rays hit `f`,
/// each with along-ray Gaussian noise.
std::vector<Eigen::Vector3d> frustumPoints(const Frustum& f, double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Vector3d center = f.base + 0.5 * f.length * f.axis;
  const Eigen::Vector3d fwd = center.normalized();
  const Eigen::Vector3d right = fwd.unitOrthogonal();
  const Eigen::Vector3d up = fwd.cross(right);
  const double half_rad = (std::max(f.r0, f.r1) + 0.5 * f.length) / center.norm() * 1.2;
  const int half_px = static_cast<int>(half_rad / kPitch) + 1;
  std::vector<Eigen::Vector3d> out;
  for (int i = -half_px; i <= half_px; ++i) {
    for (int j = -half_px; j <= half_px; ++j) {
      const Eigen::Vector3d u =
          (fwd + std::tan(i * kPitch) * right + std::tan(j * kPitch) * up).normalized();
      std::optional<double> t;
      if (f.r0 == f.r1) {
        const double s = alongRayHitRange(Eigen::Vector3d::Zero(), u, f.base, f.axis, f.r0);
        const Eigen::Vector3d x = s * u - f.base;
        const double along = x.dot(f.axis);
        if (std::abs((x - along * f.axis).norm() - f.r0) < 1e-9 && along >= 0 &&
            along <= f.length) {
          t = s;
        }
      } else {
        t = castFrustum(Eigen::Vector3d::Zero(), u, f);
      }
      if (t) out.push_back((*t + (sigma_m > 0 ? noise(rng) : 0.0)) * u);
    }
  }
  return out;
}

/// A random pipe-like frustum 4-8 m in front of the sensor, its axis 60-90 deg off the view.
Frustum randomFrustum(std::mt19937& rng, double r0, double r1, double length) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double d = 4.0 + 4.0 * uni(rng);
  const double az = (uni(rng) - 0.5) * 0.6;
  const double el = (uni(rng) - 0.5) * 0.6;
  const Eigen::Vector3d c =
      d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d fwd = c.normalized();
  const Eigen::Vector3d e1 = fwd.unitOrthogonal();
  const Eigen::Vector3d e2 = fwd.cross(e1);
  const double spin = 2 * std::numbers::pi * uni(rng);
  const double off_view = (60.0 + 30.0 * uni(rng)) * kDeg;
  const Eigen::Vector3d axis =
      (std::cos(off_view) * fwd + std::sin(off_view) * (std::cos(spin) * e1 + std::sin(spin) * e2))
          .normalized();
  return {c - 0.5 * length * axis, axis, r0, r1, length};
}

TEST(ConeHitRange, MatchesTheApexFormAndTheCylinder) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int hits = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double r0 = 0.05 + 0.1 * uni(rng);
    const double r1 = uni(rng) < 0.5 ? r0 + 0.02 + 0.1 * uni(rng) : r0 * (0.2 + 0.6 * uni(rng));
    const Frustum f = randomFrustum(rng, r0, r1, 0.2 + 0.5 * uni(rng));
    std::mt19937 no_noise(1);
    for (const Eigen::Vector3d& p : frustumPoints(f, 0.0, no_noise)) {
      const Eigen::Vector3d u = p.normalized();
      const double s = coneHitRange(Eigen::Vector3d::Zero(), u, f.base, f.axis, f.r0, f.slope());
      // kRangeTol: both are closed forms in double precision at ~6 m.
      constexpr double kRangeTol = 1e-9;
      ASSERT_NEAR(s, p.norm(), kRangeTol) << "trial " << trial;
      ++hits;
    }
  }
  EXPECT_GT(hits, 10000);
  // Slope 0 is the cylinder's measurement model exactly, hits and misses alike.
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(1.0, 0.2 * (uni(rng) - 0.5), 0.2 * (uni(rng) - 0.5)).normalized();
    const Eigen::Vector3d point(5, 0, 0), axis = Eigen::Vector3d(0.1, 0.3, 1).normalized();
    EXPECT_NEAR(coneHitRange(Eigen::Vector3d::Zero(), u, point, axis, 0.2, 0.0),
                alongRayHitRange(Eigen::Vector3d::Zero(), u, point, axis, 0.2), 1e-12);
  }
}

TEST(ConeHitRange, ExtendsContinuouslyThroughTheSilhouetteAndSkipsTheFarNappe) {
  // Axis along z through (5, 0, 0), radius 0.2 at z = 0 growing with slope 0.25.
  const Eigen::Vector3d point(5, 0, 0), axis = Eigen::Vector3d::UnitZ();
  const auto range = [&](double y) {
    return coneHitRange(Eigen::Vector3d::Zero(), Eigen::Vector3d(5, y, 0).normalized(), point, axis,
                        0.2, 0.25);
  };
  // The silhouette at z = 0 is at y ~ 0.2 * 5 / sqrt(25 - 0.04); both sides meet there.
  const double y_tan = 0.2 * 5.0 / std::sqrt(25.0 - 0.04);
  EXPECT_NEAR(range(y_tan - 1e-7), range(y_tan + 1e-7), 1e-3);
  EXPECT_GT(range(y_tan + 1e-3), range(y_tan));
  // Straight at the axis: the near wall, 4.8 m.
  EXPECT_NEAR(range(0.0), 4.8, 1e-12);
  // A ray crossing the apex region: the hit on the nappe with radius < 0 is skipped. Apex at
  // z = -0.8; a ray from below the apex going up the axis' side sees the real nappe only.
  const Eigen::Vector3d o(5.0, -3.0, -0.8);
  const Eigen::Vector3d u = Eigen::Vector3d(0, 1, 0.05).normalized();
  const double s = coneHitRange(o, u, point, axis, 0.2, 0.25);
  const Eigen::Vector3d x = o + s * u - point;
  EXPECT_GE(0.2 + 0.25 * x.z(), 0.0);
  EXPECT_NEAR(std::hypot(x.x(), x.y()), 0.2 + 0.25 * x.z(), 1e-9);
  // A ray along a surface line: no quadratic, NaN (the fit scores it orthogonally).
  const Eigen::Vector3d line = Eigen::Vector3d(0.25, 0, 1).normalized();
  EXPECT_TRUE(std::isnan(
      coneHitRange(Eigen::Vector3d(4.8 - 0.25, 0, -1.0), line, point, axis, 0.2, -0.25)));
}

TEST(FitCone, NoiseFreeRecoveryIsExact) {
  std::mt19937 rng(61);
  const Frustum f = randomFrustum(rng, 0.15, 0.08, 0.4);
  const auto pts = frustumPoints(f, 0.0, rng);
  ASSERT_GT(pts.size(), 80u);
  CylinderPrimitive start;
  start.axis_direction_F = (f.axis + Eigen::Vector3d(0.03, -0.02, 0.01)).normalized();
  start.axis_point_F = f.base + 0.5 * f.length * f.axis + Eigen::Vector3d(0.01, 0.01, -0.01);
  start.radius_m = 0.11;
  ConeParams params;
  params.max_rms_sigma = 1e6;  // sigma below is only the Huber scale here
  const ConeFitResult fit = fitCone(pts, Eigen::Vector3d::Zero(), 0.001, start, params);
  ASSERT_TRUE(fit.ok) << fit.reason;
  // kExactTol: noise-free exact ray casting; the LM stops at its own tolerance (~1e-8 relative).
  constexpr double kExactTol = 1e-5;
  EXPECT_LT(fit.rms_m, kExactTol);
  const ConePrimitive& c = fit.cone;
  EXPECT_LT(std::acos(std::min(1.0, std::abs(c.axis_direction_F.dot(f.axis)))), kExactTol);
  const Eigen::Vector3d p_min = c.axis_point_F + c.extent_min_m * c.axis_direction_F;
  const Eigen::Vector3d p_max = c.axis_point_F + c.extent_max_m * c.axis_direction_F;
  EXPECT_NEAR(c.radius_min_end_m, f.radiusAt(p_min), kExactTol);
  EXPECT_NEAR(c.radius_max_end_m, f.radiusAt(p_max), kExactTol);
  // The extent is the points': within a pixel's footprint of the true ends.
  EXPECT_NEAR(c.extent_max_m - c.extent_min_m, f.length, 0.03);
  EXPECT_NEAR(std::abs(fit.half_angle_rad), std::atan(0.07 / 0.4), kExactTol);
}

/// The statistical check for the cone: over random reducers at the paper's noise after
/// 16-frame averaging (6 cm / 4), the mean-radius bias and the 95% interval coverage.
TEST(FitCone, UnbiasedRadiiAndHonestIntervalsOver150RandomCones) {
  constexpr int kTrials = 150;
  constexpr double kSigma = 0.015;
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int fits = 0, failed = 0, covered = 0, detected = 0;
  double sum = 0, sum_sq = 0, end_abs = 0, change_sum = 0;
  ExtractionParams ex;
  for (int k = 0; k < kTrials; ++k) {
    const double r_small = 0.05 + 0.05 * uni(rng);
    const double r_large = r_small + 0.03 + 0.05 * uni(rng);
    const double length = 0.25 + 0.25 * uni(rng);
    Frustum f = uni(rng) < 0.5 ? randomFrustum(rng, r_small, r_large, length)
                               : randomFrustum(rng, r_large, r_small, length);
    const auto pts = frustumPoints(f, kSigma, rng);
    // The start extractPrimitives gives it: the relaxed cylinder through the points.
    const CylinderFitResult cyl = relaxedCylinder(pts, Eigen::Vector3d::Zero(), kSigma, ex);
    if (!cyl.ok) {
      ++failed;
      continue;
    }
    const ConeDecision decision =
        classifyCone(pts, Eigen::Vector3d::Zero(), kSigma, kSigma, cyl.cylinder, ex.cone);
    if (decision.ok) ++detected;
    const ConeFitResult& fit = decision.fit;
    if (!fit.ok) {
      ++failed;
      continue;
    }
    ++fits;
    const ConePrimitive& c = fit.cone;
    const double err = 0.5 * (c.radius_min_end_m + c.radius_max_end_m) - f.radiusAt(c.axis_point_F);
    sum += err;
    sum_sq += err * err;
    if (std::abs(err) <= 1.959964 * fit.sigma_radius_m) ++covered;
    const Eigen::Vector3d p_min = c.axis_point_F + c.extent_min_m * c.axis_direction_F;
    const Eigen::Vector3d p_max = c.axis_point_F + c.extent_max_m * c.axis_direction_F;
    end_abs += 0.5 * (std::abs(c.radius_min_end_m - f.radiusAt(p_min)) +
                      std::abs(c.radius_max_end_m - f.radiusAt(p_max)));
    change_sum +=
        (c.radius_max_end_m - c.radius_min_end_m) - (f.radiusAt(p_max) - f.radiusAt(p_min));
  }
  ASSERT_GT(fits, 1);
  const double mean = sum / fits;
  const double sd = std::sqrt(std::max(0.0, (sum_sq - fits * mean * mean) / (fits - 1)));
  const double coverage = static_cast<double>(covered) / fits;
  std::printf(
      "fitCone: %d fits (%d failed), %d detected as cones; mean signed mean-radius error %+.2f mm "
      "(standard error %.2f mm, sd %.2f mm), 95%% coverage %.1f%%, mean |end radius error| "
      "%.2f mm, mean signed radius-change error %+.2f mm\n",
      fits, failed, detected, 1e3 * mean, 1e3 * sd / std::sqrt(fits), 1e3 * sd, 100 * coverage,
      1e3 * end_abs / fits, 1e3 * change_sum / fits);
  EXPECT_GE(fits, kTrials * 95 / 100);
  // Detection is not asserted at this noise: a one-sided view of a cone is nearly a tilted
  // cylinder (only the silhouette's changing width tells them apart), so with ~100-300 points
  // at 1.5 cm many of these tapers are not significant; the rate is printed above.
  // kBiasTol: the 1 mm target for radii; checked only if the trials can resolve it.
  constexpr double kBiasTol = 1e-3;
  ASSERT_LT(3.0 * sd / std::sqrt(fits), kBiasTol) << "too few trials to test a 1 mm bias";
  EXPECT_NEAR(mean, 0.0, kBiasTol);
  // Binomial standard error of a 95% coverage over ~150 trials: 1.8%; three of them.
  EXPECT_NEAR(coverage, 0.95, 3.0 * 0.018);
}

/// Detection where the e2e scene is (2 cm single-frame noise averaged over 16 frames: 5 mm):
/// random reducers (radius change 3-8 cm over 0.25-0.5 m) are found as cones.
TEST(ClassifyCone, FindsRandomReducersAtFiveMillimetreNoise) {
  constexpr int kTrials = 100;
  constexpr double kSigma = 0.005;
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ExtractionParams ex;
  int detected = 0;
  double end_abs = 0;
  for (int k = 0; k < kTrials; ++k) {
    const double r_small = 0.05 + 0.05 * uni(rng);
    const double r_large = r_small + 0.03 + 0.05 * uni(rng);
    const double length = 0.25 + 0.25 * uni(rng);
    const Frustum f = randomFrustum(rng, r_small, r_large, length);
    const auto pts = frustumPoints(f, kSigma, rng);
    const CylinderFitResult cyl = relaxedCylinder(pts, Eigen::Vector3d::Zero(), kSigma, ex);
    if (!cyl.ok) continue;
    const ConeDecision d =
        classifyCone(pts, Eigen::Vector3d::Zero(), kSigma, kSigma, cyl.cylinder, ex.cone);
    if (!d.ok) continue;
    ++detected;
    const ConePrimitive& c = d.fit.cone;
    const Eigen::Vector3d p_min = c.axis_point_F + c.extent_min_m * c.axis_direction_F;
    const Eigen::Vector3d p_max = c.axis_point_F + c.extent_max_m * c.axis_direction_F;
    end_abs += 0.5 * (std::abs(c.radius_min_end_m - f.radiusAt(p_min)) +
                      std::abs(c.radius_max_end_m - f.radiusAt(p_max)));
  }
  std::printf("classifyCone at 5 mm: %d of %d reducers detected, mean |end radius error| %.2f mm\n",
              detected, kTrials, detected > 0 ? 1e3 * end_abs / detected : 0.0);
  EXPECT_GE(detected, kTrials * 90 / 100);
}

/// The central risk: a false cone on an ordinary pipe. Random cylinders (the radius
/// 3.5-13 cm, 4-8 m away, 0.5-2 m long) at the paper's noise after 16-frame averaging.
TEST(ClassifyCone, NoFalseConesOn200RandomCylinders) {
  constexpr int kTrials = 200;
  // The paper's 6 cm averaged over 16 frames, and the e2e scene's 2 cm over 16 frames.
  for (const double sigma_m : {0.015, 0.005}) {
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    ExtractionParams ex;
    int cylinders = 0, false_cones = 0, lr_significant = 0;
    double max_gain = 0.0;
    for (int k = 0; k < kTrials; ++k) {
      const double r = 0.035 + 0.095 * uni(rng);
      const Frustum f = randomFrustum(rng, r, r, 0.5 + 1.5 * uni(rng));
      const auto pts = frustumPoints(f, sigma_m, rng);
      const CylinderFitResult cyl = fitCylinder(pts, Eigen::Vector3d::Zero(), sigma_m, ex);
      if (!cyl.ok) continue;
      ++cylinders;
      const ConeDecision d =
          classifyCone(pts, Eigen::Vector3d::Zero(), sigma_m, sigma_m, cyl.cylinder, ex.cone);
      if (d.ok) ++false_cones;
      if (d.fit.ok && d.gain >= ex.cone.min_gain) ++lr_significant;
      max_gain = std::max(max_gain, d.gain);
    }
    std::printf(
        "classifyCone at %.1f mm: %d of %d random cylinders fitted, %d false cones, %d passed "
        "the likelihood-ratio test (largest statistic %.1f)\n",
        1e3 * sigma_m, cylinders, kTrials, false_cones, lr_significant, max_gain);
    EXPECT_GE(cylinders, kTrials * 9 / 10) << "sigma " << sigma_m;
    EXPECT_EQ(false_cones, 0) << "sigma " << sigma_m;
  }
}

TEST(FitCone, BadInputIsAResultOrAClearError) {
  std::mt19937 rng(5);
  const Frustum f = randomFrustum(rng, 0.15, 0.08, 0.4);
  const auto pts = frustumPoints(f, 0.005, rng);
  CylinderPrimitive start;
  start.axis_direction_F = f.axis;
  start.axis_point_F = f.base;
  start.radius_m = 0.1;
  try {
    (void)fitCone(pts, Eigen::Vector3d::Zero(), -0.01, start, {});
    FAIL() << "expected artisan::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-0.01"), std::string::npos) << e.what();
  }
  ConeParams bad;
  bad.min_points = 3;
  EXPECT_THROW((void)fitCone(pts, Eigen::Vector3d::Zero(), 0.005, start, bad), Error);
  // Too few points, NaN points, an invalid start: results with reasons, twice the same.
  const std::vector<Eigen::Vector3d> few(pts.begin(), pts.begin() + 10);
  EXPECT_FALSE(fitCone(few, Eigen::Vector3d::Zero(), 0.005, start, {}).ok);
  EXPECT_FALSE(fitCone({}, Eigen::Vector3d::Zero(), 0.005, start, {}).ok);
  auto with_nan = pts;
  with_nan[3].x() = std::nan("");
  const ConeFitResult nan_fit = fitCone(with_nan, Eigen::Vector3d::Zero(), 0.005, start, {});
  EXPECT_FALSE(nan_fit.ok);
  EXPECT_EQ(nan_fit.reason, "non-finite point");
  CylinderPrimitive bad_start = start;
  bad_start.radius_m = 0.0;
  EXPECT_EQ(fitCone(pts, Eigen::Vector3d::Zero(), 0.005, bad_start, {}).reason,
            "invalid initial cylinder");
  const ConeFitResult a = fitCone(pts, Eigen::Vector3d::Zero(), 0.005, start, {});
  const ConeFitResult b = fitCone(pts, Eigen::Vector3d::Zero(), 0.005, start, {});
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_EQ(a.cone.radius_min_end_m, b.cone.radius_min_end_m);
  // Planar points are no cone: the fit may converge but the decision rejects it.
  std::vector<Eigen::Vector3d> plane;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) plane.emplace_back(5.0, -0.3 + 0.02 * i, -0.3 + 0.02 * j);
  }
  EXPECT_FALSE(classifyCone(plane, Eigen::Vector3d::Zero(), 0.005, 0.005, start, {}).ok);
}

/// Pixels of a second scanner at `origin` (frustumPoints' grid about the frustum's centre) as
/// ray points with their own origin and sigma.
std::vector<RayPoint> viewPoints(const Frustum& f, const Eigen::Vector3d& origin, double sigma_m,
                                 std::mt19937& rng) {
  Frustum shifted = f;
  shifted.base -= origin;
  std::vector<RayPoint> out;
  for (const Eigen::Vector3d& p : frustumPoints(shifted, sigma_m, rng)) {
    out.push_back({p + origin, origin, std::max(sigma_m, 1e-3)});
  }
  return out;
}

/// A second pose as far from the frustum's centre as the first (the origin), 90 degrees about
/// its axis: the two views see different sides.
Eigen::Vector3d secondPose(const Frustum& f) {
  const Eigen::Vector3d c = f.base + 0.5 * f.length * f.axis;
  return c + Eigen::AngleAxisd(0.5 * std::numbers::pi, f.axis) * (-c);
}

TEST(FitConeAlongRays, TwoViewsNoiseFreeRecoverTheReducerExactly) {
  std::mt19937 rng(62);
  const Frustum f = randomFrustum(rng, 0.15, 0.08, 0.4);
  std::vector<RayPoint> pts = viewPoints(f, Eigen::Vector3d::Zero(), 0.0, rng);
  const std::size_t first = pts.size();
  const std::vector<RayPoint> second = viewPoints(f, secondPose(f), 0.0, rng);
  pts.insert(pts.end(), second.begin(), second.end());
  ASSERT_GT(first, 80u);
  ASSERT_GT(pts.size() - first, 80u);
  ConePrimitive start;  // a view's cone, a little off
  start.axis_direction_F = (f.axis + Eigen::Vector3d(0.02, -0.01, 0.01)).normalized();
  start.axis_point_F = f.base + 0.5 * f.length * f.axis + Eigen::Vector3d(0.01, 0.0, -0.01);
  start.extent_min_m = -0.2;
  start.extent_max_m = 0.2;
  start.radius_min_end_m = 0.14;
  start.radius_max_end_m = 0.09;
  ConeParams params;
  params.max_rms_sigma = 1e6;  // sigma is only the whitening and Huber scale here
  const ConeFitResult fit = fitConeAlongRays(pts, start, params);
  ASSERT_TRUE(fit.ok) << fit.reason;
  // kExactTol: noise-free exact ray casting; the LM stops at its own tolerance.
  constexpr double kExactTol = 1e-5;
  EXPECT_LT(fit.rms_m, kExactTol);
  const ConePrimitive& c = fit.cone;
  EXPECT_LT(std::acos(std::min(1.0, std::abs(c.axis_direction_F.dot(f.axis)))), kExactTol);
  EXPECT_NEAR(c.radius_min_end_m, f.radiusAt(c.axis_point_F + c.extent_min_m * c.axis_direction_F),
              kExactTol);
  EXPECT_NEAR(c.radius_max_end_m, f.radiusAt(c.axis_point_F + c.extent_max_m * c.axis_direction_F),
              kExactTol);
  // Both sides seen: the arc is wider than one view's (about 180 degrees) by the 90 degrees
  // between the poses, less what each view's silhouette loses.
  EXPECT_GT(fit.arc_rad, std::numbers::pi + 0.25 * std::numbers::pi);
}

// Random reducers at the paper's noise after 16-frame averaging, seen from two poses 90 deg
// apart: the fit on both views' points, each along its own ray, is at least as accurate as
// fitCone on the first view alone, and no less unbiased.
TEST(FitConeAlongRays, TwoViewsBeatOne) {
  constexpr int kTrials = 40;
  constexpr double kSigma = 0.015;
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ExtractionParams ex;
  int both = 0;
  double one_abs = 0, two_abs = 0, two_sum = 0;
  for (int k = 0; k < kTrials; ++k) {
    const double r_small = 0.05 + 0.05 * uni(rng);
    const double r_large = r_small + 0.03 + 0.05 * uni(rng);
    const double length = 0.25 + 0.25 * uni(rng);
    const Frustum f = randomFrustum(rng, r_large, r_small, length);
    std::vector<RayPoint> pts = viewPoints(f, Eigen::Vector3d::Zero(), kSigma, rng);
    std::vector<Eigen::Vector3d> first;
    for (const RayPoint& p : pts) first.push_back(p.p_FP);
    const std::vector<RayPoint> second = viewPoints(f, secondPose(f), kSigma, rng);
    pts.insert(pts.end(), second.begin(), second.end());
    const CylinderFitResult cyl = relaxedCylinder(first, Eigen::Vector3d::Zero(), kSigma, ex);
    if (!cyl.ok) continue;
    const ConeFitResult one =
        fitCone(first, Eigen::Vector3d::Zero(), kSigma, cyl.cylinder, ex.cone);
    if (!one.fitted) continue;
    const ConeFitResult two = fitConeAlongRays(pts, one.cone, ex.cone);
    if (!one.ok || !two.ok) continue;
    ++both;
    const auto meanRadiusError = [&](const ConePrimitive& c) {
      return 0.5 * (c.radius_min_end_m + c.radius_max_end_m) - f.radiusAt(c.axis_point_F);
    };
    one_abs += std::abs(meanRadiusError(one.cone));
    two_abs += std::abs(meanRadiusError(two.cone));
    two_sum += meanRadiusError(two.cone);
  }
  std::printf(
      "reducers, %d of %d fitted from both: mean |mean-radius error| one view %.2f mm, "
      "two views %.2f mm; two views' mean signed error %+.2f mm\n",
      both, kTrials, 1e3 * one_abs / both, 1e3 * two_abs / both, 1e3 * two_sum / both);
  ASSERT_GE(both, kTrials * 3 / 4);
  EXPECT_LT(two_abs, one_abs);
  // kBiasTol: the 1 mm radius target.
  constexpr double kBiasTol = 1e-3;
  EXPECT_NEAR(two_sum / both, 0.0, kBiasTol);
}

TEST(FitConeAlongRays, BadInputIsAResultOrAClearError) {
  ConePrimitive start;
  start.axis_direction_F = Eigen::Vector3d::UnitZ();
  start.axis_point_F = Eigen::Vector3d(5, 0, 0);
  start.extent_min_m = -0.2;
  start.extent_max_m = 0.2;
  start.radius_min_end_m = 0.1;
  start.radius_max_end_m = 0.05;
  std::vector<RayPoint> few(5, RayPoint{Eigen::Vector3d(4.9, 0, 0), Eigen::Vector3d::Zero(), 0.01});
  const ConeFitResult r = fitConeAlongRays(few, start, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("too few points: 5"), std::string::npos) << r.reason;
  std::vector<RayPoint> bad(50,
                            RayPoint{Eigen::Vector3d(4.9, 0, 0), Eigen::Vector3d::Zero(), 0.01});
  bad[7].sigma_m = -0.5;
  try {
    fitConeAlongRays(bad, start, {});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_m must be > 0, got -0.5 at point 7"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace artisan::modeling
