// Torus segments (pipe elbows, issue 6): modeling's ray-torus intersection, the along-ray fit
// (exact recovery without noise; bias and 95% interval coverage over random noisy elbows) and
// the seed of an elbow joint. The intersection is also checked against scenes' exact quartic in
// tests/twin/torus_test.cpp (modeling's tests do not link scenes/).
#include "artisan/modeling/torus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {
namespace {

constexpr double kPi = std::numbers::pi;

TorusSegmentPrimitive elbow(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R, double major,
                            double minor, double sweep) {
  TorusSegmentPrimitive t;
  t.X_FT.linear() = R;
  t.X_FT.translation() = centre;
  t.major_radius_m = major;
  t.minor_radius_m = minor;
  t.sweep_rad = sweep;
  return t;
}

// Closed-form cases in the torus frame (identity pose): rays along -z onto the tube's top,
// along -x onto its outer equator, through the hole, and past the segment's open end.
TEST(TorusIntersection, ClosedFormCases) {
  constexpr double kTol = 1e-9;  // Illinois stops at 1e-10 m
  const double R = 0.25, r = 0.1;
  const TorusSegmentPrimitive t = elbow({0, 0, 0}, Eigen::Matrix3d::Identity(), R, r, kPi / 2);
  const double a = kPi / 4;  // the middle of the sweep
  const Eigen::Vector3d mid(R * std::cos(a), R * std::sin(a), 0.0);
  struct Case {
    const char* what;
    Eigen::Vector3d origin, u;
    bool hit, in_sweep;
    double range;
  };
  const Case cases[] = {
      {"top of the tube from 5 m above",
       mid + Eigen::Vector3d(0, 0, 5),
       {0, 0, -1},
       true,
       true,
       5 - r},
      {"outer equator from 5 m out", 5.25 * Eigen::Vector3d(std::cos(a), std::sin(a), 0),
       -Eigen::Vector3d(std::cos(a), std::sin(a), 0), true, true, 5.25 - R - r},
      {"down through the hole", {0, 0, 5}, {0, 0, -1}, false, false, 0},
      {"across the inner side at 45 deg from the centre",
       {0, 0, 0},
       {std::cos(a), std::sin(a), 0},
       true,
       true,
       R - r},
      {"past the open end at angle -45 deg (no tube there)",
       5.25 * Eigen::Vector3d(std::cos(-a), std::sin(-a), 0),
       -Eigen::Vector3d(std::cos(-a), std::sin(-a), 0), false, false, 0},
  };
  for (const Case& c : cases) {
    const TorusHit h = torusHitRange(c.origin, c.u.normalized(), t);
    EXPECT_EQ(h.hit && h.in_sweep, c.hit && c.in_sweep) << c.what;
    if (c.hit) {
      EXPECT_NEAR(h.range_m, c.range, kTol) << c.what;
    }
  }
}

// A miss is scored continuously through the silhouette: rays sweeping across the tube's edge
// give hit ranges that change by no more than the geometry allows between neighbours.
TEST(TorusIntersection, MissesContinueTheHitRangeThroughTheSilhouette) {
  const TorusSegmentPrimitive t = elbow({0, 0, 0}, Eigen::Matrix3d::Identity(), 0.25, 0.1, kPi);
  const Eigen::Vector3d origin(0, 5, 0.0);  // looking at the tube's far side along -y
  double previous = std::nan("");
  int hits = 0, misses = 0;
  for (int k = 0; k <= 400; ++k) {
    const double z = -0.2 + 0.4 * k / 400.0;  // across the tube (|z| <= r hits near the top)
    const Eigen::Vector3d u = (Eigen::Vector3d(0, 0.25, z) - origin).normalized();
    const TorusHit h = torusHitRange(origin, u, t);
    (h.hit ? hits : misses)++;
    EXPECT_TRUE(std::isfinite(h.range_m)) << z;
    if (std::isfinite(previous)) {
      EXPECT_LT(std::abs(h.range_m - previous), 0.05) << z;
    }
    previous = h.range_m;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}

// Visible points of `truth` seen from `origin` on a grid of rays `pitch_rad` apart (a
// Perceptron-like 4 mrad), each moved along its ray by N(0, sigma).
std::vector<Eigen::Vector3d> scanElbow(const TorusSegmentPrimitive& truth,
                                       const Eigen::Vector3d& origin, double pitch_rad,
                                       double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Vector3d mid = truth.X_FT * Eigen::Vector3d(truth.major_radius_m, 0, 0);
  const Eigen::Vector3d centre = truth.X_FT.translation();
  const Eigen::Vector3d look = (0.5 * (mid + centre) - origin).normalized();
  const Eigen::Vector3d e1 = look.unitOrthogonal(), e2 = look.cross(e1);
  const double range = (centre - origin).norm();
  const int half =
      static_cast<int>((truth.major_radius_m + 2 * truth.minor_radius_m) / range / pitch_rad) + 2;
  std::vector<Eigen::Vector3d> points;
  for (int i = -half; i <= half; ++i) {
    for (int j = -half; j <= half; ++j) {
      const Eigen::Vector3d u = (look + i * pitch_rad * e1 + j * pitch_rad * e2).normalized();
      const TorusHit h = torusHitRange(origin, u, truth);
      if (!h.hit || !h.in_sweep) continue;
      points.push_back(origin + (h.range_m + noise(rng)) * u);
    }
  }
  return points;
}

TorusSegmentPrimitive perturbed(const TorusSegmentPrimitive& t, std::mt19937& rng, double d_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TorusSegmentPrimitive s = t;
  s.X_FT.translation() += d_m * Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.X_FT.linear() =
      (Eigen::AngleAxisd(0.05 * u(rng), Eigen::Vector3d::UnitX()) * t.X_FT.linear()).eval();
  s.major_radius_m += d_m * u(rng);
  s.minor_radius_m += 0.5 * d_m * u(rng);
  return s;
}

TorusSegmentPrimitive widened(TorusSegmentPrimitive t) {
  t.X_FT.linear() = t.X_FT.linear() * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).matrix();
  t.sweep_rad += 0.6;
  return t;
}

TEST(TorusFit, NoiseFreeElbowIsRecoveredExactly) {
  constexpr double kTol_m = 1e-5;  // exact data; LM stops at its default tolerances
  std::mt19937 rng(7);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  const TorusSegmentPrimitive truth = elbow({5, 0.3, 0.9}, R, 0.25, 0.1, kPi / 2);
  const Eigen::Vector3d origin(0, 0, 1.8);
  const auto points = scanElbow(truth, origin, 0.004, 0.0, rng);
  ASSERT_GT(points.size(), 100u);
  TorusParams params;
  // The start's window covers the data with a margin (as findTorusSegments' does): points
  // beyond it would be scored on its closing half-balls.
  TorusSegmentPrimitive start = widened(perturbed(truth, rng, 0.02));
  const TorusFitResult fit = fitTorus(points, origin, 0.005, start, params);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.torus.minor_radius_m, 0.1, kTol_m);
  EXPECT_NEAR(fit.torus.major_radius_m, 0.25, kTol_m);
  EXPECT_NEAR((fit.torus.X_FT.translation() - truth.X_FT.translation()).norm(), 0.0, kTol_m);
  EXPECT_NEAR(std::abs(fit.torus.X_FT.linear().col(2).dot(R.col(2))), 1.0, 1e-8);
  EXPECT_LT(fit.rms_m, 1e-6);
  // The sweep is the angles the points cover: the whole elbow, within a pixel's angle.
  EXPECT_NEAR(fit.torus.sweep_rad, kPi / 2, 0.1);
}

// 100 random elbows with at least min_points pixels (r 5-12 cm, R 2-3 r, 4-8 m away, random bend
// plane facing the sensor within 45 degrees), 5 mm along-ray noise (2 cm averaged over 16 frames),
// 4 mrad pixels, started 2 cm off. Measured (seed 11): see the printout and the README.
TEST(TorusFit, NoisyElbowsMinorRadiusBiasAndIntervalCoverage) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  constexpr int kTrials = 100;
  constexpr double kSigma_m = 0.005;
  TorusParams params;
  double sum = 0.0, sum_sq = 0.0, sum_major = 0.0;
  int covered = 0, covered_major = 0, fits = 0, too_small = 0, rejected = 0;
  for (int k = 0; fits < kTrials && k < 3 * kTrials; ++k) {
    const double minor = 0.05 + 0.07 * U(rng);
    const double major = minor * (2.0 + U(rng));
    const double dist = 4.0 + 4.0 * U(rng);
    const Eigen::Vector3d centre(dist, -0.5 + U(rng), 0.5 + U(rng));
    // Bend plane normal towards the sensor (-x), tilted up to 45 degrees, spun about it.
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(2 * kPi * U(rng), Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(kPi / 4 * (2 * U(rng) - 1), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    const TorusSegmentPrimitive truth = elbow(centre, R, major, minor, kPi / 2);
    const Eigen::Vector3d origin(0, 0, 1.5);
    const auto points = scanElbow(truth, origin, 0.004, kSigma_m, rng);
    if (points.size() < params.min_points) {
      ++too_small;  // too few pixels for the fit to be tried at all (by design)
      continue;
    }
    const TorusSegmentPrimitive start = widened(perturbed(truth, rng, 0.02));
    const TorusFitResult fit = fitTorus(points, origin, kSigma_m, start, params);
    if (!fit.ok) {
      // A fit that ends in a wrong minimum is rejected by its own tests (a result, not a
      // wrong answer). clang's ASan build met one in 100 before fitTorus restarted such fits
      // with the major radius held (trial 11: rms 2.8 cm at 5 mm noise; its floating point
      // draws other trials than gcc's); with the restart, 3 of 900 trials on seeds 12-14
      // (6 without it). Counted and bounded below, not taken into the statistics.
      ++rejected;
      std::printf("trial %d rejected: %s\n", k, fit.reason.c_str());
      continue;
    }
    ++fits;
    const double e = fit.torus.minor_radius_m - minor;
    const double e_major = fit.torus.major_radius_m - major;
    sum += e;
    sum_sq += e * e;
    sum_major += e_major;
    covered += std::abs(e) <= 1.96 * fit.sigma_minor_radius_m ? 1 : 0;
    covered_major += std::abs(e_major) <= 1.96 * fit.sigma_major_radius_m ? 1 : 0;
  }
  ASSERT_EQ(fits, kTrials);
  // At most 2 of the fits tried may end rejected (2%).
  EXPECT_LE(rejected, 2) << rejected << " rejected fits";
  const double mean = sum / fits;
  const double sd = std::sqrt(std::max(0.0, sum_sq / fits - mean * mean));
  const double se = sd / std::sqrt(static_cast<double>(fits));
  const double coverage = static_cast<double>(covered) / fits;
  std::printf(
      "torus fit over %d elbows (%d more with < min_points pixels skipped, %d rejected): "
      "minor radius bias "
      "%+.3f mm (se %.3f, sd %.3f), 95%% coverage "
      "%.1f%%; major radius bias %+.3f mm, coverage %.1f%%\n",
      fits, too_small, rejected, 1000 * mean, 1000 * se, 1000 * sd, 100 * coverage,
      1000 * sum_major / fits, 100.0 * covered_major / fits);
  // Unbiased within the trials' own resolution (4 standard errors) and 0.5 mm.
  EXPECT_LT(std::abs(mean), std::max(4 * se, 0.0005));
  // 95% intervals: with 100 trials, 88% is 2.3 binomial sigmas below 95%.
  EXPECT_GE(coverage, 0.88);
  EXPECT_LE(coverage, 0.995);
}

TEST(TorusSeed, ElbowJointGivesTheTangentArc) {
  // Pipe a along +x ending at (-0.25, 0, 0); pipe b along +y from (0, 0.25, 0): a 90 degree
  // bend of R 0.25 about (-0.25, 0.25, 0).
  CylinderPrimitive a{{-1, 0, 0}, {1, 0, 0}, 0.1, 0.1, 0.0, 0.75};
  CylinderPrimitive b{{0, 1, 0}, {0, 1, 0}, 0.1, 0.1, -0.75, 0.0};
  const TorusSeed s = seedTorusFromElbow(a, b, TorusParams{});
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_NEAR(s.torus.major_radius_m, 0.25, 1e-12);
  EXPECT_NEAR(s.torus.minor_radius_m, 0.1, 1e-12);
  EXPECT_NEAR(s.torus.sweep_rad, kPi / 2, 1e-12);
  EXPECT_NEAR((s.torus.X_FT.translation() - Eigen::Vector3d(-0.25, 0.25, 0)).norm(), 0, 1e-12);
  // The arc starts on a's end and ends on b's.
  const TorusSegmentPrimitive& t = s.torus;
  EXPECT_NEAR((t.X_FT * Eigen::Vector3d(0.25, 0, 0) - Eigen::Vector3d(-0.25, 0, 0)).norm(), 0,
              1e-12);
  const Eigen::Vector3d end =
      t.X_FT * Eigen::Vector3d(0.25 * std::cos(t.sweep_rad), 0.25 * std::sin(t.sweep_rad), 0);
  EXPECT_NEAR((end - Eigen::Vector3d(0, 0.25, 0)).norm(), 0, 1e-12);
  // A reducer is no elbow.
  b.radius_m = 0.2;
  const TorusSeed r = seedTorusFromElbow(a, b, TorusParams{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("reducer"), std::string::npos) << r.reason;
}

TEST(TorusFit, BadInputThrowsAndDegenerateInputIsARejection) {
  const TorusSegmentPrimitive t = elbow({5, 0, 1}, Eigen::Matrix3d::Identity(), 0.25, 0.1, kPi / 2);
  std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d(4.8, 0.1, 1));
  try {
    fitTorus(few, {0, 0, 0}, -0.01, t, TorusParams{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-0.01"), std::string::npos) << e.what();
  }
  TorusParams bad;
  bad.min_gain = 0;
  EXPECT_THROW(fitTorus(few, {0, 0, 0}, 0.01, t, bad), Error);
  const TorusFitResult r = fitTorus(few, {0, 0, 0}, 0.01, t, TorusParams{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("too few points"), std::string::npos) << r.reason;
  std::vector<Eigen::Vector3d> nan(50, Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_FALSE(fitTorus(nan, {0, 0, 0}, 0.01, t, TorusParams{}).ok);
  // Run twice: the same answer.
  std::mt19937 rng(3);
  const auto points = scanElbow(t, {0, 0, 1.5}, 0.004, 0.005, rng);
  const TorusFitResult f1 = fitTorus(points, {0, 0, 1.5}, 0.005, t, TorusParams{});
  const TorusFitResult f2 = fitTorus(points, {0, 0, 1.5}, 0.005, t, TorusParams{});
  EXPECT_EQ(f1.torus.minor_radius_m, f2.torus.minor_radius_m);
}

// An organized image of one object from `origin` (pitch_rad pixels about the direction to
// `target`), the range from `cast` (NaN = miss) plus noise; every hit is labelled region 0.
template <typename Cast>
RangeImage imageOf(const Eigen::Vector3d& origin, const Eigen::Vector3d& target, int size,
                   double pitch_rad, double sigma_m, std::mt19937& rng, Cast cast,
                   std::vector<int>& labels) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Vector3d look = (target - origin).normalized();
  const Eigen::Vector3d e1 = look.unitOrthogonal(), e2 = look.cross(e1);
  RangeImage img;
  img.width = img.height = size;
  img.p_FS = origin;
  img.ray_F.resize(img.size());
  img.range_m.assign(img.size(), NAN);
  labels.assign(img.size(), -1);
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      const Eigen::Vector3d u =
          (look + (c - size / 2) * pitch_rad * e1 + (r - size / 2) * pitch_rad * e2).normalized();
      const std::size_t i = img.index(r, c);
      img.ray_F[i] = u.cast<float>();
      const double t = cast(u);
      if (!std::isfinite(t)) continue;
      img.range_m[i] = static_cast<float>(t + noise(rng));
      labels[i] = 0;
    }
  }
  return img;
}

// What extraction reports for the region: the best cylinder through all its pixels.
std::vector<Primitive> cylinderOf(const RangeImage& img, const std::vector<int>& labels,
                                  double sigma_m) {
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < img.size(); ++i) {
    if (labels[i] == 0) points.push_back(img.point_F(i));
  }
  const CylinderFitResult fit = fitCylinder(
      points, img.p_FS, sigma_m, withCylinderAcceptanceOff(ExtractionParams{}, points.size()));
  EXPECT_TRUE(fit.ok) << fit.reason;
  Primitive p;
  p.id = "cyl-1";
  p.shape = fit.cylinder;
  p.region = 0;
  p.point_count = points.size();
  p.fit_rms_m = fit.rms_m;
  return {p};
}

// imageOf a torus segment alone.
RangeImage imageOfTorus(const TorusSegmentPrimitive& truth, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& target, int size, double sigma_m, std::mt19937& rng,
                        std::vector<int>& labels) {
  return imageOf(
      origin, target, size, 0.004, sigma_m, rng,
      [&](const Eigen::Vector3d& u) {
        const TorusHit h = torusHitRange(origin, u, truth);
        return h.hit && h.in_sweep ? h.range_m : NAN;
      },
      labels);
}

// A region that is all bend (segmentation split the straight pipes off, or they are hidden)
// passes a cylinder's tests with a wrong radius and its axis along the chord. The elbow: tube
// radius 0.1 m, bend radius 0.3 m, 90 degrees, 5 m away, 4 mrad pixels, 5 mm noise (2 cm
// averaged over 16 frames), bend plane tilted 30 degrees from facing the sensor.
TEST(BentCylinders, ARegionThatIsAllBendBecomesATorus) {
  constexpr double kSigma_m = 0.005;
  std::mt19937 rng(5);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  const TorusSegmentPrimitive truth = elbow({5, 0, 1}, R, 0.3, 0.1, kPi / 2);
  const Eigen::Vector3d origin(0, 0, 1.5);
  std::vector<int> labels;
  const RangeImage img = imageOfTorus(truth, origin, {5, 0.15, 0.85}, 128, kSigma_m, rng, labels);
  std::vector<Primitive> prims = cylinderOf(img, labels, kSigma_m);
  const double chord_radius = std::get<CylinderPrimitive>(prims[0].shape).radius_m;
  const auto decisions = replaceBentCylinders(prims, img, kSigma_m, labels, TorusParams{});
  ASSERT_EQ(decisions.size(), 1u);
  ASSERT_TRUE(decisions[0].replaced)
      << decisions[0].reason << " (cylinder r " << chord_radius << ")";
  EXPECT_EQ(decisions[0].cylinder_id, "cyl-1");
  EXPECT_EQ(prims[0].id, "tor-1");
  EXPECT_EQ(decisions[0].torus_id, "tor-1");
  EXPECT_EQ(prims[0].region, 0);
  const auto* t = std::get_if<TorusSegmentPrimitive>(&prims[0].shape);
  ASSERT_NE(t, nullptr);
  // Tolerances: 5 mm on the tube (the along-ray fit's own test allows 2 sigma of its interval
  // over random elbows, tests above), 3 cm on the bend radius and the centre, 0.2 rad on the
  // sweep (a pixel at the ends).
  EXPECT_NEAR(t->minor_radius_m, 0.1, 0.005);
  EXPECT_NEAR(t->major_radius_m, 0.3, 0.03);
  EXPECT_LT((t->X_FT.translation() - truth.X_FT.translation()).norm(), 0.03);
  EXPECT_NEAR(std::abs(t->X_FT.linear().col(2).dot(R.col(2))), 1.0, 0.01);
  EXPECT_NEAR(t->sweep_rad, kPi / 2, 0.2);
  EXPECT_GE(decisions[0].gain, TorusParams{}.min_gain);
  EXPECT_GT(decisions[0].halves_angle_rad, 0.5);
}

// A pipe bent over a radius of 6 tubes (beyond the elbows' 1.2-4 that a torus may have): its
// torus is rejected, but its halves' axes are far apart, so it is no straight pipe either and
// becomes an unclassified quadric.
TEST(BentCylinders, ABendNoTorusMayExplainIsAQuadricNotAPipe) {
  constexpr double kSigma_m = 0.005;
  std::mt19937 rng(8);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  const TorusSegmentPrimitive truth = elbow({5, -0.3, 1.3}, R, 0.6, 0.1, kPi / 2);
  const Eigen::Vector3d origin(0, 0, 1.5);
  std::vector<int> labels;
  const RangeImage img = imageOfTorus(truth, origin, {5, 0.0, 1.0}, 160, kSigma_m, rng, labels);
  std::vector<Primitive> prims = cylinderOf(img, labels, kSigma_m);
  const auto decisions = replaceBentCylinders(prims, img, kSigma_m, labels, TorusParams{});
  ASSERT_EQ(decisions.size(), 1u);
  std::printf("bent pipe, R = 6 r: %s\n", decisions[0].reason.c_str());
  EXPECT_FALSE(decisions[0].replaced) << decisions[0].reason;
  EXPECT_EQ(decisions[0].quadric_id, "quad-1") << decisions[0].reason;
  EXPECT_TRUE(std::holds_alternative<QuadricPrimitive>(prims[0].shape)) << decisions[0].reason;
  EXPECT_EQ(prims[0].id, "quad-1");
  EXPECT_EQ(prims[0].region, 0);
  EXPECT_GT(decisions[0].halves_angle_rad, TorusParams{}.min_bent_halves_angle_rad);
  EXPECT_NE(decisions[0].reason.find("not one straight pipe"), std::string::npos)
      << decisions[0].reason;
}

TEST(BentCylinders, StraightPipesAndTwoObjectsInOneRegionStayCylinders) {
  constexpr double kSigma_m = 0.005;
  std::mt19937 rng(6);
  const Eigen::Vector3d origin(0, 0, 1.5);
  // Straight 10 cm pipes 5 m away: 0.6 m long, as short as a bend, its halves' axes agree and
  // it stays; 1.2 m long, longer than any bend (12 radii > (4 x 1.92 + 2)), it is not tried.
  for (const double length_m : {0.6, 1.2}) {
    const Eigen::Vector3d base(5, -0.5 * length_m, 1.0), axis(0, 1, 0);
    std::vector<int> labels;
    const RangeImage img = imageOf(
        origin, {5, 0, 1}, 128, 0.004, kSigma_m, rng,
        [&](const Eigen::Vector3d& u) {
          const auto h = rayCylinderHit(origin, u, base, axis, 0.1);
          return h && h->axial_m >= 0 && h->axial_m <= length_m ? h->range_m : NAN;
        },
        labels);
    std::vector<Primitive> prims = cylinderOf(img, labels, kSigma_m);
    const auto decisions = replaceBentCylinders(prims, img, kSigma_m, labels, TorusParams{});
    if (length_m < 1.0) {
      ASSERT_EQ(decisions.size(), 1u);
      EXPECT_FALSE(decisions[0].replaced) << decisions[0].reason;
    } else {
      EXPECT_TRUE(decisions.empty());
    }
    EXPECT_EQ(prims[0].id, "cyl-1");
    EXPECT_TRUE(std::holds_alternative<CylinderPrimitive>(prims[0].shape));
  }
  // Two objects in one region (a pump's motor, r 0.08 m, and its casing, r 0.12 m, axes 60
  // degrees apart) are no bend: the cylinder stays (here no torus explains the pixels within
  // the noise; in the generated cell 9 at 2 cm it was the halves' radii, 0.16 and 0.05 m).
  {
    const Eigen::Vector3d b1(5, -0.5, 1.0), a1(0, 1, 0);
    const Eigen::Vector3d a2 = Eigen::Vector3d(0, 0.5, std::sqrt(0.75));
    const Eigen::Vector3d b2 = b1 + 0.3 * a1;
    std::vector<int> labels;
    const RangeImage img = imageOf(
        origin, {5, 0, 1.1}, 128, 0.004, kSigma_m, rng,
        [&](const Eigen::Vector3d& u) {
          double best = NAN;
          for (const auto& [b, a, r, l] :
               {std::tuple{b1, a1, 0.08, 0.3}, std::tuple{b2, a2, 0.12, 0.25}}) {
            const auto h = rayCylinderHit(origin, u, b, a, r);
            if (h && h->axial_m >= 0 && h->axial_m <= l && !(h->range_m >= best)) best = h->range_m;
          }
          return best;
        },
        labels);
    std::vector<Primitive> prims = cylinderOf(img, labels, kSigma_m);
    const CylinderPrimitive c = std::get<CylinderPrimitive>(prims[0].shape);
    const auto decisions = replaceBentCylinders(prims, img, kSigma_m, labels, TorusParams{});
    ASSERT_EQ(decisions.size(), 1u)
        << "cylinder r " << c.radius_m << " m, length " << c.extent_max_m - c.extent_min_m << " m";
    EXPECT_FALSE(decisions[0].replaced) << decisions[0].reason;
    EXPECT_TRUE(std::holds_alternative<CylinderPrimitive>(prims[0].shape));
  }
}

TEST(BentCylinders, BadInputThrows) {
  RangeImage img;
  img.width = img.height = 4;
  img.ray_F.assign(16, Eigen::Vector3f::UnitX());
  img.range_m.assign(16, 1.0f);
  std::vector<Primitive> prims;
  std::vector<int> labels(15, 0);
  try {
    replaceBentCylinders(prims, img, 0.01, labels, TorusParams{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("15 labels"), std::string::npos) << e.what();
  }
  labels.assign(16, 0);
  EXPECT_THROW(replaceBentCylinders(prims, img, -0.01, labels, TorusParams{}), Error);
  TorusParams bad;
  bad.min_bent_halves_angle_rad = 0.0;
  EXPECT_THROW(replaceBentCylinders(prims, img, 0.01, labels, bad), Error);
  EXPECT_TRUE(replaceBentCylinders(prims, img, 0.01, labels, TorusParams{}).empty());
}

// One elbow in two regions, strips along its sweep (one each side of the bend plane), each
// fitted by its own torus: merged into one torus of both regions' pixels.
struct TwoHalves {
  RangeImage img;
  std::vector<int> labels;
  std::vector<Primitive> prims;
};

TwoHalves elbowInTwoTori(const TorusSegmentPrimitive& truth, double second_tube_m) {
  constexpr double kSigma_m = 0.005;
  std::mt19937 rng(5);
  const Eigen::Vector3d origin(0, 0, 1.5);
  TwoHalves out;
  out.img = imageOfTorus(truth, origin, {5, 0.15, 0.85}, 128, kSigma_m, rng, out.labels);
  // Each pixel's angle about the tube's centre line; the strips split at its median.
  const Eigen::Isometry3d X_TF = truth.X_FT.inverse();
  const auto tubeAngle = [&](const Eigen::Vector3d& p_F) {
    const Eigen::Vector3d p = X_TF * p_F;
    return std::atan2(p.z(), std::hypot(p.x(), p.y()) - truth.major_radius_m);
  };
  std::vector<double> angles;
  for (std::size_t i = 0; i < out.labels.size(); ++i) {
    if (out.labels[i] == 0) angles.push_back(tubeAngle(out.img.point_F(i)));
  }
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  const double split = angles[angles.size() / 2];
  std::array<std::vector<Eigen::Vector3d>, 2> points;
  for (std::size_t i = 0; i < out.labels.size(); ++i) {
    if (out.labels[i] != 0) continue;
    const Eigen::Vector3d p = out.img.point_F(i);
    const int half = tubeAngle(p) < split ? 0 : 1;
    out.labels[i] = half;
    points[half].push_back(p);
  }
  for (int h = 0; h < 2; ++h) {
    TorusSegmentPrimitive seed = truth;
    seed.minor_radius_m = h == 0 ? 0.1 : second_tube_m;
    const TorusFitResult fit = fitTorus(points[h], origin, kSigma_m, seed, TorusParams{});
    Primitive p;
    p.id = "tor-" + std::to_string(h + 1);
    p.region = h;
    p.shape = fit.ok ? fit.torus : seed;
    p.point_count = points[h].size();
    p.fit_rms_m = fit.ok ? fit.rms_m : kSigma_m;
    out.prims.push_back(p);
  }
  return out;
}

TEST(DuplicateTori, OneElbowInTwoRegionsIsOneTorus) {
  const Eigen::Matrix3d R(Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  const TorusSegmentPrimitive truth = elbow({5, 0, 1}, R, 0.3, 0.1, kPi / 2);
  TwoHalves t = elbowInTwoTori(truth, 0.1);
  const std::size_t n = t.prims[0].point_count + t.prims[1].point_count;
  ASSERT_GE(t.prims[0].point_count, 40u);
  ASSERT_GE(t.prims[1].point_count, 40u);
  const auto merges = mergeDuplicateTori(t.prims, t.img, 0.005, t.labels, TorusParams{});
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].kept_id, t.prims[0].id);
  EXPECT_EQ(merges[0].absorbed_region, merges[0].kept_id == "tor-1" ? 1 : 0);
  EXPECT_LE(merges[0].error_increase_sigma2, TorusParams{}.max_duplicate_error_sigma2);
  ASSERT_EQ(t.prims.size(), 1u);
  EXPECT_EQ(t.prims[0].point_count, n);
  const auto& torus = std::get<TorusSegmentPrimitive>(t.prims[0].shape);
  std::printf("merged: %zu points, tube %.4f m, bend %.3f m, sweep %.2f rad, chi^2 rise %.1f\n", n,
              torus.minor_radius_m, torus.major_radius_m, torus.sweep_rad,
              merges[0].error_increase_sigma2);
  // The tolerances of ARegionThatIsAllBendBecomesATorus.
  EXPECT_NEAR(torus.minor_radius_m, 0.1, 0.005);
  EXPECT_NEAR(torus.major_radius_m, 0.3, 0.03);
  EXPECT_LT((torus.X_FT.translation() - truth.X_FT.translation()).norm(), 0.03);
  EXPECT_NEAR(torus.sweep_rad, kPi / 2, 0.2);
}

TEST(DuplicateTori, TubesThatDisagreeStayTwoAndBadInputThrows) {
  const Eigen::Matrix3d R(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  const TorusSegmentPrimitive truth = elbow({5, 0, 1}, R, 0.3, 0.1, kPi / 2);
  TwoHalves t = elbowInTwoTori(truth, 0.1);
  // The second torus's tube 1.5 times the first's: no merge is tried.
  std::get<TorusSegmentPrimitive>(t.prims[1].shape).minor_radius_m = 0.15;
  EXPECT_TRUE(mergeDuplicateTori(t.prims, t.img, 0.005, t.labels, TorusParams{}).empty());
  EXPECT_EQ(t.prims.size(), 2u);
  TorusParams off;
  off.enabled = false;
  t = elbowInTwoTori(truth, 0.1);
  EXPECT_TRUE(mergeDuplicateTori(t.prims, t.img, 0.005, t.labels, off).empty());
  EXPECT_EQ(t.prims.size(), 2u);
  TorusParams bad;
  bad.max_duplicate_error_sigma2 = 0.0;
  EXPECT_THROW(mergeDuplicateTori(t.prims, t.img, 0.005, t.labels, bad), Error);
  EXPECT_THROW(mergeDuplicateTori(t.prims, t.img, 0.0, t.labels, TorusParams{}), Error);
  std::vector<int> short_labels(t.labels.begin(), t.labels.end() - 1);
  EXPECT_THROW(mergeDuplicateTori(t.prims, t.img, 0.005, short_labels, TorusParams{}), Error);
}

}  // namespace
}  // namespace artisan::modeling
