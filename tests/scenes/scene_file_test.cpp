/// The scene file format: bundled scenes load, every bad input gives a message naming the file,
/// the line and the problem, and save/load round-trips.
#include "artisan/scenes/scene_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"

namespace artisan::scenes {
namespace {

namespace fs = std::filesystem;

constexpr double kTol = 1e-12;  // exact parse of decimal numbers and composed poses
const fs::path kSourceDir = ARTISAN_SOURCE_DIR;

/// A fresh scratch directory per test (no shared state between tests).
fs::path scratchDir(const std::string& name) {
  return artisan::test_files::scratchDir("scene_file", name);
}

std::string header() { return "format: artisan-scene\nversion: 1\nname: t\n"; }

TEST(SceneFile, LoadsTheBundledTestbed) {
  const Scene scene = loadScene(resolveScene("testbed", kSourceDir));
  EXPECT_EQ(scene.name, "testbed");
  ASSERT_EQ(scene.sensor_poses.size(), 3u);
  EXPECT_EQ(scene.sensor_poses[0].name, "front");
  auto find = [&](const std::string& name) -> const Object& {
    for (const Object& o : scene.objects)
      if (o.name == name) return o;
    ADD_FAILURE() << "no object " << name;
    return scene.objects.front();
  };
  const struct {
    const char* name;
    double radius_m;
  } pipes[] = {{"pipe-A", 0.048}, {"pipe-B", 0.080}, {"pipe-C", 0.130}};
  for (const auto& p : pipes) {
    SCOPED_TRACE(p.name);
    const Object& o = find(p.name);
    EXPECT_EQ(o.role, Role::kPipe);
    EXPECT_EQ(o.group, "pipes");
    ASSERT_TRUE(std::holds_alternative<Cylinder>(o.shape));
    EXPECT_NEAR(std::get<Cylinder>(o.shape).radius_m, p.radius_m, kTol);
  }
  // z_axis [0, 1, 0] turns pipe B's axis onto world y.
  EXPECT_NEAR((find("pipe-B").X_WO.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0.0, kTol);
  // The inch helper: pipe D is 1 inch in radius.
  EXPECT_NEAR(std::get<Cylinder>(find("pipe-D").shape).radius_m, 0.0254, kTol);
  // Named materials and group defaults.
  EXPECT_NEAR(find("pipe-C").material.albedo, 0.3, kTol);
  EXPECT_NEAR(find("pipe-A").material.albedo, 0.55, kTol);
  EXPECT_EQ(find("post-1").role, Role::kStructure);
  // The default sensor pose looks at the pipes: its boresight ray hits something.
  const SensorPose& front = findSensorPose(scene);
  const Ray boresight{front.X_WS.translation(), front.X_WS.linear().col(0)};
  const auto hit = intersectScene(scene, boresight, 2.0, 40.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_GT(hit->t, 5.0);
  EXPECT_LT(hit->t, 6.5);
}

TEST(SceneFile, EveryBundledSceneLoads) {
  const std::vector<BundledScene> bundled = bundledScenes(kSourceDir);
  ASSERT_GE(bundled.size(), 2u);
  for (const BundledScene& b : bundled) {
    SCOPED_TRACE(b.path.string());
    const Scene scene = loadScene(b.path);
    EXPECT_FALSE(scene.objects.empty());
    EXPECT_FALSE(scene.sensor_poses.empty());
  }
}

TEST(SceneFile, GroupsNestAndComposePoses) {
  const std::string text = header() + R"(objects:
  - group: outer
    pose: {xyz: [1, 0, 0], rpy: [0, 0, {deg: 90}]}
    role: pipe
    objects:
      - group: inner
        pose: {xyz: [0, 2, 0]}
        objects:
          - {name: ball, pose: {xyz: [0, 0, 3]}, shape: {type: sphere, radius: {mm: 50}}}
)";
  const Scene scene = parseScene(text, "nested.yaml");
  ASSERT_EQ(scene.objects.size(), 1u);
  const Object& ball = scene.objects[0];
  EXPECT_EQ(ball.group, "outer/inner");
  EXPECT_EQ(ball.role, Role::kPipe);
  // Inner's y = 2 is world -x after outer's 90 deg yaw, then outer's offset of x = 1.
  EXPECT_NEAR((ball.X_WO.translation() - Eigen::Vector3d(-1, 0, 3)).norm(), 0.0, kTol);
  EXPECT_NEAR(std::get<Sphere>(ball.shape).radius_m, 0.05, kTol);
}

TEST(SceneFile, LookAtPoseFramesTheTarget) {
  const std::string text = header() +
                           "sensor_poses:\n  - {name: s, xyz: [-6, 0, 1], look_at: [0, 0, 1]}\n"
                           "objects: []\n";
  const Scene scene = parseScene(text, "look.yaml");
  const Eigen::Isometry3d& X_WS = scene.sensor_poses.at(0).X_WS;
  EXPECT_NEAR((X_WS.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 0.0, kTol);
  EXPECT_NEAR((X_WS.linear().col(1) - Eigen::Vector3d::UnitY()).norm(), 0.0, kTol);
  EXPECT_NEAR((X_WS.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 0.0, kTol);
}

TEST(SceneFile, LoadsMeshesRelativeToTheFile) {
  const fs::path dir = scratchDir("mesh");
  fs::create_directories(dir / "meshes");
  {
    std::ofstream obj(dir / "meshes" / "square.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  }
  {
    std::ofstream yaml(dir / "scene.yaml");
    yaml << header()
         << "objects:\n  - {name: m, shape: {type: mesh, path: meshes/square.obj, scale: 2}}\n";
  }
  const Scene scene = loadScene(dir / "scene.yaml");
  const auto& mesh = std::get<TriangleMesh>(scene.objects.at(0).shape);
  EXPECT_EQ(mesh.triangles.size(), 2u);  // the quad triangulated
  EXPECT_NEAR(localBounds(mesh).max().x(), 2.0, kTol);
  // Round trip keeps the relative path and the scale.
  saveScene(scene, dir / "copy.yaml");
  const Scene copy = loadScene(dir / "copy.yaml");
  const auto& copy_mesh = std::get<TriangleMesh>(copy.objects.at(0).shape);
  EXPECT_EQ(copy_mesh.vertices_O.size(), mesh.vertices_O.size());
  EXPECT_NEAR(localBounds(copy_mesh).max().y(), 2.0, kTol);
}

struct BadInput {
  std::string description;
  std::string text;
  std::vector<std::string> message_parts;  ///< each must appear in the error message
};

TEST(SceneFile, BadInputNamesFileLineAndProblem) {
  const std::string sphere = "shape: {type: sphere, radius: 0.1}";
  const std::vector<BadInput> cases{
      {"missing version",
       "format: artisan-scene\nobjects: []\n",
       {"bad.yaml:1:1", "missing key 'version'"}},
      {"newer version",
       "format: artisan-scene\nversion: 2\n",
       {"bad.yaml:2:10", "version 2 is newer"}},
      {"wrong format", "format: artisan-world\nversion: 1\n", {"bad.yaml:1:9", "artisan-world"}},
      {"unknown top-level key",
       header() + "objetcs: []\n",
       {"bad.yaml:4:1", "unknown key 'objetcs'", "allowed:"}},
      {"unknown object key",
       header() + "objects:\n  - {name: a, colour: red, " + sphere + "}\n",
       {"bad.yaml:5:15", "unknown key 'colour'"}},
      {"unknown shape key",
       header() + "objects:\n  - name: a\n    shape: {type: sphere, r: 1}\n",
       {"bad.yaml:6:27", "unknown key 'r'", "sphere"}},
      {"negative radius",
       header() + "objects:\n  - name: a\n    shape: {type: cylinder, radius: -0.1, length: 1}\n",
       {"bad.yaml:6:37", "object 'a'.shape.radius must be > 0", "-0.1"}},
      {"negative inch radius",
       header() + "objects:\n  - name: a\n    shape: {type: sphere, radius: {inch: -2}}\n",
       {"bad.yaml:6:42", "radius must be > 0", "-0.0508"}},
      {"zero axis",
       header() + "objects:\n  - name: a\n    pose: {z_axis: [0, 0, 0]}\n    " + sphere + "\n",
       {"bad.yaml:6:20", "z_axis is the zero vector"}},
      {"non-unit axis",
       header() + "objects:\n  - name: a\n    pose: {z_axis: [0, 0, 2]}\n    " + sphere + "\n",
       {"bad.yaml:6:20", "must be a unit vector", "|axis| = 2"}},
      {"NaN",
       header() + "objects:\n  - name: a\n    pose: {xyz: [0, .nan, 0]}\n    " + sphere + "\n",
       {"bad.yaml:6:21", "xyz[1] must be finite"}},
      {"wrong type",
       header() + "objects:\n  - name: a\n    pose: {xyz: [0, zero, 0]}\n    " + sphere + "\n",
       {"bad.yaml:6:21", "xyz[1] must be a number", "zero"}},
      {"duplicate object names",
       header() + "objects:\n  - {name: a, " + sphere + "}\n  - {name: a, " + sphere + "}\n",
       {"bad.yaml:6:12", "duplicate object name 'a'"}},
      {"duplicate sensor pose names",
       header() + "sensor_poses:\n  - {name: s, xyz: [0, 0, 0]}\n  - {name: s, xyz: [1, 0, 0]}\n",
       {"bad.yaml:6:5", "duplicate sensor pose name 's'"}},
      {"missing mesh file",
       header() + "objects:\n  - name: a\n    shape: {type: mesh, path: nowhere.stl}\n",
       {"bad.yaml:6:31", "nowhere.stl", "does not exist"}},
      {"unknown role",
       header() + "objects:\n  - {name: a, role: pipes, " + sphere + "}\n",
       {"bad.yaml:5:21", "unknown role 'pipes'", "control_box"}},
      {"unknown unit",
       header() + "objects:\n  - name: a\n    shape: {type: sphere, radius: {yd: 1}}\n",
       {"bad.yaml:6:36", "unknown unit 'yd'"}},
      {"unknown shape type",
       header() + "objects:\n  - name: a\n    shape: {type: capsule}\n",
       {"bad.yaml:6:19", "unknown shape type 'capsule'"}},
      {"torus minor radius not below major",
       header() + "objects:\n  - name: a\n    shape: {type: torus_segment, major_radius: 0.1, "
                  "minor_radius: 0.2, sweep: {deg: 90}}\n",
       {"bad.yaml:6", "minor_radius (0.2 m) must be < major_radius (0.1 m)"}},
      {"cone with two zero radii",
       header() + "objects:\n  - name: a\n    shape: {type: cone, radius_bottom: 0, radius_top: 0, "
                  "length: 1}\n",
       {"bad.yaml:6", "cannot both be 0"}},
      {"albedo out of range",
       header() + "objects:\n  - {name: a, material: {albedo: 1.5}, " + sphere + "}\n",
       {"bad.yaml:5:34", "albedo must be in [0, 1]", "1.5"}},
      {"unknown named material",
       header() + "objects:\n  - {name: a, material: chrome, " + sphere + "}\n",
       {"bad.yaml:5:25", "unknown material 'chrome'"}},
      {"two orientations",
       header() +
           "objects:\n  - name: a\n    pose: {rpy: [0, 0, 0], z_axis: "
           "[0, 0, 1]}\n    " +
           sphere + "\n",
       {"bad.yaml:6:11", "at most one of rpy, z_axis"}},
      {"vertical look_at",
       header() + "sensor_poses:\n  - {name: s, xyz: [0, 0, 5], look_at: [0, 0, 0]}\n",
       {"bad.yaml:5:40", "vertical"}},
      {"missing shape",
       header() + "objects:\n  - {name: a}\n",
       {"bad.yaml:5:5", "object 'a': missing key 'shape'"}},
      {"capped not a bool",
       header() + "objects:\n  - name: a\n    shape: {type: cylinder, radius: 1, length: 1, "
                  "capped: maybe}\n",
       {"bad.yaml:6", "capped must be true or false", "maybe"}},
      {"YAML syntax error", header() + "objects: [\n", {"bad.yaml:", "YAML syntax error"}},
  };
  const fs::path origin = scratchDir("bad") / "bad.yaml";
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.description);
    try {
      parseScene(c.text, origin);
      ADD_FAILURE() << "no error for:\n" << c.text;
    } catch (const artisan::Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
      for (const std::string& part : c.message_parts)
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

TEST(SceneFile, MissingFileIsAnError) {
  try {
    loadScene("/nonexistent/scene.yaml");
    FAIL() << "no error";
  } catch (const artisan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.yaml"), std::string::npos);
  }
}

/// A scene with every primitive, nested groups, rotated poses and odd numbers.
Scene everyPrimitive() {
  Scene scene;
  scene.name = "every";
  scene.description = "all: the shapes";
  auto add = [&](const std::string& name, const std::string& group, Role role, Shape shape,
                 const Eigen::Isometry3d& X_WO) {
    Object o;
    o.name = name;
    o.group = group;
    o.role = role;
    o.material.albedo = 0.123456789;
    o.material.color_rgb = {0.1, 0.2, 1.0 / 3.0};
    o.shape = std::move(shape);
    o.X_WO = X_WO;
    scene.objects.push_back(std::move(o));
  };
  const Eigen::Isometry3d X_a = Eigen::Translation3d(1.1, -2.2, 3.3) *
                                Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const Eigen::Isometry3d X_b = Eigen::Translation3d(0, 0, 0.1) *
                                Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY());
  add("patch", "", Role::kFloor, PlanePatch{{2.5, 0.75}}, Eigen::Isometry3d::Identity());
  add("box", "frame", Role::kStructure, Box{{0.1, 0.2, 0.30000000000000004}}, X_a);
  add("cyl", "frame/story-1", Role::kPipe, Cylinder{0.0254 * 2, 3.0, true}, X_b);
  add("tube", "frame/story-1", Role::kPipe, Cylinder{0.05, 1.0, false}, X_a * X_b);
  add("ball", "frame", Role::kTank, Sphere{0.4}, X_b * X_a);
  add("cone", "", Role::kValve, Cone{0.1, 0.0, 0.2}, X_a);
  add("elbow", "pipes", Role::kPipe, TorusSegment{0.3, 0.05, 2.0}, X_b);
  scene.sensor_poses.push_back({"one", lookAt({-6, 1, 2}, {0, 0, 1})});
  scene.sensor_poses.push_back({"two", X_a});
  return scene;
}

TEST(SceneFile, SaveLoadRoundTrip) {
  const Scene scene = everyPrimitive();
  const fs::path file = scratchDir("roundtrip") / "every.yaml";
  saveScene(scene, file);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  const Scene copy = loadScene(file);
  EXPECT_EQ(copy.name, scene.name);
  EXPECT_EQ(copy.description, scene.description);
  ASSERT_EQ(copy.objects.size(), scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& a = scene.objects[i];
    const Object& b = copy.objects[i];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.group, b.group);
    EXPECT_EQ(a.role, b.role);
    EXPECT_EQ(a.material.albedo, b.material.albedo);
    EXPECT_EQ(a.material.color_rgb, b.material.color_rgb);
    EXPECT_EQ(a.shape.index(), b.shape.index());
    EXPECT_NEAR((a.X_WO.matrix() - b.X_WO.matrix()).norm(), 0.0, kTol);
    // Shape parameters survive exactly: the written text (without the pose) is identical.
    Object a_at_origin = a, b_at_origin = b;
    a_at_origin.X_WO = b_at_origin.X_WO = Eigen::Isometry3d::Identity();
    EXPECT_EQ(sceneToYaml(Scene{"", "", {a_at_origin}, {}}, "."),
              sceneToYaml(Scene{"", "", {b_at_origin}, {}}, "."));
  }
  ASSERT_EQ(copy.sensor_poses.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(copy.sensor_poses[i].name, scene.sensor_poses[i].name);
    EXPECT_NEAR((copy.sensor_poses[i].X_WS.matrix() - scene.sensor_poses[i].X_WS.matrix()).norm(),
                0.0, kTol);
  }
}

TEST(SceneFile, RolesRoundTripThroughNames) {
  for (Role role : {Role::kStructure, Role::kPipe, Role::kTank, Role::kPump, Role::kValve,
                    Role::kGrating, Role::kFloor, Role::kControlBox, Role::kOther}) {
    EXPECT_EQ(roleFromString(toString(role)), role) << toString(role);
  }
  EXPECT_EQ(toString(Role::kControlBox), "control_box");
  EXPECT_THROW(roleFromString("Pipe"), artisan::Error);
}

TEST(SceneFile, RpyRoundTripsIncludingGimbalLock) {
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(3.0, 1.2, -2.9),
        Eigen::Vector3d(0.0, std::numbers::pi / 2, 0.4),
        Eigen::Vector3d(0.0, -std::numbers::pi / 2, -1.0)}) {
    const Eigen::Matrix3d R = rotationFromRpy(rpy);
    EXPECT_NEAR((rotationFromRpy(rpyFromRotation(R)) - R).norm(), 0.0, 1e-12) << rpy.transpose();
  }
}

TEST(SceneFile, ResolvesBundledNamesAndPaths) {
  EXPECT_EQ(resolveScene("testbed", kSourceDir), kSourceDir / "scenes/testbed/testbed.yaml");
  const fs::path explicit_path = kSourceDir / "scenes/testbed/testbed.yaml";
  EXPECT_EQ(resolveScene(explicit_path.string(), kSourceDir), explicit_path);
  try {
    resolveScene("no-such-scene", kSourceDir);
    FAIL() << "no error";
  } catch (const artisan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("testbed"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, FindSensorPose) {
  const Scene scene = everyPrimitive();
  EXPECT_EQ(findSensorPose(scene).name, "one");
  EXPECT_EQ(findSensorPose(scene, "two").name, "two");
  try {
    findSensorPose(scene, "three");
    FAIL() << "no error";
  } catch (const artisan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("one, two"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace artisan::scenes
