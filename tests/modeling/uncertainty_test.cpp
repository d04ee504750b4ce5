// Statistical validation of the cylinder fits under the scanner's measurement model: bias of the
// radius and coverage of the 95% interval over random synthetic cylinders, simulated here with
// exact ray casting on the Perceptron's angular grid and Gaussian noise ALONG each ray.
#include "artisan/modeling/uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"

namespace artisan::modeling {
namespace {

constexpr double kPixelSpacing_rad = (60.0 * std::numbers::pi / 180.0) / 256.0;  // 4.09 mrad
// The paper's Perceptron: 6 cm per frame; 16-frame averaging -> 1.5 cm per averaged point.
constexpr double kSigmaAveraged_m = 0.06 / 4.0;

struct TrueCylinder {
  Eigen::Vector3d center;  ///< middle of the axis segment
  Eigen::Vector3d axis;
  double radius;
  double length;
};

/// First hit of the ray o + t u (unit u) on the finite open cylinder's outer surface.
std::optional<double> castCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                                   const TrueCylinder& c) {
  const Eigen::Vector3d w = o - c.center;
  const Eigen::Vector3d up = u - u.dot(c.axis) * c.axis;
  const Eigen::Vector3d wp = w - w.dot(c.axis) * c.axis;
  const double a = up.squaredNorm();
  const double b = 2 * wp.dot(up);
  const double cc = wp.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - 4 * a * cc;
  if (a < 1e-14 || disc < 0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0 || std::abs((o + t * u - c.center).dot(c.axis)) > 0.5 * c.length) return std::nullopt;
  return t;
}

/// Points of `c` seen from the origin on the spherical grid (azimuth and elevation steps of
/// kPixelSpacing_rad, grid phase `phase` in [0, 1) pixels), noise sigma along each ray.
std::vector<RayPoint> scanCylinder(const TrueCylinder& c, double sigma_m, double phase,
                                   std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const double dist = c.center.norm();
  const double half_angle = (0.5 * c.length + c.radius) / dist + 2 * kPixelSpacing_rad;
  const double az0 = std::atan2(c.center.y(), c.center.x());
  const double el0 = std::asin(c.center.z() / dist);
  const int n = static_cast<int>(std::ceil(half_angle / kPixelSpacing_rad));
  std::vector<RayPoint> out;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const double el = el0 + (i + phase) * kPixelSpacing_rad;
      const double az = az0 + (j + phase) * kPixelSpacing_rad;
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      if (auto t = castCylinder(o, u, c)) {
        out.push_back({o + (*t + noise(rng)) * u, o, sigma_m});
      }
    }
  }
  return out;
}

/// A random cylinder of the population: radius 3.5-13 cm, 4-8 m away, length 0.6-1.5 m,
/// axis perpendicular to the view up to a +-20 deg tilt towards it, any roll in the image.
TrueCylinder randomCylinder(std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  TrueCylinder c;
  c.radius = 0.035 + uni(rng) * (0.13 - 0.035);
  c.length = 0.6 + uni(rng) * 0.9;
  const double range = 4.0 + uni(rng) * 4.0;
  const double az = (uni(rng) - 0.5) * 0.6;
  const double el = (uni(rng) - 0.5) * 0.6;
  const Eigen::Vector3d view(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                             std::sin(el));
  c.center = range * view;
  const Eigen::Vector3d e1 = view.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d e2 = view.cross(e1);
  const double roll = uni(rng) * std::numbers::pi;
  const double tilt = (uni(rng) - 0.5) * 2.0 * (20.0 * std::numbers::pi / 180.0);
  c.axis = (std::cos(tilt) * (std::cos(roll) * e1 + std::sin(roll) * e2) + std::sin(tilt) * view)
               .normalized();
  return c;
}

struct Stats {
  int trials = 0;
  int failed = 0;
  int covered = 0;
  double sum = 0;
  double sum_sq = 0;
  void add(double err, double sigma) {
    ++trials;
    sum += err;
    sum_sq += err * err;
    if (std::abs(err) <= 1.959964 * sigma) ++covered;
  }
  [[nodiscard]] double mean() const { return sum / trials; }
  [[nodiscard]] double stddev() const {
    return std::sqrt(std::max(0.0, (sum_sq - trials * mean() * mean()) / (trials - 1)));
  }
  [[nodiscard]] double standardError() const { return stddev() / std::sqrt(trials); }
  [[nodiscard]] double coverage() const { return static_cast<double>(covered) / trials; }
};

constexpr int kTrials = 200;
constexpr unsigned kSeed = 20240606;
// The target: mean signed radius error within 1 mm of zero.
constexpr double kBiasTol_m = 1e-3;
// Coverage of the nominal 95% interval over 200 trials: binomial sd sqrt(.95 .05 / 200) = 1.54%;
// +-3 sd = [90.4%, 99.6%] (a correct covariance fails this with probability ~0.3%).
constexpr double kCoverageTol = 3.0 * 0.0154;

TEST(AlongRayFit, UnbiasedRadiusAndHonestIntervalsOver200RandomCylinders) {
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Stats existing;
  Stats ours;
  ExtractionParams params;
  // Population check, not a detection test: the small pipes at 8 m are 2-3 pixels wide and
  // their arc is short; keep them all.
  params.min_arc_rad = 0.0;
  params.min_cylinder_points = 9;
  for (int k = 0; k < kTrials; ++k) {
    const TrueCylinder truth = randomCylinder(rng);
    const std::vector<RayPoint> rp = scanCylinder(truth, kSigmaAveraged_m, uni(rng), rng);
    std::vector<Eigen::Vector3d> pts;
    for (const RayPoint& p : rp) pts.push_back(p.p_FP);
    const CylinderFitResult fit =
        fitCylinder(pts, Eigen::Vector3d::Zero(), kSigmaAveraged_m, params);
    if (!fit.ok) {
      ++existing.failed;
      ++ours.failed;
      continue;
    }
    existing.add(fit.cylinder.radius_m - truth.radius, fit.sigma_radius_m);
    // Ours, started from the existing fit's axis and radius.
    const AlongRayCylinderFit mine = fitCylinderAlongRays(rp, fit.cylinder);
    if (!mine.ok) {
      ++ours.failed;
      continue;
    }
    ours.add(mine.cylinder.radius_m - truth.radius, mine.sigma_radius_m);
  }
  for (const auto& [name, s] :
       {std::pair{"fitCylinder", existing}, {"fitCylinderAlongRays", ours}}) {
    std::printf(
        "%s: %d fits (%d failed), mean signed radius error %+.2f mm (standard error %.2f mm, "
        "sd %.2f mm), 95%% coverage %.1f%%\n",
        name, s.trials, s.failed, s.mean() * 1e3, s.standardError() * 1e3, s.stddev() * 1e3,
        100 * s.coverage());
  }
  // Honest only if the standard error is well below the tolerance.
  for (const Stats* s : {&existing, &ours}) {
    ASSERT_LT(3.0 * s->standardError(), kBiasTol_m) << "too few trials to test a 1 mm bias";
    EXPECT_GE(s->trials, kTrials * 95 / 100);
    EXPECT_NEAR(s->mean(), 0.0, kBiasTol_m);
    EXPECT_NEAR(s->coverage(), 0.95, kCoverageTol);
  }
}

TEST(AlongRayFit, BadInputIsAResultOrAnError) {
  const CylinderPrimitive init;
  EXPECT_FALSE(fitCylinderAlongRays({}, init).ok);
  std::vector<RayPoint> pts(10);
  for (int i = 0; i < 10; ++i) pts[i].p_FP = Eigen::Vector3d(5, 0.01 * i, 0);
  CylinderPrimitive bad = init;
  bad.radius_m = std::nan("");
  EXPECT_FALSE(fitCylinderAlongRays(pts, bad).ok);
  pts[3].sigma_m = 0.0;
  CylinderPrimitive good;
  good.radius_m = 0.1;
  EXPECT_THROW(fitCylinderAlongRays(pts, good), artisan::Error);
}

}  // namespace
}  // namespace artisan::modeling
