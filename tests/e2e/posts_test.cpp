// The testbed's 10 cm square support posts against the opt-in detectors (README "Opt-in
// detectors"): `--region-split` splits post-2 off pipe B's region, and the post, seen nearly
// face-on from `front` (one face and a grazing sliver of the next), passes for a r 5 cm
// cylinder; the corner rival measured along the rays (ExtractionParams::
// corner_residuals_along_rays) rejects it. Paper's noise, 16 frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "artisan/modeling/reconstruct.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"

namespace artisan {
namespace {

// Cylinders whose axis runs within 10 degrees of the object's z axis and within
// max(5 cm, r / 2) of it: the evaluation's matching (twin::evaluateCylinders).
int cylindersOn(const std::vector<modeling::Primitive>& prims, const scenes::Object& o,
                double radius_m, double* radius_error_m = nullptr) {
  const Eigen::Vector3d a = o.X_WO.linear().col(2);
  const Eigen::Vector3d p0 = o.X_WO.translation();
  int n = 0;
  for (const auto& p : prims) {
    const auto* c = std::get_if<modeling::CylinderPrimitive>(&p.shape);
    if (c == nullptr || std::abs(c->axis_direction_F.dot(a)) < std::cos(10.0 * M_PI / 180.0))
      continue;
    const Eigen::Vector3d d = c->axis_point_F - p0;
    if ((d - d.dot(a) * a).norm() > std::max(0.05, 0.5 * radius_m)) continue;
    ++n;
    if (radius_error_m != nullptr) *radius_error_m = c->radius_m - radius_m;
  }
  return n;
}

TEST(Posts, RegionSplitPostIsACornerAlongTheRays) {
  const scenes::Scene scene =
      scenes::loadScene(std::string(ARTISAN_SOURCE_DIR) + "/scenes/testbed/testbed.yaml");
  const sensorsim::Scanner scanner(scene);
  const scenes::SensorPose& front = scene.sensor_poses.front();
  ASSERT_EQ(front.name, "front");
  std::vector<OrganizedScan> frames;
  for (auto& f : scanner.scanSequence(front.X_WS, 16, 4)) frames.push_back(std::move(f.scan));
  const scenes::Object* post = nullptr;
  const scenes::Object* pipe_c = nullptr;
  for (const auto& o : scene.objects) {
    if (o.name == "post-2") post = &o;
    if (o.name == "pipe-C") pipe_c = &o;
  }
  ASSERT_NE(post, nullptr);
  ASSERT_NE(pipe_c, nullptr);
  const double post_half_width_m = 0.05;
  const double pipe_c_radius_m = std::get<scenes::Cylinder>(pipe_c->shape).radius_m;

  modeling::ReconstructionParams split;
  split.region_split.enabled = true;
  const modeling::ModelResult without = modeling::reconstruct(frames, split);
  modeling::ReconstructionParams corner = split;
  corner.extraction.corner_residuals_along_rays = true;
  const modeling::ModelResult with = modeling::reconstruct(frames, corner);
  const int post_without = cylindersOn(without.primitives, *post, post_half_width_m);
  const int post_with = cylindersOn(with.primitives, *post, post_half_width_m);
  double c_error_m = NAN;
  const int c_with = cylindersOn(with.primitives, *pipe_c, pipe_c_radius_m, &c_error_m);
  std::printf(
      "cylinders on post-2: %d without the corner along the rays, %d with; pipe C %d "
      "(radius error %+.1f mm)\n",
      post_without, post_with, c_with, c_error_m * 1e3);
  for (const auto& r : with.rejected) {
    if (r.reason.find("along the rays") != std::string::npos)
      std::printf("region %d (%zu points): %s\n", r.region, r.point_count, r.reason.c_str());
  }
  // The premise: region splitting alone takes the post for a pipe on this scan.
  EXPECT_EQ(post_without, 1);
  EXPECT_EQ(post_with, 0);
  // Pipe C (13 cm, 1415 pixels) stays, as accurate as the support refinement makes it.
  EXPECT_EQ(c_with, 1);
  EXPECT_LT(std::abs(c_error_m), 0.005);
}

}  // namespace
}  // namespace artisan
