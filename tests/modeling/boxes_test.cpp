#include "artisan/modeling/boxes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/reconstruct.h"
#include "synthetic_scan.h"

namespace artisan::modeling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// A plane primitive for the face of box (X, size) with outward normal +-axis k, its outline
/// the face's rectangle shrunk by `shrink_m` on each side (segmentation loses edge pixels).
Primitive face(const Eigen::Isometry3d& X, const Eigen::Vector3d& size, int k, double sign,
               const std::string& id, double shrink_m = 0.0) {
  const Eigen::Vector3d n = sign * X.linear().col(k);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const Eigen::Vector3d c = X.translation() + 0.5 * size[k] * n;
  const Eigen::Vector3d u = X.linear().col(i) * (0.5 * size[i] - shrink_m);
  const Eigen::Vector3d v = X.linear().col(j) * (0.5 * size[j] - shrink_m);
  PlanePrimitive plane;
  plane.normal_F = n;
  plane.offset_m = n.dot(c);
  plane.boundary_F = {c - u - v, c + u - v, c + u + v, c - u + v};
  Primitive p;
  p.id = id;
  p.shape = plane;
  p.point_count = 500;
  p.fit_rms_m = 0.003;
  p.region = static_cast<int>(id.back() - '0');
  return p;
}

Eigen::Isometry3d pose(double yaw_rad, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = t;
  return X;
}

/// The box's edge along true axis k, matched to the most parallel recovered axis.
double edgeAlong(const BoxPrimitive& box, const Eigen::Vector3d& axis) {
  Eigen::Index j = 0;
  (box.X_FB.linear().transpose() * axis).cwiseAbs().maxCoeff(&j);
  return box.size_m[j];
}

TEST(FindBoxes, ThreeFacesOfACornerBecomeOneBox) {
  const Eigen::Isometry3d X = pose(30 * kDeg, Eigen::Vector3d(5, 0.5, 0.25));
  const Eigen::Vector3d size(0.6, 0.4, 0.5);
  std::vector<Primitive> prims{face(X, size, 0, -1, "pl-1"), face(X, size, 1, -1, "pl-2"),
                               face(X, size, 2, +1, "pl-3")};
  Primitive floor =
      face(pose(0, Eigen::Vector3d(5, 0, -0.05)), Eigen::Vector3d(8, 8, 0.1), 2, 1, "pl-4");
  prims.push_back(floor);
  const BoxReport report = findBoxes(prims, {}, 0.005);
  EXPECT_EQ(report.boxes, 1u);
  EXPECT_EQ(report.faces_replaced, 3u);
  ASSERT_EQ(prims.size(), 2u);  // the floor and the box
  EXPECT_EQ(prims[0].id, "pl-4");
  const auto* box = std::get_if<BoxPrimitive>(&prims[1].shape);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(prims[1].id, "box-1");
  EXPECT_EQ(box->face_ids, (std::vector<std::string>{"pl-1", "pl-2", "pl-3"}));
  EXPECT_EQ(box->face_regions, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(prims[1].point_count, 1500u);
  EXPECT_LT((box->X_FB.translation() - X.translation()).norm(), 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(edgeAlong(*box, X.linear().col(k)), size[k], 1e-9);
}

TEST(FindBoxes, TwoFacesGiveAllThreeEdges) {
  const Eigen::Isometry3d X = pose(-20 * kDeg, Eigen::Vector3d(4, -1, 0.25));
  const Eigen::Vector3d size(0.6, 0.4, 0.5);
  // Front face (normal -x_B) and top (+z_B); outlines 1 cm short of the true edges.
  std::vector<Primitive> prims{face(X, size, 0, -1, "pl-1", 0.01),
                               face(X, size, 2, +1, "pl-2", 0.01)};
  findBoxes(prims, {}, 0.005);
  ASSERT_EQ(prims.size(), 1u);
  const auto* box = std::get_if<BoxPrimitive>(&prims[0].shape);
  ASSERT_NE(box, nullptr);
  // Along x_B: the top's extent (shrunk 1 cm at the far side); y_B: both faces; z_B: the front.
  EXPECT_NEAR(edgeAlong(*box, X.linear().col(0)), 0.59, 1e-9);
  EXPECT_NEAR(edgeAlong(*box, X.linear().col(1)), 0.38, 1e-9);
  EXPECT_NEAR(edgeAlong(*box, X.linear().col(2)), 0.49, 1e-9);
}

TEST(FindBoxes, WallsConcaveCornersAndLoneFacesAreNoBoxes) {
  // A wall meeting the floor: faces too large.
  const Eigen::Isometry3d room = pose(0, Eigen::Vector3d(5, 0, 1.5));
  std::vector<Primitive> walls{face(room, Eigen::Vector3d(6, 6, 3), 0, -1, "pl-1"),
                               face(room, Eigen::Vector3d(6, 6, 3), 2, +1, "pl-2")};
  findBoxes(walls, {}, 0.005);
  EXPECT_EQ(walls.size(), 2u);
  for (const auto& p : walls) EXPECT_TRUE(std::holds_alternative<PlanePrimitive>(p.shape));
  // The inside of a small niche (concave: normals point into the box).
  const Eigen::Isometry3d X = pose(0, Eigen::Vector3d(5, 0, 0.25));
  const Eigen::Vector3d size(0.6, 0.4, 0.5);
  std::vector<Primitive> niche{face(X, size, 0, +1, "pl-1"), face(X, size, 2, -1, "pl-2")};
  Primitive& a = niche[0];
  Primitive& b = niche[1];
  // Inner faces: the far wall (at +x, facing -x... seen from inside) and the floor of the niche.
  std::get<PlanePrimitive>(a.shape).normal_F *= -1;
  std::get<PlanePrimitive>(a.shape).offset_m *= -1;
  std::get<PlanePrimitive>(b.shape).normal_F *= -1;
  std::get<PlanePrimitive>(b.shape).offset_m *= -1;
  findBoxes(niche, {}, 0.005);
  EXPECT_EQ(niche.size(), 2u);
  // One face alone, and two perpendicular faces far apart.
  std::vector<Primitive> lone{face(X, size, 0, -1, "pl-1")};
  findBoxes(lone, {}, 0.005);
  EXPECT_EQ(lone.size(), 1u);
  std::vector<Primitive> apart{face(X, size, 0, -1, "pl-1"),
                               face(pose(0, Eigen::Vector3d(5, 3, 0.25)), size, 2, +1, "pl-2")};
  findBoxes(apart, {}, 0.005);
  EXPECT_EQ(apart.size(), 2u);
  // Not perpendicular (20 degrees off).
  std::vector<Primitive> skew{face(X, size, 0, -1, "pl-1"), face(X, size, 2, +1, "pl-2")};
  auto& top = std::get<PlanePrimitive>(skew[1].shape);
  top.normal_F = Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitY()) * top.normal_F;
  findBoxes(skew, {}, 0.005);
  EXPECT_EQ(skew.size(), 2u);
}

// Faces that extraction left as unclassified quadrics (stray points at their edges) are faces
// too when the mesh is given: a trimmed plane fit explains them.
TEST(FindBoxes, PlanarQuadricRegionsWithStrayPointsAreFaces) {
  const Eigen::Isometry3d X = pose(30 * kDeg, Eigen::Vector3d(5, 0.3, 0.25));
  const Eigen::Vector3d size(0.6, 0.4, 0.5);
  GridMesh mesh;
  mesh.width = 3 * 400;
  mesh.height = 1;
  mesh.sigma_m = 0.005;
  mesh.vertex_sigma_m = 0.003;
  mesh.p_FS = Eigen::Vector3d(0, 0, 1.8);
  std::vector<int> labels;
  std::vector<Primitive> prims;
  const std::pair<int, double> faces[] = {{0, -1.0}, {1, +1.0}, {2, +1.0}};  // seen faces
  int region = 0;
  for (const auto& [k, sign] : faces) {
    const Eigen::Vector3d n = sign * X.linear().col(k);
    const Eigen::Vector3d c = X.translation() + 0.5 * size[k] * n;
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    for (int a = 0; a < 20; ++a) {
      for (int b = 0; b < 20; ++b) {
        Eigen::Vector3d p = c + X.linear().col(i) * size[i] * ((a + 0.5) / 20 - 0.5) +
                            X.linear().col(j) * size[j] * ((b + 0.5) / 20 - 0.5);
        if (a == 0 && b % 4 == 0) p += 0.05 * n;  // stray (mixed) points along one edge
        mesh.p_FP.push_back(p);
        labels.push_back(region);
      }
    }
    Primitive q;
    q.id = "quad-" + std::to_string(region + 1);
    q.shape = QuadricPrimitive{};
    q.point_count = 400;
    q.region = region++;
    prims.push_back(q);
  }
  std::vector<Primitive> planes_only = prims;
  EXPECT_EQ(findBoxes(planes_only, {}, 0.005).boxes, 0u) << "no planes, no faces";
  const BoxReport report = findBoxes(prims, mesh, labels, {});
  EXPECT_EQ(report.boxes, 1u);
  ASSERT_EQ(prims.size(), 1u);
  const auto& box = std::get<BoxPrimitive>(prims[0].shape);
  EXPECT_EQ(box.face_ids, (std::vector<std::string>{"quad-1", "quad-2", "quad-3"}));
  for (int k = 0; k < 3; ++k) {
    // The outlines run through the outermost sample rows, half a sample inside each edge.
    EXPECT_NEAR(edgeAlong(box, X.linear().col(k)), size[k] * (1 - 1.0 / 40), 0.01) << k;
  }
  EXPECT_THROW(findBoxes(prims, mesh, std::vector<int>(3, 0), {}), Error);
}

TEST(FindBoxes, InvalidParamsThrow) {
  std::vector<Primitive> none;
  BoxParams p;
  p.max_face_size_m = -1;
  EXPECT_THROW(findBoxes(none, p, 0.005), Error);
  EXPECT_THROW(findBoxes(none, {}, 0.0), Error);
  p = {};
  p.min_edge_overlap = 0;
  EXPECT_THROW(findBoxes(none, p, 0.005), Error);
}

// The task's case: a 0.6 x 0.4 x 0.5 m control box on the floor 5 m away, 2 cm noise per
// frame, 16 frames, 256 x 256 over 60 degrees (2 cm pixel spacing at 5 m).
TEST(Reconstruct, FindsAControlBoxOnTheFloor) {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 4, 4});
  scene.rectangles.push_back(
      {Eigen::Vector3d(8, 0, 2), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 4, 2});
  testing::Box truth;
  truth.X = pose(30 * kDeg, Eigen::Vector3d(5, 0.3, 0.25));
  truth.size = Eigen::Vector3d(0.6, 0.4, 0.5);
  scene.boxes.push_back(truth);
  testing::SphericalScanner scanner;
  scanner.sigma_m = 0.02;
  scanner.X_FS = testing::lookAt(Eigen::Vector3d(0, 0, 1.8), Eigen::Vector3d(5, 0, 0.4));
  const auto frames = testing::scanFrames(scene, scanner, 16, 21);
  const ModelResult r = reconstruct(frames, {});
  std::vector<const Primitive*> boxes;
  for (const Primitive& p : r.primitives) {
    if (std::holds_alternative<BoxPrimitive>(p.shape)) boxes.push_back(&p);
  }
  ASSERT_EQ(boxes.size(), 1u);
  const auto& box = std::get<BoxPrimitive>(boxes[0]->shape);
  const double centre_error = (box.X_FB.translation() - truth.X.translation()).norm();
  std::printf("box: %zu faces, centre error %.1f mm, size errors", box.face_ids.size(),
              1000 * centre_error);
  for (int k = 0; k < 3; ++k) {
    const double err = edgeAlong(box, truth.X.linear().col(k)) - truth.size[k];
    std::printf(" %+.1f", 1000 * err);
    EXPECT_LT(std::abs(err), 0.05) << "edge " << k;
  }
  std::printf(" mm\n");
  EXPECT_LT(centre_error, 0.04);
}

}  // namespace
}  // namespace artisan::modeling
