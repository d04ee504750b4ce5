// Multi-view fusion on the paper's testbed: three poses ('front', 'left', 'right-high'), the
// Perceptron's 6 cm noise, 16 frames per pose; radius errors of one view against three fused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "artisan/modeling/fusion.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"
#include "artisan/twin/evaluation.h"
#include "artisan/twin/world_model.h"

namespace artisan {
namespace {

constexpr int kFrames = 16;
constexpr std::uint64_t kSeed = 7;

twin::WorldModel toWorld(const std::vector<modeling::Primitive>& primitives) {
  twin::WorldModel world;
  for (const auto& p : primitives) {
    twin::WorldPrimitive wp;
    wp.primitive = p;
    world.primitives.push_back(std::move(wp));
  }
  return world;
}

struct Score {
  int found = 0;
  int visible = 0;
  double mean_abs_radius_error_m = 0;
  std::string detail;
};

Score score(const twin::WorldModel& world, const scenes::Scene& scene) {
  const twin::EvaluationReport r = twin::evaluateCylinders(world, scene);
  Score s;
  double sum = 0;
  for (const auto& m : r.cylinders) {
    if (m.role != scenes::Role::kPipe) continue;
    ++s.visible;
    char buf[128];
    if (m.primitive < 0) {
      std::snprintf(buf, sizeof buf, " %s: not found;", m.truth_name.c_str());
    } else {
      ++s.found;
      sum += std::abs(m.radius_error_m);
      std::snprintf(buf, sizeof buf, " %s: r %.1f mm err %+.1f mm;", m.truth_name.c_str(),
                    m.true_radius_m * 1e3, m.radius_error_m * 1e3);
    }
    s.detail += buf;
  }
  s.mean_abs_radius_error_m = s.found > 0 ? sum / s.found : NAN;
  return s;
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
  const Score one = score(toWorld(views.front().primitives), scene);
  // The front view alone, refit through fuseViews (same along-ray refit, one origin).
  const modeling::FusionResult one_refit = modeling::fuseViews({views.front()});
  std::vector<modeling::Primitive> refit_prims;
  for (const auto& f : one_refit.primitives) refit_prims.push_back(f.primitive);
  const Score one_r = score(toWorld(refit_prims), scene);
  const modeling::FusionResult fused = modeling::fuseViews(views);
  std::vector<modeling::Primitive> fused_prims;
  for (const auto& f : fused.primitives) fused_prims.push_back(f.primitive);
  const Score three = score(toWorld(fused_prims), scene);
  std::printf("one view (reconstruct): %d/%d pipes, mean |radius error| %.2f mm;%s\n", one.found,
              one.visible, one.mean_abs_radius_error_m * 1e3, one.detail.c_str());
  std::printf("one view (refit):       %d/%d pipes, mean |radius error| %.2f mm;%s\n", one_r.found,
              one_r.visible, one_r.mean_abs_radius_error_m * 1e3, one_r.detail.c_str());
  std::printf("three views fused:      %d/%d pipes, mean |radius error| %.2f mm;%s\n", three.found,
              three.visible, three.mean_abs_radius_error_m * 1e3, three.detail.c_str());
  for (const auto& note : fused.notes) std::printf("note: %s\n", note.c_str());
  EXPECT_GE(three.found, one.found);
  // The targets (Table 1 case, 6 cm, 16 frames): one view <= 3 mm, three <= 2 mm.
  constexpr double kThreeViewTarget_m = 0.002;
  EXPECT_LE(three.mean_abs_radius_error_m, kThreeViewTarget_m);
}

}  // namespace
}  // namespace artisan
