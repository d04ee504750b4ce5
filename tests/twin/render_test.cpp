#include "artisan/twin/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/common/png.h"
#include "artisan/twin/scene_mesh.h"

namespace artisan::twin {
namespace {

// Unlit, non-supersampled pixels hold the colour given, up to 8-bit quantisation (1/255 each
// way after rounding in GL's float -> byte conversion).
constexpr int kColorTol = 1;
// Pixels this far inside or outside a projected edge are clear of rasterisation's half-pixel
// rule and of float rounding in the GL pipeline.
constexpr double kEdgeClearance_px = 1.5;

const Eigen::Vector3d kBackground{0.1, 0.2, 0.3};
const Eigen::Vector3d kOrange{0.9, 0.5, 0.1};

std::array<int, 3> bytes(const Eigen::Vector3d& rgb) {
  return {static_cast<int>(std::lround(rgb.x() * 255)),
          static_cast<int>(std::lround(rgb.y() * 255)),
          static_cast<int>(std::lround(rgb.z() * 255))};
}

::testing::AssertionResult pixelIs(const RgbImage& image, double x_px, double y_px,
                                   const Eigen::Vector3d& rgb) {
  const int x = static_cast<int>(std::floor(x_px)), y = static_cast<int>(std::floor(y_px));
  const auto got = image.at(x, y);
  const auto want = bytes(rgb);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(got[c] - want[c]) > kColorTol) {
      return ::testing::AssertionFailure()
             << "pixel (" << x << ", " << y << ") is (" << int(got[0]) << ", " << int(got[1])
             << ", " << int(got[2]) << "), expected (" << want[0] << ", " << want[1] << ", "
             << want[2] << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

Solid box(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& size_m) {
  Solid s;
  s.kind = Solid::Kind::kBox;
  s.id = "box";
  s.X_WG.translation() = centre_W;
  s.box_size_m = size_m;
  return s;
}

// Looking from +x at the origin, z up: the picture's right is +y_W, its top +z_W.
Camera cameraOnX(double distance_m, double fov_deg) {
  Camera camera;
  camera.p_W_eye = {distance_m, 0, 0};
  camera.p_W_target = Eigen::Vector3d::Zero();
  camera.up_W = Eigen::Vector3d::UnitZ();
  camera.vertical_fov_rad = fov_deg * std::numbers::pi / 180.0;
  return camera;
}

RenderParams unlit(int width_px, int height_px, const Camera& camera) {
  RenderParams params;
  params.width_px = width_px;
  params.height_px = height_px;
  params.camera = camera;
  params.background_rgb = kBackground;
  params.lighting = false;
  params.supersampling = 1;
  return params;
}

TEST(Render, DefaultSizeIs1024By768) {
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  const RgbImage image = render(view);
  EXPECT_EQ(image.width_px, 1024);
  EXPECT_EQ(image.height_px, 768);
  EXPECT_EQ(image.rgb.size(), 1024u * 768u * 3u);
}

TEST(Render, ProjectToPixelMatchesThePinholeModel) {
  const Camera camera = cameraOnX(5.0, 40.0);
  const int W = 200, H = 150;
  const double f_px = 0.5 * H / std::tan(20.0 * std::numbers::pi / 180.0);
  struct Case {
    const char* description;
    Eigen::Vector3d p_W;
    Eigen::Vector2d expected_px;
  };
  const Case cases[] = {
      {"target at the centre", {0, 0, 0}, {100, 75}},
      {"+y_W to the right", {0, 1, 0}, {100 + f_px / 5.0, 75}},
      {"+z_W to the top", {0, 0, 1}, {100, 75 - f_px / 5.0}},
      {"nearer is larger", {2, -0.5, 0.5}, {100 - f_px * 0.5 / 3.0, 75 - f_px * 0.5 / 3.0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const auto px = projectToPixel(camera, W, H, c.p_W);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), c.expected_px.x(), 1e-9);
    EXPECT_NEAR(px->y(), c.expected_px.y(), 1e-9);
  }
  EXPECT_FALSE(projectToPixel(camera, W, H, {6, 0, 0}).has_value()) << "behind the eye";
}

TEST(Render, BoxCoversExactlyItsProjectedSilhouette) {
  // A unit cube at the origin seen face-on from x = 5: its silhouette is the front face x = 0.5
  // at depth 4.5, a square of half-side f * 0.5 / 4.5 pixels around the centre.
  const int W = 200, H = 150;
  const Camera camera = cameraOnX(5.0, 40.0);
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  const RgbImage image = render(view, unlit(W, H, camera));
  ASSERT_EQ(image.width_px, W);
  ASSERT_EQ(image.height_px, H);
  const double f_px = 0.5 * H / std::tan(20.0 * std::numbers::pi / 180.0);
  const double half_px = f_px * 0.5 / 4.5;
  const double cx = 0.5 * W, cy = 0.5 * H;
  EXPECT_TRUE(pixelIs(image, cx, cy, kOrange)) << "projected centre";
  for (const double sign : {-1.0, 1.0}) {
    SCOPED_TRACE(sign);
    const double inside = half_px - kEdgeClearance_px, outside = half_px + kEdgeClearance_px;
    EXPECT_TRUE(pixelIs(image, cx + sign * inside, cy, kOrange));
    EXPECT_TRUE(pixelIs(image, cx + sign * outside, cy, kBackground));
    EXPECT_TRUE(pixelIs(image, cx, cy + sign * inside, kOrange));
    EXPECT_TRUE(pixelIs(image, cx, cy + sign * outside, kBackground));
  }
  EXPECT_TRUE(pixelIs(image, 0, 0, kBackground)) << "corner";
  // The covered area is the square's, within one pixel row/column around its border.
  int covered = 0;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) covered += image.at(x, y)[0] == bytes(kOrange)[0];
  }
  const double side_px = 2 * half_px;
  EXPECT_NEAR(covered, side_px * side_px, 4 * side_px);
}

TEST(Render, PictureIsNotMirroredOrUpsideDown) {
  // Red box at +y_W (right), green box at +z_W (top); their mirror places stay background.
  const int W = 160, H = 120;
  const Camera camera = cameraOnX(6.0, 50.0);
  const Eigen::Vector3d red{1, 0, 0}, green{0, 1, 0};
  ViewContent view;
  addSolids(view, {box({0, 1.2, 0}, {0.4, 0.4, 0.4})}, red);
  addSolids(view, {box({0, 0, 1.2}, {0.4, 0.4, 0.4})}, green);
  const RgbImage image = render(view, unlit(W, H, camera));
  const auto right = projectToPixel(camera, W, H, {0.2, 1.2, 0});
  const auto top = projectToPixel(camera, W, H, {0.2, 0, 1.2});
  ASSERT_TRUE(right && top);
  EXPECT_GT(right->x(), W / 2.0 + 10);
  EXPECT_LT(top->y(), H / 2.0 - 10);
  EXPECT_TRUE(pixelIs(image, right->x(), right->y(), red));
  EXPECT_TRUE(pixelIs(image, W - right->x(), right->y(), kBackground));
  EXPECT_TRUE(pixelIs(image, top->x(), top->y(), green));
  EXPECT_TRUE(pixelIs(image, top->x(), H - top->y(), kBackground));
}

TEST(Render, NearerSurfaceHidesTheFartherOne) {
  const int W = 120, H = 90;
  const Camera camera = cameraOnX(5.0, 40.0);
  // Added far first, then near, and the reverse: the depth test decides, not the order.
  for (const bool near_first : {false, true}) {
    SCOPED_TRACE(near_first);
    ViewContent v;
    const Solid far_box = box({-1, 0, 0}, {0.5, 2, 2});
    const Solid near_box = box({1, 0, 0}, {0.5, 0.5, 0.5});
    if (near_first) {
      addSolids(v, {near_box}, kOrange);
      addSolids(v, {far_box}, {0, 0, 1});
    } else {
      addSolids(v, {far_box}, {0, 0, 1});
      addSolids(v, {near_box}, kOrange);
    }
    const RgbImage image = render(v, unlit(W, H, camera));
    EXPECT_TRUE(pixelIs(image, W / 2.0, H / 2.0, kOrange));
  }
}

TEST(Render, TranslucentMeshBlendsOverWhatIsBehind) {
  const int W = 100, H = 80;
  const Camera camera = cameraOnX(5.0, 40.0);
  ViewContent view;
  addSolids(view, {box({-1, 0, 0}, {0.2, 3, 3})}, {1, 0, 0});
  addSolids(view, {box({1, 0, 0}, {0.01, 1, 1})}, {0, 0, 1}, 0.5);
  const RgbImage image = render(view, unlit(W, H, camera));
  // Both faces of the thin translucent box blend, far first: the back face over red gives
  // (0.5, 0, 0.5), the front face over that (0.25, 0, 0.75).
  EXPECT_TRUE(pixelIs(image, W / 2.0, H / 2.0, {0.25, 0, 0.75}));
  // Beside the translucent box (13.7 px half-size) but on the red wall (28 px): pure red.
  EXPECT_TRUE(pixelIs(image, W / 2.0 - 20, H / 2.0, {1, 0, 0}));
}

TEST(Render, LightingShadesButKeepsTheHue) {
  const int W = 120, H = 90;
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  RenderParams params = unlit(W, H, cameraOnX(5.0, 40.0));
  params.lighting = true;
  const auto p = render(view, params).at(W / 2, H / 2);
  EXPECT_GT(p[0], p[1]);
  EXPECT_GT(p[1], p[2]);
  EXPECT_GT(p[0], 100) << "the face towards the camera is lit";
}

TEST(Render, SupersamplingKeepsTheOutputSizeAndInteriorColours) {
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  RenderParams params = unlit(90, 70, cameraOnX(5.0, 40.0));
  params.supersampling = 3;
  const RgbImage image = render(view, params);
  EXPECT_EQ(image.width_px, 90);
  EXPECT_EQ(image.height_px, 70);
  EXPECT_TRUE(pixelIs(image, 45, 35, kOrange));
  EXPECT_TRUE(pixelIs(image, 1, 1, kBackground));
}

TEST(Render, DefaultCameraFramesTheWholeContentTightly) {
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(-1, 2, 0), Eigen::Vector3d(3, 3, 0.5));
  const int W = 400, H = 300;
  const Camera camera = framingCamera(box_W, double(W) / H);
  double max_margin_fraction = 0.0;
  for (int i = 0; i < 8; ++i) {
    const auto px =
        projectToPixel(camera, W, H, box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
    ASSERT_TRUE(px.has_value());
    EXPECT_GE(px->x(), 0);
    EXPECT_LE(px->x(), W);
    EXPECT_GE(px->y(), 0);
    EXPECT_LE(px->y(), H);
    max_margin_fraction = std::max({max_margin_fraction, std::abs(px->x() - W / 2.0) / (W / 2.0),
                                    std::abs(px->y() - H / 2.0) / (H / 2.0)});
  }
  // Some corner touches the 95% margin framingCamera promises (not a far-away speck).
  EXPECT_NEAR(max_margin_fraction, 0.95, 1e-6);
  // Centred: the corners' picture spans equally far left and right of the centre.
  double x_min = W, x_max = 0;
  for (int i = 0; i < 8; ++i) {
    const auto px =
        projectToPixel(camera, W, H, box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
    x_min = std::min(x_min, px->x()), x_max = std::max(x_max, px->x());
  }
  EXPECT_NEAR(0.5 * (x_min + x_max), W / 2.0, 0.02 * W);
  // From above and in front (-y side of the target).
  EXPECT_GT(camera.p_W_eye.z(), box_W.center().z());
  EXPECT_LT(camera.p_W_eye.y(), box_W.center().y());
}

TEST(Render, WorldSolidsAreColouredByTypeAndStatus) {
  WorldModel world;
  modeling::PlanePrimitive plane;
  plane.normal_F = Eigen::Vector3d::UnitX();
  plane.offset_m = 0.0;
  for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                        Eigen::Vector2d(-1, 1)}) {
    plane.boundary_F.emplace_back(0.0, c.x(), c.y());
  }
  WorldPrimitive wall;
  wall.primitive.id = "pl-1";
  wall.primitive.shape = plane;
  wall.status = Status::kAccepted;
  world.primitives.push_back(wall);
  ViewContent view;
  addWorld(view, world);
  const RgbImage image = render(view, unlit(100, 80, cameraOnX(5.0, 40.0)));
  EXPECT_TRUE(pixelIs(image, 50, 40, worldPrimitiveColor(wall)));
  EXPECT_TRUE(pixelIs(image, 1, 1, kBackground));

  WorldPrimitive rejected = wall;
  rejected.status = Status::kRejected;
  WorldPrimitive candidate = wall;
  candidate.status = Status::kCandidate;
  EXPECT_NE(worldPrimitiveColor(rejected), worldPrimitiveColor(wall));
  EXPECT_NE(worldPrimitiveColor(candidate), worldPrimitiveColor(wall));
  WorldModel only_rejected;
  only_rejected.primitives = {rejected};
  ViewContent hidden, shown;
  addWorld(hidden, only_rejected);
  WorldStyle style;
  style.show_rejected = true;
  addWorld(shown, only_rejected, style);
  EXPECT_TRUE(hidden.meshes[0].soup.triangles.empty());
  EXPECT_EQ(shown.meshes[0].soup.triangles.size(), 12u);
}

TEST(Render, SceneObjectsTakeTheirMaterialColour) {
  scenes::Scene scene;
  scenes::Object ball;
  ball.name = "ball";
  ball.material.color_rgb = {0.2, 0.7, 0.4};
  ball.shape = scenes::Sphere{0.5};
  scene.objects.push_back(ball);
  ViewContent view;
  addScene(view, scene);
  const RgbImage image = render(view, unlit(100, 80, cameraOnX(5.0, 40.0)));
  EXPECT_TRUE(pixelIs(image, 50, 40, ball.material.color_rgb));
  EXPECT_TRUE(pixelIs(image, 1, 1, kBackground));
}

TEST(Render, RobotPathHookDrawsEveryWaypointAndTheToolTrace) {
  std::vector<std::vector<Solid>> links;
  std::vector<Eigen::Vector3d> tool;
  for (int k = 0; k < 4; ++k) {
    links.push_back({box({0, -1.0 + 0.6 * k, 0}, {0.2, 0.2, 0.8})});
    tool.emplace_back(0, -1.0 + 0.6 * k, 0.5);
  }
  ViewContent view;
  addRobotPath(view, links, tool);
  ASSERT_EQ(view.meshes.size(), 4u);
  EXPECT_EQ(view.meshes.front().opacity, 1.0);
  EXPECT_LT(view.meshes[1].opacity, 1.0);
  ASSERT_EQ(view.polylines.size(), 1u);
  EXPECT_EQ(view.polylines[0].points_W.size(), 4u);
  // The start pose is drawn in the start colour where it projects.
  const Camera camera = cameraOnX(5.0, 40.0);
  const RgbImage image = render(view, unlit(160, 120, camera));
  const auto start = projectToPixel(camera, 160, 120, {0.1, -1.0, -0.2});
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(pixelIs(image, start->x(), start->y(), PathStyle{}.start_rgb));
  EXPECT_THROW(addRobotPath(view, links, {tool[0]}), Error) << "a one-point trace";
}

TEST(Render, CapsulesCoverTheirSegmentAndRoundEnds) {
  // A capsule along y from -0.5 to 0.5, radius 0.2, seen from +x: its silhouette is a stadium
  // reaching y = +-0.7 on the axis.
  const int W = 200, H = 150;
  const Camera camera = cameraOnX(5.0, 40.0);
  ViewContent view;
  addCapsules(view, {Capsule{{0, -0.5, 0}, {0, 0.5, 0}, 0.2}}, kOrange);
  const RgbImage image = render(view, unlit(W, H, camera));
  const double f_px = 0.5 * H / std::tan(20.0 * std::numbers::pi / 180.0);
  EXPECT_TRUE(pixelIs(image, W / 2.0, H / 2.0, kOrange));
  // The tip of the round end is nearest at depth 5 (x = 0 on the axis): 0.7 / 5 * f pixels out.
  // Polygonal spheres are inscribed, so allow one segment's sagitta (1 - cos(pi/24)) * 0.2 m.
  const double tip_px = f_px * 0.7 / 5.0;
  EXPECT_TRUE(pixelIs(image, W / 2.0 + tip_px - 3, H / 2.0, kOrange));
  EXPECT_TRUE(pixelIs(image, W / 2.0 + tip_px + 3, H / 2.0, kBackground));
  // Beyond the radius above the middle of the tube: background.
  EXPECT_TRUE(pixelIs(image, W / 2.0, H / 2.0 - f_px * 0.2 / 4.8 - 3, kBackground));
  EXPECT_TRUE(pixelIs(image, W / 2.0, H / 2.0 - f_px * 0.2 / 5.0 + 3, kOrange));
}

TEST(Render, BadInputThrowsNamingTheProblem) {
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  RenderParams params;
  params.camera = Camera{};
  params.camera->p_W_target = params.camera->p_W_eye;
  try {
    render(view, params);
    FAIL() << "expected artisan::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eye and target coincide"), std::string::npos) << e.what();
  }
  params.camera = Camera{};
  params.camera->up_W = params.camera->p_W_target - params.camera->p_W_eye;
  EXPECT_THROW(render(view, params), Error);
  params.camera.reset();
  params.width_px = 0;
  EXPECT_THROW(render(view, params), Error);
  EXPECT_THROW(render(ViewContent{}, RenderParams{}), Error) << "empty view, no camera";
  EXPECT_THROW(addSolids(view, {}, kOrange, 0.0), Error) << "zero opacity";
}

TEST(Render, EmptyViewWithACameraIsBackground) {
  const RgbImage image = render(ViewContent{}, unlit(40, 30, cameraOnX(5.0, 40.0)));
  EXPECT_TRUE(pixelIs(image, 20, 15, kBackground));
}

TEST(Render, SideBySideAndPngRoundTrip) {
  ViewContent view;
  addSolids(view, {box({0, 0, 0}, {1, 1, 1})}, kOrange);
  const RgbImage left = render(view, unlit(60, 40, cameraOnX(5.0, 40.0)));
  const RgbImage right = render(ViewContent{}, unlit(30, 40, cameraOnX(5.0, 40.0)));
  const RgbImage both = sideBySide(left, right);
  EXPECT_EQ(both.width_px, 90);
  EXPECT_EQ(both.at(30, 20), left.at(30, 20));
  EXPECT_EQ(both.at(75, 20), right.at(15, 20));
  EXPECT_THROW(sideBySide(left, render(ViewContent{}, unlit(30, 41, cameraOnX(5, 40)))), Error);

  const auto path = test_files::scratchDir("render", "png") / "both.png";
  writePng(both, path);
  const Image8 read = readPng8(path);
  EXPECT_EQ(read.width, 90);
  EXPECT_EQ(read.height, 40);
  EXPECT_EQ(read.pixels, both.rgb);
}

// ---- display tessellation of ground-truth scenes ----

double signedVolume(const TriangleSoup& soup) {
  double six_v = 0.0;
  for (const auto& t : soup.triangles) {
    six_v += soup.vertices_W[t[0]].dot(soup.vertices_W[t[1]].cross(soup.vertices_W[t[2]]));
  }
  return six_v / 6.0;
}

scenes::Scene oneObject(const scenes::Shape& shape, const Eigen::Vector3d& p_WO) {
  scenes::Scene scene;
  scenes::Object object;
  object.name = "o";
  object.shape = shape;
  object.X_WO =
      Eigen::Translation3d(p_WO) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  scene.objects.push_back(object);
  return scene;
}

TEST(SceneMesh, ClosedShapesEncloseTheirVolumeFacingOutward) {
  // Inscribed polygons with 48 segments lose 1 - sin(2pi/48) 48/(2pi) = 0.3% of a disc's area;
  // a sphere with 24 latitude bands loses about 1%. 1.5% catches a missing cap or inverted face.
  constexpr double kRelTol = 0.015;
  const double pi = std::numbers::pi;
  // One call per shape (a table of variants trips GCC 12's -Wmaybe-uninitialized at -O3).
  const auto expectVolume = [&](const char* description, const scenes::Shape& shape,
                                double volume_m3) {
    SCOPED_TRACE(description);
    const TriangleSoup soup = tessellateScene(oneObject(shape, {1, -2, 3}));
    ASSERT_FALSE(soup.triangles.empty());
    EXPECT_NEAR(signedVolume(soup) / volume_m3, 1.0, kRelTol);
    for (int oi : soup.solid_index) EXPECT_EQ(oi, 0);
  };
  expectVolume("box", scenes::Box{{0.5, 0.25, 0.1}}, 1.0 * 0.5 * 0.2);
  expectVolume("capped cylinder", scenes::Cylinder{0.2, 1.5, true}, pi * 0.04 * 1.5);
  expectVolume("sphere", scenes::Sphere{0.3}, 4.0 / 3.0 * pi * 0.027);
  expectVolume("cone frustum", scenes::Cone{0.3, 0.1, 0.5}, pi * 0.5 / 3.0 * (0.09 + 0.03 + 0.01));
  expectVolume("cone to an apex", scenes::Cone{0.3, 0.0, 0.5}, pi * 0.5 / 3.0 * 0.09);
}

TEST(SceneMesh, VerticesLieOnTheExactSurfaces) {
  constexpr double kOnSurfaceTol_m = 1e-12;  // vertices are sampled on the surface exactly
  const Eigen::Vector3d p_WO(1, -2, 3);
  {
    const scenes::Scene scene = oneObject(scenes::TorusSegment{0.4, 0.05, 1.2}, p_WO);
    const TriangleSoup soup = tessellateScene(scene);
    ASSERT_FALSE(soup.triangles.empty());
    const Eigen::Isometry3d X_OW = scene.objects[0].X_WO.inverse();
    for (const auto& p_W : soup.vertices_W) {
      const Eigen::Vector3d p_O = X_OW * p_W;
      const double rho = std::hypot(p_O.x(), p_O.y());
      EXPECT_NEAR(std::hypot(rho - 0.4, p_O.z()), 0.05, kOnSurfaceTol_m);
      const double angle = std::atan2(p_O.y(), p_O.x());
      EXPECT_GE(angle, -1e-12);
      EXPECT_LE(angle, 1.2 + 1e-12);
    }
  }
  {
    const scenes::Scene scene = oneObject(scenes::Cylinder{0.2, 1.0, false}, p_WO);
    const TriangleSoup soup = tessellateScene(scene);
    const Eigen::Isometry3d X_OW = scene.objects[0].X_WO.inverse();
    for (const auto& p_W : soup.vertices_W) {
      const Eigen::Vector3d p_O = X_OW * p_W;
      EXPECT_NEAR(std::hypot(p_O.x(), p_O.y()), 0.2, kOnSurfaceTol_m) << "open tube: no caps";
    }
  }
}

TEST(SceneMesh, EveryShapeTypeIsTaggedWithItsObject) {
  scenes::Scene scene;
  scenes::TriangleMesh mesh;
  mesh.path = "tri";
  mesh.vertices_O = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
  const std::vector<scenes::Shape> shapes = {
      scenes::PlanePatch{},   scenes::Box{}, scenes::Cylinder{}, scenes::Sphere{}, scenes::Cone{},
      scenes::TorusSegment{}, mesh};
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    scenes::Object object;
    object.name = std::to_string(i);  // ("o" + ... trips GCC 12 -Wrestrict)
    object.shape = shapes[i];
    scene.objects.push_back(object);
  }
  const TriangleSoup soup = tessellateScene(scene);
  ASSERT_EQ(soup.solid_index.size(), soup.triangles.size());
  std::vector<int> per_object(shapes.size(), 0);
  for (int oi : soup.solid_index) {
    ASSERT_GE(oi, 0);
    ASSERT_LT(oi, static_cast<int>(shapes.size()));
    ++per_object[oi];
  }
  EXPECT_EQ(per_object[0], 2) << "plane patch";
  EXPECT_EQ(per_object[1], 12) << "box";
  EXPECT_EQ(per_object[6], 1) << "mesh";
  for (int count : per_object) EXPECT_GT(count, 0);
  SceneMeshParams bad;
  bad.circle_segments = 4;
  EXPECT_THROW(tessellateScene(scene, bad), Error);
}

}  // namespace
}  // namespace artisan::twin
