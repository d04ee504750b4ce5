/// The generated IODOX-like cell: its dimensions, no interpenetrating pipes, determinism, the
/// committed scene file, and sensor poses that see pipes.
#include "artisan/scenes/iodox.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"
#include "artisan/scenes/scene_file.h"

namespace artisan::scenes {
namespace {

constexpr double kTol = 1e-9;  // exact construction of the frame
constexpr double kFoot_m = 0.3048;
/// Axis sampling step of the interpenetration check: an axis point is within step/2 of a
/// sample, so a sample clearance above radius + step/2 proves separation.
constexpr double kStep_m = 0.005;

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// "pipes/line-3/tee" -> "line-3".
std::string lineOf(const Object& o) {
  const std::size_t a = o.group.find('/') + 1;
  return o.group.substr(a, o.group.find('/', a) - a);
}

/// Points along a pipe object's centre line (cylinder axis or torus arc), in W.
std::vector<Eigen::Vector3d> axisSamples(const Object& o, double& radius_m) {
  std::vector<Eigen::Vector3d> out;
  if (const auto* c = std::get_if<Cylinder>(&o.shape)) {
    radius_m = c->radius_m;
    const int n = static_cast<int>(std::ceil(c->length_m / kStep_m));
    for (int i = 0; i <= n; ++i)
      out.push_back(o.X_WO *
                    Eigen::Vector3d(0, 0, c->length_m * (static_cast<double>(i) / n - 0.5)));
  } else if (const auto* t = std::get_if<TorusSegment>(&o.shape)) {
    radius_m = t->minor_radius_m;
    const int n = static_cast<int>(std::ceil(t->major_radius_m * t->sweep_rad / kStep_m));
    for (int i = 0; i <= n; ++i) {
      const double a = t->sweep_rad * i / n;
      out.push_back(o.X_WO * Eigen::Vector3d(t->major_radius_m * std::cos(a),
                                             t->major_radius_m * std::sin(a), 0));
    }
  } else {
    ADD_FAILURE() << o.name << ": a pipe that is neither a cylinder nor a torus segment";
  }
  return out;
}

TEST(Iodox, DefaultCellHasTheStatedDimensions) {
  const Scene scene = generateIodox();
  Eigen::AlignedBox3d frame;
  int frame_objects = 0;
  for (const Object& o : scene.objects) {
    if (!startsWith(o.group, "frame/")) continue;
    frame.extend(worldBounds(o));
    ++frame_objects;
    EXPECT_EQ(o.role, Role::kStructure) << o.name;
  }
  // 4 columns and 3 levels x 4 beams, each of 3 boxes (two flanges and a web).
  EXPECT_EQ(frame_objects, (4 + 3 * 4) * 3);
  const double column_half_depth_m = 0.5 * 8.0 * 0.0254;
  EXPECT_NEAR(frame.min().z(), 0.0, kTol);
  EXPECT_NEAR(frame.max().z(), 24.0 * kFoot_m, kTol);
  // The seed turns the layout by multiples of 90 deg, so x and y may swap.
  const double column_flange_m = 7.995 * 0.0254;
  const double along_depth_m = 14.0 * kFoot_m + 2.0 * column_half_depth_m;
  const double along_flange_m = 14.0 * kFoot_m + column_flange_m;
  EXPECT_NEAR(std::max(frame.sizes().x(), frame.sizes().y()), along_depth_m, kTol);
  EXPECT_NEAR(std::min(frame.sizes().x(), frame.sizes().y()), along_flange_m, kTol);
  // Beam tops at every 8-ft level.
  for (int k = 1; k <= 3; ++k) {
    Eigen::AlignedBox3d level;
    for (const Object& o : scene.objects)
      if (o.group.find("frame/level-" + std::to_string(k) + "/") == 0) level.extend(worldBounds(o));
    EXPECT_NEAR(level.max().z(), 8.0 * kFoot_m * k, kTol) << "level " << k;
  }
  EXPECT_LT(scene.objects.size(), 400u) << "a moderate object count";
  int grating = 0, pipes = 0, tanks = 0, valves = 0, pumps = 0, boxes = 0;
  for (const Object& o : scene.objects) {
    grating += o.role == Role::kGrating;
    pipes += o.role == Role::kPipe;
    tanks += o.role == Role::kTank;
    valves += o.role == Role::kValve;
    pumps += o.role == Role::kPump;
    boxes += o.role == Role::kControlBox;
  }
  EXPECT_GT(grating, 60);
  EXPECT_GT(pipes, 30);
  EXPECT_GE(tanks, 3);
  EXPECT_GE(valves, 7);
  EXPECT_GT(pumps, 0);
  EXPECT_EQ(boxes, 2);
  EXPECT_EQ(scene.description.find("left out"), std::string::npos) << scene.description;
}

TEST(Iodox, PipesDoNotInterpenetrateOtherLinesTheFrameOrTheGrating) {
  for (std::uint64_t seed : {13u, 1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    IodoxParams params;
    params.seed = seed;
    const Scene scene = generateIodox(params);
    int checked_pairs = 0;
    for (const Object& pipe : scene.objects) {
      if (pipe.role != Role::kPipe) continue;
      double radius_m = 0.0;
      const std::vector<Eigen::Vector3d> samples = axisSamples(pipe, radius_m);
      for (const Object& other : scene.objects) {
        const bool other_line = other.role == Role::kPipe && lineOf(other) != lineOf(pipe);
        const bool frame = startsWith(other.group, "frame/") || other.role == Role::kGrating;
        if (!other_line && !frame) continue;
        ++checked_pairs;
        const Eigen::Isometry3d X_OW = other.X_WO.inverse();
        double min_clearance = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& p_W : samples)
          min_clearance =
              std::min(min_clearance, signedDistance(other.shape, X_OW * p_W) - radius_m);
        ASSERT_GT(min_clearance, 0.5 * kStep_m) << pipe.name << " vs " << other.name;
      }
    }
    EXPECT_GT(checked_pairs, 1000);
  }
}

TEST(Iodox, GenerationIsDeterministicPerSeed) {
  IodoxParams a;
  a.seed = 42;
  const std::string first = sceneToYaml(generateIodox(a), ".");
  EXPECT_EQ(first, sceneToYaml(generateIodox(a), "."));
  IodoxParams b = a;
  b.seed = 43;
  EXPECT_NE(first, sceneToYaml(generateIodox(b), "."));
}

TEST(Iodox, StoriesParameterAndRangeChecks) {
  IodoxParams two;
  two.stories = 2;
  const Scene scene = generateIodox(two);
  Eigen::AlignedBox3d frame;
  for (const Object& o : scene.objects)
    if (startsWith(o.group, "frame/")) frame.extend(worldBounds(o));
  EXPECT_NEAR(frame.max().z(), 16.0 * kFoot_m, kTol);
  IodoxParams bad;
  bad.stories = 9;
  EXPECT_THROW(generateIodox(bad), artisan::Error);
  bad = {};
  bad.grating_pitch_m = 0.001;
  EXPECT_THROW(generateIodox(bad), artisan::Error);
}

TEST(Iodox, CommittedSceneFileIsTheDefaultGeneration) {
  const Scene generated = generateIodox();
  const Scene loaded = loadScene(resolveScene("iodox", ARTISAN_SOURCE_DIR));
  ASSERT_EQ(loaded.objects.size(), generated.objects.size())
      << "regenerate with: artisan scenes generate -o scenes/iodox/iodox.yaml";
  // Saving groups objects by group path, so compare by name.
  std::map<std::string, const Object*> by_name;
  for (const Object& o : loaded.objects) by_name[o.name] = &o;
  for (const Object& o : generated.objects) {
    SCOPED_TRACE(o.name);
    ASSERT_EQ(by_name.count(o.name), 1u);
    const Object& l = *by_name[o.name];
    EXPECT_EQ(l.group, o.group);
    EXPECT_EQ(l.shape.index(), o.shape.index());
    EXPECT_NEAR((l.X_WO.matrix() - o.X_WO.matrix()).norm(), 0.0, 1e-12);
  }
  ASSERT_GE(loaded.sensor_poses.size(), 3u);
}

TEST(Iodox, SensorPosesAreOutsideAndSeePipes) {
  const Scene scene = generateIodox();
  ASSERT_GE(scene.sensor_poses.size(), 3u);
  const Eigen::Vector3d centre(0.5 * 14 * kFoot_m, 0.5 * 14 * kFoot_m, 12 * kFoot_m);
  for (const SensorPose& pose : scene.sensor_poses) {
    SCOPED_TRACE(pose.name);
    const Eigen::Vector3d p_WS = pose.X_WS.translation();
    EXPECT_TRUE(p_WS.x() < -0.5 || p_WS.y() < -0.5 || p_WS.x() > 14 * kFoot_m + 0.5 ||
                p_WS.y() > 14 * kFoot_m + 0.5)
        << "outside the frame";
    const double distance_m = (p_WS - centre).norm();
    EXPECT_GT(distance_m, 6.0);
    EXPECT_LT(distance_m, 10.5);
    // A kGrid x kGrid scan over the 60 x 60 deg field of view, 2-40 m; pipes are thin, about
    // 1-1.5 % of the rays of the default cell land on them (hundreds of pixels at 256 x 256).
    constexpr int kGrid = 64;
    int pipe_hits = 0;
    const double half_fov_rad = 30.0 * std::numbers::pi / 180.0;
    for (int r = 0; r < kGrid; ++r) {
      for (int c = 0; c < kGrid; ++c) {
        const double elevation = half_fov_rad * (1.0 - 2.0 * (r + 0.5) / kGrid);
        const double azimuth = half_fov_rad * (1.0 - 2.0 * (c + 0.5) / kGrid);
        const Eigen::Vector3d d_S(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
        const auto hit = intersectScene(scene, Ray{p_WS, pose.X_WS.linear() * d_S}, 2.0, 40.0);
        if (hit && scene.objects[static_cast<std::size_t>(hit->object_index)].role == Role::kPipe)
          ++pipe_hits;
      }
    }
    EXPECT_GE(pipe_hits, 25) << "of " << kGrid * kGrid << " rays";
  }
}

}  // namespace
}  // namespace artisan::scenes
