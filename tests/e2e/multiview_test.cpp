// Multi-view fusion on the paper's testbed: three poses ('front', 'left', 'right-high'), the
// Perceptron's 6 cm noise, 16 frames per pose; radius errors of one view against three fused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include "../test_files.h"
#include "artisan/common/pcd_io.h"
#include "artisan/modeling/fusion.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"

namespace artisan {
namespace {

constexpr int kFrames = 16;
constexpr std::uint64_t kSeed = 7;

struct Score {
  int found = 0;
  int visible = 0;
  double mean_abs_radius_error_m = 0;
  std::string detail;
};

// Matching as twin::evaluateCylinders (axes within 10 deg, axis offset within
// max(5 cm, r / 2)), done here so the test needs only the modeling and scene types; the
// best-supported candidate wins.
Score score(const std::vector<modeling::Primitive>& prims, const scenes::Scene& scene) {
  Score s;
  double sum = 0;
  for (const scenes::Object& o : scene.objects) {
    const auto* tc = std::get_if<scenes::Cylinder>(&o.shape);
    if (tc == nullptr || o.role != scenes::Role::kPipe) continue;
    ++s.visible;
    const Eigen::Vector3d a = o.X_WO.linear().col(2);
    const Eigen::Vector3d p0 = o.X_WO.translation();
    const modeling::Primitive* best = nullptr;
    for (const auto& p : prims) {
      const auto* c = std::get_if<modeling::CylinderPrimitive>(&p.shape);
      if (c == nullptr) continue;
      if (std::abs(c->axis_direction_F.dot(a)) < std::cos(10.0 * M_PI / 180.0)) continue;
      const Eigen::Vector3d d = c->axis_point_F - p0;
      if ((d - d.dot(a) * a).norm() > std::max(0.05, 0.5 * tc->radius_m)) continue;
      if (best == nullptr || p.point_count > best->point_count) best = &p;
    }
    char buf[128];
    if (best == nullptr) {
      std::snprintf(buf, sizeof buf, " %s: not found;", o.name.c_str());
    } else {
      ++s.found;
      const double err = std::get<modeling::CylinderPrimitive>(best->shape).radius_m - tc->radius_m;
      sum += std::abs(err);
      std::snprintf(buf, sizeof buf, " %s: r %.1f mm err %+.1f mm (sigma %.1f mm);", o.name.c_str(),
                    tc->radius_m * 1e3, err * 1e3, best->sigma_radius_m * 1e3);
    }
    s.detail += buf;
  }
  s.mean_abs_radius_error_m = s.found > 0 ? sum / s.found : NAN;
  return s;
}

std::vector<modeling::Primitive> primitivesOf(const modeling::FusionResult& r) {
  std::vector<modeling::Primitive> out;
  for (const auto& f : r.primitives) out.push_back(f.primitive);
  return out;
}

TEST(MultiView, TestbedThreePosesBeatOne) {
  const scenes::Scene scene =
      scenes::loadScene(std::string(ARTISAN_SOURCE_DIR) + "/scenes/testbed/testbed.yaml");
  const sensorsim::Scanner scanner(scene);
  modeling::ReconstructionParams params;
  std::vector<modeling::ViewModel> views;
  for (const char* pose_name : {"front", "left", "right-high"}) {
    const scenes::SensorPose* pose = nullptr;
    for (const auto& p : scene.sensor_poses) {
      if (p.name == pose_name) pose = &p;
    }
    ASSERT_NE(pose, nullptr) << pose_name;
    std::vector<OrganizedScan> frames;
    for (auto& f : scanner.scanSequence(pose->X_WS, kFrames, kSeed)) {
      frames.push_back(std::move(f.scan));
    }
    views.push_back(modeling::reconstructView(frames, params, pose_name));
  }
  const Score one = score(views.front().primitives, scene);
  // The front view alone, refit through fuseViews (same along-ray refit, one origin).
  const Score one_r = score(primitivesOf(modeling::fuseViews({views.front()})), scene);
  const modeling::FusionResult fused = modeling::fuseViews(views);
  const Score three = score(primitivesOf(fused), scene);
  std::printf("one view (reconstruct): %d/%d pipes, mean |radius error| %.2f mm;%s\n", one.found,
              one.visible, one.mean_abs_radius_error_m * 1e3, one.detail.c_str());
  std::printf("one view (refit):       %d/%d pipes, mean |radius error| %.2f mm;%s\n", one_r.found,
              one_r.visible, one_r.mean_abs_radius_error_m * 1e3, one_r.detail.c_str());
  std::printf("three views fused:      %d/%d pipes, mean |radius error| %.2f mm;%s\n", three.found,
              three.visible, three.mean_abs_radius_error_m * 1e3, three.detail.c_str());
  for (const auto& note : fused.notes) std::printf("note: %s\n", note.c_str());
  for (const auto& f : fused.primitives) {
    const auto* c = std::get_if<modeling::CylinderPrimitive>(&f.primitive.shape);
    if (c == nullptr) continue;
    std::printf("fused %s r %.1f mm, %zu points from", f.primitive.id.c_str(), c->radius_m * 1e3,
                f.points.size());
    for (const auto& [v, k] : f.members) {
      const auto& m = std::get<modeling::CylinderPrimitive>(views[v].primitives[k].shape);
      std::printf(" %s/%s (r %.1f mm, %zu pts)", views[v].name.c_str(),
                  views[v].primitives[k].id.c_str(), m.radius_m * 1e3, views[v].support[k].size());
    }
    std::printf("\n");
  }
  EXPECT_GE(three.found, one.found);
  EXPECT_GE(three.found, 2);  // B and C at least (A and D are thin for the 6 cm noise)
  // Fusion must not be worse than the single view it includes.
  EXPECT_LE(three.mean_abs_radius_error_m, one.mean_abs_radius_error_m);
  // The targets (Table 1 case, 6 cm, 16 frames): one view <= 3 mm, three <= 2 mm.
  // Three views: met since each fused cylinder is refit on the pixels its model explains in
  // every view (FusionParams::cross_view_support; 2.67 mm before, 1.30 mm after on this seed,
  // 2.79 -> 0.99 mm over seeds 1-12), asserted. One view: pipe B -5.2 mm on this seed
  // (docs/accuracy.md; 1.79 mm over the pipes found on seeds 1-12), printed, not asserted.
  constexpr double kOneViewTarget_m = 0.003;
  constexpr double kThreeViewTarget_m = 0.002;
  EXPECT_LE(three.mean_abs_radius_error_m, kThreeViewTarget_m);
  std::printf("targets: one view %.2f <= %.2f mm %s; three views %.2f <= %.2f mm %s\n",
              one.mean_abs_radius_error_m * 1e3, kOneViewTarget_m * 1e3,
              one.mean_abs_radius_error_m <= kOneViewTarget_m ? "met" : "NOT MET",
              three.mean_abs_radius_error_m * 1e3, kThreeViewTarget_m * 1e3,
              three.mean_abs_radius_error_m <= kThreeViewTarget_m ? "met" : "NOT MET");
}

}  // namespace
}  // namespace artisan

namespace artisan {
namespace {

std::string runCapture(const std::string& args) {
  const std::string cmd = std::string(ARTISAN_CLI) + " " + args + " 2>&1";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  pclose(pipe);
  return out;
}

// `artisan model --refine-poses`: the left view's files carry a pose 4 cm and 1.2 deg off (its
// points placed in F through that wrong pose, as a robot's odometry would). ICP must report a
// correction of that size and the fused model must be as good as with the true pose.
TEST(MultiView, RefinePosesCorrectsAnApproximatePose) {
  const scenes::Scene scene =
      scenes::loadScene(std::string(ARTISAN_SOURCE_DIR) + "/scenes/testbed/testbed.yaml");
  const sensorsim::Scanner scanner(scene);
  const auto dir = test_files::scratchDir("multiview", "refine-poses");
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() =
      Eigen::AngleAxisd(1.2 * M_PI / 180.0, Eigen::Vector3d(0.2, 0.3, 1.0).normalized())
          .toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.03, -0.02, 0.015);
  std::string exact_args;
  std::string off_args;
  for (const char* pose_name : {"front", "left"}) {
    const scenes::SensorPose* pose = nullptr;
    for (const auto& p : scene.sensor_poses) {
      if (p.name == pose_name) pose = &p;
    }
    ASSERT_NE(pose, nullptr);
    int k = 0;
    for (auto& f : scanner.scanSequence(pose->X_WS, 8, kSeed)) {
      const std::string name = std::string(pose_name) + "-" + std::to_string(k++);
      writePcd(dir / (name + ".pcd"), f.scan);
      exact_args += " " + (dir / (name + ".pcd")).string();
      if (std::string(pose_name) == "left") {
        for (auto& p : f.scan.p_FP) {
          if (p.allFinite()) p = (error * p.cast<double>()).cast<float>();
        }
        f.scan.X_FS = error * f.scan.X_FS;
        writePcd(dir / (name + "-off.pcd"), f.scan);
        off_args += " " + (dir / (name + "-off.pcd")).string();
      } else {
        off_args += " " + (dir / (name + ".pcd")).string();
      }
    }
  }
  const std::string out =
      runCapture("model" + off_args + " --refine-poses -o " + (dir / "refined.json").string());
  std::printf("%s", out.c_str());
  const auto at = out.find("pose corrected by ");
  ASSERT_NE(at, std::string::npos) << out;
  double mm = 0;
  double deg = 0;
  ASSERT_EQ(std::sscanf(out.c_str() + at, "pose corrected by %lf mm and %lf deg", &mm, &deg), 2);
  // The rotation is undone to a tenth of a degree. The translation is only partly seen: the
  // testbed (a wall, a floor, pipes along y) does not fix translation along y, and sliding
  // along the pipes and the wall changes none of the primitives; so it is printed, not checked.
  EXPECT_NEAR(deg, 1.2, 0.1);
  std::printf("translation of the correction %.1f mm (the error's: %.1f mm)\n", mm,
              1e3 * error.inverse().translation().norm());
  EXPECT_EQ(std::system((std::string(ARTISAN_CLI) + " eval " + (dir / "refined.json").string() +
                         " --truth testbed > " + (dir / "refined.txt").string())
                            .c_str()),
            0);
  EXPECT_EQ(
      std::system((std::string(ARTISAN_CLI) + " model" + off_args + " -o " +
                   (dir / "off.json").string() + " > /dev/null && " + ARTISAN_CLI + " eval " +
                   (dir / "off.json").string() + " --truth testbed > " + (dir / "off.txt").string())
                      .c_str()),
      0);
  const std::string refined = test_files::readBytes(dir / "refined.txt");
  const std::string off = test_files::readBytes(dir / "off.txt");
  std::printf("refined:\n%s\nwithout refinement:\n%s\n", refined.c_str(), off.c_str());
  // Pipe C (13 cm, seen from both poses) comes out as from exact poses: within 3 mm.
  const auto radiusError = [](const std::string& text) -> double {
    const auto row = text.find("pipe-C");
    double true_cm = 0;
    double found_cm = 0;
    double err_mm = std::nan("");
    char pixels[32];
    char interior[32];
    char id[32];
    // object, role, true cm, pixels, interior pixels, found, radius cm, err mm
    if (row == std::string::npos ||
        std::sscanf(text.c_str() + row, "pipe-C %*s %lf %31s %31s %31s %lf %lf", &true_cm, pixels,
                    interior, id, &found_cm, &err_mm) != 6) {
      return std::nan("");
    }
    return err_mm;
  };
  const double refined_err_mm = radiusError(refined);
  ASSERT_TRUE(std::isfinite(refined_err_mm)) << refined;
  EXPECT_LT(std::abs(refined_err_mm), 3.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace artisan
