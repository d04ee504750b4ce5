// The error prediction (Cramer-Rao bound of the along-ray model) against Monte-Carlo trials of
// the along-ray fit on the same geometry.
#include "artisan/modeling/predict.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {
namespace {

struct Trials {
  double sd_radius_m = 0;
  double sd_range_m = 0;
  double sd_lateral_m = 0;
  double mean_radius_error_m = 0;
  int failed = 0;
};

/// The prediction's geometry (predict.h): sensor at the origin, axis along z through
/// (range, 0, 0), a random grid phase per trial, noise along each ray, grazing returns dropped.
Trials runTrials(const PredictionInput& in, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double sigma = in.sigma_m / std::sqrt(static_cast<double>(in.frames));
  std::normal_distribution<double> noise(0.0, sigma);
  const double d = in.pixel_spacing_rad;
  const int n_az = static_cast<int>(std::ceil(std::asin(in.radius_m / in.range_m) / d)) + 2;
  const int n_el = static_cast<int>(std::ceil(std::atan(0.5 * in.length_m / in.range_m) / d)) + 2;
  const double cos_max = std::cos(in.max_incidence_rad);
  std::vector<double> er, ex, ey;
  Trials out;
  for (int k = 0; k < trials; ++k) {
    const double pa = uni(rng);
    const double pe = uni(rng);
    std::vector<RayPoint> pts;
    for (int i = -n_el; i <= n_el; ++i) {
      for (int j = -n_az; j <= n_az; ++j) {
        const double el = (i + pe) * d;
        const double az = (j + pa) * d;
        const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        const double a = u.x() * u.x() + u.y() * u.y();
        const double b = -2.0 * in.range_m * u.x();
        const double c = in.range_m * in.range_m - in.radius_m * in.radius_m;
        const double disc = b * b - 4 * a * c;
        if (disc < 0) continue;
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        const Eigen::Vector3d p = t * u;
        if (std::abs(p.z()) > 0.5 * in.length_m) continue;
        const Eigen::Vector3d n = (p - Eigen::Vector3d(in.range_m, 0, p.z())).normalized();
        if (-n.dot(u) < cos_max) continue;
        if (in.visible_arc_rad > 0 &&
            std::atan2(std::abs(n.y()), -n.x()) > 0.5 * in.visible_arc_rad) {
          continue;
        }
        pts.push_back({(t + noise(rng)) * u, Eigen::Vector3d::Zero(), sigma});
      }
    }
    CylinderPrimitive init;
    init.axis_point_F = Eigen::Vector3d(in.range_m - 0.01, 0.005, 0.0);
    init.axis_direction_F = Eigen::Vector3d(0.01, 0.0, 1.0).normalized();
    init.radius_m = in.radius_m + 0.01;
    const AlongRayCylinderFit fit = fitCylinderAlongRays(pts, init);
    if (!fit.ok) {
      ++out.failed;
      continue;
    }
    const Eigen::Vector3d& a = fit.cylinder.axis_direction_F;
    const Eigen::Vector3d q = fit.cylinder.axis_point_F - fit.cylinder.axis_point_F.z() / a.z() * a;
    er.push_back(fit.cylinder.radius_m - in.radius_m);
    ex.push_back(q.x() - in.range_m);
    ey.push_back(q.y());
  }
  const auto sd = [](const std::vector<double>& v, double* mean_out) {
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    if (mean_out != nullptr) *mean_out = m;
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  out.sd_radius_m = sd(er, &out.mean_radius_error_m);
  out.sd_range_m = sd(ex, nullptr);
  out.sd_lateral_m = sd(ey, nullptr);
  return out;
}

// Sample sd over 400 trials has a relative standard error 1 / sqrt(2 * 400) = 3.5%; the 20%
// tolerance leaves ~15% for the bound's own approximation (linearisation, phase quadrature).
constexpr int kTrials = 400;
constexpr double kRelTol = 0.20;

struct Case {
  const char* description;
  double radius_m;
  double range_m;
  double length_m;
  double arc_rad;
  /// false: a measured gap of the bound, printed and documented in docs/accuracy.md, not
  /// asserted (the linearised bound is optimistic there; see the case comments).
  bool asserted;
};

TEST(PredictCylinderAccuracy, MatchesMonteCarloTrials) {
  const Case cases[] = {
      {"pipe C: r 13 cm at 5.5 m", 0.130, 5.5, 1.0, 0.0, true},
      {"r 10 cm at 4 m", 0.100, 4.0, 1.0, 0.0, true},
      // KNOWN GAP: 8 pixels across, trials 2.2 mm against 1.4 mm predicted (radius and range
      // position, the coupled pair; lateral agrees): the fit is nonlinear at the silhouette,
      // the same with the fit started at the truth.
      {"pipe B of the testbed: r 8 cm at 5 m", 0.080, 5.0, 1.0, 0.0, false},
      // KNOWN GAP: 4.5 pixels across, heavy-tailed trials (sd 60 mm against 5.4 mm).
      {"pipe A: r 4.8 cm at 5 m", 0.048, 5.0, 1.0, 0.0, false},
      // KNOWN GAP: 6 pixels of a 1.6 rad arc: trials 13 mm against 9.3 mm.
      {"r 13 cm at 8 m, half the arc occluded", 0.130, 8.0, 1.0, 1.6, false},
  };
  unsigned seed = 11;
  for (const Case& c : cases) {
    PredictionInput in;
    in.radius_m = c.radius_m;
    in.range_m = c.range_m;
    in.length_m = c.length_m;
    in.visible_arc_rad = c.arc_rad;
    const CylinderAccuracyPrediction p = predictCylinderAccuracy(in);
    ASSERT_TRUE(p.ok) << c.description << ": " << p.reason;
    const Trials t = runTrials(in, kTrials, seed++);
    std::printf(
        "%s: %.0f points (%.1f across), arc %.2f rad; sigma radius predicted %.2f mm, trials "
        "%.2f mm (bias %+.2f mm); range %.2f / %.2f mm; lateral %.2f / %.2f mm; %d failed\n",
        c.description, p.points, p.pixels_across, p.visible_arc_rad, p.sigma_radius_m * 1e3,
        t.sd_radius_m * 1e3, t.mean_radius_error_m * 1e3, p.sigma_range_m * 1e3, t.sd_range_m * 1e3,
        p.sigma_lateral_m * 1e3, t.sd_lateral_m * 1e3, t.failed);
    if (!c.asserted) continue;
    EXPECT_EQ(t.failed, 0) << c.description;
    EXPECT_NEAR(t.sd_radius_m / p.sigma_radius_m, 1.0, kRelTol) << c.description;
    EXPECT_NEAR(t.sd_range_m / p.sigma_range_m, 1.0, kRelTol) << c.description;
    EXPECT_NEAR(t.sd_lateral_m / p.sigma_lateral_m, 1.0, kRelTol) << c.description;
  }
}

TEST(PredictCylinderAccuracy, ScalesAsExpected) {
  PredictionInput in;
  const double base = predictCylinderAccuracy(in).sigma_radius_m;
  in.frames = 64;  // 4x the frames: half the sigma (the bound is linear in the point noise)
  EXPECT_NEAR(predictCylinderAccuracy(in).sigma_radius_m / (0.5 * base), 1.0, 1e-9);
  in.frames = 16;
  in.length_m = 2.0;  // twice the rows: 1/sqrt(2), up to the grid's row rounding (3%)
  EXPECT_NEAR(predictCylinderAccuracy(in).sigma_radius_m / base, 1.0 / std::sqrt(2.0), 0.03);
}

TEST(PredictCylinderAccuracy, BadInputThrowsAndTinyPipesAreResults) {
  PredictionInput in;
  in.radius_m = -1;
  EXPECT_THROW(predictCylinderAccuracy(in), artisan::Error);
  in = {};
  in.frames = 0;
  EXPECT_THROW(predictCylinderAccuracy(in), artisan::Error);
  in = {};
  in.range_m = 0.01;
  EXPECT_THROW(predictCylinderAccuracy(in), artisan::Error);
  in = {};
  in.radius_m = 0.001;  // far thinner than a pixel at 5 m
  in.length_m = 0.01;
  const CylinderAccuracyPrediction p = predictCylinderAccuracy(in);
  EXPECT_FALSE(p.ok);
  EXPECT_FALSE(p.reason.empty());
}

}  // namespace
}  // namespace artisan::modeling
