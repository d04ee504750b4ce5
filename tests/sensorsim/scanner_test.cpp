#include "artisan/sensorsim/scanner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"
#include "artisan/common/pgm.h"
#include "artisan/scenes/geometry.h"

namespace artisan::sensorsim {
namespace {

using Eigen::Vector3d;
using scenes::Object;
using scenes::Scene;

constexpr double kPi = 3.14159265358979323846;
/// Exact ray casting in double precision: the bound for noise-free ranges.
constexpr double kExactRangeTol_m = 1e-6;
/// Pixels whose ray passes within this of a silhouette edge are skipped when comparing hit/miss
/// against a closed form (the two are free to round differently there).
constexpr double kSilhouetteMargin_m = 1e-6;

Object makeObject(std::string name, scenes::Shape shape, const Eigen::Isometry3d& X_WO,
                  double albedo = 0.5) {
  Object object;
  object.name = std::move(name);
  object.shape = std::move(shape);
  object.X_WO = X_WO;
  object.material.albedo = albedo;
  return object;
}

Scene sceneOf(std::vector<Object> objects) {
  Scene scene;
  scene.name = "test";
  scene.objects = std::move(objects);
  scene.sensor_poses.push_back({"origin", Eigen::Isometry3d::Identity()});
  return scene;
}

/// Rotation taking z_O to +x_W (so an O-frame xy shape faces the sensor on the x axis).
Eigen::Isometry3d facingSensor(const Vector3d& p_WO) {
  return Eigen::Translation3d(p_WO) * Eigen::AngleAxisd(kPi / 2, Vector3d::UnitY());
}

/// The analytic answer for one ray from the origin: a hit at t, a miss, or too close to a
/// silhouette to say.
struct Expected {
  bool hit = false;
  double t = 0.0;
  bool ambiguous = false;
};

Expected hitIf(double t, double slack_m) {
  return {slack_m >= 0, t, std::abs(slack_m) < kSilhouetteMargin_m};
}

/// Smallest positive root of a t^2 + b t + c for which accept(t) >= 0 (margin), else a miss.
Expected quadraticHit(double a, double b, double c, const std::function<double(double)>& margin) {
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return {false, 0, disc > -1e-9};
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (b + std::copysign(sq, b));
  double roots[2] = {q / a, c / q};
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  for (double t : roots) {
    if (t <= 0) continue;
    const double m = margin(t);
    if (m >= 0 || std::abs(m) < kSilhouetteMargin_m) return hitIf(t, m);
  }
  return {false, 0, false};
}

struct PrimitiveCase {
  const char* description;
  Object object;
  std::function<Expected(const Vector3d& d_W)> expected;  ///< closed form, or null
};

std::vector<PrimitiveCase> primitiveCases() {
  constexpr double kD = 10.0;  // distance of each object along the boresight, metres
  std::vector<PrimitiveCase> cases;
  {
    scenes::PlanePatch patch;
    patch.half_size_m = {2.0, 3.0};  // along z_W and y_W after facingSensor
    cases.push_back({"plane patch", makeObject("plane", patch, facingSensor({kD, 0, 0})),
                     [=](const Vector3d& d) {
                       const double t = kD / d.x();
                       return hitIf(t,
                                    std::min(2.0 - std::abs(t * d.z()), 3.0 - std::abs(t * d.y())));
                     }});
  }
  {
    scenes::Box box;
    box.half_size_m = {0.5, 2.5, 1.5};
    cases.push_back(
        {"box", makeObject("box", box, Eigen::Isometry3d(Eigen::Translation3d(kD, 0, 0))),
         [=](const Vector3d& d) {
           const double t = (kD - 0.5) / d.x();
           return hitIf(t, std::min(2.5 - std::abs(t * d.y()), 1.5 - std::abs(t * d.z())));
         }});
  }
  {
    scenes::Sphere sphere;
    sphere.radius_m = 2.0;
    const Vector3d c(kD, 0.7, -0.4);
    cases.push_back({"sphere",
                     makeObject("sphere", sphere, Eigen::Isometry3d(Eigen::Translation3d(c))),
                     [=](const Vector3d& d) {
                       return quadraticHit(1.0, -2 * d.dot(c), c.squaredNorm() - 4.0,
                                           [](double) { return 1.0; });
                     }});
  }
  {
    // Vertical capped cylinder and cone centred at the sensor's height: the caps face away from
    // the sensor, so the first hit is always on the lateral surface.
    scenes::Cylinder cylinder;
    cylinder.radius_m = 1.2;
    cylinder.length_m = 4.0;
    cases.push_back({"cylinder",
                     makeObject("cyl", cylinder, Eigen::Isometry3d(Eigen::Translation3d(kD, 0, 0))),
                     [=](const Vector3d& d) {
                       const double a = d.x() * d.x() + d.y() * d.y();
                       return quadraticHit(a, -2 * kD * d.x(), kD * kD - 1.44,
                                           [&](double t) { return 2.0 - std::abs(t * d.z()); });
                     }});
    scenes::Cylinder tube = cylinder;
    tube.capped = false;
    cases.push_back({"open tube",
                     makeObject("tube", tube, Eigen::Isometry3d(Eigen::Translation3d(kD, 0, 0))),
                     [=](const Vector3d& d) {
                       const double a = d.x() * d.x() + d.y() * d.y();
                       return quadraticHit(a, -2 * kD * d.x(), kD * kD - 1.44,
                                           [&](double t) { return 2.0 - std::abs(t * d.z()); });
                     }});
  }
  {
    scenes::Cone cone;
    cone.radius_bottom_m = 2.0;
    cone.radius_top_m = 0.5;
    cone.length_m = 4.0;
    const double k = (0.5 - 2.0) / 4.0, a0 = 2.0 + k * 2.0;  // r(z) = a0 + k z
    cases.push_back({"cone",
                     makeObject("cone", cone, Eigen::Isometry3d(Eigen::Translation3d(kD, 0, 0))),
                     [=](const Vector3d& d) {
                       const double a = d.x() * d.x() + d.y() * d.y() - k * k * d.z() * d.z();
                       const double b = -2 * kD * d.x() - 2 * a0 * k * d.z();
                       return quadraticHit(a, b, kD * kD - a0 * a0, [&](double t) {
                         return std::min(2.0 - std::abs(t * d.z()), a0 + k * t * d.z());
                       });
                     }});
  }
  {
    scenes::TorusSegment torus;
    torus.major_radius_m = 2.5;
    torus.minor_radius_m = 0.4;
    torus.sweep_rad = 1.5 * kPi;
    cases.push_back({"torus segment", makeObject("elbow", torus, facingSensor({kD, 0, 0})),
                     nullptr});  // no closed form: checked on the implicit surface below
  }
  {
    scenes::TriangleMesh mesh;
    mesh.path = "in-code square";
    mesh.vertices_O = {{0, -2, -1.5}, {0, 2, -1.5}, {0, 2, 1.5}, {0, -2, 1.5}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    cases.push_back({"triangle mesh",
                     makeObject("mesh", mesh, Eigen::Isometry3d(Eigen::Translation3d(kD, 0, 0))),
                     [=](const Vector3d& d) {
                       const double t = kD / d.x();
                       return hitIf(t,
                                    std::min(2.0 - std::abs(t * d.y()), 1.5 - std::abs(t * d.z())));
                     }});
  }
  return cases;
}

TEST(Scanner, PixelGeometryFollowsTheDocumentedConvention) {
  const ScannerParams params;
  const double pitch = params.fov_azimuth_rad / params.width;
  const Vector3d top_left = pixelDirection_S(params, 0, 0);
  EXPECT_GT(top_left.y(), 0) << "image left is +y_S";
  EXPECT_GT(top_left.z(), 0) << "row 0 is the top (+z_S)";
  const double az = std::atan2(top_left.y(), top_left.x());
  const double el = std::asin(top_left.z());
  constexpr double kAngleTol = 1e-12;  // closed-form trigonometry
  EXPECT_NEAR(az, 0.5 * params.fov_azimuth_rad - 0.5 * pitch, kAngleTol);
  EXPECT_NEAR(el, 0.5 * params.fov_elevation_rad - 0.5 * pitch, kAngleTol);
  // Symmetric about the boresight.
  const Vector3d bottom_right = pixelDirection_S(params, params.height - 1, params.width - 1);
  EXPECT_NEAR(bottom_right.y(), -top_left.y(), kAngleTol);
  EXPECT_NEAR(bottom_right.z(), -top_left.z(), kAngleTol);
  EXPECT_NEAR(pixelDirection_S(params, 3, 7).norm(), 1.0, kAngleTol);
}

TEST(Scanner, NoiseFreeRangesAreExactForEachPrimitiveKind) {
  const ScannerParams params = ScannerParams().ideal();
  // An oblique pose: the comparison is made in the world frame.
  const Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  for (PrimitiveCase& c : primitiveCases()) {
    SCOPED_TRACE(c.description);
    const Scene scene = sceneOf({c.object});
    const Scanner scanner(scene, params);
    const SimulatedFrame frame = scanner.scanFrame(X_WS, 1);
    int hits = 0, compared = 0;
    double max_error_m = 0;
    for (int row = 0; row < params.height; ++row) {
      for (int col = 0; col < params.width; ++col) {
        const std::size_t i = frame.scan.index(row, col);
        const Vector3d d_W = X_WS.linear() * pixelDirection_S(params, row, col);
        const bool has_return = (frame.flags[i] & kPixelReturn) != 0;
        hits += has_return;
        if (c.expected) {
          const Expected e = c.expected(d_W);
          if (e.ambiguous) continue;
          ++compared;
          ASSERT_EQ(has_return, e.hit) << "pixel " << row << "," << col;
          if (e.hit) max_error_m = std::max(max_error_m, std::abs(frame.range_m[i] - e.t));
        } else if (has_return) {
          // Torus: the hit lies on the tube surface and agrees with the brute-force reference.
          ++compared;
          const Vector3d p_O = c.object.X_WO.inverse() * (frame.range_m[i] * d_W);
          const auto& torus = std::get<scenes::TorusSegment>(c.object.shape);
          const double q = std::hypot(p_O.x(), p_O.y()) - torus.major_radius_m;
          max_error_m =
              std::max(max_error_m, std::abs(std::hypot(q, p_O.z()) - torus.minor_radius_m));
          const auto reference =
              scenes::intersectScene(scene, {X_WS.translation(), d_W}, 0.0, params.max_range_m);
          ASSERT_TRUE(reference.has_value());
          max_error_m = std::max(max_error_m, std::abs(reference->t - frame.range_m[i]));
        }
        if (has_return) {
          EXPECT_EQ(frame.label[i], 0);
          // The stored point is the range along the ray, in the world frame (float32).
          const Vector3d p_W = frame.scan.p_FP[i].cast<double>();
          EXPECT_LT((p_W - frame.range_m[i] * d_W).norm(), 1e-5);
        } else {
          EXPECT_TRUE(std::isnan(frame.range_m[i]));
          EXPECT_FALSE(frame.scan.valid(i));
        }
      }
    }
    EXPECT_GT(hits, 1000) << "the object must fill part of the view";
    EXPECT_GT(compared, 1000);
    EXPECT_LT(max_error_m, kExactRangeTol_m);
  }
}

/// Several objects of every kind, some occluding others, a floor and a back wall.
Scene clutteredScene() {
  std::vector<Object> objects;
  for (PrimitiveCase& c : primitiveCases()) objects.push_back(c.object);
  // Spread the test primitives over the field of view at different depths.
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const double angle = (static_cast<double>(k) / objects.size() - 0.5) * 0.9;
    const double depth = 8.0 + 3.0 * (k % 3);
    Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
    shift.translation() = Vector3d(depth - 10.0, depth * std::tan(angle), (k % 2 ? 1.0 : -1.0));
    objects[k].X_WO = shift * objects[k].X_WO;
    objects[k].name += "-" + std::to_string(k);
  }
  scenes::Box wall;
  wall.half_size_m = {0.1, 20, 20};
  objects.push_back(makeObject("wall", wall, Eigen::Isometry3d(Eigen::Translation3d(20, 0, 0))));
  scenes::PlanePatch floor;
  floor.half_size_m = {30, 30};
  objects.push_back(
      makeObject("floor", floor, Eigen::Isometry3d(Eigen::Translation3d(10, 0, -3)), 0.3));
  return sceneOf(std::move(objects));
}

TEST(Scanner, LabelsAndRangesAgreeWithBruteForceRayCasting) {
  const Scene scene = clutteredScene();
  const ScannerParams params = ScannerParams().ideal();
  const Scanner scanner(scene, params);
  const Eigen::Isometry3d X_WS = Eigen::Translation3d(0.3, -0.2, 0.5) *
                                 Eigen::AngleAxisd(0.1, Vector3d(0.2, 0.3, 1).normalized());
  const SimulatedFrame frame = scanner.scanFrame(X_WS, 3);
  std::vector<int> seen(scene.objects.size(), 0);
  int mismatches = 0;
  for (int row = 0; row < params.height; ++row) {
    for (int col = 0; col < params.width; ++col) {
      const std::size_t i = frame.scan.index(row, col);
      const scenes::Ray ray{X_WS.translation(), X_WS.linear() * pixelDirection_S(params, row, col)};
      const auto reference = scenes::intersectScene(scene, ray, 0.0, params.max_range_m);
      const int expected_label = reference ? reference->object_index : -1;
      if (frame.label[i] != expected_label) {
        ++mismatches;
        ADD_FAILURE() << "pixel " << row << "," << col << ": label " << frame.label[i]
                      << ", brute force " << expected_label;
        continue;
      }
      if (reference) {
        ++seen[reference->object_index];
        EXPECT_NEAR(frame.range_m[i], reference->t, kExactRangeTol_m);
      }
      if (mismatches > 10) return;
    }
  }
  // The comparison must cover most objects (a few may be occluded by nearer ones).
  const auto visible = std::count_if(seen.begin(), seen.end(), [](int n) { return n > 0; });
  EXPECT_GE(visible, static_cast<long>(seen.size()) - 2);
}

/// Residual statistics of range noise on a wall facing the sensor.
struct Residuals {
  std::vector<double> values;
  double mean = 0, variance = 0;
};

Residuals wallResiduals(const ScannerParams& params, std::uint64_t seed, int frame_index) {
  scenes::Box wall;
  wall.half_size_m = {0.1, 30, 30};
  const Scene scene =
      sceneOf({makeObject("wall", wall, Eigen::Isometry3d(Eigen::Translation3d(10.1, 0, 0)))});
  const Scanner scanner(scene, params);
  const SimulatedFrame frame = scanner.scanFrame(Eigen::Isometry3d::Identity(), seed, frame_index);
  Residuals r;
  for (int row = 0; row < params.height; ++row) {
    for (int col = 0; col < params.width; ++col) {
      const std::size_t i = frame.scan.index(row, col);
      if (!(frame.flags[i] & kPixelReturn)) continue;
      r.values.push_back(frame.range_m[i] - 10.0 / pixelDirection_S(params, row, col).x());
    }
  }
  const double n = static_cast<double>(r.values.size());
  r.mean = std::accumulate(r.values.begin(), r.values.end(), 0.0) / n;
  for (double v : r.values) r.variance += (v - r.mean) * (v - r.mean);
  r.variance /= n - 1;
  return r;
}

TEST(Scanner, RangeNoiseMatchesSigmaChiSquare) {
  ScannerParams params = ScannerParams().ideal();
  params.noise.range_noise = true;
  for (const double sigma_m : {0.06, 0.02}) {
    params.noise.range_sigma_m = sigma_m;
    const Residuals r = wallResiduals(params, 42, 0);
    const double n = static_cast<double>(r.values.size());
    ASSERT_EQ(n, params.width * params.height);
    // Mean: N(0, sigma^2 / n); 5 standard errors (false alarm ~6e-7).
    EXPECT_LT(std::abs(r.mean), 5 * sigma_m / std::sqrt(n));
    // (n-1) s^2 / sigma^2 ~ chi-square(n-1), approximately N(n-1, 2(n-1)) for n = 65536;
    // accept within 5 standard deviations.
    const double chi2 = (n - 1) * r.variance / (sigma_m * sigma_m);
    EXPECT_LT(std::abs(chi2 - (n - 1)) / std::sqrt(2 * (n - 1)), 5.0)
        << "sigma " << sigma_m << ": sample sigma " << std::sqrt(r.variance);
  }
  // Range-dependent sigma: sigma = 0.01 + 0.005 * range; the wall is at 10-11.5 m.
  params.noise.range_sigma_m = 0.01;
  params.noise.range_sigma_per_m = 0.005;
  const Residuals r = wallResiduals(params, 7, 0);
  EXPECT_GT(std::sqrt(r.variance), 0.01 + 0.005 * 10.0 - 0.002);
  EXPECT_LT(std::sqrt(r.variance), 0.01 + 0.005 * 11.6 + 0.002);
}

TEST(Scanner, FramesHaveIndependentNoiseAndSameSeedIsBitIdentical) {
  ScannerParams params = ScannerParams().ideal();
  params.noise.range_noise = true;
  const Residuals a = wallResiduals(params, 42, 0);
  const Residuals b = wallResiduals(params, 42, 1);
  const Residuals a_again = wallResiduals(params, 42, 0);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(std::memcmp(a.values.data(), a_again.values.data(), a.values.size() * sizeof(double)),
            0);
  double cov = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    cov += (a.values[i] - a.mean) * (b.values[i] - b.mean);
  const double corr = cov / (a.values.size() - 1) / std::sqrt(a.variance * b.variance);
  // Independent: the sample correlation is ~N(0, 1/n); 5 standard errors.
  EXPECT_LT(std::abs(corr), 5.0 / std::sqrt(static_cast<double>(a.values.size())));
}

bool sameFrame(const SimulatedFrame& a, const SimulatedFrame& b) {
  const std::size_t n = a.scan.size();
  return b.scan.size() == n &&
         std::memcmp(a.scan.p_FP.data(), b.scan.p_FP.data(), n * sizeof(Eigen::Vector3f)) == 0 &&
         std::memcmp(a.scan.intensity.data(), b.scan.intensity.data(), n * sizeof(float)) == 0 &&
         std::memcmp(a.range_m.data(), b.range_m.data(), n * sizeof(double)) == 0 &&
         a.label == b.label && a.flags == b.flags;
}

TEST(Scanner, SameSeedGivesTheSameFrameForAnyThreadCount) {
  const Scene scene = clutteredScene();
  ScannerParams params;  // every artefact on
  params.num_threads = 1;
  const Scanner one(scene, params);
  params.num_threads = 2;
  const Scanner two(scene, params);
  const Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  const SimulatedFrame a = one.scanFrame(X_WS, 99, 4);
  EXPECT_TRUE(sameFrame(a, two.scanFrame(X_WS, 99, 4)));
  EXPECT_TRUE(sameFrame(a, one.scanFrame(X_WS, 99, 4)));
  EXPECT_FALSE(sameFrame(a, one.scanFrame(X_WS, 100, 4)));
  EXPECT_FALSE(sameFrame(a, one.scanFrame(X_WS, 99, 5)));
  const std::vector<SimulatedFrame> sequence = one.scanSequence(X_WS, 3, 99);
  ASSERT_EQ(sequence.size(), 3u);
  EXPECT_DOUBLE_EQ(sequence[2].time_s, 1.0);  // 2 Hz
  EXPECT_FALSE(sameFrame(sequence[0], sequence[1]));
}

TEST(Scanner, MixedPixelsOccurOnlyAtDepthEdges) {
  // A box 8 m away in front of a wall at 20 m: a 12 m depth discontinuity around its outline.
  scenes::Box box;
  box.half_size_m = {0.5, 1.5, 1.0};
  scenes::Box wall;
  wall.half_size_m = {0.1, 30, 30};
  const Scene scene =
      sceneOf({makeObject("box", box, Eigen::Isometry3d(Eigen::Translation3d(8.5, 0, 0))),
               makeObject("wall", wall, Eigen::Isometry3d(Eigen::Translation3d(20.1, 0, 0)))});
  const ScannerParams ideal = ScannerParams().ideal();
  ScannerParams params = ideal;
  params.noise.mixed_pixels = true;
  const SimulatedFrame truth = Scanner(scene, ideal).scanFrame(Eigen::Isometry3d::Identity(), 1);
  const SimulatedFrame frame = Scanner(scene, params).scanFrame(Eigen::Isometry3d::Identity(), 1);
  int mixed = 0;
  for (int row = 0; row < params.height; ++row) {
    for (int col = 0; col < params.width; ++col) {
      const std::size_t i = frame.scan.index(row, col);
      bool at_edge = false;
      double near_m = truth.range_m[i], far_m = truth.range_m[i];
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r2 = row + dr, c2 = col + dc;
          if (r2 < 0 || r2 >= params.height || c2 < 0 || c2 >= params.width) continue;
          const std::size_t j = truth.scan.index(r2, c2);
          at_edge |= truth.label[j] != truth.label[i];
          near_m = std::min(near_m, truth.range_m[j]);
          far_m = std::max(far_m, truth.range_m[j]);
        }
      }
      if (frame.flags[i] & kPixelMixed) {
        ++mixed;
        EXPECT_TRUE(at_edge) << "mixed pixel " << row << "," << col << " is not at a depth edge";
        // The mixed range lies between the two surfaces, strictly inside (a floating point).
        EXPECT_GT(frame.range_m[i], near_m);
        EXPECT_LT(frame.range_m[i], far_m + 1.0);
      } else if (!at_edge) {
        EXPECT_EQ(frame.range_m[i], truth.range_m[i]) << "pixel " << row << "," << col;
      }
    }
  }
  // The outline of a 3 x 2 m box at 8 m spans ~2 * (94 + 63) pixels; most are mixed.
  EXPECT_GT(mixed, 150);
  EXPECT_LT(mixed, 2 * 2 * (94 + 63));
}

TEST(Scanner, DropoutsOnDarkAndGrazingSurfacesAndNearObjectsBlock) {
  scenes::Box wall;
  wall.half_size_m = {0.1, 30, 30};
  ScannerParams params = ScannerParams().ideal();
  params.noise.dropouts = true;
  const auto returns = [&](const Scene& scene) {
    const SimulatedFrame f = Scanner(scene, params).scanFrame(Eigen::Isometry3d::Identity(), 5);
    int n = 0, dropped = 0;
    for (std::uint8_t flag : f.flags) {
      n += (flag & kPixelReturn) != 0;
      dropped += (flag & kPixelDropout) != 0;
    }
    return std::make_pair(n, dropped);
  };
  // A white wall at 10 m (signal ~1): no dropouts.
  const auto bright = returns(
      sceneOf({makeObject("w", wall, Eigen::Isometry3d(Eigen::Translation3d(10.1, 0, 0)), 1.0)}));
  EXPECT_EQ(bright.first, params.width * params.height);
  // A black wall (albedo 0.02) at 35 m: signal <= 0.0016 < dropout_signal_50: almost all lost.
  const auto dark = returns(
      sceneOf({makeObject("w", wall, Eigen::Isometry3d(Eigen::Translation3d(35.1, 0, 0)), 0.02)}));
  // (The corners are beyond the 40 m window: no hit at all there.)
  EXPECT_GT(dark.second, 0.9 * (dark.first + dark.second));
  // A floor seen at grazing incidence beyond 85 degrees: always lost.
  scenes::PlanePatch floor;
  floor.half_size_m = {40, 40};
  params.min_range_m = 0.0;
  const SimulatedFrame f =
      Scanner(sceneOf({makeObject("floor", floor, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -1)),
                                  1.0)}),
              params)
          .scanFrame(Eigen::Isometry3d::Identity(), 5);
  for (std::size_t i = 0; i < f.flags.size(); ++i) {
    if (!(f.flags[i] & kPixelReturn)) continue;
    const Vector3d d = f.scan.p_FP[i].cast<double>().normalized();
    EXPECT_GT(std::abs(d.z()), std::cos(params.noise.max_incidence_rad) - 1e-6);
  }
  // An object 1 m away (inside the 2 m minimum range) blocks the beam: no return behind it.
  params = ScannerParams().ideal();
  scenes::Sphere near;
  near.radius_m = 0.3;
  const SimulatedFrame blocked =
      Scanner(sceneOf({makeObject("near", near, Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0))),
                       makeObject("w", wall, Eigen::Isometry3d(Eigen::Translation3d(10.1, 0, 0)))}),
              params)
          .scanFrame(Eigen::Isometry3d::Identity(), 5);
  const std::size_t centre = blocked.scan.index(params.height / 2, params.width / 2);
  EXPECT_TRUE(blocked.flags[centre] & kPixelTooNear);
  EXPECT_FALSE(blocked.flags[centre] & kPixelReturn);
  EXPECT_EQ(blocked.label[centre], 0);
}

TEST(Scanner, ReflectanceFollowsAlbedoCosineAndInverseSquare) {
  scenes::Box wall;
  wall.half_size_m = {0.1, 30, 30};
  const ScannerParams params = ScannerParams().ideal();
  const SimulatedFrame f =
      Scanner(sceneOf({makeObject("w", wall, Eigen::Isometry3d(Eigen::Translation3d(20.1, 0, 0)),
                                  0.8)}),
              params)
          .scanFrame(Eigen::Isometry3d::Identity(), 5);
  for (const auto& [row, col] : {std::pair{0, 0}, std::pair{128, 128}, std::pair{40, 200}}) {
    const std::size_t i = f.scan.index(row, col);
    const double cos_incidence = pixelDirection_S(params, row, col).x();
    const double range_m = 20.0 / cos_incidence;
    const double expected = 0.8 * cos_incidence * std::pow(10.0 / range_m, 2);
    EXPECT_NEAR(f.scan.intensity[i], expected, 1e-6) << row << "," << col;  // float32 storage
  }
}

TEST(Scanner, SaveFrameWritesPcdAndPictures) {
  const Scene scene = clutteredScene();
  const ScannerParams params;
  const SimulatedFrame frame = Scanner(scene, params).scanFrame(Eigen::Isometry3d::Identity(), 8);
  const std::filesystem::path dir = artisan::test_files::scratchDir("sensorsim", "save");
  const FrameFiles files = saveFrame(dir, "frame-000", frame, params);
  const OrganizedScan back = readPcd(files.pcd);
  EXPECT_EQ(
      std::memcmp(back.p_FP.data(), frame.scan.p_FP.data(), back.size() * sizeof(Eigen::Vector3f)),
      0);
  EXPECT_TRUE(back.X_FS.isApprox(frame.scan.X_FS, 1e-12));
  const Pgm16 labels = readPgm(files.label_pgm);
  for (std::size_t i = 0; i < frame.label.size(); ++i) {
    ASSERT_EQ(labels.values[i], frame.label[i] + 1);
  }
  const Pgm16 surfaces = readPgm(files.surface_pgm);
  for (std::size_t i = 0; i < frame.surface_label.size(); ++i) {
    ASSERT_EQ(surfaces.values[i], frame.surface_label[i] + 1);
  }
  EXPECT_TRUE(std::filesystem::exists(files.range_png));
  EXPECT_TRUE(std::filesystem::exists(files.reflectance_png));
  EXPECT_TRUE(std::filesystem::exists(files.label_png));
  std::filesystem::remove_all(dir);
}

// Surface labels: a box seen at an angle shows faces that are regions of their own (Hoover's
// ground truth is surfaces), each pixel on the face its point lies on; the object label stays
// the box.
TEST(Scanner, SurfaceLabelsSplitABoxIntoItsFaces) {
  Scene scene;
  Object box;
  box.name = "box";
  box.shape = scenes::Box{Eigen::Vector3d(0.5, 0.5, 0.5)};
  // Turned 40 deg about z, 5 m ahead and below: the scanner sees its -x and +y faces (normals
  // (-0.76, -0.64, 0) and (-0.64, 0.76, 0) in the world), and its top from above.
  box.X_WO =
      Eigen::Translation3d(5.0, 0.0, -1.5) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  scene.objects.push_back(box);
  const ScannerParams params = ScannerParams().ideal();
  const SimulatedFrame frame = Scanner(scene, params).scanFrame(Eigen::Isometry3d::Identity(), 1);
  std::map<int, int> faces;
  for (std::size_t i = 0; i < frame.label.size(); ++i) {
    if (frame.label[i] < 0) {
      EXPECT_EQ(frame.surface_label[i], -1);
      continue;
    }
    ASSERT_EQ(frame.label[i], 0);
    const int face = frame.surface_label[i];
    ASSERT_GE(face, 0);
    ASSERT_LT(face, scenes::kMaxSurfacesPerShape);
    ++faces[face];
    // The face is the one the pixel's point lies on, in the box's frame.
    const Eigen::Vector3d p_O = box.X_WO.inverse() * frame.scan.p_FP[i].cast<double>();
    const int axis = face / 2;
    EXPECT_NEAR(std::abs(p_O[axis]), 0.5, 1e-3) << "pixel " << i << " face " << face;
    EXPECT_EQ(p_O[axis] < 0, face % 2 == 1) << "pixel " << i;
  }
  for (const auto& [face, count] : faces) std::printf("face %d: %d pixels\n", face, count);
  ASSERT_EQ(faces.size(), 3u) << "the -x, +y and +z faces";
  EXPECT_GT(faces[1], 100);  // -x
  EXPECT_GT(faces[2], 100);  // +y
  EXPECT_GT(faces[4], 100);  // +z
}

TEST(Scanner, InvalidParamsAreRejected) {
  ScannerParams params;
  params.min_range_m = 50;
  EXPECT_THROW(Scanner(sceneOf({}), params), Error);
  params = ScannerParams();
  params.noise.range_sigma_m = -1;
  EXPECT_THROW(params.validate(), Error);
}

}  // namespace
}  // namespace artisan::sensorsim
