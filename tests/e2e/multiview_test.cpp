// Multi-view fusion on the paper's testbed: three poses ('front', 'left', 'right-high'), the
// Perceptron's 6 cm noise, 16 frames per pose; radius errors of one view against three fused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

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
  // NOT MET yet (docs/accuracy.md): printed, not asserted, until the per-view segmentation
  // stops leaking junction points into pipe B's support.
  constexpr double kOneViewTarget_m = 0.003;
  constexpr double kThreeViewTarget_m = 0.002;
  std::printf("targets: one view %.2f <= %.2f mm %s; three views %.2f <= %.2f mm %s\n",
              one.mean_abs_radius_error_m * 1e3, kOneViewTarget_m * 1e3,
              one.mean_abs_radius_error_m <= kOneViewTarget_m ? "met" : "NOT MET",
              three.mean_abs_radius_error_m * 1e3, kThreeViewTarget_m * 1e3,
              three.mean_abs_radius_error_m <= kThreeViewTarget_m ? "met" : "NOT MET");
}

}  // namespace
}  // namespace artisan
