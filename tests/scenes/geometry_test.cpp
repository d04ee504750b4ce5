/// Exact ray intersection, signed distance and bounds of every scene primitive against
/// closed-form answers.
#include "artisan/scenes/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "artisan/common/error.h"

namespace artisan::scenes {
namespace {

constexpr double kTol = 1e-9;  // exact ray casting and exact distances, metres
/// A ray exactly tangent to a curved surface has a double root: rounding of ~1e-16 in the
/// polynomial moves the root by ~sqrt(1e-16) along the ray, while the point stays on the surface.
constexpr double kTangentTol = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2 = std::sqrt(2.0);
const double kPi = std::numbers::pi;

Ray makeRay(Eigen::Vector3d origin, Eigen::Vector3d direction) {
  return Ray{origin, direction.normalized()};
}

struct RayCase {
  std::string description;
  Shape shape;
  Ray ray;
  double t_min = 0.0;
  double t_max = kInf;
  bool expect_hit = true;
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double t_tol = kTol;
};

const PlanePatch kPatch{{1.0, 0.5}};
const Box kBox{{1.0, 2.0, 3.0}};
const Cylinder kCapped{0.5, 2.0, true};
const Cylinder kTube{0.5, 2.0, false};
const Sphere kSphere{1.0};
const Cone kFrustum{1.0, 0.5, 2.0};  // r(z) = 0.75 - 0.25 z on z in [-1, 1]
const Cone kPointed{1.0, 0.0, 2.0};
const TorusSegment kElbow{1.0, 0.25, std::numbers::pi / 2.0};

TriangleMesh unitSquareMesh() {
  TriangleMesh mesh;
  mesh.path = "unit-square";
  mesh.vertices_O = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

std::vector<RayCase> rayCases() {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  const double c45 = std::cos(kPi / 4.0), s45 = std::sin(kPi / 4.0);
  const Eigen::Vector3d frustum_side_n = Eigen::Vector3d(1.0, 0.0, 0.25).normalized();
  const double tube_dir_norm = std::sqrt(1.09);
  return {
      // PlanePatch, half sizes (1, 0.5).
      {"patch: straight down onto the face", kPatch, makeRay({0.3, 0.2, 2}, -Z), 0, kInf, true, 2.0,
       Z},
      {"patch: from below, back face also hit", kPatch, makeRay({0, 0, -1}, Z), 0, kInf, true, 1.0,
       -Z},
      {"patch: outside the rectangle in x", kPatch, makeRay({1.5, 0, 1}, -Z), 0, kInf, false},
      {"patch: on the corner (inclusive edges)", kPatch, makeRay({1, 0.5, 1}, -Z), 0, kInf, true,
       1.0, Z},
      {"patch: oblique 3-4-5 ray", kPatch, makeRay({0, 0, 1}, {0.6, 0, -0.8}), 0, kInf, true, 1.25,
       Z},
      {"patch: ray in the plane enters at the edge", kPatch, makeRay({-3, 0, 0}, X), 0, kInf, true,
       2.0, Z},
      {"patch: parallel above misses", kPatch, makeRay({0, 0, 1}, X), 0, kInf, false},
      {"patch: clipped by t_max", kPatch, makeRay({0.3, 0.2, 2}, -Z), 0, 1.5, false},
      // Box, half sizes (1, 2, 3).
      {"box: head on, -x face", kBox, makeRay({-5, 0, 0}, X), 0, kInf, true, 4.0, -X},
      {"box: from the centre, exit face, normal faces the ray", kBox, makeRay({0, 0, 0}, X), 0,
       kInf, true, 1.0, -X},
      {"box: t_min past the entry gives the exit", kBox, makeRay({-5, 0, 0}, X), 4.5, kInf, true,
       6.0, -X},
      {"box: grazing along the +y face", kBox, makeRay({-5, 2, 0}, X), 0, kInf, true, 4.0, -X},
      {"box: just off the +y face misses", kBox, makeRay({-5, 2.000001, 0}, X), 0, kInf, false},
      {"box: diagonal ray enters through -x", kBox, makeRay({-5, -5, 0}, {1, 1, 0}), 0, kInf, true,
       4.0 * kSqrt2, -X},
      {"box: t_max before the entry", kBox, makeRay({-5, 0, 0}, X), 0, 3.9, false},
      // Capped cylinder r = 0.5, length 2.
      {"cylinder: side head on", kCapped, makeRay({-3, 0, 0}, X), 0, kInf, true, 2.5, -X},
      {"cylinder: top cap", kCapped, makeRay({0.2, 0.1, 5}, -Z), 0, kInf, true, 4.0, Z},
      {"cylinder: bottom cap from below", kCapped, makeRay({0, 0.4, -5}, Z), 0, kInf, true, 4.0,
       -Z},
      {"cylinder: from inside", kCapped, makeRay({0, 0, 0}, X), 0, kInf, true, 0.5, -X},
      {"cylinder: tangent to the side", kCapped, makeRay({-3, 0.5, 0}, X), 0, kInf, true, 3.0, Y,
       kTangentTol},
      {"cylinder: passes above the top", kCapped, makeRay({-3, 0, 1.5}, X), 0, kInf, false},
      {"cylinder: oblique ray through the top cap", kCapped, makeRay({0, 0, 1.5}, {0.3, 0, -1}), 0,
       kInf, true, 0.5 * tube_dir_norm, Z},
      {"cylinder: t_min past the entry gives the far side", kCapped, makeRay({-3, 0, 0}, X), 2.6,
       kInf, true, 3.5, -X},
      // Open tube r = 0.5, length 2.
      {"tube: side from outside", kTube, makeRay({-3, 0, 0}, X), 0, kInf, true, 2.5, -X},
      {"tube: through the open end to the inner wall", kTube, makeRay({0, 0, 1.5}, {0.3, 0, -1}), 0,
       kInf, true, (5.0 / 3.0) * tube_dir_norm, -X},
      {"tube: along the axis hits nothing", kTube, makeRay({0, 0, 5}, -Z), 0, kInf, false},
      {"tube: from the axis to the wall", kTube, makeRay({0, 0, 0}, X), 0, kInf, true, 0.5, -X},
      // Sphere r = 1.
      {"sphere: head on", kSphere, makeRay({-5, 0, 0}, X), 0, kInf, true, 4.0, -X},
      {"sphere: from the centre", kSphere, makeRay({0, 0, 0}, X), 0, kInf, true, 1.0, -X},
      {"sphere: tangent", kSphere, makeRay({-5, 1, 0}, X), 0, kInf, true, 5.0, Y, kTangentTol},
      {"sphere: just misses", kSphere, makeRay({-5, 1.000001, 0}, X), 0, kInf, false},
      {"sphere: t_min inside gives the exit", kSphere, makeRay({-5, 0, 0}, X), 4.5, kInf, true, 6.0,
       -X},
      {"sphere: t_max short of it", kSphere, makeRay({-5, 0, 0}, X), 0, 3.9, false},
      {"sphere: 3-4-5 oblique", kSphere, makeRay({-0.6, -5, 0}, Y), 0, kInf, true, 4.2,
       Eigen::Vector3d(-0.6, -0.8, 0)},
      // Cone frustum r_bottom = 1, r_top = 0.5, length 2.
      {"cone: side at mid height", kFrustum, makeRay({-3, 0, 0}, X), 0, kInf, true, 2.25,
       Eigen::Vector3d(-1.0, 0.0, 0.25).normalized()},
      {"cone: top cap", kFrustum, makeRay({0.4, 0, 5}, -Z), 0, kInf, true, 4.0, Z},
      {"cone: bottom cap", kFrustum, makeRay({0.9, 0, -5}, Z), 0, kInf, true, 4.0, -Z},
      {"cone: down past the top cap onto the slanted side", kFrustum, makeRay({0.6, 0, 5}, -Z), 0,
       kInf, true, 4.4, frustum_side_n},
      {"cone: from inside", kFrustum, makeRay({0, 0, 0}, X), 0, kInf, true, 0.75, -frustum_side_n},
      {"cone: misses beside the base", kFrustum, makeRay({-3, 0, -1.01}, X), 0, kInf, false},
      {"cone: pointed cone hit at the apex", kPointed, makeRay({0, 0, 5}, -Z), 0, kInf, true, 4.0,
       Z},
      // Torus segment R = 1, r = 0.25, sweep 90 deg (first quadrant).
      {"elbow: down onto the crown at 45 deg", kElbow, makeRay({c45, s45, 5}, -Z), 0, kInf, true,
       4.75, Z},
      {"elbow: down onto the crown at the start angle (inclusive)", kElbow, makeRay({1, 0, 5}, -Z),
       0, kInf, true, 4.75, Z},
      {"elbow: outside the sweep misses", kElbow, makeRay({std::cos(-0.1), std::sin(-0.1), 5}, -Z),
       0, kInf, false},
      {"elbow: in-plane ray hits the outer wall", kElbow, makeRay({1, 5, 0}, -Y), 0, kInf, true,
       4.25, Eigen::Vector3d(0.8, 0.6, 0)},
      {"elbow: in through the open end, out through the wall", kElbow, makeRay({1, -5, 0}, Y), 0,
       kInf, true, 5.75, Eigen::Vector3d(-0.8, -0.6, 0)},
      {"elbow: from inside the tube", kElbow, makeRay({c45, s45, 0}, Z), 0, kInf, true, 0.25, -Z},
      {"elbow: tangent to the outer equator", kElbow, makeRay({1.25 * c45, 1.25 * s45, 5}, -Z), 0,
       kInf, true, 5.0, Eigen::Vector3d(c45, s45, 0), kTangentTol},
      {"elbow: t_max short of it", kElbow, makeRay({c45, s45, 5}, -Z), 0, 4.7, false},
      {"elbow: t_min past the crown gives the underside", kElbow, makeRay({c45, s45, 5}, -Z), 4.8,
       kInf, true, 5.25, Z},
      {"elbow: through the hole misses", kElbow, makeRay({0, 0, 5}, -Z), 0, kInf, false},
      {"elbow: from 30 m along the bisector, hits the outer wall", kElbow,
       makeRay({30 * c45, 30 * s45, 0}, {-c45, -s45, 0}), 0, kInf, true, 30 - 1.25,
       Eigen::Vector3d(c45, s45, 0)},
      // Triangle mesh: the unit square in z = 0 as two triangles.
      {"mesh: down onto a triangle", unitSquareMesh(), makeRay({0.25, 0.75, 2}, -Z), 0, kInf, true,
       2.0, Z},
      {"mesh: on the shared diagonal edge", unitSquareMesh(), makeRay({0.5, 0.5, 1}, -Z), 0, kInf,
       true, 1.0, Z},
      {"mesh: from below", unitSquareMesh(), makeRay({0.5, 0.2, -3}, Z), 0, kInf, true, 3.0, -Z},
      {"mesh: outside misses", unitSquareMesh(), makeRay({1.1, 0.5, 1}, -Z), 0, kInf, false},
  };
}

TEST(IntersectShape, ClosedFormCases) {
  for (const RayCase& c : rayCases()) {
    SCOPED_TRACE(c.description);
    const std::optional<ShapeHit> hit = intersectShape(c.shape, c.ray, c.t_min, c.t_max);
    ASSERT_EQ(hit.has_value(), c.expect_hit);
    if (!hit) continue;
    EXPECT_NEAR(hit->t, c.t, c.t_tol);
    EXPECT_NEAR((hit->normal - c.normal).norm(), 0.0, c.t_tol);
    EXPECT_NEAR(hit->normal.norm(), 1.0, kTol);
    EXPECT_LE(hit->normal.dot(c.ray.direction), 0.0) << "normal must face the ray";
    // The hit point lies on the surface.
    const Eigen::Vector3d p = c.ray.origin + hit->t * c.ray.direction;
    EXPECT_NEAR(signedDistance(c.shape, p), 0.0, kTol);
  }
}

TEST(IntersectShape, RejectsNonUnitDirection) {
  EXPECT_THROW(intersectShape(kSphere, Ray{{-5, 0, 0}, {2, 0, 0}}, 0, kInf), artisan::Error);
}

/// Random rays at every primitive: hits lie on the surface to 1e-9 m, and for solids the
/// segment before the hit never crosses the surface (it is the first hit).
TEST(IntersectShape, RandomRaysHitTheSurfaceFirst) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<std::pair<std::string, Shape>> shapes{
      {"patch", kPatch},     {"box", kBox},       {"capped cylinder", kCapped},
      {"tube", kTube},       {"sphere", kSphere}, {"frustum", kFrustum},
      {"pointed", kPointed}, {"elbow", kElbow},   {"elbow 270 deg", TorusSegment{1.0, 0.3, 4.7}},
  };
  for (const auto& [name, shape] : shapes) {
    SCOPED_TRACE(name);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d target(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
      const Eigen::Vector3d from = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 8.0;
      const Ray ray = makeRay(from, target - from);
      const auto hit = intersectShape(shape, ray, 0.0, kInf);
      if (!hit) continue;
      ++hits;
      const Eigen::Vector3d p = ray.origin + hit->t * ray.direction;
      ASSERT_NEAR(signedDistance(shape, p), 0.0, kTol) << "ray " << i;
      const bool solid = name != "patch" && name != "tube" && name.rfind("elbow", 0) != 0;
      if (solid) {
        for (int k = 0; k < 50; ++k) {
          const double t = hit->t * (k / 50.0);
          ASSERT_GT(signedDistance(shape, ray.origin + t * ray.direction), 0.0)
              << "ray " << i << " crosses the surface before its hit";
        }
      }
    }
    EXPECT_GT(hits, 100);
  }
}

/// The torus quartic against an independent root search: march along the ray in 1 mm steps and
/// find the first step across which "inside the tube" flips with both samples within the sweep
/// (a flip across an open end face is not a surface crossing).
TEST(IntersectShape, TorusAgreesWithMarchingOnTheTube) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const TorusSegment elbow{0.6, 0.1, 2.0};
  auto inSweep = [&](const Eigen::Vector3d& p) {
    const double phi = std::atan2(p.y(), p.x());
    return (phi < 0 ? phi + 2 * kPi : phi) <= elbow.sweep_rad;
  };
  auto inTube = [&](const Eigen::Vector3d& p) {
    return std::hypot(std::hypot(p.x(), p.y()) - 0.6, p.z()) < 0.1;
  };
  constexpr double kStep = 1e-3;
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d target(0.8 * u(rng), 0.8 * u(rng), 0.12 * u(rng));
    const Eigen::Vector3d from = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng)).normalized() * 5;
    const Ray ray = makeRay(from, target - from);
    const auto hit = intersectShape(elbow, ray, 0.0, kInf);
    std::optional<double> crossing_start;
    for (double t = 0.0; t < 10.0; t += kStep) {
      const Eigen::Vector3d a = ray.origin + t * ray.direction;
      const Eigen::Vector3d b = ray.origin + (t + kStep) * ray.direction;
      if (inSweep(a) && inSweep(b) && inTube(a) != inTube(b)) {
        crossing_start = t;
        break;
      }
    }
    if (!crossing_start) continue;  // grazing chords shorter than a step are not compared
    ++compared;
    ASSERT_TRUE(hit.has_value()) << "ray " << i;
    EXPECT_GE(hit->t, *crossing_start - 1e-12) << "ray " << i;
    EXPECT_LE(hit->t, *crossing_start + kStep + 1e-12) << "ray " << i;
  }
  EXPECT_GT(compared, 50);
}

struct DistanceCase {
  std::string description;
  Shape shape;
  Eigen::Vector3d p_O;
  double distance_m;
};

// Surfaces for ground-truth surface labels: a box's six faces, a capped cylinder's side and
// two caps (an open tube and a sphere are one surface), each found from a point on it.
TEST(SurfaceIndex, BoxFacesAndCylinderCaps) {
  const Shape box = Box{Eigen::Vector3d(1.0, 0.5, 0.25)};
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(1.0, 0.1, -0.2)), 0);
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(-1.0, 0.4, 0.2)), 1);
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(0.9, 0.5, 0.0)), 2);
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(-0.9, -0.5, 0.1)), 3);
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(0.0, 0.45, 0.25)), 4);
  EXPECT_EQ(surfaceIndex(box, Eigen::Vector3d(0.3, 0.0, -0.25)), 5);
  const Shape cylinder = Cylinder{0.1, 2.0, true};
  EXPECT_EQ(surfaceIndex(cylinder, Eigen::Vector3d(0.1, 0.0, 0.999)), 0);
  EXPECT_EQ(surfaceIndex(cylinder, Eigen::Vector3d(0.05, 0.02, 1.0)), 1);
  EXPECT_EQ(surfaceIndex(cylinder, Eigen::Vector3d(0.0, -0.09, -1.0)), 2);
  EXPECT_EQ(surfaceIndex(Cylinder{0.1, 2.0, false}, Eigen::Vector3d(0.0, -0.1, -1.0)), 0);
  EXPECT_EQ(surfaceIndex(Cone{0.2, 0.1, 0.5}, Eigen::Vector3d(0.0, 0.05, 0.25)), 1);
  EXPECT_EQ(surfaceIndex(Sphere{0.3}, Eigen::Vector3d(0.0, 0.0, 0.3)), 0);
  // Every hit of random rays on a box lies on the face its index names.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d origin(3 * u(rng), 3 * u(rng), 3 * u(rng));
    const Ray ray{
        origin, (Eigen::Vector3d(0.5 * u(rng), 0.3 * u(rng), 0.1 * u(rng)) - origin).normalized()};
    const auto hit = intersectShape(box, ray, 0.0, 100.0);
    if (!hit) continue;
    ++hits;
    const Eigen::Vector3d p = ray.origin + hit->t * ray.direction;
    const int face = surfaceIndex(box, p);
    const Eigen::Vector3d half(1.0, 0.5, 0.25);
    EXPECT_NEAR(std::abs(p[face / 2]), half[face / 2], 1e-9) << "ray " << k;
    EXPECT_EQ(p[face / 2] < 0, face % 2 == 1) << "ray " << k;
  }
  EXPECT_GT(hits, 400);
}

TEST(SignedDistance, ClosedFormCases) {
  const double c45 = std::cos(kPi / 4.0), s45 = std::sin(kPi / 4.0);
  const double slant = std::sqrt(1.0625);  // |(1, 0.25)|: the frustum's side normal
  const std::vector<DistanceCase> cases{
      {"patch: above the centre", kPatch, {0, 0, 2}, 2.0},
      {"patch: below the centre (unsigned)", kPatch, {0, 0, -1}, 1.0},
      {"patch: beside the edge in plane", kPatch, {2, 0, 0}, 1.0},
      {"patch: off the corner", kPatch, {2, 1.5, 1}, std::sqrt(3.0)},
      {"box: outside a face", kBox, {3, 0, 0}, 2.0},
      {"box: outside an edge", kBox, {2, 3, 0}, kSqrt2},
      {"box: outside a corner", kBox, {2, 3, 4}, std::sqrt(3.0)},
      {"box: centre is inside by the smallest half size", kBox, {0, 0, 0}, -1.0},
      {"box: inside near the +x face", kBox, {0.5, 0, 0}, -0.5},
      {"capped cylinder: outside the side", kCapped, {2, 0, 0}, 1.5},
      {"capped cylinder: above the cap", kCapped, {0, 0, 3}, 2.0},
      {"capped cylinder: off the rim", kCapped, {1.5, 0, 2}, kSqrt2},
      {"capped cylinder: centre", kCapped, {0, 0, 0}, -0.5},
      {"capped cylinder: inside near the cap", kCapped, {0, 0, 0.9}, -0.1},
      {"tube: on the axis (unsigned)", kTube, {0, 0, 0}, 0.5},
      {"tube: inside near the wall", kTube, {0.4, 0, 0}, 0.1},
      {"tube: beyond the open end, on the axis", kTube, {0, 0, 3}, std::sqrt(0.25 + 4.0)},
      {"tube: outside the wall", kTube, {1, 0, 0}, 0.5},
      {"sphere: outside", kSphere, {3, 0, 0}, 2.0},
      {"sphere: centre", kSphere, {0, 0, 0}, -1.0},
      {"sphere: inside", kSphere, {0, 0.25, 0}, -0.75},
      {"cone: centre is inside, nearest the slanted side", kFrustum, {0, 0, 0}, -0.75 / slant},
      {"cone: above the top cap", kFrustum, {0.2, 0, 3}, 2.0},
      {"cone: beside the side", kFrustum, {2, 0, 0}, 1.25 / slant},
      {"cone: off the bottom rim", kFrustum, {2, 0, -2}, kSqrt2},
      {"cone: below the bottom cap", kFrustum, {0.5, 0.3, -1.5}, 0.5},
      {"cone: pointed, above the apex", kPointed, {0, 0, 2}, 1.0},
      {"elbow: on the centre line", kElbow, {c45, s45, 0}, -0.25},
      {"elbow: outside the outer wall", kElbow, {2 * c45, 2 * s45, 0}, 0.75},
      {"elbow: at the torus centre", kElbow, {0, 0, 0}, 0.75},
      {"elbow: above the centre line", kElbow, {c45, s45, 1}, 0.75},
      {"elbow: beyond the start, nearest the start of the centre line", kElbow, {1, -1, 0}, 0.75},
      {"mesh: above a triangle", unitSquareMesh(), {0.25, 0.25, 2}, 2.0},
      {"mesh: beside an edge", unitSquareMesh(), {2, 0.5, 0}, 1.0},
      {"mesh: off a corner", unitSquareMesh(), {-1, -1, 0}, kSqrt2},
  };
  for (const DistanceCase& c : cases) {
    SCOPED_TRACE(c.description);
    EXPECT_NEAR(signedDistance(c.shape, c.p_O), c.distance_m, kTol);
  }
}

TEST(Bounds, LocalBoundsAreTight) {
  struct Case {
    std::string description;
    Shape shape;
    Eigen::Vector3d min, max;
  };
  const std::vector<Case> cases{
      {"patch", kPatch, {-1, -0.5, 0}, {1, 0.5, 0}},
      {"box", kBox, {-1, -2, -3}, {1, 2, 3}},
      {"cylinder", kCapped, {-0.5, -0.5, -1}, {0.5, 0.5, 1}},
      {"sphere", kSphere, {-1, -1, -1}, {1, 1, 1}},
      {"cone", kFrustum, {-1, -1, -1}, {1, 1, 1}},
      {"elbow 90 deg", kElbow, {0, 0, -0.25}, {1.25, 1.25, 0.25}},
      {"elbow 180 deg", TorusSegment{1.0, 0.25, kPi}, {-1.25, 0, -0.25}, {1.25, 1.25, 0.25}},
      {"mesh", unitSquareMesh(), {0, 0, 0}, {1, 1, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const Eigen::AlignedBox3d box = localBounds(c.shape);
    EXPECT_NEAR((box.min() - c.min).norm(), 0.0, kTol);
    EXPECT_NEAR((box.max() - c.max).norm(), 0.0, kTol);
  }
}

TEST(Bounds, WorldBoundsOfARotatedBox) {
  Object object;
  object.shape = Box{{1.0, 2.0, 3.0}};
  object.X_WO =
      Eigen::Translation3d(10, 0, 0) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ());
  const Eigen::AlignedBox3d box = worldBounds(object);
  EXPECT_NEAR((box.min() - Eigen::Vector3d(8, -1, -3)).norm(), 0.0, kTol);
  EXPECT_NEAR((box.max() - Eigen::Vector3d(12, 1, 3)).norm(), 0.0, kTol);
}

Scene twoObjectScene() {
  Scene scene;
  Object pipe;
  pipe.name = "pipe";
  pipe.role = Role::kPipe;
  pipe.shape = Cylinder{0.5, 4.0, true};
  // Axis along world x, centred at (5, 0, 1).
  pipe.X_WO = Eigen::Translation3d(5, 0, 1) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY());
  Object wall;
  wall.name = "wall";
  wall.role = Role::kStructure;
  wall.shape = PlanePatch{{10, 10}};
  // The patch's normal along world -y, at y = 3.
  wall.X_WO = Eigen::Translation3d(5, 3, 0) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  scene.objects = {pipe, wall};
  return scene;
}

TEST(IntersectScene, RotatedPosesAndOcclusion) {
  const Scene scene = twoObjectScene();
  struct Case {
    std::string description;
    Ray ray_W;
    double t_max;
    int object_index;
    double t;
    Eigen::Vector3d normal_W;
  };
  const std::vector<Case> cases{
      {"the pipe's side occludes the wall",
       makeRay({5, -5, 1}, {0, 1, 0}),
       kInf,
       0,
       4.5,
       {0, -1, 0}},
      {"the pipe's end cap along its axis",
       makeRay({10, 0, 1}, {-1, 0, 0}),
       kInf,
       0,
       3.0,
       {1, 0, 0}},
      {"beside the pipe, the wall", makeRay({5, -5, 3}, {0, 1, 0}), kInf, 1, 8.0, {0, -1, 0}},
      {"clipped before the pipe", makeRay({5, -5, 1}, {0, 1, 0}), 4.0, -1, 0, {0, 0, 0}},
      {"nothing behind the sensor", makeRay({5, -5, 1}, {0, -1, 0}), kInf, -1, 0, {0, 0, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const auto hit = intersectScene(scene, c.ray_W, 0.0, c.t_max);
    ASSERT_EQ(hit.has_value(), c.object_index >= 0);
    if (!hit) continue;
    EXPECT_EQ(hit->object_index, c.object_index);
    EXPECT_NEAR(hit->t, c.t, kTol);
    EXPECT_NEAR((hit->normal_W - c.normal_W).norm(), 0.0, kTol);
    EXPECT_NEAR((hit->p_W - (c.ray_W.origin + c.t * c.ray_W.direction)).norm(), 0.0, kTol);
  }
}

TEST(SceneSignedDistance, NearestObjectAndSign) {
  const Scene scene = twoObjectScene();
  const SceneDistance inside = signedDistance(scene, Eigen::Vector3d(5, 0, 1));
  EXPECT_EQ(inside.object_index, 0);
  EXPECT_NEAR(inside.distance_m, -0.5, kTol);
  const SceneDistance near_wall = signedDistance(scene, Eigen::Vector3d(5, 2.5, 1));
  EXPECT_EQ(near_wall.object_index, 1);
  EXPECT_NEAR(near_wall.distance_m, 0.5, kTol);
  const SceneDistance above_pipe = signedDistance(scene, Eigen::Vector3d(6, 0, 2));
  EXPECT_EQ(above_pipe.object_index, 0);
  EXPECT_NEAR(above_pipe.distance_m, 0.5, kTol);
  const SceneDistance empty = signedDistance(Scene{}, Eigen::Vector3d::Zero());
  EXPECT_EQ(empty.object_index, -1);
  EXPECT_TRUE(std::isinf(empty.distance_m));
}

}  // namespace
}  // namespace artisan::scenes
