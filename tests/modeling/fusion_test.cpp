// fuseViews on hand-made views: which cones, elbows and boxes of two views are one, and what the
// merged primitive covers (an elbow: refit on both views' points; a box: each face at its
// points), and a cylinder measured on a view that has no primitive for it (the synthetic
// testbed, tests/modeling/testbed.h). (Cylinders, planes and spheres from scanned views:
// tests/e2e/multiview_test, FuseViews.OneBallFromTwoPosesIsOneSphereRefitOnBoth.)
#include "artisan/modeling/fusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/range_image.h"
#include "testbed.h"

namespace artisan::modeling {
namespace {

constexpr double kPi = std::numbers::pi;

/// `n` placeholder supporting points (fuseViews only counts and carries them for these kinds).
std::vector<RayPoint> support(std::size_t n, const Eigen::Vector3d& p_FS) {
  return std::vector<RayPoint>(n, RayPoint{Eigen::Vector3d(5, 0, 1), p_FS, 0.01});
}

ViewModel view(const std::string& name, const Eigen::Vector3d& p_FS) {
  ViewModel v;
  v.name = name;
  v.X_FS.translation() = p_FS;
  v.sigma_m = 0.01;
  return v;
}

void add(ViewModel& v, const std::string& id, PrimitiveShape shape, std::size_t points) {
  Primitive p;
  p.id = id;
  p.shape = std::move(shape);
  p.point_count = points;
  v.primitives.push_back(p);
  v.support.push_back(support(points, v.X_FS.translation()));
}

/// A reducer along +x through (5, 0, 1): radius 0.08 m at t = 0, shrinking 2 cm per 30 cm.
ConePrimitive reducer(double t0, double t1) {
  ConePrimitive c;
  c.axis_point_F = Eigen::Vector3d(5, 0, 1);
  c.axis_direction_F = Eigen::Vector3d::UnitX();
  c.extent_min_m = t0;
  c.extent_max_m = t1;
  c.radius_min_end_m = 0.08 - t0 * 0.02 / 0.3;
  c.radius_max_end_m = 0.08 - t1 * 0.02 / 0.3;
  return c;
}

/// An elbow about (2, 3, 1) bending in the x-y plane (R 0.3 m, r 0.08 m), its arc from angle
/// `from` over `sweep` radians.
TorusSegmentPrimitive elbow(double from, double sweep) {
  TorusSegmentPrimitive t;
  t.X_FT.translation() = Eigen::Vector3d(2, 3, 1);
  t.X_FT.linear() = Eigen::AngleAxisd(from, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.major_radius_m = 0.3;
  t.minor_radius_m = 0.08;
  t.sweep_rad = sweep;
  return t;
}

/// Noise-free points of the truth elbow `truth` seen from `p_FS`, on the part of its arc from
/// angle `from` over `sweep` (about truth's axis): the front-facing surface samples its own ray
/// reaches first.
std::vector<RayPoint> elbowSurface(const TorusSegmentPrimitive& truth, double from, double sweep,
                                   const Eigen::Vector3d& p_FS) {
  std::vector<RayPoint> out;
  const double big_r = truth.major_radius_m, r = truth.minor_radius_m;
  for (int i = 0; i <= 40; ++i) {
    const double th = from + sweep * i / 40.0;
    for (int k = 0; k < 48; ++k) {
      const double ph = 2 * kPi * k / 48.0;
      const Eigen::Vector3d n_T(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th),
                                std::sin(ph));
      const Eigen::Vector3d q =
          truth.X_FT * (Eigen::Vector3d(big_r * std::cos(th), big_r * std::sin(th), 0.0) + r * n_T);
      if ((truth.X_FT.linear() * n_T).dot(p_FS - q) <= 0) continue;
      const double rho = (q - p_FS).norm();
      const TorusHit hit = torusHitRange(p_FS, (q - p_FS) / rho, truth);
      if (hit.hit && std::abs(hit.range_m - rho) < 1e-6) out.push_back({q, p_FS, 0.005});
    }
  }
  return out;
}

template <typename Shape>
std::vector<const FusedPrimitive*> ofKind(const FusionResult& r) {
  std::vector<const FusedPrimitive*> out;
  for (const FusedPrimitive& f : r.primitives) {
    if (std::holds_alternative<Shape>(f.primitive.shape)) out.push_back(&f);
  }
  return out;
}

TEST(FuseViews, OneReducerSeenTwiceIsOneConeCoveringBothExtents) {
  ViewModel a = view("a", Eigen::Vector3d(0, 0, 1));
  ViewModel b = view("b", Eigen::Vector3d(5, -5, 1));
  add(a, "cone-1", reducer(-0.3, 0.0), 100);
  add(b, "cone-1", reducer(-0.1, 0.25), 50);
  // A wider cone beside it (radius 0.2 m) is another object.
  ConePrimitive other = reducer(-0.3, 0.0);
  other.radius_min_end_m += 0.12;
  other.radius_max_end_m += 0.12;
  other.axis_point_F.y() += 0.5;
  add(b, "cone-2", other, 40);
  const FusionResult r = fuseViews({a, b});
  const auto cones = ofKind<ConePrimitive>(r);
  ASSERT_EQ(cones.size(), 2u);
  const FusedPrimitive& merged = cones[0]->members.size() == 2 ? *cones[0] : *cones[1];
  ASSERT_EQ(merged.members.size(), 2u);
  EXPECT_EQ(merged.primitive.point_count, 150u);
  EXPECT_EQ(merged.points.size(), 150u);
  const auto& c = std::get<ConePrimitive>(merged.primitive.shape);
  // The best-supported member (a) with its extent grown over b's, the radii on a's taper.
  EXPECT_NEAR(c.extent_min_m, -0.3, 1e-12);
  EXPECT_NEAR(c.extent_max_m, 0.25, 1e-12);
  EXPECT_NEAR(c.radius_min_end_m, 0.10, 1e-12);
  EXPECT_NEAR(c.radius_max_end_m, 0.08 - 0.25 * 0.02 / 0.3, 1e-12);
}

TEST(FuseViews, OneElbowSeenTwiceIsOneTorusRefitOnBothArcs) {
  // A 90 degree elbow; view a sees its first 1.0 rad, view b the rest, each from its side.
  const TorusSegmentPrimitive truth = elbow(0.0, kPi / 2);
  ViewModel a = view("a", Eigen::Vector3d(2.5, 0.0, 3.0));
  ViewModel b = view("b", Eigen::Vector3d(-1.0, 3.5, 3.0));
  TorusSegmentPrimitive seen_a = elbow(0.0, 1.0), seen_b = elbow(0.5, kPi / 2 - 0.5);
  // Each view's own fit a few millimetres off, as noise leaves it.
  seen_a.minor_radius_m += 0.004;
  seen_b.X_FT.translation().x() += 0.005;
  add(a, "tor-1", seen_a, 0);
  add(b, "tor-1", seen_b, 0);
  a.support[0] = elbowSurface(truth, 0.0, 1.0, a.X_FS.translation());
  b.support[0] = elbowSurface(truth, 0.5, kPi / 2 - 0.5, b.X_FS.translation());
  a.primitives[0].point_count = a.support[0].size();
  b.primitives[0].point_count = b.support[0].size();
  ASSERT_GT(a.support[0].size(), 100u);
  ASSERT_GT(b.support[0].size(), 60u);
  // The same centre and radii but bending in a perpendicular plane: another elbow.
  TorusSegmentPrimitive crossed = elbow(0.0, 1.0);
  crossed.X_FT.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  add(b, "tor-2", crossed, 30);
  const FusionResult r = fuseViews({a, b});
  for (const std::string& note : r.notes) std::printf("note: %s\n", note.c_str());
  const auto tori = ofKind<TorusSegmentPrimitive>(r);
  ASSERT_EQ(tori.size(), 2u);
  const FusedPrimitive& merged = tori[0]->members.size() == 2 ? *tori[0] : *tori[1];
  ASSERT_EQ(merged.members.size(), 2u);
  EXPECT_EQ(merged.primitive.point_count, a.support[0].size() + b.support[0].size());
  const auto& t = std::get<TorusSegmentPrimitive>(merged.primitive.shape);
  // Refit on both views' points (noise-free): the truth over the whole arc, within what the
  // fit's stopping tolerances leave (a's own fit was 4 mm off in the tube radius, b's 5 mm in
  // the centre).
  EXPECT_NEAR(t.minor_radius_m, 0.08, 0.0005);
  EXPECT_NEAR(t.major_radius_m, 0.3, 0.0005);
  EXPECT_LT((t.X_FT.translation() - truth.X_FT.translation()).norm(), 0.002);
  EXPECT_NEAR(t.sweep_rad, kPi / 2, 0.01);
  EXPECT_GT(std::abs(t.X_FT.linear().col(2).z()), std::cos(0.5 * kPi / 180));
  EXPECT_LT(merged.primitive.fit_rms_m, 0.002);
}

TEST(FuseViews, BadTorusAngleOrSphereFractionIsAClearError) {
  FusionParams p;
  p.max_torus_normal_angle_rad = 0.0;
  EXPECT_THROW(fuseViews({}, p), Error);
  p = FusionParams{};
  p.spheres.merge_fraction = 1.0;
  EXPECT_THROW(fuseViews({}, p), Error);
  p = FusionParams{};
  p.box_centre_fraction = 0.0;
  try {
    fuseViews({}, p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 < box_centre_fraction <= 1"), std::string::npos)
        << e.what();
  }
}

/// Points on the face of the box (centre c, axis-aligned, size s) whose outward normal is
/// `sign` along axis k: a grid of n x n with Gaussian noise along the normal.
std::vector<RayPoint> facePoints(const Eigen::Vector3d& c, const Eigen::Vector3d& s, int k,
                                 double sign, const Eigen::Vector3d& p_FS, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<RayPoint> out;
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  constexpr int n = 8;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Eigen::Vector3d q = c;
      q(k) += sign * 0.5 * s(k) + noise(rng);
      q(u) += ((i + 0.5) / n - 0.5) * s(u);
      q(v) += ((j + 0.5) / n - 0.5) * s(v);
      out.push_back({q, p_FS, 0.005});
    }
  }
  return out;
}

// A control box (0.6 x 0.4 x 0.8 m) seen from two poses: one sees its -x and -y faces, the
// other its +x and +y faces, each view's box off by a few centimetres in depth (the far face
// guessed from the other visible face's extent). Fused, the box takes each face from its own
// points: its size along x and y from two opposite faces. A box 1 m away stays its own.
TEST(FuseViews, OneBoxFromTwoPosesTakesEachFaceFromItsPoints) {
  std::mt19937 rng(5);
  const Eigen::Vector3d centre(5, 0, 0.4), size(0.6, 0.4, 0.8);
  const Eigen::Vector3d p_a(0, -3, 1), p_b(10, 3, 1);
  BoxPrimitive seen_a;
  seen_a.X_FB.translation() = centre + Eigen::Vector3d(0.02, 0.015, 0);
  seen_a.size_m = size + Eigen::Vector3d(0.04, 0.03, 0);
  BoxPrimitive seen_b;
  // b's frame: its axes are a's permuted and flipped (x_b = -y, y_b = x).
  seen_b.X_FB.linear() << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  seen_b.X_FB.translation() = centre + Eigen::Vector3d(-0.025, -0.01, 0.005);
  seen_b.size_m = Eigen::Vector3d(size.y() - 0.02, size.x() - 0.05, size.z() + 0.01);
  ViewModel a = view("a", p_a);
  ViewModel b = view("b", p_b);
  Primitive box_a;
  box_a.id = "box-1";
  box_a.shape = seen_a;
  a.primitives.push_back(box_a);
  a.support.emplace_back();
  for (int k : {0, 1}) {
    const auto f = facePoints(centre, size, k, -1.0, p_a, rng);
    a.support.back().insert(a.support.back().end(), f.begin(), f.end());
  }
  const auto top_a = facePoints(centre, size, 2, +1.0, p_a, rng);
  a.support.back().insert(a.support.back().end(), top_a.begin(), top_a.end());
  a.primitives.back().point_count = a.support.back().size();
  Primitive box_b;
  box_b.id = "box-1";
  box_b.shape = seen_b;
  b.primitives.push_back(box_b);
  b.support.emplace_back();
  for (int k : {0, 1}) {
    const auto f = facePoints(centre, size, k, +1.0, p_b, rng);
    b.support.back().insert(b.support.back().end(), f.begin(), f.end());
  }
  b.primitives.back().point_count = b.support.back().size() - 10;  // a is the better supported
  BoxPrimitive other = seen_a;
  other.X_FB.translation().y() += 1.0;
  add(b, "box-2", other, 30);
  const FusionResult r = fuseViews({a, b});
  const auto boxes = ofKind<BoxPrimitive>(r);
  ASSERT_EQ(boxes.size(), 2u);
  const FusedPrimitive& merged = boxes[0]->members.size() == 2 ? *boxes[0] : *boxes[1];
  ASSERT_EQ(merged.members.size(), 2u);
  const auto& fused = std::get<BoxPrimitive>(merged.primitive.shape);
  // kFaceTol: the median of 64 points at 5 mm noise is good to ~1 mm; 3 mm allows for it.
  constexpr double kFaceTol = 0.003;
  EXPECT_NEAR(fused.size_m.x(), size.x(), 2 * kFaceTol);
  EXPECT_NEAR(fused.size_m.y(), size.y(), 2 * kFaceTol);
  EXPECT_NEAR(fused.X_FB.translation().x(), centre.x(), kFaceTol);
  EXPECT_NEAR(fused.X_FB.translation().y(), centre.y(), kFaceTol);
  // z: only the top face seen; it is placed at its points, the size kept from a.
  EXPECT_NEAR(fused.size_m.z(), seen_a.size_m.z(), 1e-12);
  EXPECT_NEAR(fused.X_FB.translation().z() + 0.5 * fused.size_m.z(), centre.z() + 0.5 * size.z(),
              kFaceTol);
}

}  // namespace
}  // namespace artisan::modeling

namespace artisan::modeling {
namespace {

RangeImage averagedTestbedFrom(const Eigen::Isometry3d& X_FS, std::uint64_t seed) {
  testing::Testbed tb = testing::makeTestbed(0.06);
  tb.scanner.X_FS = X_FS;
  const auto frames = testing::scanFrames(tb.scene, tb.scanner, 16, seed);
  return averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
}

// A cylinder one view found is measured on the other view's pixels too, though that view has
// no primitive for it (its segmentation merged the pipe with a neighbour, or missed it): the
// synthetic testbed's pipe B, found 12 mm too wide from the front, its support those region
// pixels; the left view gives only its image.
TEST(FuseViews, ACylinderOneViewFoundIsMeasuredOnTheOtherViewsPixels) {
  const Eigen::Isometry3d X_front =
      testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  const Eigen::Isometry3d X_left =
      testing::lookAt(Eigen::Vector3d(0.8, -3.3, 0.3), Eigen::Vector3d(5.0, 0.0, 0.0));
  ViewModel front = view("front", X_front.translation());
  ViewModel left = view("left", X_left.translation());
  front.X_FS = X_front;
  left.X_FS = X_left;
  front.image = averagedTestbedFrom(X_front, 5);
  left.image = averagedTestbedFrom(X_left, 6);
  front.sigma_m = left.sigma_m = 0.015;
  CylinderPrimitive b;
  b.axis_direction_F = Eigen::Vector3d::UnitY();
  b.axis_point_F = Eigen::Vector3d(5.012, 0.0, 0.0);
  b.radius_m = testing::kRadiusB + 0.012;
  b.extent_min_m = -1.3;
  b.extent_max_m = 1.3;
  // Its support: the front pixels within 3 cm of the biased model's surface.
  Primitive p;
  p.id = "cyl-1";
  p.shape = b;
  std::vector<RayPoint> pts;
  for (std::size_t i = 0; i < front.image.size(); ++i) {
    if (!front.image.valid(i)) continue;
    const Eigen::Vector3d q = front.image.point_F(i) - b.axis_point_F;
    const double off = (q - q.dot(b.axis_direction_F) * b.axis_direction_F).norm();
    if (std::abs(off - b.radius_m) < 0.03 && std::abs(q.y()) < 1.3)
      pts.push_back({front.image.point_F(i), front.image.p_FS, 0.015});
  }
  ASSERT_GT(pts.size(), 300u);
  p.point_count = pts.size();
  front.primitives.push_back(p);
  front.support.push_back(pts);

  const FusionResult with = fuseViews({front, left});
  FusionParams members_only;
  members_only.cross_view_support.enabled = false;
  const FusionResult without = fuseViews({front, left}, members_only);
  const auto cylinderOf = [](const FusionResult& r) -> const FusedPrimitive* {
    for (const FusedPrimitive& f : r.primitives) {
      if (std::holds_alternative<CylinderPrimitive>(f.primitive.shape)) return &f;
    }
    return nullptr;
  };
  const FusedPrimitive* c_with = cylinderOf(with);
  const FusedPrimitive* c_without = cylinderOf(without);
  ASSERT_NE(c_with, nullptr);
  ASSERT_NE(c_without, nullptr);
  const double err_with =
      std::get<CylinderPrimitive>(c_with->primitive.shape).radius_m - testing::kRadiusB;
  const double err_without =
      std::get<CylinderPrimitive>(c_without->primitive.shape).radius_m - testing::kRadiusB;
  ASSERT_EQ(c_with->points_per_view.size(), 2u);
  std::printf(
      "pipe B: members' points %+.1f mm (sigma %.2f mm); every view's pixels %+.1f mm "
      "(sigma %.2f mm), %zu front + %zu left pixels\n",
      1e3 * err_without, 1e3 * c_without->primitive.sigma_radius_m, 1e3 * err_with,
      1e3 * c_with->primitive.sigma_radius_m, c_with->points_per_view[0],
      c_with->points_per_view[1]);
  EXPECT_GT(c_with->points_per_view[1], 300u);
  EXPECT_TRUE(c_without->points_per_view.empty());
  EXPECT_LT(std::abs(err_with), 0.002);
  EXPECT_LT(c_with->primitive.sigma_radius_m, c_without->primitive.sigma_radius_m);
  // A view without an image gives no pixels: the members' refit stands.
  ViewModel no_image = left;
  no_image.image = RangeImage{};
  const FusionResult members_only_views = fuseViews({front, no_image});
  const FusedPrimitive* c_no_image = cylinderOf(members_only_views);
  ASSERT_NE(c_no_image, nullptr);
  EXPECT_TRUE(c_no_image->points_per_view.empty());
}

}  // namespace
}  // namespace artisan::modeling
