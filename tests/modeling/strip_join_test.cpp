// Strip joins (modeling/region_split.h, joinStripsIntoCylinders): a 3" pipe seen from 10 m is
// four pixels across, and the planar stage cuts it lengthwise into strips, one of them one
// pixel thick (its one-sided normals undefined, so the quadric stage never joins it). The
// strips are built here by hand from the truth, as the planar stage leaves them on IODOX
// `west` (line-5-pipe-2: rows of 2, 1 and 2 pixels). Synthetic scans, fixed seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/region_split.h"
#include "synthetic_scan.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSigmaM = 0.02;  // per frame, the IODOX noise
constexpr int kFrames = 16;

testing::SphericalScanner scanner() {
  // The Perceptron's angular step (60 deg over 256 pixels) on a smaller image.
  testing::SphericalScanner s;
  s.width = 96;
  s.height = 96;
  s.fov_h_rad = s.fov_v_rad = 96 * (60.0 / 256.0) * kDeg;
  s.sigma_m = kSigmaM;
  s.X_FS = testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  return s;
}

struct Fixture {
  GridMesh mesh;
  RangeImage averaged;
  double sigma_m = 0.0;
  PlanarSegmentation planar;
  QuadricSegmentation quadrics;
  int n_parts = 0;  ///< regions 0..n_parts-1 are the object's parts, n_parts the background
};

/// Scans `scene`, labels each vertex for which `part` returns >= 0 with that region and every
/// other vertex with the background region; one planar region per quadric region.
Fixture labelled(const testing::Scene& scene,
                 const std::function<int(const Eigen::Vector3d&, int row)>& part, int n_parts,
                 unsigned seed) {
  const auto frames = testing::scanFrames(scene, scanner(), kFrames, seed);
  Fixture f;
  f.averaged =
      averageFrames(frames, resolveRoi({}, frames.front().width, frames.front().height), {});
  f.sigma_m = kSigmaM / std::sqrt(kFrames);
  f.mesh = buildMesh(smoothRange(f.averaged, f.sigma_m, {}), f.sigma_m, {});
  f.n_parts = n_parts;
  f.planar.labels.assign(f.mesh.size(), -1);
  f.planar.regions.resize(static_cast<std::size_t>(n_parts) + 1);
  for (std::size_t i = 0; i < f.mesh.size(); ++i) {
    if (!f.mesh.vertex(i)) continue;
    const int k = part(f.mesh.p_FP[i], static_cast<int>(i) / f.mesh.width);
    const int label = k >= 0 ? k : n_parts;
    f.planar.labels[i] = label;
    f.planar.regions[static_cast<std::size_t>(label)].moments.add(f.mesh.p_FP[i]);
    ++f.planar.regions[static_cast<std::size_t>(label)].count;
  }
  f.quadrics.labels = f.planar.labels;
  f.quadrics.region_of_planar.resize(f.planar.regions.size());
  for (std::size_t k = 0; k < f.planar.regions.size(); ++k) {
    PlanarRegion& r = f.planar.regions[k];
    r.plane = r.moments.fit();
    r.rms_m = r.moments.w > 0 ? std::sqrt(r.moments.fitError() / r.moments.w) : 0.0;
    QuadricRegion q;
    q.planar_regions = {static_cast<int>(k)};
    q.count = r.count;
    q.flat = isFlatPatchSet(f.mesh, f.planar, q.planar_regions, {});
    f.quadrics.regions.push_back(q);
    f.quadrics.region_of_planar[k] = static_cast<int>(k);
  }
  return f;
}

Extraction extract(const Fixture& f) {
  return extractPrimitives(f.mesh, f.quadrics, {}, &f.averaged, f.sigma_m);
}

const CylinderPrimitive* cylinderOf(const Extraction& e, int region) {
  for (const Primitive& p : e.primitives) {
    if (p.region == region) return std::get_if<CylinderPrimitive>(&p.shape);
  }
  return nullptr;
}

StripJoinParams on() {
  StripJoinParams p;
  p.enabled = true;  // off in the chain by default
  return p;
}

std::vector<StripJoin> join(Fixture& f, const Extraction& e, const StripJoinParams& params = on()) {
  return joinStripsIntoCylinders(f.mesh, f.planar, f.quadrics, e, f.averaged, f.sigma_m, {}, {},
                                 params);
}

// A 3" pipe (r 7.62 cm) along y at 10 m in front of a wall at 11 m.
constexpr double kPipeRadiusM = 0.0762;
testing::Scene pipeBeforeAWall() {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(11.0, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4.0, 4.0});
  scene.cylinders.push_back(
      {Eigen::Vector3d(10.0, -1.5, 0.0), Eigen::Vector3d::UnitY(), kPipeRadiusM, 3.0});
  return scene;
}

/// The pipe's vertices in three strips by image row, as the planar stage cuts it: its first
/// two rows, the third (one pixel thick), the rest.
Fixture pipeInStrips(unsigned seed) {
  const auto onPipe = [](const Eigen::Vector3d& p) {
    return std::abs(std::hypot(p.x() - 10.0, p.z()) - kPipeRadiusM) < 0.05 && std::abs(p.y()) < 1.4;
  };
  // The pipe's first row, from a first pass.
  int first_row = 1 << 30;
  labelled(
      pipeBeforeAWall(),
      [&](const Eigen::Vector3d& p, int row) {
        if (onPipe(p)) first_row = std::min(first_row, row);
        return -1;
      },
      0, seed);
  return labelled(
      pipeBeforeAWall(),
      [&](const Eigen::Vector3d& p, int row) {
        if (!onPipe(p)) return -1;
        return row <= first_row + 1 ? 0 : row == first_row + 2 ? 1 : 2;
      },
      3, seed);
}

TEST(StripJoins, APipeCutIntoStripsIsOneCylinder) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    Fixture f = pipeInStrips(seed);
    for (int k = 0; k < 3; ++k) {
      std::printf("seed %u strip %d: %zu points\n", seed, k, f.quadrics.regions[k].count);
      ASSERT_GE(f.quadrics.regions[k].count, 12u);
    }
    // The premise: no strip alone is a cylinder.
    const Extraction before = extract(f);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(cylinderOf(before, k), nullptr) << "strip " << k;

    const std::vector<StripJoin> joins = join(f, before);
    ASSERT_EQ(joins.size(), 1u);
    const StripJoin& s = joins[0];
    ASSERT_EQ(s.absorbed.size(), 2u);
    EXPECT_EQ(s.error_increase_sigma2.size(), 2u);
    EXPECT_LE(s.error_increase_sigma2[0], on().max_error_increase_sigma2);
    EXPECT_EQ(s.points, f.quadrics.regions[0].count + f.quadrics.regions[1].count +
                            f.quadrics.regions[2].count);
    for (const int k : s.absorbed) EXPECT_EQ(f.quadrics.regions[k].count, 0u);
    EXPECT_EQ(f.quadrics.regions[s.region].count, s.points);
    // The background (the wall) is not part of it.
    EXPECT_EQ(std::count(s.absorbed.begin(), s.absorbed.end(), 3), 0);

    const Extraction after = extract(f);
    const CylinderPrimitive* c = cylinderOf(after, s.region);
    ASSERT_NE(c, nullptr);
    const double angle_deg =
        std::acos(std::min(1.0, std::abs(c->axis_direction_F.dot(Eigen::Vector3d::UnitY())))) /
        kDeg;
    std::printf("seed %u: joined %zu points, E_T %.1f then %.1f; r %.4f m, axis %.2f deg\n", seed,
                s.points, s.error_increase_sigma2[0], s.error_increase_sigma2[1], c->radius_m,
                angle_deg);
    // Four pixels across at 5 mm averaged noise: the radius within 2 cm (a third of the
    // pipe's), the axis within 3 degrees.
    EXPECT_NEAR(c->radius_m, kPipeRadiusM, 0.02);
    EXPECT_LT(angle_deg, 3.0);
  }
}

// A 14 cm square post at 6 m, two faces seen at 45 degrees, each its own region: a crease,
// not a pipe. Both faces are two-dimensional, their one-sided normals defined: the quadric
// stage judged this boundary, and the pair is not tried.
TEST(StripJoins, TwoFacesOfAPostStayApart) {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(7.0, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4.0, 4.0});
  testing::Box post;
  post.X.translation() = Eigen::Vector3d(6.0, 0.0, 0.0);
  post.X.linear() = Eigen::AngleAxisd(45 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  post.size = Eigen::Vector3d(0.14, 0.14, 2.0);
  scene.boxes.push_back(post);
  for (const unsigned seed : {1u, 2u, 3u}) {
    Fixture f = labelled(
        scene,
        [](const Eigen::Vector3d& p, int) {
          const Eigen::Vector3d q = p - Eigen::Vector3d(6.0, 0.0, 0.0);
          if (std::abs(q.z()) > 0.95 || q.head<2>().norm() > 0.12) return -1;
          return q.y() < 0 ? 0 : 1;
        },
        2, seed);
    ASSERT_GE(f.quadrics.regions[0].count, 30u);
    ASSERT_GE(f.quadrics.regions[1].count, 30u);
    const Extraction before = extract(f);
    const std::vector<StripJoin> joins = join(f, before);
    EXPECT_TRUE(joins.empty()) << "seed " << seed << ": joined " << joins.size();
  }
}

// Two halves of one wall: the union is flat; nothing to join.
TEST(StripJoins, TwoPiecesOfOnePlaneStayAsTheyAre) {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(6.0, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4.0, 4.0});
  Fixture f = labelled(
      scene, [](const Eigen::Vector3d& p, int) { return p.y() < 0 ? 0 : 1; }, 2, 5);
  const std::vector<int> before = f.quadrics.labels;
  EXPECT_TRUE(join(f, extract(f)).empty());
  EXPECT_EQ(f.quadrics.labels, before);
}

TEST(StripJoins, DisabledChangesNothingAndBadInputThrows) {
  Fixture f = pipeInStrips(1);
  const Extraction e = extract(f);
  const std::vector<int> before = f.quadrics.labels;
  EXPECT_FALSE(StripJoinParams{}.enabled);
  EXPECT_TRUE(join(f, e, StripJoinParams{}).empty());
  StripJoinParams none = on();
  none.max_probes = 0;
  EXPECT_TRUE(join(f, e, none).empty());
  EXPECT_EQ(f.quadrics.labels, before);

  StripJoinParams bad = on();
  bad.max_error_increase_sigma2 = 0.0;
  EXPECT_THROW(join(f, e, bad), Error);
  bad = on();
  bad.max_error_increase_sigma2 = std::nan("");
  EXPECT_THROW(join(f, e, bad), Error);
  bad = on();
  bad.min_strip_points = 2;
  EXPECT_THROW(join(f, e, bad), Error);
  bad = on();
  bad.max_probes = -1;
  EXPECT_THROW(join(f, e, bad), Error);
  bad = on();
  bad.min_boundary_edges = 0;
  EXPECT_THROW(join(f, e, bad), Error);
  EXPECT_THROW(
      joinStripsIntoCylinders(f.mesh, f.planar, f.quadrics, e, f.averaged, 0.0, {}, {}, on()),
      Error);
  QuadricSegmentation wrong = f.quadrics;
  wrong.labels.pop_back();
  EXPECT_THROW(
      joinStripsIntoCylinders(f.mesh, f.planar, wrong, e, f.averaged, f.sigma_m, {}, {}, {}),
      Error);
}

}  // namespace
}  // namespace artisan::modeling
